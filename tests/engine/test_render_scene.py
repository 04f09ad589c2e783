"""The frame renderer: draw calls per primitive whatever the instance count, one palette upload, modes."""

from __future__ import annotations

import numpy as np
import pytest

from engine.maths.transforms import translation
from engine.render.camera import OrbitCamera
from engine.terrain.profile import stairs_profile
from tests.conftest import GL_WINDOW_SIZE, box_chain_model

DIFFERENT = 30  # summed RGB difference that counts as drawn


def crowd(model, count: int) -> np.ndarray:
    rest = model.skeleton.rest_global()
    return np.stack([translation([0.6 * (i % 5), 0.0, -0.6 * (i // 5)]) @ rest for i in range(count)])


@pytest.fixture(scope="module")
def renderer(gl_window):
    from engine.render.scene import SceneRenderer

    gl_window.switch_to()
    r = SceneRenderer()
    r.set_terrain(stairs_profile(0.15, 0.4, start=5.0), (-3.0, 8.0), (-4.0, 4.0))
    return r


def draw(renderer, batches, **kwargs):
    from engine.render.gpu import read_pixels_rgba

    camera = OrbitCamera(target=np.array([1.2, 0.7, -1.0]), yaw=0.3, pitch=0.35, distance=6.0)
    renderer.draw(batches, camera, *GL_WINDOW_SIZE, **kwargs)
    return read_pixels_rgba(*GL_WINDOW_SIZE), camera


@pytest.mark.gl
@pytest.mark.parametrize("display, calls", [("skin", 3), ("skeleton", 3), ("both", 4)])
def test_draw_calls_do_not_grow_with_the_walker_count(renderer, display, calls):
    from engine.render.scene import DrawBatch

    model = box_chain_model()
    for count in (1, 40):
        draw(renderer, [DrawBatch(model, crowd(model, count))], display=display, skinning="dqs")
        assert renderer.draw_calls == calls  # terrain + shadows + (one primitive and/or one bone shape)
        assert renderer.palette_uploads == (0 if display == "skeleton" else 1)


@pytest.mark.gl
def test_two_models_share_one_palette_upload(renderer):
    from engine.render.scene import DrawBatch

    a, b = box_chain_model(3), box_chain_model(5)
    draw(renderer, [DrawBatch(a, crowd(a, 4)), DrawBatch(b, crowd(b, 2) @ translation([0.0, 0.0, 2.0]))])
    assert renderer.palette_uploads == 1 and renderer.draw_calls == 4


@pytest.mark.gl
@pytest.mark.parametrize("display", ["skin", "skeleton", "both"])
def test_instances_appear_where_they_stand(renderer, display):
    from engine.render.scene import DrawBatch

    model = box_chain_model()
    joint_ws = crowd(model, 10)
    empty, _ = draw(renderer, [])
    shot, camera = draw(renderer, [DrawBatch(model, joint_ws)], display=display, selected=(0, 3))
    # The widest point of the middle bone (a fifth up from its joint), inside the middle box too.
    mid = 0.8 * joint_ws[:, 1, :3, 3] + 0.2 * joint_ws[:, 2, :3, 3]
    px = camera.project(mid, *GL_WINDOW_SIZE)
    rows = (GL_WINDOW_SIZE[1] - 1 - px[:, 1]).astype(int)
    cols = px[:, 0].astype(int)
    diff = np.abs(shot[rows, cols, :3].astype(int) - empty[rows, cols, :3].astype(int)).sum(axis=1)
    assert np.all(diff > DIFFERENT), diff


@pytest.mark.gl
def test_bad_batches_are_refused_by_name(renderer):
    from engine.render.scene import DrawBatch

    model = box_chain_model()
    with pytest.raises(ValueError, match="display mode"):
        draw(renderer, [], display="wireframe")
    with pytest.raises(ValueError, match=r"joint_ws of <box chain> must be \(W, 3, 4, 4\)"):
        draw(renderer, [DrawBatch(model, np.zeros((2, 4, 4, 4)))])


@pytest.mark.gl
def test_unreadable_texture_falls_back_to_the_colour_with_a_warning(gl_window, tmp_path):
    from engine.assets.model import Material
    from engine.render.model_gpu import load_texture

    broken = tmp_path / "skin_D.png"
    broken.write_bytes(b"not a png at all")
    with pytest.warns(UserWarning, match="skin_D.png"):
        assert load_texture(Material("skin", texture_path=str(broken))) is None
    assert load_texture(Material("plain")) is None
    good = load_texture(Material("adult", texture_path=character_texture()))
    assert good is not None and good.width > 0


def character_texture() -> str:
    from pathlib import Path

    from assets import character_path

    return str(Path(character_path("adult")).with_name("adult_D.png"))
