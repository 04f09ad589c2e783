"""Draws a frame: lit terrain (with highlight rings), blob shadows, instanced skinned models and skeletons.

Per frame the renderer packs the skinning palettes of every batch into one
float texture (one upload), then issues one instanced draw call per mesh
primitive of each model, one for all shadows, and one per model for bones.
It only reads the poses it is given.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from pyglet import gl

from engine.assets.model import Model
from engine.maths.color import srgb_to_linear
from engine.render.bone_shapes import bone_offsets, octahedron_bone
from engine.render.camera import OrbitCamera
from engine.render.gpu import Buffer, MultisampleFramebuffer, TexelTexture, VertexArray
from engine.render.highlight import RING_RADIUS_SHARE, RING_WIDTH_SHARE, Highlight, ring_uniforms
from engine.render.lighting import (
    FOG_RANGE,
    SKY_COLOR,
    SPECULAR,
    TERRAIN_APRON,
    light_uniforms,
    sky_linear,
)
from engine.render.marker_shapes import Markers
from engine.render.markers import MarkerDrawer
from engine.render.model_gpu import ModelGPU
from engine.render.modes import DISPLAY_MODES
from engine.render.palette import TEXELS_PER_JOINT, check_skinning_mode, pack_palettes
from engine.render.shaders import gl_matrix, program, set_uniforms
from engine.render.shadow_points import shadow_casters
from engine.render.terrain_mesh import terrain_grid
from engine.terrain.base import Terrain

Array = np.ndarray

MSAA_SAMPLES = 4
"""Samples per pixel of the renderer's anti-aliasing by default (the most Mesa's llvmpipe offers)."""

BONE_COLOR = (0.95, 0.85, 0.35)
"""Display (sRGB) colour of the skeleton view's bones."""


class PosedInstances(Protocol):
    """Instances of one model to draw, e.g. ``gait_systems.walker_poses()``'s batches.

    Attributes:
        model: the model (its GPU copy is made at first sight and cached).
        joint_ws: joint globals ``(W, J, 4, 4)``, world space, skeleton order.
    """

    model: Model
    joint_ws: Array


@dataclass
class DrawBatch:
    """A plain :class:`PosedInstances` for games that pose models themselves."""

    model: Model
    joint_ws: Array


