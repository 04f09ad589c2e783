"""Every humanoid of ``../shared/models`` (and the shipped adult) walking, side by side mid-stride.

``python examples/humanoid_lineup.py [--out docs/images/humanoids.png]`` spawns
each model with ``gait_systems.spawn_walker(model)`` alone (other rigs are
mapped automatically), walks it on flat ground until just after its second
heel strike (both feet down, the stride at its widest), draws it with
:class:`engine.render.scene.SceneRenderer` from the same three-quarter side
view, framed to its height, and sets the tiles in a row with the rig's
name, format and height. Off-screen through EGL when there is no display.

``--measures`` draws nothing: it walks them all for 10 s on flat ground and on
two random H = 0.3 profiles (as ``tests/gait/test_any_humanoid.py`` does) and
prints each one's largest joint-angle step per 60 Hz frame, planted slip and
deepest stance foot; then, walked 6 s on flat ground, how far each forearm (as
its mesh shows) hangs ahead of the vertical in mid-stance and the range of its
elbow's flexion (as ``tests/gait/test_rig_pose.py`` bounds them).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import pyglet

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT / ".." / "shared" / "models"
LINEUP = {
    "adult (shipped)": None,
    "RiggedFigure (.dae)": "dae_riggedfigure_blender/RiggedFigure.dae",
    "CesiumMan (.dae)": "dae_cesiumman_blender/CesiumMan.dae",
    "CesiumMan (.glb)": "glb_cesiumman_collada2gltf/CesiumMan.glb",
    "COLLADA-CTS boy (.dae)": "dae_cts_boy_joints_in_library_nodes/JointsInLN.dae",
    "KayKit mannequin (.gltf)": "gltf_kaykit_rig_medium_mannequin/manny_med_mod.gltf",
    "Godot robot (.glb)": "glb_godot_platformer_robot/player.glb",
    "RobotExpressive (.glb)": "glb_robot_expressive/RobotExpressive.glb",
}
"""Tile title -> model path under ``../shared/models`` (None: the shipped adult character)."""
TILE = (300, 420)
"""Width and height of one tile, pixels."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "docs" / "images" / "humanoids.png"))
    parser.add_argument("--measures", action="store_true", help="print the walking measures, draw nothing")
    args = parser.parse_args()
    if not SHARED.is_dir():  # the models made by others live beside the checkout, not in it
        parser.exit(2, f"humanoid_lineup: the humanoids it walks are in {SHARED.resolve()}, which is not "
                       "there (the project's shared test models, kept outside the repository)\n")
    if args.measures:
        print_measures()
        print_arm_measures()
        return
    if not os.environ.get("DISPLAY"):
        pyglet.options["headless"] = True

    import esper
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    import gait_systems
    from assets import character_path
    from engine.assets import load_model
    from engine.render.camera import OrbitCamera
    from engine.render.gpu import read_pixels_rgba
    from engine.render.scene import SceneRenderer
    from engine.render.window import open_window
    from engine.skinning import skin_vertices, skinning_palette
    from engine.terrain import flat_profile

    window = open_window(*TILE, visible=False)  # 8-bit colour (pyglet's off-screen default is RGB565)
    renderer = SceneRenderer()
    terrain = flat_profile()
    renderer.set_terrain(terrain, x_range=(-5.0, 15.0), z_range=(-5.0, 5.0), spacing=(0.5, 0.5))
    tiles = []
    for title, rel in LINEUP.items():
        model = load_model(character_path("adult") if rel is None else SHARED / rel)
        esper.switch_world(f"lineup-{title}")
        gait_systems.install_gait_systems(terrain)
        walker = gait_systems.spawn_walker(model)
        strikes = 0
        for _ in range(600):
            esper.process(1 / 60)
            events = gait_systems.footstep_events()
            strikes += sum(e.kind == "heel_strike" and e.entity == walker for e in events)
            if strikes >= 2:
                break
        for _ in range(3):  # into the loading response: both feet flat on the ground
            esper.process(1 / 60)
        poses = gait_systems.walker_poses()
        palette = skinning_palette(poses[0].joint_ws[0].astype(float), model.skeleton.inverse_bind)
        height = max(float(skin_vertices(m.positions, m.joints, m.weights, palette)[:, 1].max())
                     for m in model.meshes)  # as it walks: the ground is at y = 0
        hips = gait_systems.probe(walker).root_ws
        camera = OrbitCamera(target=np.array([hips[0], 0.5 * height, hips[2]]), yaw=0.45, pitch=0.12,
                             distance=2.3 * height)
        window.switch_to()
        renderer.draw(poses, camera, *window.get_framebuffer_size())
        tiles.append((title, height, read_pixels_rgba(*window.get_framebuffer_size())))
        renderer.forget_model(model)
        esper.switch_world("default")
        esper.delete_world(f"lineup-{title}")
    fig, axes = plt.subplots(1, len(tiles), figsize=(1.6 * len(tiles), 2.9), squeeze=False)
    for ax, (title, height, pixels) in zip(axes[0], tiles, strict=True):
        ax.imshow(pixels)
        ax.set_title(f"{title}\n{height:.2f} m tall", fontsize=6.5)
        ax.set_axis_off()
    fig.tight_layout(pad=0.3)
    fig.savefig(args.out, dpi=200)
    print(f"wrote {args.out}")


