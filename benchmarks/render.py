"""Time the renderer alone (no gait): W instances of a shipped character, off-screen.

``python -m benchmarks.render --walkers 10 100 1000`` prints milliseconds per
frame (``glFinish`` included), draw calls and palette uploads per frame for
each count, walkers in their rest pose in rows of 7. :func:`measure_render`
is the shared timing loop (:mod:`benchmarks.crowd` uses it with walking poses).
Without a display it runs pyglet headless (EGL).
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Sequence

import numpy as np

Array = np.ndarray


def open_headless_window(width: int, height: int):
    """An invisible pyglet window (headless EGL when there is no display) to render into."""
    import pyglet

    if not os.environ.get("DISPLAY"):
        pyglet.options["headless"] = True
    from engine.render.window import open_window

    return open_window(width, height, visible=False)


def measure_render(renderer, batches: Sequence, camera, width: int, height: int, frames: int,
                   skinning: str = "lbs") -> dict[str, float]:
    """Median milliseconds per frame of ``renderer.draw(batches, ...)`` + ``glFinish`` over ``frames``.

    One untimed frame first (uploads, shader warm-up). Returns ``ms``, ``fps``,
    ``draw_calls`` and ``palette_uploads`` of the last frame.
    """
    from pyglet import gl

    renderer.draw(batches, camera, width, height, skinning=skinning)
    gl.glFinish()
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        renderer.draw(batches, camera, width, height, skinning=skinning)
        gl.glFinish()
        times.append(time.perf_counter() - start)
    ms = 1000.0 * float(np.median(times))
    return {"ms": ms, "fps": 1000.0 / ms, "draw_calls": float(renderer.draw_calls),
            "palette_uploads": float(renderer.palette_uploads)}


def main(argv: list[str] | None = None) -> int:
    """Print the renderer's frame time for each walker count (rest poses)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--walkers", type=int, nargs="+", default=[10, 100])
    parser.add_argument("--size", type=int, nargs=2, default=(1280, 720), metavar=("WIDTH", "HEIGHT"))
    parser.add_argument("--frames", type=int, default=10)
    parser.add_argument("--skinning", choices=("lbs", "dqs"), default="lbs")
    args = parser.parse_args(argv)
    width, height = args.size
    window = open_headless_window(width, height)
    from pyglet import gl

    from assets import character_path
    from engine.assets import load_model
    from engine.maths.transforms import translation
    from engine.render.camera import OrbitCamera
    from engine.render.scene import DrawBatch, SceneRenderer
    from engine.terrain import flat_profile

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
        r = measure_render(renderer, [DrawBatch(model, joint_ws)], camera, width, height, args.frames,
                           args.skinning)
        print(f"{count:5d} walkers: {r['ms']:7.1f} ms per frame ({r['fps']:6.1f} fps), "
              f"{r['draw_calls']:.0f} draw calls, {r['palette_uploads']:.0f} palette upload")
    window.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
