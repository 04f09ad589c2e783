"""Shared test fixtures: one off-screen GL window for all GL tests, and a small synthetic skinned model.

GL tests are marked ``@pytest.mark.gl`` and run off-screen through pyglet's
headless EGL mode, which must be chosen before pyglet is imported: run them
with ``PYGLET_HEADLESS=true PYOPENGL_PLATFORM=egl`` in the environment.

lxml is imported before anything else: ``pyglet.font`` (its fontconfig module) loads the system's libxml2,
and once that is in the process before lxml's own, compiling the COLLADA XML schema (pycollada's
validator, in the writer tests) crashes the interpreter with a segmentation fault.
"""

from __future__ import annotations

import os

import lxml.etree  # noqa: F401  (first: see the module docstring)
import numpy as np
import pytest

from engine.assets.model import Material, MeshPrimitive, Model
from engine.maths.transforms import translation
from engine.skeleton import Skeleton

GL_WINDOW_SIZE = (320, 240)


@pytest.fixture(scope="session")
def gl_window():
    """A hidden pyglet window whose GL context is current, shared by the whole session.

    Fails (never skips) with a message saying how to run GL tests when no context can be made.
    """
    if os.environ.get("PYGLET_HEADLESS", "").lower() not in ("1", "true") and not os.environ.get("DISPLAY"):
        pytest.fail("GL tests need PYGLET_HEADLESS=true PYOPENGL_PLATFORM=egl in the environment "
                    "(set before pyglet is imported), or a DISPLAY", pytrace=False)
    try:
        from engine.render.window import open_window

        window = open_window(*GL_WINDOW_SIZE, visible=False)  # 8-bit colour (not pyglet's RGB565 default)
    except Exception as exc:
        pytest.fail(f"cannot create an OpenGL context for the GL tests: {exc}", pytrace=False)
    window.switch_to()
    yield window
    window.close()


@pytest.fixture(autouse=True)
def _current_gl_context(request):
    """Make the shared window's context current again for every test that uses it.

    The demo tests open and close windows of their own, which leaves another context current.
    """
    if "gl_window" in request.fixturenames:
        request.getfixturevalue("gl_window").switch_to()
    yield


def box_chain_model(segments: int = 3, length: float = 0.5, path: str = "<box chain>") -> Model:
    """A vertical chain of ``segments`` boxes, each skinned to its own joint, blending at the seams.

    Joint ``i`` sits at height ``i * length``; a box's bottom vertices are weighted
    half to the joint below, so bending the chain exercises real blending.
    """
    names = [f"j{i}" for i in range(segments)]
    parents = [-1] + list(range(segments - 1))
    local = np.stack([translation([0.0, 0.0 if i == 0 else length, 0.0]) for i in range(segments)])
    skeleton, _ = Skeleton.build(names, parents, local)
    corners = np.array([[x, y, z] for y in (0.0, 1.0) for x in (-0.1, 0.1) for z in (-0.1, 0.1)])
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    positions, normals, joints, weights, indices = [], [], [], [], []
    for s in range(segments):
        for q in quads:
            base = len(positions)
            p = corners[list(q)] * [1.0, length, 1.0] + [0.0, s * length, 0.0]
            n = np.cross(p[1] - p[0], p[2] - p[0])
            for k, v in enumerate(p):
                positions.append(v)
                normals.append(n / np.linalg.norm(n))
                bottom = corners[q[k]][1] == 0.0 and s > 0
                joints.append([s, s - 1 if bottom else 0, 0, 0])
                weights.append([0.5, 0.5, 0.0, 0.0] if bottom else [1.0, 0.0, 0.0, 0.0])
            indices += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    count = len(positions)
    mesh = MeshPrimitive("boxes", np.asarray(positions, np.float32), np.asarray(normals, np.float32),
                         np.zeros((count, 2), np.float32), np.asarray(indices, np.uint32),
                         np.asarray(joints, np.uint16), np.asarray(weights, np.float32))
    return Model(path, skeleton, [mesh], [Material("box", (0.8, 0.3, 0.2, 1.0))])


@pytest.fixture
def box_chain() -> Model:
    """A 3-joint synthetic skinned model (see :func:`box_chain_model`)."""
    return box_chain_model()