class SceneRenderer:
    """Owns the GL programs and buffers; :meth:`draw` renders one frame into the current framebuffer.

    Each frame is drawn into a multisampled framebuffer and resolved into the one bound when
    :meth:`draw` is called (anti-aliased silhouettes), where the GL offers multisampling; else straight
    into it.

    Attributes:
        draw_calls: draw calls issued by the last :meth:`draw`.
        palette_uploads: palette texture uploads in the last :meth:`draw` (1 when anything is skinned).
        msaa_samples: samples per pixel of the anti-aliasing (0: none).
    """

    def __init__(self, msaa: int = MSAA_SAMPLES) -> None:
        """Make the programs and buffers in the current GL context; ``msaa`` samples per pixel (0: none,
        fewer where the GL offers fewer)."""
        self._multisample = MultisampleFramebuffer(msaa)
        self._marker_drawer: MarkerDrawer | None = None
        self._skinned = program("skinned")
        self._bone = program("bone")
        self._terrain = program("terrain")
        self._shadow = program("shadow")
        self._palette = TexelTexture()
        self._models: dict[int, ModelGPU] = {}
        self._bone_offsets: dict[int, tuple[Array, Array]] = {}
        self._shadow_joints: dict[int, tuple[Array, Array]] = {}
        self._ring_radius: dict[int, float] = {}
        bone_p, bone_n, bone_i = octahedron_bone()
        self._bones = VertexArray()
        self._bones.attribute(self._bone, "position", bone_p)
        self._bones.attribute(self._bone, "normal", bone_n)
        self._bones.indices(bone_i)
        self._bone_matrices = self._bones.attribute(self._bone, "bone_ws", np.zeros((1, 4, 4), np.float32),
                                                    divisor=1, usage=gl.GL_STREAM_DRAW)
        corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=np.float32)
        self._shadows = VertexArray()
        self._shadows.attribute(self._shadow, "corner", corners)
        self._shadows.indices(np.array([[0, 1, 2], [0, 2, 3]]))
        self._shadow_buffers: dict[str, Buffer | None] = {
            name: self._shadows.attribute(self._shadow, name, np.zeros((1, width), np.float32), divisor=1,
                                          usage=gl.GL_STREAM_DRAW)
            for name, width in (("center_ws", 3), ("ground_normal", 3), ("radius_strength", 2))}
        self._terrain_vao: VertexArray | None = None
        self.terrain: Terrain | None = None
        self.draw_calls = 0
        self.palette_uploads = 0

    @property
    def msaa_samples(self) -> int:
        """Samples per pixel of the anti-aliasing (0: none)."""
        return self._multisample.samples

    def set_terrain(self, terrain: Terrain, x_range: tuple[float, float], z_range: tuple[float, float],
                    spacing: tuple[float, float] = (0.25, 0.25), x_extra: Array | None = None,
                    z_extra: Array | None = None) -> None:
        """Build the ground mesh from ``terrain`` (see :func:`engine.render.terrain_mesh.terrain_grid`),
        with :data:`engine.render.lighting.TERRAIN_APRON` metres of flat ground around it."""
        positions, normals, indices = terrain_grid(terrain, x_range, z_range, spacing, x_extra, TERRAIN_APRON,
                                                   z_extra)
        if self._terrain_vao is not None:
            self._terrain_vao.delete()
        vao = VertexArray()
        vao.attribute(self._terrain, "position", positions)
        vao.attribute(self._terrain, "normal", normals)
        vao.indices(indices)
        self._terrain_vao = vao
        self.terrain = terrain

    def model_gpu(self, model: Model) -> ModelGPU:
        """The cached GPU copy of ``model``, uploaded on first use."""
        key = id(model)
        if key not in self._models:
            self._models[key] = ModelGPU(self._skinned, model)
            joints, offsets = bone_offsets(model)
            self._bone_offsets[key] = (joints, offsets.astype(np.float32))
            self._shadow_joints[key] = shadow_casters(model)
            low, high = model.bounds()
            self._ring_radius[key] = RING_RADIUS_SHARE * float(max(high[1] - low[1], 1e-3))
        return self._models[key]

    def forget_model(self, model: Model) -> None:
        """Free the GPU copy of a model no longer drawn."""
        gpu = self._models.pop(id(model), None)
        if gpu is not None:
            gpu.delete()
        self._bone_offsets.pop(id(model), None)
        self._shadow_joints.pop(id(model), None)
        self._ring_radius.pop(id(model), None)

    def draw(self, batches: Sequence[PosedInstances], camera: OrbitCamera, width: int, height: int,
             display: str = "skin", skinning: str = "lbs", selected: tuple[int, int] | None = None,
             highlights: Sequence[Highlight] = (), markers: Markers | None = None) -> None:
        """Render one frame.

        Args:
            batches: what to draw; each batch is one model with W instances.
            camera: the view.
            width: viewport width, pixels.
            height: viewport height, pixels.
            display: ``"skin"``, ``"skeleton"`` or ``"both"``.
            skinning: ``"lbs"`` or ``"dqs"``.
            selected: ``(batch index, instance index)`` of the user's selection, or None: drawn as
                ``Highlight(*selected)`` (an orange ring on the ground; the model keeps its colours).
            highlights: more rings (a game's player, team marks ...), see
                :class:`engine.render.highlight.Highlight`; ones naming no drawn instance are skipped.
            markers: translucent cylinders (beacons) drawn over the scene, hidden behind what stands in
                front of them (:class:`engine.render.markers.MarkerDrawer`).

        Raises:
            ValueError: unknown display or skinning mode, or a batch whose
                ``joint_ws`` does not match its model's skeleton.
        """
        if display not in DISPLAY_MODES:
            raise ValueError(f"display mode must be one of {DISPLAY_MODES}, got {display!r}")
        check_skinning_mode(skinning)
        rings = [*highlights, *([Highlight(*selected)] if selected is not None else [])]
        for b in batches:
            shape = np.shape(b.joint_ws)
            if shape[1:] != (b.model.skeleton.joint_count, 4, 4):
                raise ValueError(f"draw: joint_ws of {b.model.path} must be (W, "
                                 f"{b.model.skeleton.joint_count}, 4, 4), got {shape}")
        self.draw_calls = 0
        self.palette_uploads = 0
        vp = gl_matrix(camera.view_projection(width, height))
        eye = tuple(float(v) for v in camera.eye())
        light = light_uniforms()
        multisampled = self._multisample.begin(width, height)
        gl.glViewport(0, 0, width, height)
        gl.glDisable(gl.GL_SCISSOR_TEST)  # a GUI drawn last frame may have left it on
        gl.glDisable(gl.GL_DITHER)  # exact colours, no noise
        gl.glClearColor(*SKY_COLOR, 1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDisable(gl.GL_CULL_FACE)
        gl.glDisable(gl.GL_BLEND)
        if self._terrain_vao is not None:
            self._terrain.use()
            set_uniforms(self._terrain, u_view_proj=vp, u_eye_ws=eye, u_fog_color=sky_linear(),
                         u_fog_range=self.fog_range(camera), **light, **self._ring_uniforms(batches, rings))
            self._terrain_vao.draw_instanced(1)
            self.draw_calls += 1
        self._draw_shadows(batches, vp)
        if display in ("skin", "both"):
            self._draw_skins(batches, vp, eye, light, skinning)
        if markers is not None:
            if self._marker_drawer is None:
                self._marker_drawer = MarkerDrawer()
            self._marker_drawer.draw(markers, camera, width, height)
            self.draw_calls += self._marker_drawer.draw_calls
        if display in ("skeleton", "both"):
            if display == "both":
                gl.glClear(gl.GL_DEPTH_BUFFER_BIT)
            self._draw_bones(batches, vp, eye, light)
        gl.glUseProgram(0)
        if multisampled:
            self._multisample.resolve()

    def _draw_skins(self, batches: Sequence[PosedInstances], vp: tuple[float, ...], eye: tuple[float, ...],
                    light: dict, skinning: str) -> None:
        gpus = [self.model_gpu(b.model) for b in batches]
        texels, offsets = pack_palettes([(b.joint_ws, b.model.skeleton.inverse_bind) for b in batches],
                                        skinning)
        self._palette.upload(texels)
        self.palette_uploads += 1
        self._palette.bind(0)
        prog = self._skinned
        prog.use()
        set_uniforms(prog, u_view_proj=vp, u_eye_ws=eye, u_palette=0, u_texture=1, u_emissive_texture=2,
                     u_palette_width=self._palette.width, u_texels_per_joint=TEXELS_PER_JOINT[skinning],
                     u_skinning=int(skinning == "dqs"), u_specular=SPECULAR, **light)
        for batch, gpu, offset in zip(batches, gpus, offsets, strict=True):
            if not len(batch.joint_ws):
                continue
            set_uniforms(prog, u_palette_offset=offset, u_joint_count=batch.model.skeleton.joint_count)
            for prim in gpu.primitives:
                for unit, texture in ((1, prim.texture), (2, prim.emissive_texture)):
                    if texture is not None:
                        texture.bind(unit)
                set_uniforms(prog, u_color=prim.color, u_emissive=prim.emissive,
                             u_has_texture=int(prim.texture is not None),
                             u_has_emissive_texture=int(prim.emissive_texture is not None))
                prim.vertex_array.draw_instanced(len(batch.joint_ws))
                self.draw_calls += 1
        gl.glActiveTexture(gl.GL_TEXTURE0)

    def _draw_bones(self, batches: Sequence[PosedInstances], vp: tuple[float, ...], eye: tuple[float, ...],
                    light: dict) -> None:
        prog = self._bone
        prog.use()
        color = (*(float(c) for c in srgb_to_linear(BONE_COLOR)), 1.0)
        set_uniforms(prog, u_view_proj=vp, u_eye_ws=eye, u_color=color, u_emissive=(0.0, 0.0, 0.0),
                     u_has_texture=0, u_has_emissive_texture=0, u_specular=SPECULAR, **light)
        for batch in batches:
            self.model_gpu(batch.model)
            joints, offsets = self._bone_offsets[id(batch.model)]
            bones_ws = np.asarray(batch.joint_ws, dtype=np.float32)[:, joints] @ offsets
            self._bone_matrices.upload(np.swapaxes(bones_ws, -1, -2).reshape(-1, 4, 4))
            self._bones.draw_instanced(bones_ws.shape[0] * bones_ws.shape[1])
            self.draw_calls += 1

    @staticmethod
    def fog_range(camera: OrbitCamera) -> tuple[float, float]:
        """Eye distances where the fog starts and where it is complete (:data:`FOG_RANGE` of the far
        clip distance)."""
        return (FOG_RANGE[0] * float(camera.far), FOG_RANGE[1] * float(camera.far))

    def _ring_uniforms(self, batches: Sequence[PosedInstances], rings: Sequence[Highlight]) -> dict:
        """The terrain shader's ring uniforms: rings around the highlighted instances (those naming a drawn
        one), each centred on the instance's shadow casters (root and feet), sized to its model."""
        rings = [h for h in rings
                 if 0 <= h.batch < len(batches) and 0 <= h.instance < len(batches[h.batch].joint_ws)]
        centres, radii = [], []
        for h in rings:
            model = batches[h.batch].model
            self.model_gpu(model)
            joints = self._shadow_joints[id(model)][0]
            feet = np.asarray(batches[h.batch].joint_ws[h.instance], dtype=float)[joints, :3, 3]
            centres.append(feet[:, ::2].mean(axis=0))
            radii.append(self._ring_radius[id(model)])
        packed, colors, count = ring_uniforms(rings, np.reshape(centres, (-1, 2)), radii)
        return {"u_rings": packed, "u_ring_colors": colors, "u_ring_count": count,
                "u_ring_width": RING_WIDTH_SHARE}

    def _draw_shadows(self, batches: Sequence[PosedInstances], vp: tuple[float, ...]) -> None:
        if self.terrain is None or not batches:
            return
        centres, radii = [], []
        for batch in batches:
            self.model_gpu(batch.model)
            joints, radius = self._shadow_joints[id(batch.model)]
            centres.append(np.asarray(batch.joint_ws)[:, joints, :3, 3].reshape(-1, 3))
            radii.append(np.tile(radius, len(batch.joint_ws)))
        p = np.concatenate(centres).astype(float)
        radius = np.concatenate(radii)
        ground = np.asarray(self.terrain.height(p[:, 0], p[:, 2]), dtype=float)
        above = p[:, 1] - ground
        # Darker as the caster nears the ground; the pelvis-sized blob stays faint.
        strengths = 0.55 * np.clip(1.0 - above / (4.0 * radius), 0.15, 1.0)
        centre_ws = np.stack([p[:, 0], ground, p[:, 2]], axis=-1)
        normal = np.asarray(self.terrain.normal(p[:, 0], p[:, 2]), dtype=float).reshape(-1, 3)
        data = {"center_ws": centre_ws, "ground_normal": normal,
                "radius_strength": np.stack([radius, strengths], axis=-1)}
        for name, buf in self._shadow_buffers.items():
            if buf is not None:
                buf.upload(data[name].astype(np.float32))
        gl.glEnable(gl.GL_BLEND)
        gl.glBlendFunc(gl.GL_SRC_ALPHA, gl.GL_ONE_MINUS_SRC_ALPHA)
        gl.glDepthMask(gl.GL_FALSE)
        self._shadow.use()
        set_uniforms(self._shadow, u_view_proj=vp)
        self._shadows.draw_instanced(p.shape[0])
        self.draw_calls += 1
        gl.glDepthMask(gl.GL_TRUE)
        gl.glDisable(gl.GL_BLEND)
