"""Reference pictures of the shared humanoids, drawn by the renderer, and how a new picture compares.

``tests/engine/test_render_pictures.py`` draws each humanoid of ``../shared/models`` in its rest pose
from the front and the side and compares the pixels with ``tests/engine/references/<name>_<view>.png``.
After a change to the picture that is meant (a new light, another colour space), look at the new
pictures and store them: ``PYGLET_HEADLESS=true PYOPENGL_PLATFORM=egl python -m
tests.engine.render_references`` (``--out DIR`` writes them elsewhere, to look at first).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from tests.shared_models import SHARED_MODELS as MODELS_DIR

ROOT = Path(__file__).resolve().parents[2]
REFERENCES = Path(__file__).resolve().parent / "references"

HUMANOIDS = {
    "riggedfigure": "dae_riggedfigure_blender/RiggedFigure.dae",
    "cesiumman_dae": "dae_cesiumman_blender/CesiumMan.dae",
    "cesiumman_glb": "glb_cesiumman_collada2gltf/CesiumMan.glb",
    "cts_boy": "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae",
    "kaykit": "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf",
    "godot_robot": "glb_godot_platformer_robot/player.glb",
    "robot_expressive": "glb_robot_expressive/RobotExpressive.glb",
}
"""Picture name -> model under ``../shared/models``."""

VIEWS = ("front", "side")
SIZE = (120, 160)
"""Width and height of one picture, pixels."""

MEAN_LEVELS = 3.0
"""A picture matches its reference when, over the pixels where the reference shows the model (it
differs from the empty scene), they differ by at most this many levels (of 255) on average ..."""

CHANGED_LEVELS, CHANGED_SHARE = 48, 0.03
"""... and at most this share of those pixels differs by more than this many levels in some channel
(another driver's rounding moves an edge by a pixel, not the colours). On this machine: the same
picture twice 0 levels; sRGB colours left undecoded put RiggedFigure 18-20 levels off, a sun 10 %
dimmer the models 1.4-4.2, drawing without anti-aliasing 2.8-9.5 and 0.5-8.7 % of the pixels."""

MODEL_LEVELS = 8
"""A pixel shows the model where the reference differs from the empty scene by more than this."""


def render(name: str, empty: bool = False) -> dict[str, np.ndarray]:
    """``view -> (H, W, 3)`` uint8 pictures of humanoid ``name`` in its rest pose (needs a GL context):
    on flat ground, lit by the scene's light, multisampled, the camera level at mid-height, in front
    of the face (found as the gait finds it) and on the model's left; with ``empty`` the same views
    without the model."""
    from engine.assets import load_model
    from engine.render.camera import OrbitCamera
    from engine.render.gpu import read_pixels_rgba
    from engine.render.scene import DrawBatch, SceneRenderer
    from engine.terrain import flat_profile
    from gait_systems.rig import build_gait_rig

    model = load_model(MODELS_DIR / HUMANOIDS[name])
    facing = build_gait_rig(model).facing_ms.T @ np.array([1.0, 0.0, 0.0])  # the face, as loaded
    low, high = model.bounds()
    height = float(high[1] - low[1])
    renderer = SceneRenderer()
    renderer.set_terrain(flat_profile(), (-3.0 * height, 3.0 * height), (-3.0 * height, 3.0 * height),
                         spacing=(0.25 * height, 0.25 * height))
    batch = DrawBatch(model, model.skeleton.rest_global()[None])
    front = float(np.arctan2(facing[0], facing[2]))
    out = {}
    for view, yaw in zip(VIEWS, (front, front + 0.5 * np.pi), strict=True):
        camera = OrbitCamera(target=np.array([0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]),
                                              0.5 * (low[2] + high[2])]),
                             yaw=yaw, pitch=0.1, distance=2.6 * height)
        renderer.draw([] if empty else [batch], camera, *SIZE)
        out[view] = read_pixels_rgba(*SIZE)[..., :3].copy()
    renderer.forget_model(model)
    return out


def difference(picture: np.ndarray, reference: np.ndarray, empty: np.ndarray) -> tuple[float, float]:
    """``(mean level difference, share off by more than CHANGED_LEVELS)`` of ``picture`` against
    ``reference`` over the pixels where the reference shows the model (differs from ``empty``, the scene
    without it, by more than :data:`MODEL_LEVELS`)."""
    model = np.abs(reference.astype(int) - empty.astype(int)).max(axis=-1) > MODEL_LEVELS
    delta = np.abs(picture.astype(int) - reference.astype(int))[model]
    if delta.size == 0:
        return 0.0, 0.0
    return float(delta.mean()), float(np.mean(delta.max(axis=-1) > CHANGED_LEVELS))


def reference_path(name: str, view: str, folder: Path = REFERENCES) -> Path:
    """Where the reference picture of humanoid ``name`` seen from ``view`` is stored."""
    return folder / f"{name}_{view}.png"


def main(argv: list[str] | None = None) -> int:
    """Write every reference picture (the command line of the module docstring)."""
    import pyglet

    from engine.assets.png import write_png
    from engine.render.window import open_window

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REFERENCES, help="folder to write to")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    window = open_window(*SIZE, visible=False)
    try:
        window.switch_to()
        for name in HUMANOIDS:
            for view, picture in render(name).items():
                write_png(reference_path(name, view, args.out), picture)
                print(f"wrote {reference_path(name, view, args.out)}")
    finally:
        window.close()
        pyglet.app.exit()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
