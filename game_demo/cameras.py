"""Camera placements of the demo: follow, side, front, top and a slow orbit around the selected walker."""

from __future__ import annotations

import numpy as np

from engine.render.camera import OrbitCamera

Array = np.ndarray

CAMERA_MODES = ("follow", "side", "front", "top", "orbit")

_PLACEMENT = {  # mode -> (yaw relative to the walker's heading, pitch, distance), radians and metres
    "follow": (0.75, 0.28, 5.5),
    "side": (0.0, 0.08, 4.5),
    "front": (0.5 * np.pi, 0.08, 4.5),
    "top": (0.3, 1.35, 7.0),
    "orbit": (0.0, 0.3, 5.5),
}
ORBIT_RATE = 0.25
"""Radians per simulated second of the orbit camera."""
TARGET_HEIGHT = 0.9
"""How far above the walker's ground point the camera looks, metres."""


def place_camera(camera: OrbitCamera, mode: str, ground_ws: Array, heading: float) -> None:
    """Set yaw, pitch and distance for ``mode`` around a walker at ``ground_ws`` ``(3,)`` with ``heading``.

    A yaw equal to the heading puts the eye on the walker's right (+Z at
    heading 0), i.e. a side view of the walk.

    Raises:
        ValueError: unknown mode.
    """
    if mode not in _PLACEMENT:
        raise ValueError(f"camera must be one of {CAMERA_MODES}, got {mode!r}")
    yaw, pitch, distance = _PLACEMENT[mode]
    camera.yaw, camera.pitch, camera.distance = float(heading) + yaw, pitch, distance
    follow_camera(camera, ground_ws, 1.0)


def follow_camera(camera: OrbitCamera, ground_ws: Array, blend: float) -> None:
    """Move the look-at point toward ``ground_ws`` ``(3,)`` plus :data:`TARGET_HEIGHT` by ``blend`` (0..1)."""
    goal = np.asarray(ground_ws, dtype=float) + [0.0, TARGET_HEIGHT, 0.0]
    camera.target = np.asarray(camera.target, dtype=float) + blend * (goal - camera.target)


def orbit_step(camera: OrbitCamera, mode: str, dt: float) -> None:
    """Advance the automatic orbit (only in ``"orbit"`` mode) by ``dt`` simulated seconds."""
    if mode == "orbit":
        camera.yaw += ORBIT_RATE * dt
