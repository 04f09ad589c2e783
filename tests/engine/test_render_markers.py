"""Marker geometry and instance packing (no GL), and the marker drawer on screen (GL)."""

from __future__ import annotations

import numpy as np
import pytest

from engine.render.marker_shapes import Markers, unit_cylinder


def test_unit_cylinder_spans_radius_one_from_y0_to_y1_with_outward_normals():
    positions, normals, indices = unit_cylinder(12)
    assert positions.shape == normals.shape == (24, 3) and indices.shape == (24, 3)
    assert np.allclose(np.hypot(positions[:, 0], positions[:, 2]), 1.0)
    assert set(np.round(positions[:, 1], 6)) == {0.0, 1.0}
    assert np.allclose(normals[:, [0, 2]], positions[:, [0, 2]]) and np.allclose(normals[:, 1], 0.0)
    assert indices.max() == 23 and len(np.unique(indices)) == 24, "every vertex is used"
    with pytest.raises(ValueError, match="segments"):
        unit_cylinder(2)


def test_markers_broadcast_and_pack_nine_floats_per_instance():
    m = Markers([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], radius=0.5, height=[2.0, 3.0], color=(1.0, 0.5, 0.0, 0.8))
    rows = m.instance_data()
    assert rows.shape == (2, 9) and rows.dtype == np.float32
    assert np.allclose(rows[1], [4.0, 5.0, 6.0, 0.5, 3.0, 1.0, 0.5, 0.0, 0.8])
    both = Markers.concatenate([m, m])
    assert both.base_ws.shape == (4, 3) and np.allclose(both.height, [2.0, 3.0, 2.0, 3.0])
    assert Markers.concatenate([]).instance_data().shape == (0, 9)


@pytest.mark.parametrize("kwargs, fragment", [
    ({"color": (1.0, 0.0, 0.0)}, "color must be"),
    ({"radius": [np.nan]}, "radius holds non-finite"),
])
def test_bad_markers_are_refused_by_name(kwargs, fragment):
    args = {"base_ws": [[0.0, 0.0, 0.0]], "radius": 1.0, "height": 1.0, "color": (1, 1, 1, 1)} | kwargs
    with pytest.raises(ValueError, match=fragment):
        Markers(**args)


@pytest.mark.gl
def test_marker_drawer_draws_every_marker_in_one_call_where_it_stands(gl_window):
    from engine.render.camera import OrbitCamera
    from engine.render.gpu import read_pixels_rgba
    from engine.render.markers import MarkerDrawer
    from engine.render.scene import SKY_COLOR, SceneRenderer

    size = 160
    camera = OrbitCamera(target=np.array([0.0, 1.0, 0.0]), yaw=0.0, pitch=0.0, distance=8.0)
    scene, drawer = SceneRenderer(msaa=0), MarkerDrawer()
    markers = Markers([[-1.5, 0.0, 0.0], [1.5, 0.0, 0.0]], radius=0.3, height=2.0,
                      color=[(1.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0, 1.0)])
    gl_window.switch_to()
    scene.draw([], camera, size, size)  # drawn straight into the window: the drawer adds to it
    drawer.draw(markers, camera, size, size, fade=1.0)
    pixels = read_pixels_rgba(size, size)[..., :3].astype(int)
    assert drawer.draw_calls == 1
    multisampled = SceneRenderer()  # the scene draws them itself into its multisampled frame
    multisampled.draw([], camera, size, size, markers=markers)
    assert multisampled.draw_calls == 1
    (lx, ly), (rx, ry) = camera.project(markers.base_ws + [0.0, 1.0, 0.0], size, size)
    for shot in (pixels, read_pixels_rgba(size, size)[..., :3].astype(int)):
        left, right = shot[size - 1 - int(ly), int(lx)], shot[size - 1 - int(ry), int(rx)]
        assert left[0] > 120 and left[2] < 60, f"red marker on the left, got {left}"
        assert right[2] > 120 and right[0] < 60, f"blue marker on the right, got {right}"
    sky = np.round(np.array(SKY_COLOR) * 255)
    assert np.abs(pixels[size // 2, size // 2] - sky).sum() < 12, "nothing drawn between them"
    drawer.delete()
