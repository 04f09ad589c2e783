"""Walking parameters, their ranges, and the speed that drives them.

:class:`GaitParams` holds every parameter of the walk (pelvis motion, trunk lean,
steps, cycle duration, arms, and the weights of the pelvis search), frozen and
checked when made; change fields with :meth:`GaitParams.replace`. Lengths are given for
the reference leg (:data:`REFERENCE_LEG_LENGTH`, hip joint height above the
sole of a 1.75 m adult); a walker scales them by its own leg length ``L``
(lengths by ``L / L_ref``, durations by ``sqrt(L / L_ref)``, so a child walks
with the same Froude number as the adult: same look, shorter and quicker
steps). Angles are degrees (what the sliders show); kernels convert.

**Speed and the explicit fields.** ``speed`` is the top-level control:
:meth:`GaitParams.for_speed` derives every speed-dependent field from it
(step length and cadence from the walk ratio 0.0065 m per step/min, step
width, pelvis vertical and lateral displacement from Orendurff et al. 2004,
pelvis height, arm swing), then applies explicit overrides. The fields are
what the walker actually uses: its forward speed is always
``2 * step_length / cycle_duration`` (scaled), and ``speed`` records the
value the fields were derived for. Presets (``presets/*.json``) are a speed
plus overrides, so :func:`preset_for_speed` re-derives a preset at any speed.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path

from gait_systems.kernels.gaits import GAIT_INDEX, GAITS

REFERENCE_LEG_LENGTH = 0.92
"""Hip-joint height above the sole (m) the length parameters are written for."""

MIDSTANCE_HEIGHT = 0.997
"""Hip height at mid-stance over the standing one that :meth:`GaitParams.for_speed` derives at every
speed: people's hips peak at 99.7-99.9 % of it (rebuilt from normative joint angles at slow, free and
fast speed); the heel-off leg raises its heel as far as it needs to reach (kernels/legs.py), so long
fast strides need no lower pelvis."""

SLOW_VERTICAL_CUT = 0.19
"""Share by which :meth:`GaitParams.for_speed` lowers Orendurff et al.'s pelvis vertical travel at 0.8
m/s and slower, less and less up to none at :data:`SLOW_VERTICAL_UNTIL` (ours, a departure from people's
figure: at 0.8 m/s the hips travel 2.4 cm, Orendurff's 2.7-2.9). Our trailing foot, its heel risen as
people's, holds its ankle 1-2 cm nearer the hip in double support than people's does (rebuilt from
normative joint angles at free speed), so at people's travel the slow walks' double-support hips bent
the trailing knee 12-22 deg more than people's from 44 to 56 % of the cycle; with the hips that much
higher there, ``stroll`` scores knee / ankle / thigh 8.4 / 4.8 / 4.5 (were 9.8 / 5.2 / 5.6, profile 5.1
-> 4.6), ``for_speed(1.1)`` 7.2 / 3.9 / 3.9 (7.8 / 3.9 / 4.3). Cut down to 1.6 m/s, it lowered
``normal``'s too, and a ``normal`` walker stepping sideways up the test stairs at 0.5 m/s turned a joint
10.4 deg in a frame."""

SLOW_VERTICAL_UNTIL = 1.3
"""Speed (m/s) from which :meth:`GaitParams.for_speed` keeps Orendurff's pelvis vertical travel (see
:data:`SLOW_VERTICAL_CUT`); the cut grows to all of it over the 0.5 m/s below."""

WALK_RATIO = 0.0065
"""Step length / cadence, m per (step/min) (Terrier & Schutz 2003)."""

_RANGES: dict[str, tuple[float, float]] = {
    "speed": (0.3, 5.5),
    "pelvis_rotation": (0.0, 15.0),
    "pelvis_list": (0.0, 12.0),
    "pelvis_tilt": (0.0, 10.0),
    "pelvis_lateral": (0.0, 0.15),
    "pelvis_vertical": (0.0, 0.10),
    "max_pelvis_height": (0.85, 1.0),
    "trunk_lean": (-10.0, 30.0),
    "pelvis_midstance_offset": (-0.15, 0.4),
    "step_length": (0.15, 2.0),
    "step_width": (0.0, 0.35),
    "foot_progression_angle": (-10.0, 30.0),
    "knee_lift": (0.0, 0.25),
    "cycle_duration": (0.55, 2.5),
    "shoulder_swing": (0.0, 70.0),
    "elbow_swing": (0.0, 60.0),
    "arm_spread": (0.0, 45.0),
    "max_elbow_extension": (0.0, 90.0),
    "weight_hip": (0.0, 10.0),
    "weight_knee": (0.0, 10.0),
    "weight_ankle": (0.0, 10.0),
    "run_speed": (1.2, 3.5),
    "run_hysteresis": (0.05, 0.5),
    "stance_knee": (20.0, 60.0),
    "swing_heel": (0.0, 0.6),
}



@dataclass(frozen=True)
class GaitParams:
    """Every walking parameter, with its unit: angles in degrees (headings elsewhere are radians),
    lengths in metres for the reference leg (:data:`REFERENCE_LEG_LENGTH`; each walker scales them
    to its own legs), durations in seconds. Ranges: :func:`param_ranges`.

    Frozen and checked when made (``ValueError`` naming a field outside its range); change
    fields with :meth:`replace` (``params.replace(trunk_lean=12.0)``), or derive every
    speed-dependent field from a speed with :meth:`for_speed`.

    Attributes:
        speed: top-level walking speed the other fields were derived for, m/s
            (reference leg).
        pelvis_rotation: pelvic rotation amplitude (horizontal plane), +- degrees.
        pelvis_list: pelvic list / obliquity amplitude (frontal plane), +- degrees.
        pelvis_tilt: pelvic tilt amplitude (sagittal plane), +- degrees.
        pelvis_lateral: lateral pelvis displacement, peak-to-peak metres.
        pelvis_vertical: vertical pelvis displacement, peak-to-peak metres.
        max_pelvis_height: hip height at mid-stance as a fraction of the
            standing (rest) hip height above the sole.
        trunk_lean: forward trunk lean, degrees (negative leans back).
        pelvis_midstance_offset: pelvis forward position at mid-stance relative
            to the stance heel, metres.
        step_length: heel-to-heel distance of one step, metres (stride = 2 steps).
        step_width: distance between the lines through the two heels, metres.
        foot_progression_angle: toe-out angle of each foot, degrees (turns the
            IK reference vector too).
        knee_lift: extra swing-heel height at mid-swing, metres.
        cycle_duration: duration of one gait cycle (stride), seconds.
        shoulder_swing: shoulder flexion/extension swing, peak-to-peak degrees.
        elbow_swing: elbow flexion swing, peak-to-peak degrees.
        arm_spread: arm abduction away from the body, degrees.
        max_elbow_extension: the elbow never straightens beyond this flexion, degrees.
        weight_hip: weight of hip angular acceleration in the pelvis search.
        weight_knee: weight of knee angular acceleration in the pelvis search.
        weight_ankle: weight of ankle angular acceleration in the pelvis search.
        run_speed: speed (m/s, reference leg) from which the walker runs (people's walk-run transition:
            about Froude 0.5, 2.0 m/s for the adult).
        run_hysteresis: how far (m/s) under ``run_speed`` a runner slows before it walks again (the
            hysteresis people show: they go back to walking a little slower than they start running).
        stance_knee: running: knee flexion at mid-stance, degrees (people's stance peak 35-50); the
            pelvis comes as low as it puts the hips.
        swing_heel: running: extra swing-heel height (metres, reference leg) kicked up behind early in the
            swing, which folds the knee (people's swing peak 80-130 deg).
    """

    speed: float = 1.3
    pelvis_rotation: float = 4.0
    pelvis_list: float = 4.0
    pelvis_tilt: float = 2.0
    pelvis_lateral: float = 0.050
    pelvis_vertical: float = 0.040
    max_pelvis_height: float = 0.994
    trunk_lean: float = 3.0
    pelvis_midstance_offset: float = 0.0
    step_length: float = 0.71
    step_width: float = 0.10
    foot_progression_angle: float = 7.0
    knee_lift: float = 0.0
    cycle_duration: float = 1.10
    shoulder_swing: float = 30.0
    elbow_swing: float = 20.0
    arm_spread: float = 6.0
    max_elbow_extension: float = 12.0
    weight_hip: float = 1.0
    weight_knee: float = 1.0
    weight_ankle: float = 0.5
    run_speed: float = 2.0
    run_hysteresis: float = 0.2
    stance_knee: float = 40.0
    swing_heel: float = 0.3

    @property
    def runs(self) -> bool:
        """Whether these parameters ask for a run (``speed`` at or above ``run_speed``) rather than a
        walk; within ``run_hysteresis`` under ``run_speed`` a walker keeps its gait (:func:`gait_for`)."""
        return self.speed >= self.run_speed

    @classmethod
    def for_speed(cls, speed: float, **overrides: float) -> GaitParams:
        """Parameters derived from a walking speed (m/s, reference leg), then ``overrides``.

        Cadence from the walk ratio: ``v = WALK_RATIO * cadence^2 / 60``;
        pelvis vertical / lateral peak-to-peak interpolate Orendurff et al.
        2004 (2.7 / 7.0 cm at 0.7 m/s, 4.8 / 3.9 cm at 1.6 m/s), the vertical
        lowered under :data:`SLOW_VERTICAL_UNTIL` by up to :data:`SLOW_VERTICAL_CUT`; step width and
        arm swing rise with speed; the pelvis maximum height is
        ``MIDSTANCE_HEIGHT`` of the standing hip height at every speed (people's
        hips peak at 99.7-99.9 % of standing; the heel-off rise lets long strides
        reach without a lower pelvis) and the pelvis's mid-stance position moves
        forward with speed.

        At or above the run speed (``run_speed``, an override or the default) the fields are a run's
        (:func:`running_fields`).

        Raises:
            ValueError: speed or an override out of range, or an unknown override name.
        """
        check_value("speed", speed)
        v = float(speed)
        unknown = sorted(set(overrides) - set(_RANGES))
        if unknown:
            raise ValueError(f"GaitParams.for_speed: unknown parameter(s) {unknown}")
        if v >= float(overrides.get("run_speed", cls.run_speed)):
            params = replace(cls(), **running_fields(v))
            params = replace(params, **{key: float(val) for key, val in overrides.items()})
            params.validate()
            return params
        cadence = math.sqrt(60.0 * v / WALK_RATIO)
        step = WALK_RATIO * cadence
        k = (v - 0.7) / 0.9
        derived = {
            "speed": v,
            "step_length": step,
            "cycle_duration": 120.0 / cadence,
            "pelvis_vertical": _clip("pelvis_vertical", (0.027 + 0.021 * k)
                                     * (1.0 - SLOW_VERTICAL_CUT * min(max((SLOW_VERTICAL_UNTIL - v) / 0.5,
                                                                          0.0), 1.0))),
            "pelvis_lateral": _clip("pelvis_lateral", 0.070 - 0.031 * k),
            "step_width": _clip("step_width", 0.09 + 0.02 * k),
            "max_pelvis_height": MIDSTANCE_HEIGHT,
            "pelvis_midstance_offset": _clip("pelvis_midstance_offset", 0.06 + 0.03 * k),
            "shoulder_swing": _clip("shoulder_swing", 18.0 + 16.0 * k),
            "elbow_swing": _clip("elbow_swing", 12.0 + 12.0 * k),
            "pelvis_rotation": _clip("pelvis_rotation", 3.0 + 2.0 * k),
        }
        params = replace(cls(), **derived)
        params = replace(params, **{key: float(val) for key, val in overrides.items()})
        params.validate()
        return params

    def __post_init__(self) -> None:
        self.validate()  # checked when made: GaitParams(step_length=5.0) raises, naming the field

    def replace(self, **changes: float) -> GaitParams:
        """A copy with ``changes`` (field name -> value), checked, e.g. ``params.replace(trunk_lean=12.0)``
        (the fields are frozen). Unlike :meth:`for_speed` nothing else is re-derived.

        Raises:
            ValueError: an unknown field name, or a value outside its range (naming the field).
        """
        unknown = sorted(set(changes) - set(_RANGES))
        if unknown:
            raise ValueError(f"GaitParams.replace: unknown parameter(s) {unknown}; "
                             f"fields are {sorted(_RANGES)}")
        return replace(self, **changes)

    def validate(self) -> None:
        """Raise ``ValueError`` naming the first field outside its range (or not finite)."""
        for f in fields(self):
            check_value(f.name, getattr(self, f.name))

    def to_dict(self) -> dict[str, float]:
        """Field name -> value."""
        return asdict(self)


RUN_CADENCE = (142.0, 7.5)
"""Running step rate, steps/min, ``a + b v`` (m/s): 161 / 168 / 176 at 2.5 / 3.5 / 4.5 m/s, as people's
rise slowly with speed (Fukuchi et al. 2017: 2.5-4.5 m/s; Novacheck 1998) while the step lengthens."""


def running_fields(speed: float) -> dict[str, float]:
    """The fields a run at ``speed`` m/s (reference leg) derives: step rate :data:`RUN_CADENCE`, the step
    length that gives the speed, the pelvis's vertical travel falling from 8 cm with speed (people's
    5-10 cm), a narrow step, the trunk leaning forward more the faster, the arms swinging wider with the
    elbows bent about 90 deg (people's), a deeper stance knee and a higher heel kick the faster (the
    ``jog`` / ``run`` / ``sprint`` presets' 0.10 / 0.16 / 0.23 m at 2.6 / 3.5 / 4.5 m/s, whose knees swing
    up to people's peaks; 0.17 + 0.06 (v - 2.5) m swung them 14 deg higher)."""
    v = float(speed)
    cadence = RUN_CADENCE[0] + RUN_CADENCE[1] * v
    k = v - 2.5
    low_key = GAITS[GAIT_INDEX[run_table(v)]].key_times[0]  # cycles from the landing to the low key
    return {
        "speed": v,
        "step_length": _clip("step_length", 60.0 * v / cadence),
        "cycle_duration": _clip("cycle_duration", 120.0 / cadence),
        "pelvis_vertical": _clip("pelvis_vertical", 0.065 - 0.005 * k),
        "pelvis_lateral": 0.02,
        "step_width": 0.05,
        "max_pelvis_height": MIDSTANCE_HEIGHT,
        # the heel lands 0.25-0.29 m ahead of the hips, and the pelvis reaches its low key (0.18 cycles,
        # 0.36 steps, after the landing in the run) the rest of the way on
        "pelvis_midstance_offset": _clip("pelvis_midstance_offset",
                                         2.0 * low_key * 60.0 * v / cadence - (0.21 + 0.015 * v)),
        "trunk_lean": _clip("trunk_lean", 5.0 + 1.5 * k),
        "foot_progression_angle": 5.0,
        "shoulder_swing": _clip("shoulder_swing", 45.0 + 8.0 * k),
        "elbow_swing": 20.0,
        "arm_spread": 10.0,
        "max_elbow_extension": 75.0,
        "pelvis_rotation": 6.0,
        "pelvis_list": 5.0,
        "pelvis_tilt": 3.0,
        "stance_knee": _clip("stance_knee", 42.0 + 2.0 * k),
        "swing_heel": _clip("swing_heel", 0.095 + 0.066 * k),
    }


SPRINT_SPEED = 4.0
"""Speed (m/s, reference leg) from which a run takes the sprint's table
(:data:`gait_systems.kernels.gaits.SPRINT`: a stance of 30 % of the cycle, the run's 36 % below)."""

DASH_SPEED = 5.0
"""Speed (m/s, reference leg) from which a run takes the dash's table
(:data:`gait_systems.kernels.gaits.DASH`: a stance of 26 %; at the sprint's 30 % the knee turned 21-27 deg a
60 Hz frame at 5.0-5.5 m/s)."""


def run_table(speed: float) -> str:
    """The name of the running gait table for ``speed`` m/s (``"run"``, ``"sprint"`` or ``"dash"``)."""
    return "dash" if speed >= DASH_SPEED else "sprint" if speed >= SPRINT_SPEED else "run"


FAST_WALK_SPEED = 1.55
"""Speed (m/s, reference leg) from which a walk takes the fast walk's table
(:data:`gait_systems.kernels.gaits.WALK_FAST`: toe off at 58 % of the cycle, the walk's 60 % below;
people's 59 % at free speed, 58 % fast, Schwartz et al. 2008)."""


def walk_table(speed: float) -> str:
    """The name of the walking gait table for ``speed`` m/s (``"walk"`` or ``"walk_fast"``)."""
    return "walk_fast" if speed >= FAST_WALK_SPEED else "walk"


def gait_table(params: GaitParams, running: bool) -> str:
    """The name of the gait table of a walker with ``params`` that runs if ``running``."""
    return run_table(params.speed) if running else walk_table(params.speed)


def gait_for(params: GaitParams, running: bool) -> bool:
    """Whether a walker with ``params`` runs, given whether it is ``running`` now: it starts running at
    ``run_speed`` and walks again at ``run_hysteresis`` below it."""
    if params.speed >= params.run_speed:
        return True
    if params.speed <= params.run_speed - params.run_hysteresis:
        return False
    return running


def _clip(name: str, value: float) -> float:
    low, high = _RANGES[name]
    return min(max(value, low), high)


def check_value(name: str, value: float) -> None:
    """Raise ``ValueError`` if ``value`` is not finite or outside ``param_ranges()[name]``."""
    low, high = _RANGES[name]
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"gait parameter {name!r} = {value!r} is not a number") from None
    if not (math.isfinite(v) and low <= v <= high):
        raise ValueError(f"gait parameter {name!r} = {value!r} is outside its range [{low}, {high}]")


def param_ranges() -> dict[str, tuple[float, float]]:
    """Field name -> (low, high) allowed values (units as in :class:`GaitParams`)."""
    return dict(_RANGES)


PRESET_DIR = Path(__file__).resolve().parent / "presets"

RUN_PRESET_DIR = PRESET_DIR / "run"
"""The running presets (jog, run, sprint): their speeds are past the run speed."""


def load_presets(folder: Path = PRESET_DIR) -> dict[str, GaitParams]:
    """Read every ``*.json`` preset (``{"speed": v, "overrides": {...}}``) in ``folder``.

    Raises:
        ValueError: a file that is not valid JSON, lacks ``speed``, or holds a
            bad value (the message names the file).
    """
    return {name: GaitParams.for_speed(spec["speed"], **spec["overrides"])
            for name, spec in _read_preset_files(folder).items()}


def _read_preset_files(folder: Path) -> dict[str, dict]:
    out: dict[str, dict] = {}
    for path in sorted(Path(folder).glob("*.json")):
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            speed = data["speed"]
            overrides = dict(data.get("overrides", {}))
            GaitParams.for_speed(speed, **overrides)
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"gait preset {path}: {exc}") from None
        out[path.stem] = {"speed": speed, "overrides": overrides}
    return out


def running_params(speed: float, **overrides: float) -> GaitParams:
    """A run at ``speed`` m/s (reference leg, clipped to the parameters' speed range) in the style of the
    run preset (:data:`gait_systems.run_presets`) whose speed is nearest, ``overrides`` on top."""
    specs = _read_preset_files(RUN_PRESET_DIR)
    nearest = min(specs, key=lambda name: abs(specs[name]["speed"] - speed))
    return GaitParams.for_speed(_clip("speed", speed), **(specs[nearest]["overrides"] | overrides))


def preset_for_speed(name: str, speed: float) -> GaitParams:
    """The preset ``name`` (a walk's or a run's) re-derived at ``speed`` (its overrides kept)."""
    specs = _read_preset_files(PRESET_DIR) | _read_preset_files(RUN_PRESET_DIR)
    if name not in specs:
        raise KeyError(f"no gait preset {name!r}; presets are {sorted(specs)}")
    return GaitParams.for_speed(speed, **specs[name]["overrides"])
