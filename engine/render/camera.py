"""Orbit camera maths (no GL): view / projection matrices, projection of points, pick rays.

Matrices follow the engine convention (column vectors, ``(4, 4)`` numpy,
transposed when uploaded). Pixel coordinates are pyglet's: origin bottom-left.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from engine.maths.transforms import normalize

Array = np.ndarray


def perspective(fov_y: float, aspect: float, near: float, far: float) -> Array:
    """OpenGL perspective projection ``(4, 4)`` (clip z in [-1, 1]); ``fov_y`` in radians."""
    f = 1.0 / np.tan(0.5 * fov_y)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def look_at(eye: Array, target: Array, up: Array = (0.0, 1.0, 0.0)) -> Array:
    """World -> view transform ``(4, 4)`` looking from ``eye`` to ``target`` (view looks down -Z)."""
    eye = np.asarray(eye, dtype=float)
    forward = normalize(np.asarray(target, dtype=float) - eye)
    side = normalize(np.cross(forward, np.asarray(up, dtype=float)))
    true_up = np.cross(side, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = side, true_up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return m


@dataclass
class OrbitCamera:
    """A camera orbiting a target point.

    Attributes:
        target: point looked at ``(3,)``, world metres.
        yaw: rotation of the eye about +Y around the target, radians (0: eye on +Z).
        pitch: elevation of the eye above the target's horizontal plane, radians.
        distance: eye to target, metres.
        fov_y: vertical field of view, radians.
        near: near clip distance, metres.
        far: far clip distance, metres.
        lens_shift: offset of the image centre in normalised device coordinates
            ``(x, y)``, e.g. to centre the target in the part of the window a
            side panel leaves free.
    """

    target: Array = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    yaw: float = 0.6
    pitch: float = 0.3
    distance: float = 6.0
    fov_y: float = np.radians(45.0)
    near: float = 0.05
    far: float = 300.0
    lens_shift: tuple[float, float] = (0.0, 0.0)

    def eye(self) -> Array:
        """Eye position ``(3,)``, world metres."""
        cp = np.cos(self.pitch)
        offset = np.array([cp * np.sin(self.yaw), np.sin(self.pitch), cp * np.cos(self.yaw)])
        return np.asarray(self.target, dtype=float) + self.distance * offset

    def view(self) -> Array:
        """World -> view ``(4, 4)``."""
        return look_at(self.eye(), self.target)

    def projection(self, aspect: float) -> Array:
        """View -> clip ``(4, 4)`` for a viewport of width / height ``aspect`` (lens shift applied)."""
        m = perspective(self.fov_y, aspect, self.near, self.far)
        m[0, :] += self.lens_shift[0] * m[3, :]
        m[1, :] += self.lens_shift[1] * m[3, :]
        return m

    def view_projection(self, width: int, height: int) -> Array:
        """World -> clip ``(4, 4)`` for a ``width`` x ``height`` pixel viewport."""
        return self.projection(width / max(height, 1)) @ self.view()

    def orbit(self, d_yaw: float, d_pitch: float) -> None:
        """Turn the eye about the target (radians); pitch stays within (-85, 85) degrees."""
        self.yaw += d_yaw
        self.pitch = float(np.clip(self.pitch + d_pitch, -np.radians(85), np.radians(85)))

    def zoom(self, factor: float) -> None:
        """Scale the distance by ``factor`` (kept within 0.5 .. 200 m)."""
        self.distance = float(np.clip(self.distance * factor, 0.5, 200.0))

    def project(self, points_ws: Array, width: int, height: int) -> Array:
        """Pixel coordinates ``(..., 2)`` (origin bottom-left) of world points ``(..., 3)``."""
        p = np.asarray(points_ws, dtype=float)
        clip = np.einsum("ij,...j->...i", self.view_projection(width, height),
                         np.concatenate([p, np.ones((*p.shape[:-1], 1))], axis=-1))
        ndc = clip[..., :2] / clip[..., 3:4]
        return (ndc * 0.5 + 0.5) * np.array([width, height])

    def ray(self, x: float, y: float, width: int, height: int) -> tuple[Array, Array]:
        """Pick ray through pixel ``(x, y)`` (origin bottom-left): ``(origin (3,), unit direction (3,))``."""
        ndc = np.array([2.0 * x / width - 1.0, 2.0 * y / height - 1.0])
        inv = np.linalg.inv(self.view_projection(width, height))
        near = inv @ np.array([ndc[0], ndc[1], -1.0, 1.0])
        far = inv @ np.array([ndc[0], ndc[1], 1.0, 1.0])
        near, far = near[:3] / near[3], far[:3] / far[3]
        return near, normalize(far - near)
