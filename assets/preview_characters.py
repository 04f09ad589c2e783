"""Off-screen preview of the shipped characters: front and side, as skin, skeleton and both.

``python -m assets.preview_characters [--out docs/images/characters.png]``
draws every character of :data:`assets.character_spec.CHARACTERS` with a small
orthographic painter's-algorithm renderer in matplotlib (no OpenGL): triangles
sorted back to front, coloured by the texture at their centre and lit by a
fixed light; the skeleton is drawn over the skin, as the renderer does after
clearing depth. An optional pose (e.g. bent knees) checks the skinning by eye.

``--gl`` draws the same sheet with the project's own GPU renderer
(:class:`engine.render.scene.SceneRenderer`) instead; run it with
``PYGLET_HEADLESS=true PYOPENGL_PLATFORM=egl`` when there is no display.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

from assets.character_spec import CHARACTERS  # noqa: E402
from assets.generate_characters import build_character, character_texture  # noqa: E402
from engine.assets.model import Model  # noqa: E402
from engine.maths.transforms import rotation_z  # noqa: E402
from engine.skinning import skin_vertices, skinning_palette  # noqa: E402

Array = np.ndarray

_IMAGES = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "docs", "images")
DEFAULT_OUT = {"gl": os.path.join(_IMAGES, "characters.png"),
               "matplotlib": os.path.join(_IMAGES, "characters_matplotlib.png"),
               "weights": os.path.join(_IMAGES, "characters_weights.png")}
"""Where the sheets go by default: the README shows the GPU renderer's."""

VIEWS = {  # name: (screen right axis, screen up axis, towards the viewer), model space
    "front": (np.array([0.0, 0.0, -1.0]), np.array([0.0, 1.0, 0.0]), np.array([1.0, 0.0, 0.0])),
    "side": (np.array([-1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, -1.0])),
}
"""``front`` looks at the face (the character's left, -Z, on the screen's right); ``side`` at its
left flank (the character faces the screen's left). ``right x up = toward`` keeps the views unmirrored."""


def bent_pose(model: Model, angle: float) -> Array:
    """Local rest pose ``(J, 4, 4)`` with both knees bent back and both elbows bent forward by ``angle``."""
    skel = model.skeleton
    local = skel.rest_local.copy()
    for side in "LR":
        for joint, sign in ((f"shin.{side}", -1.0), (f"forearm.{side}", 1.0)):
            j = skel.index(joint)
            local[j] = local[j] @ rotation_z(sign * angle)
    return local


def draw(
    ax: plt.Axes, model: Model, texture: Array, view: str, mode: str, local: Array | None = None
) -> None:
    """Draw ``model`` into ``ax`` from ``view`` as ``"skin"``, ``"skeleton"``, ``"both"`` or ``"weights"``
    (each vertex coloured by the weight-blended colours of its joints, to spot spiky weights)."""
    right, up, toward = VIEWS[view]
    skel = model.skeleton
    globals_ = skel.forward_kinematics(skel.rest_local if local is None else local)
    if mode in ("skin", "both", "weights"):
        mesh = model.meshes[0]
        pos, nrm = skin_vertices(mesh.positions, mesh.joints, mesh.weights,
                                 skinning_palette(globals_, skel.inverse_bind), mesh.normals)
        tri = pos[mesh.indices]
        face_n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        facing = face_n @ toward > 0
        tri, face_n = tri[facing], face_n[facing]
        depth = tri.mean(axis=1) @ toward
        order = np.argsort(depth, kind="stable")
        if mode == "weights":
            joint_rgb = plt.get_cmap("tab20")(np.arange(skel.joint_count) % 20)[:, :3]
            vertex_rgb = np.einsum("nk,nkc->nc", mesh.weights, joint_rgb[mesh.joints.astype(int)])
            colour = vertex_rgb[mesh.indices[facing]].mean(axis=1)
        else:
            uv = mesh.uvs[mesh.indices[facing]].mean(axis=1)
            size = texture.shape[0]
            px = np.clip((uv[:, 0] * size).astype(int), 0, size - 1)
            py = np.clip(((1.0 - uv[:, 1]) * size).astype(int), 0, size - 1)
            colour = texture[py, px, :3] / 255.0
        light = toward + up * 0.6 + right * 0.3
        light /= np.linalg.norm(light)
        unit = face_n / np.linalg.norm(face_n, axis=1, keepdims=True)
        shade = 0.35 + 0.65 * np.clip(unit @ light, 0.0, 1.0)
        colour = colour * shade[:, None]
        xy = np.stack([tri @ right, tri @ up], axis=-1)
        alpha = 0.55 if mode == "both" else 1.0
        rgba = np.c_[colour[order], np.full(len(order), alpha)]
        ax.add_collection(PolyCollection(xy[order], facecolors=rgba, edgecolors=rgba, linewidths=0.2))
    if mode in ("skeleton", "both"):
        joints = globals_[:, :3, 3]
        for j, p in enumerate(skel.parents):
            if p >= 0:
                seg = joints[[p, j]]
                ax.plot(seg @ right, seg @ up, color="black", lw=1.4, zorder=3)
        ax.scatter(joints @ right, joints @ up, s=9, color="crimson", zorder=4)
    ax.set_aspect("equal")
    ax.set_axis_off()


