"""esper components of a walker: plain data, no logic.

The hot state lives in the world's :class:`gait_systems.pool.WalkerPool`;
an entity holds its slot there, its parameters and its model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from engine.assets.model import Model
from gait_systems.params import GaitParams


@dataclass
class Walker:
    """Marks a walking entity. ``slot``: its row in the world's walker pool (kept up to date)."""

    slot: int


@dataclass
class GaitParamsComponent:
    """The parameters the walker walks with (change them with :func:`gait_systems.set_params`)."""

    params: GaitParams


@dataclass
class WalkerModel:
    """The model the walker animates."""

    model: Model


def _finite(owner: str, name: str, value: float, low: float = -math.inf) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {name} must be a number, got {value!r}") from None
    if not math.isfinite(value) or value < low:
        raise ValueError(f"{owner}: {name} must be finite and >= {low}, got {value!r}")
    return value


def _point(owner: str, name: str, value: object) -> tuple[float, float]:
    try:
        x, z = (float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError):
        raise ValueError(f"{owner}: {name} must be a world (x, z) pair, got {value!r}") from None
    if not (math.isfinite(x) and math.isfinite(z)):
        raise ValueError(f"{owner}: {name} must be finite, got {value!r}")
    return x, z


def _speed(owner: str, value: object) -> float | None:
    return None if value is None else _finite(owner, "speed", value, 0.0)


def _facing(owner: str, facing: object, look_at: object) -> tuple[float | None, tuple[float, float] | None]:
    return (None if facing is None else _finite(owner, "facing", facing),
            None if look_at is None else _point(owner, "look_at", look_at))


@dataclass
class WalkIntent:
    """Where a walker wants to go; the steering stage turns it into the gait's speed and heading.

    Change the fields at any time (a game's controls write them each frame).

    Attributes:
        speed: desired walking speed, m/s, or None (the default): the walker's own speed, the
            one its parameters give (``2 * step_length / cycle_duration`` on its legs; a preset's
            speed, and after :func:`gait_systems.set_params` the new parameters'). 0 stops with the
            feet side by side; the walk keeps within its speed range, about 0.3-2 m/s, and stands
            below it. A number other than the parameters' own speed overrides it (also after a
            ``set_params``) and changes cadence and step length together, the walker's walk ratio
            kept; its style (pelvis, arms, lean) stays the parameters'
            (:func:`gait_systems.kernels.steering.tempo_for_speed`). At or past the parameters'
            ``run_speed`` (2 m/s for the adult) the walker runs, up to 5.5 m/s, and walks again
            with its own parameters once asked a walking speed (:mod:`gait_systems.intent_gaits`).
        heading: desired walking direction about +Y, radians (0 walks toward +X).
        target: world ``(x, z)`` to walk to and stop at, or None; overrides ``heading``.
        arrive_radius: distance (m) from ``target`` at which the walker stops.
        facing: the direction the walker faces, about +Y, radians, or None (the default): it faces
            where it walks. Apart from ``heading`` it walks sideways, backward or at a slant, turning
            its body (at most 25 degrees a step) to the facing; standing, it turns on the spot. Its
            speed is capped by the direction (:func:`gait_systems.kernels.travel.speed_cap`). A running
            gait ignores it.
        look_at: world ``(x, z)`` the walker faces, or None; overrides ``facing``.
    """

    speed: float | None = None
    heading: float = 0.0
    target: tuple[float, float] | None = None
    arrive_radius: float = 0.15
    facing: float | None = None
    look_at: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        self.speed = _speed("WalkIntent", self.speed)
        self.heading = _finite("WalkIntent", "heading", self.heading)
        self.arrive_radius = _finite("WalkIntent", "arrive_radius", self.arrive_radius, 0.0)
        if self.target is not None:
            self.target = _point("WalkIntent", "target", self.target)
        self.facing, self.look_at = _facing("WalkIntent", self.facing, self.look_at)


@dataclass
class PathFollower:
    """A list of world ``(x, z)`` waypoints walked in order (the steering stage advances ``index``).

    A walker with a PathFollower walks toward ``waypoints[index]``; when the
    waypoint lies within ``arrive_radius`` of the stretch its coming step walks
    (pelvis to the foothold it lands on) it moves on to the next (0.25 m is
    enough for a zig-zag of sharp corners). Without ``loop`` it stops at the
    last one (``done`` becomes True); with ``loop`` it starts again at the first.

    Attributes:
        waypoints: world ``(x, z)`` points, at least one.
        loop: walk the path again and again.
        arrive_radius: distance (m) at which a waypoint counts as reached (the last one of
            an open path is approached to within a few centimetres of where the walker stops).
        speed: walking speed along the path, m/s, or None (the default): the walker's own
            speed, as for :attr:`WalkIntent.speed`.
        index: the waypoint walked to now.
        done: True once the last waypoint of an open path is reached.
        facing, look_at: the direction (radians) or world ``(x, z)`` point the walker faces while it
            walks the path, as for :attr:`WalkIntent.facing`; None (the default): along the path.
    """

    waypoints: list[tuple[float, float]] = field(default_factory=list)
    loop: bool = False
    arrive_radius: float = 0.5
    speed: float | None = None
    index: int = 0
    done: bool = False
    facing: float | None = None
    look_at: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if isinstance(self.waypoints, (str, bytes)) or not hasattr(self.waypoints, "__iter__"):
            raise ValueError(f"PathFollower: waypoints must be a list of (x, z), got {self.waypoints!r}")
        self.waypoints = [_point("PathFollower", f"waypoints[{i}]", p) for i, p in enumerate(self.waypoints)]
        if not self.waypoints:
            raise ValueError("PathFollower: waypoints must hold at least one (x, z) point")
        self.arrive_radius = _finite("PathFollower", "arrive_radius", self.arrive_radius, 0.0)
        self.speed = _speed("PathFollower", self.speed)
        if not 0 <= int(self.index) < len(self.waypoints):
            raise ValueError(f"PathFollower: index {self.index!r} outside 0..{len(self.waypoints) - 1}")
        self.index = int(self.index)
        self.facing, self.look_at = _facing("PathFollower", self.facing, self.look_at)


WALKER_COMPONENTS: tuple[type, ...] = (Walker, GaitParamsComponent, WalkerModel, WalkIntent, PathFollower)
"""Every component type the gait stages read (what :func:`gait_systems.scratch.scratch_copy` copies)."""
