"""Drawing skinned models with OpenGL through pyglet (GAIT_SPEC §4).

GL-free parts, importable without a display: :mod:`~engine.render.camera`
(orbit camera, pick rays), :mod:`~engine.render.picking` (ray vs terrain and
walker capsules), :mod:`~engine.render.palette` (packing skinning palettes),
:mod:`~engine.render.terrain_mesh`, :mod:`~engine.render.bone_shapes`,
:mod:`~engine.render.shadow_points` and :mod:`~engine.render.modes`. GL parts: :mod:`~engine.render.scene`
(:class:`~engine.render.scene.SceneRenderer`, the frame), ``model_gpu``,
``gpu``, ``shaders`` and ``readback`` (GPU skinning read back for tests).
"""
