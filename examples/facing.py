"""Walkers that face one way and walk another (issue 23): a ``WalkIntent`` with a ``facing``.

Five walkers all face +X (toward the camera's right) and walk at 0, 45, 90, 135 and 180 degrees from
it: ahead, at a slant, sideways, back at a slant and straight backward. Run
``python examples/facing.py`` for a window, or
``python examples/facing.py --frames 240 --screenshot out.png`` off-screen.
"""

import argparse
import math
import os

import pyglet

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--frames", type=int, help="run this many frames, then exit")
parser.add_argument("--screenshot", help="save the last frame as this PNG")
parser.add_argument("--record", help="save every frame as DIR/frame_00000.png ...")
parser.add_argument("--speed", type=float, default=0.6, help="walking speed, m/s (default 0.6)")
parser.add_argument("--distance", type=float, default=11.0, help="camera distance, m")
parser.add_argument("--yaw", type=float, default=0.6, help="camera yaw about the walkers, rad")
parser.add_argument("--travel", default="0,45,90,135,180",
                    help="walking directions from the facing, degrees, comma-separated")
args = parser.parse_args()
if not os.environ.get("DISPLAY"):  # no screen: draw off-screen through EGL
    pyglet.options["headless"] = True

import esper  # noqa: E402

import gait_systems  # noqa: E402
from assets import character_path  # noqa: E402
from engine.app import FixedStepClock, run  # noqa: E402
from engine.assets import load_model  # noqa: E402
from engine.render.camera import OrbitCamera  # noqa: E402
from engine.render.scene import SceneRenderer  # noqa: E402
from engine.terrain import flat_profile  # noqa: E402

window = pyglet.window.Window(960, 540, caption="facing apart from travel", visible=args.frames is None)
terrain = flat_profile()
gait_systems.install_gait_systems(terrain)
model = load_model(character_path("adult"))
for i, degrees in enumerate(float(d) for d in args.travel.split(",")):
    walker = gait_systems.spawn_walker(model, position=(0.0, 2.0 * i - 4.0), heading=0.0)
    # face +X, walk `degrees` from it (positive: to the walker's left)
    esper.add_component(walker, gait_systems.WalkIntent(speed=args.speed, heading=math.radians(degrees),
                                                        facing=0.0))

renderer = SceneRenderer()
renderer.set_terrain(terrain, x_range=(-15.0, 15.0), z_range=(-15.0, 15.0), spacing=(0.1, 1.0))
camera = OrbitCamera(yaw=args.yaw, pitch=0.3, distance=args.distance)


def draw() -> None:
    poses = gait_systems.walker_poses()
    camera.target = poses[0].joint_ws[:, 0, :3, 3].mean(axis=0)
    renderer.draw(poses, camera, *window.get_framebuffer_size())


def after_frame(frame: int) -> None:
    buffer = pyglet.image.get_buffer_manager().get_color_buffer()
    if args.record:
        os.makedirs(args.record, exist_ok=True)
        buffer.save(os.path.join(args.record, f"frame_{frame:05d}.png"))
    if args.screenshot and frame == args.frames - 1:
        buffer.save(args.screenshot)


run(window, FixedStepClock(), draw, frames=args.frames, after_frame=after_frame)
