"""Highlights are rings painted on the ground: the model keeps its colours, the ring shows around it."""

from __future__ import annotations

import numpy as np
import pytest

from engine.maths.transforms import translation
from engine.render.camera import OrbitCamera
from engine.render.highlight import MAX_RINGS, NESTED_STEP, SELECTION_COLOR, Highlight, ring_uniforms
from engine.terrain.profile import flat_profile
from tests.conftest import GL_WINDOW_SIZE, box_chain_model


def test_rings_of_one_instance_nest_and_extra_ones_are_left_out():
    highlights = [Highlight(0, 1), Highlight(0, 2, dashed=True), Highlight(0, 1, (0.2, 0.5, 1.0))]
    rings, colors, count = ring_uniforms(highlights, [[1.0, 2.0], [3.0, 4.0], [1.0, 2.0]], [0.5, 0.5, 0.5])
    assert count == 3 and len(rings) == len(colors) == MAX_RINGS
    assert rings[0] == (1.0, 2.0, 0.5, 0.0) and rings[1] == (3.0, 4.0, 0.5, 1.0)
    assert rings[2] == (1.0, 2.0, 0.5 * NESTED_STEP, 0.0), "the second ring of instance 1 lies outside"
    assert colors[2] == (0.2, 0.5, 1.0) and rings[3] == (0.0, 0.0, 0.0, 0.0)
    many = [Highlight(0, i) for i in range(MAX_RINGS + 3)]
    assert ring_uniforms(many, np.zeros((len(many), 2)), [1.0] * len(many))[2] == MAX_RINGS


@pytest.mark.parametrize("color", [(1.0, 0.5), (0.0, 2.0, 0.0), (float("nan"), 0.0, 0.0)])
def test_a_bad_ring_colour_is_refused(color):
    with pytest.raises(ValueError, match="Highlight: color"):
        Highlight(0, 0, color)


@pytest.mark.gl
def test_the_selection_is_a_ring_on_the_ground_and_the_model_keeps_its_colours(gl_window):
    from engine.render.gpu import read_pixels_rgba
    from engine.render.scene import DrawBatch, SceneRenderer

    renderer = SceneRenderer()
    renderer.set_terrain(flat_profile(), (-3.0, 3.0), (-3.0, 3.0))
    model = box_chain_model()  # 1.5 m tall: a ring of radius 0.45 m
    batch = DrawBatch(model, np.stack([translation([x, 0.0, 0.0]) @ model.skeleton.rest_global()
                                       for x in (-0.8, 0.8)]))
    camera = OrbitCamera(target=np.array([0.0, 0.6, 0.0]), yaw=0.0, pitch=0.9, distance=4.5)

    def shot(**kwargs):
        renderer.draw([batch], camera, *GL_WINDOW_SIZE, **kwargs)
        return read_pixels_rgba(*GL_WINDOW_SIZE)[..., :3].astype(int)

    plain, selected = shot(), shot(selected=(0, 1))
    both = shot(selected=(0, 1), highlights=[Highlight(0, 0, (0.2, 0.5, 1.0), dashed=True)])

    def pixel(p):  # (row, column) of a world point
        x, y = camera.project(np.asarray([p], dtype=float), *GL_WINDOW_SIZE)[0]
        return int(GL_WINDOW_SIZE[1] - 1 - y), int(x)

    def around(x):
        return [pixel([x + 0.45 * np.cos(a), 0.0, 0.45 * np.sin(a)])
                for a in np.linspace(0.0, 2 * np.pi, 48, endpoint=False)]

    for p in [pixel([x, 0.75, 0.0]) for x in (-0.8, 0.8)] + [pixel([0.0, 0.0, 1.2])] + around(-0.8):
        assert np.array_equal(selected[p], plain[p]), "the models and the ground off the ring keep colours"
    orange = [selected[p][0] > plain[p][0] + 30 and selected[p][0] > selected[p][2] + 100
              for p in around(0.8)]
    assert sum(orange) >= 36, "an orange ring around the selected walker (the box hides some of it)"
    core = np.all(np.abs(selected - np.array(SELECTION_COLOR) * 255) <= 2, axis=-1)
    assert core.sum() >= 40, "its middle in the selection colour itself, unlit"
    assert all(np.array_equal(both[p], selected[p]) for p in around(0.8)), "the other ring leaves this one"
    blue = [both[p][2] > both[p][0] + 60 for p in around(-0.8)]
    assert 12 <= sum(blue) <= 40, "a dashed blue ring around the other walker"
