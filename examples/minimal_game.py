"""A minimal pyglet game with procedural walkers, using only pyglet-gait's public API.

Run ``python examples/minimal_game.py`` for a window, or
``python examples/minimal_game.py --frames 120 --screenshot out.png`` off-screen.
"""

import argparse
import os

import pyglet

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--frames", type=int, help="run this many frames, then exit")
parser.add_argument("--screenshot", help="save the last frame as this PNG")
args = parser.parse_args()
if not os.environ.get("DISPLAY"):  # no screen: draw off-screen through EGL
    pyglet.options["headless"] = True

import gait_systems  # noqa: E402
from assets import character_path  # noqa: E402
from engine.app import FixedStepClock, run  # noqa: E402
from engine.assets import load_model  # noqa: E402
from engine.render.camera import OrbitCamera  # noqa: E402
from engine.render.scene import SceneRenderer  # noqa: E402
from engine.terrain import midpoint_displacement_profile  # noqa: E402

window = pyglet.window.Window(960, 540, caption="minimal pyglet-gait game", visible=args.frames is None)

# 1. Terrain: anything with height(x, z) and normal(x, z); here a random 1-D profile.
terrain = midpoint_displacement_profile(roughness_h=0.6, seed=4)

# 2. The gait systems go into the current esper world; walkers are ordinary entities.
gait_systems.install_gait_systems(terrain)
model = load_model(character_path("adult"))
for i in range(4):
    gait_systems.spawn_walker(model, position=(-1.5 * i, 1.2 * i - 1.8), heading=0.0)

# 3. Drawing only reads the poses the systems wrote.
renderer = SceneRenderer()
renderer.set_terrain(terrain, x_range=(-10.0, 40.0), z_range=(-8.0, 8.0), spacing=(0.1, 1.0))
camera = OrbitCamera(yaw=0.8, pitch=0.25, distance=8.0)


def draw() -> None:
    poses = gait_systems.walker_poses()  # one batch per model: entities and joint matrices
    camera.target = poses[0].joint_ws[:, 0, :3, 3].mean(axis=0)  # look at the group's hips
    renderer.draw(poses, camera, *window.get_framebuffer_size())


def after_frame(frame: int) -> None:
    if args.screenshot and frame == args.frames - 1:
        pyglet.image.get_buffer_manager().get_color_buffer().save(args.screenshot)


# 4. A fixed-step loop: esper.process(1/60) per step, then draw.
run(window, FixedStepClock(), draw, frames=args.frames, after_frame=after_frame)