def print_measures(seconds: float = 10.0) -> None:
    """Largest joint step (deg/frame), planted slip (mm) and deepest stance heel or toe (mm) of each
    humanoid on flat ground and two random H = 0.3 profiles, all walkers of a terrain in one world."""
    import dataclasses

    import esper
    import numpy as np

    import gait_systems
    from assets import character_path
    from engine.assets import load_model
    from engine.terrain import flat_profile, midpoint_displacement_profile
    from gait_systems import metrics
    from gait_systems.recording import record_walk

    models = {title: load_model(character_path("adult") if rel is None else SHARED / rel)
              for title, rel in LINEUP.items()}
    terrains = {"flat": flat_profile(), "H0.3-s1": midpoint_displacement_profile(0.3, seed=1),
                "H0.3-s2": midpoint_displacement_profile(0.3, seed=2)}
    for name, terrain in terrains.items():
        esper.switch_world(f"measures-{name}")
        gait_systems.install_gait_systems(terrain)
        for i, model in enumerate(models.values()):
            gait_systems.spawn_walker(model, position=(0.0, 2.5 * i))
        rec = record_walk(int(seconds * 60))
        steps = np.degrees(metrics.joint_angle_steps(rec).max(axis=(0, 2)))
        height, swing = metrics.clearance(rec, terrain)
        for w, title in enumerate(models):
            one = dataclasses.replace(rec, phase=rec.phase[:, w:w + 1], heel_ws=rec.heel_ws[:, w:w + 1],
                                      toe_ws=rec.toe_ws[:, w:w + 1])
            slip, deepest = metrics.planted_slip(one).max(), height[:, w][~swing[:, w]].min()
            print(f"{name:8s} {title:26s} step {steps[w]:5.1f} deg  slip {slip * 1e3:5.1f} mm  "
                  f"deepest {deepest * 1e3:6.1f} mm")
        esper.switch_world("default")
        esper.delete_world(f"measures-{name}")


def print_arm_measures(seconds: float = 6.0) -> None:
    """Each humanoid's forearm angle ahead of the vertical at its foot's mid-stance (the foot passing
    under the hips) and its elbow flexion over the walk, both arms, degrees, on flat ground."""
    import esper
    import numpy as np

    import gait_systems
    from assets import character_path
    from engine.assets import load_model
    from engine.terrain import flat_profile
    from gait_systems.canonical import CANONICAL_INDEX as CJ
    from gait_systems.rig_arms import posed_arm_directions

    models = {title: load_model(character_path("adult") if rel is None else SHARED / rel)
              for title, rel in LINEUP.items()}
    esper.switch_world("arm-measures")
    gait = gait_systems.install_gait_systems(flat_profile())
    walkers = {t: gait_systems.spawn_walker(m, position=(0.0, 2.5 * i))
               for i, (t, m) in enumerate(models.items())}
    poses = {t: [] for t in models}
    mid = {t: [] for t in models}
    before = {}
    for frame in range(int(seconds * 60)):
        esper.process(1 / 60)
        rows = {int(e): (b, i) for b in gait_systems.walker_poses() for i, e in enumerate(b.entities)}
        for title, walker in walkers.items():
            batch, row = rows[walker]
            poses[title].append(np.asarray(batch.joint_ws[row], dtype=float))
            probe = gait_systems.probe(walker)
            forward = np.array([np.cos(probe.heading), 0.0, -np.sin(probe.heading)])
            for k, side in enumerate("LR"):
                ahead = float((probe.joint_ws(f"foot.{side}") - probe.root_ws) @ forward)
                if before.get((title, k), -1.0) > 0.0 >= ahead and probe.contact[k]:
                    mid[title].append((frame, side, forward))
                before[(title, k)] = ahead
    for title, model in models.items():
        rig = gait.rig_for(model, None)[1]
        joint_ws = np.stack(poses[title])
        ahead, flexion = [], []
        for side in "LR":
            upper, fore = posed_arm_directions(model, rig.joint_index[CJ[f"upper_arm.{side}"]],
                                               rig.joint_index[CJ[f"forearm.{side}"]], joint_ws)
            flexion.append(np.degrees(np.arccos(np.clip(np.sum(upper * fore, axis=-1), -1.0, 1.0))))
            ahead += [np.degrees(np.arctan2(fore[f] @ fwd, -fore[f, 1]))
                      for f, s, fwd in mid[title] if s == side]
        flexion = np.concatenate(flexion)
        print(f"{title:26s} forearm ahead of vertical in mid-stance {min(ahead):5.1f}..{max(ahead):5.1f} "
              f"deg  elbow flexion {flexion.min():5.1f}..{flexion.max():5.1f} deg")
    esper.switch_world("default")
    esper.delete_world("arm-measures")


if __name__ == "__main__":
    main()
