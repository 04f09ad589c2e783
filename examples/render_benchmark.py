"""Time the renderer alone (no gait): W instances of a shipped character, off-screen.

``python examples/render_benchmark.py --walkers 10 100 1000`` prints milliseconds
per frame (``glFinish`` included) and draw calls per frame for each count.
"""

import argparse
import os
import time

import numpy as np
import pyglet

parser = argparse.ArgumentParser(description=__doc__)
parser.add_argument("--walkers", type=int, nargs="+", default=[10, 100])
parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("WIDTH", "HEIGHT"))
parser.add_argument("--frames", type=int, default=10)
parser.add_argument("--skinning", choices=("lbs", "dqs"), default="lbs")
args = parser.parse_args()
if not os.environ.get("DISPLAY"):
    pyglet.options["headless"] = True

from pyglet import gl  # noqa: E402

from assets import character_path  # noqa: E402
from engine.assets import load_model  # noqa: E402
from engine.maths.transforms import translation  # noqa: E402
from engine.render.camera import OrbitCamera  # noqa: E402
from engine.render.scene import DrawBatch, SceneRenderer  # noqa: E402
from engine.terrain import flat_profile  # noqa: E402

width, height = args.size
window = pyglet.window.Window(width, height, visible=False)
model = load_model(character_path("adult"))
renderer = SceneRenderer()
renderer.set_terrain(flat_profile(), (-12.0, 48.0), (-8.0, 8.0), spacing=(0.1, 1.0))
camera = OrbitCamera(target=np.array([-3.0, 0.9, 0.0]), yaw=0.8, pitch=0.3, distance=9.0)
rest = model.skeleton.rest_global()
print(f"{model.vertex_count} vertices, {model.triangle_count} triangles per walker; "
      f"{gl.gl_info.get_renderer()}; {width}x{height}, {args.skinning}")
for count in args.walkers:
    places = [(-1.8 * (i // 7), 0.0, 1.3 * (i % 7) - 3.9) for i in range(count)]  # rows of 7
    joint_ws = translation(np.array(places))[:, None] @ rest[None]
    batch = [DrawBatch(model, joint_ws)]
    renderer.draw(batch, camera, width, height, skinning=args.skinning)
    gl.glFinish()
    start = time.perf_counter()
    for _ in range(args.frames):
        renderer.draw(batch, camera, width, height, skinning=args.skinning)
        gl.glFinish()
    ms = 1000.0 * (time.perf_counter() - start) / args.frames
    print(f"{count:5d} walkers: {ms:7.1f} ms per frame ({1000.0 / ms:6.1f} fps), "
          f"{renderer.draw_calls} draw calls, {renderer.palette_uploads} palette upload")
