"""Walkers that face one way and walk another (issue 23): a ``WalkIntent`` with a ``facing``.

Five walkers all face +X (the camera's right) and walk off at 0, 45, 90, 135 and 180 degrees from it:
ahead, at a slant, sideways, back at a slant and straight backward; a disc marks each heel strike.
Run ``python examples/facing.py`` for a window, or
``python examples/facing.py --frames 300 --screenshot out.png`` off-screen.
"""

import argparse
import math
import os

import pyglet

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--frames", type=int, help="run this many frames, then exit")
parser.add_argument("--screenshot", help="save the last frame as this PNG")
parser.add_argument("--record", help="save every frame as DIR/frame_00000.png ...")
parser.add_argument("--travel", default="0,45,90,135,180",
                    help="walking directions from the facing, degrees (to its left), comma-separated")
parser.add_argument("--distance", type=float, default=9.0, help="camera distance, m")
parser.add_argument("--yaw", type=float, default=0.0, help="camera yaw about the walkers, rad (0: from +Z)")
args = parser.parse_args()
if not os.environ.get("DISPLAY"):  # no screen: draw off-screen through EGL
    pyglet.options["headless"] = True

import esper  # noqa: E402
import numpy as np  # noqa: E402

import gait_systems  # noqa: E402
from assets import character_path  # noqa: E402
from engine.app import FixedStepClock, run  # noqa: E402
from engine.assets import load_model  # noqa: E402
from engine.render.camera import OrbitCamera  # noqa: E402
from engine.render.marker_shapes import Markers  # noqa: E402
from engine.render.scene import SceneRenderer  # noqa: E402
from engine.terrain import flat_profile  # noqa: E402

window = pyglet.window.Window(960, 540, caption="facing apart from travel", visible=args.frames is None)
terrain = flat_profile()
gait_systems.install_gait_systems(terrain)
model = load_model(character_path("adult"))
for degrees in (float(d) for d in args.travel.split(",")):
    walk = math.radians(degrees)  # each starts 1.2 m out along its way from the centre, facing +X
    start = (1.2 * math.cos(walk), -1.2 * math.sin(walk))
    walker = gait_systems.spawn_walker(model, position=start, heading=0.0)
    esper.add_component(walker, gait_systems.WalkIntent(speed=0.5, heading=walk, facing=0.0))

renderer = SceneRenderer()
renderer.set_terrain(terrain, x_range=(-15.0, 15.0), z_range=(-15.0, 15.0), spacing=(0.1, 1.0))
camera = OrbitCamera(target=np.array([0.6, 0.5, -1.4]), yaw=args.yaw, pitch=0.85, distance=args.distance)
prints = gait_systems.footstep_queue()
heels: list[np.ndarray] = []


def draw() -> None:
    heels.extend(e.position_ws for e in prints.read() if e.kind == "heel_strike")
    marks = Markers(np.array(heels).reshape(-1, 3), radius=0.07, height=0.03, color=(0.95, 0.25, 0.05, 1.0))
    renderer.draw(gait_systems.walker_poses(), camera, *window.get_framebuffer_size(), markers=marks)


def after_frame(frame: int) -> None:
    buffer = pyglet.image.get_buffer_manager().get_color_buffer()
    if args.record:
        os.makedirs(args.record, exist_ok=True)
        buffer.save(os.path.join(args.record, f"frame_{frame:05d}.png"))
    if args.screenshot and frame == args.frames - 1:
        buffer.save(args.screenshot)


run(window, FixedStepClock(), draw, frames=args.frames, after_frame=after_frame)
