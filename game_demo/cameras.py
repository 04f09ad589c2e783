"""Camera placements of the demo: follow, chase (behind), side, front, top and a slow orbit of a walker.

The following cameras ease toward their goal with time constants (so the motion is the same at any
frame rate, and never overshoots).
"""

from __future__ import annotations

import math

import numpy as np

from engine.render.camera import OrbitCamera

Array = np.ndarray

CAMERA_MODES = ("follow", "chase", "side", "front", "top", "orbit")

_PLACEMENT = {  # mode -> (yaw relative to the walker's heading, pitch, distance), radians and metres
    "follow": (0.75, 0.28, 5.5),
    "chase": (-0.5 * np.pi + 0.2, 0.38, 6.0),
    "side": (0.0, 0.08, 4.5),
    "front": (0.5 * np.pi, 0.08, 4.5),
    "top": (0.3, 1.35, 7.0),
    "orbit": (0.0, 0.3, 5.5),
}
ORBIT_RATE = 0.25
"""Radians per simulated second of the orbit camera."""
LOOK_FRACTION = 0.5
"""The camera looks at this fraction of the walker's height above its ground point."""
FOLLOW_S = 0.2
"""Time constant (s) of the look-at point following its walker."""
CHASE_TURN_S = 0.12
"""Time constant (s) of the chase camera turning to the player's aim (which turns as the keys are held
and stops when they are let go, so the view neither lags a turn nor swings past it)."""


def ease(dt: float, tau: float) -> float:
    """Share of the way to its goal a quantity easing with time constant ``tau`` goes in ``dt`` seconds."""
    return 1.0 - math.exp(-max(float(dt), 0.0) / tau)


def place_camera(camera: OrbitCamera, mode: str, ground_ws: Array, heading: float,
                 size: float = 1.75) -> None:
    """Set yaw, pitch and distance for ``mode`` around a walker at ``ground_ws`` ``(3,)`` with ``heading``.

    A yaw equal to the heading puts the eye on the walker's right (+Z at
    heading 0), i.e. a side view of the walk. Distances are for a 1.75 m
    walker and scale with ``size`` (the walker's height, metres).

    Raises:
        ValueError: unknown mode.
    """
    if mode not in _PLACEMENT:
        raise ValueError(f"camera must be one of {CAMERA_MODES}, got {mode!r}")
    yaw, pitch, distance = _PLACEMENT[mode]
    camera.yaw, camera.pitch, camera.distance = float(heading) + yaw, pitch, distance * size / 1.75
    follow_camera(camera, ground_ws, math.inf, size)


def follow_camera(camera: OrbitCamera, ground_ws: Array, dt: float, size: float = 1.75) -> None:
    """Ease the look-at point toward the middle of a walker of height ``size`` standing at ``ground_ws``.

    Args:
        camera: the camera to move.
        ground_ws: the walker's ground point ``(3,)``, world metres.
        dt: seconds since the last call (``math.inf``: jump there).
        size: the walker's height, metres.
    """
    goal = np.asarray(ground_ws, dtype=float) + [0.0, LOOK_FRACTION * size, 0.0]
    camera.target = np.asarray(camera.target, dtype=float) + ease(dt, FOLLOW_S) * (goal - camera.target)


def orbit_step(camera: OrbitCamera, mode: str, dt: float) -> None:
    """Advance the automatic orbit (only in ``"orbit"`` mode) by ``dt`` simulated seconds."""
    if mode == "orbit":
        camera.yaw += ORBIT_RATE * dt


def chase_camera(camera: OrbitCamera, ground_ws: Array, heading: float, dt: float,
                 size: float = 1.75) -> None:
    """Turn the eye behind a walker aiming along ``heading`` (radians) and follow it (:func:`follow_camera`)
    over ``dt`` seconds."""
    goal = float(heading) + _PLACEMENT["chase"][0]
    turn = (goal - camera.yaw + np.pi) % (2.0 * np.pi) - np.pi
    camera.yaw += ease(dt, CHASE_TURN_S) * turn
    follow_camera(camera, ground_ws, dt, size)