def render_sheet(out: str, names: Sequence[str], pose_angle: float = 0.0,
                 modes: Sequence[str] = ("skin", "skeleton", "both")) -> None:
    """One picture: a column per (character, mode), a row per view, shared metric scale."""
    models = [(build_character(CHARACTERS[n]), character_texture(CHARACTERS[n])) for n in names]
    fig, axes = plt.subplots(2, len(models) * len(modes), figsize=(2.0 * len(models) * len(modes), 8.0),
                             squeeze=False)
    top = max(m.bounds()[1][1] for m, _ in models) + 0.05
    for c, (model, texture) in enumerate(models):
        local = bent_pose(model, np.radians(pose_angle)) if pose_angle else None
        for k, mode in enumerate(modes):
            for r, view in enumerate(VIEWS):
                ax = axes[r, c * len(modes) + k]
                draw(ax, model, texture, view, mode, local)
                ax.set_xlim(-0.45, 0.45)
                ax.set_ylim(-0.05, top)
                ax.set_title(f"{model.metadata['character']} {view} {mode}", fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)


GL_TILE = (260, 470)
"""Width and height of one view in the GL sheet, pixels."""


def render_sheet_gl(out: str, names: Sequence[str], pose_angle: float = 0.0) -> None:
    """The same sheet drawn by :class:`engine.render.scene.SceneRenderer` (needs a GL context).

    Columns are (character, mode), rows the front and side views; the camera
    looks level at mid-height from the same distance for every character, so
    their sizes compare.
    """
    from engine.assets.png import write_png
    from engine.render.camera import OrbitCamera
    from engine.render.gpu import read_pixels_rgba
    from engine.render.scene import DrawBatch, SceneRenderer
    from engine.render.window import open_window

    width, height = GL_TILE
    window = open_window(width, height, visible=False)  # 8-bit colour (the off-screen default is RGB565)
    window.switch_to()
    try:
        renderer = SceneRenderer()
        models = [build_character(CHARACTERS[n]) for n in names]
        top = max(m.bounds()[1][1] for m in models)
        modes = ("skin", "skeleton", "both")
        sheet = np.zeros((2 * height, len(models) * len(modes) * width, 4), np.uint8)
        yaws = {"front": 0.5 * np.pi, "side": np.pi}  # eye on +X (the face), eye on -Z (the left flank)
        for c, model in enumerate(models):
            local = bent_pose(model, np.radians(pose_angle)) if pose_angle else model.skeleton.rest_local
            batch = DrawBatch(model, model.skeleton.forward_kinematics(local)[None])
            for k, mode in enumerate(modes):
                for r, view in enumerate(VIEWS):
                    camera = OrbitCamera(target=np.array([0.0, 0.5 * top, 0.0]), yaw=yaws[view], pitch=0.0,
                                         distance=4.2 * top, fov_y=np.radians(15.0))
                    renderer.draw([batch], camera, width, height, display=mode)
                    col = (c * len(modes) + k) * width
                    sheet[r * height:(r + 1) * height, col:col + width] = read_pixels_rgba(width, height)
        write_png(out, sheet)
    finally:
        window.close()


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: write the preview sheet."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", help="output PNG (default: docs/images/characters.png with --gl, "
                        "else docs/images/characters_matplotlib.png)")
    parser.add_argument("--bend", type=float, default=0.0, help="bend knees and elbows by this many degrees")
    parser.add_argument("--gl", action="store_true", help="draw with the GPU renderer (engine.render)")
    parser.add_argument("--weights", action="store_true", help="matplotlib sheet of the skin weights")
    parser.add_argument("names", nargs="*", default=sorted(CHARACTERS), help="characters to draw")
    args = parser.parse_args(argv)
    out = args.out or DEFAULT_OUT["gl" if args.gl else "weights" if args.weights else "matplotlib"]
    if args.gl:
        render_sheet_gl(out, args.names, args.bend)
    else:
        modes = ("weights",) if args.weights else ("skin", "skeleton", "both")
        render_sheet(out, args.names, args.bend, modes)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
