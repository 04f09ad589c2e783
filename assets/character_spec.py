"""Body parameters of a generated character and where its joints go.

Lengths are fractions of the standing height ``H`` (Drillis & Contini's
anthropometric segment ratios for the adult), so one set of numbers scales to
any height. The joint set is :data:`gait_systems.canonical.CANONICAL_PARENTS`;
:func:`joint_positions` documents where each joint sits. Characters face +X,
their left is -Z, and they stand on y = 0 (heel on the ground).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from gait_systems.canonical import CANONICAL_JOINTS

Rgb = tuple[int, int, int]

COLOUR_REGIONS = ("shirt_front", "shirt_back", "sleeve_left", "sleeve_right", "trousers_left",
                  "trousers_right", "belt", "shoe", "sole", "skin", "hair", "eye", "mouth")
"""The regions every character's ``colours`` must name (see :mod:`assets.character_texture`)."""


def palette(*rgb: Rgb) -> tuple[tuple[str, Rgb], ...]:
    """``(region, rgb)`` pairs from one colour per :data:`COLOUR_REGIONS` entry, in that order
    (shirt front, back; sleeves left, right; trousers left, right; belt, shoe, sole, skin, hair,
    eye, mouth)."""
    if len(rgb) != len(COLOUR_REGIONS):
        raise ValueError(f"palette: need {len(COLOUR_REGIONS)} colours {COLOUR_REGIONS}, got {len(rgb)}")
    return tuple(zip(COLOUR_REGIONS, rgb, strict=True))


@dataclass(frozen=True)
class CharacterSpec:
    """Height, proportions and clothing colours of one character.

    Every length below except ``height`` is a fraction of ``height``.

    Attributes:
        name: file stem of the character (``adult`` -> ``adult.dae``, ``adult_D.png``).
        height: standing height H, metres (top of the head; feet on y = 0).
        hip_height: hip joint (femur head) above the ground.
        knee_height: knee joint above the ground.
        ankle_height: ankle joint above the ground.
        shoulder_height: shoulder joint (gleno-humeral) above the ground.
        upper_arm: shoulder joint to elbow.
        forearm: elbow to wrist.
        hand: wrist to fingertip.
        foot_length: heel to toe tip.
        hip_width: body breadth at hip-joint height (outer surface to outer surface).
        shoulder_width: body breadth at shoulder-joint height, across the upper arms.
        head_height: chin to crown.
        hip_joint_spacing: distance between the two hip joints as a fraction of ``hip_width``.
        girth: multiplies every limb and trunk thickness (1 = average build).
        arm_abduction: arms hang this far out from vertical in the rest pose, radians.
        colours: clothing and skin colours by region name (see
            :mod:`assets.character_texture`).
    """

    name: str
    height: float
    hip_height: float = 0.530
    knee_height: float = 0.285
    ankle_height: float = 0.039
    shoulder_height: float = 0.818
    upper_arm: float = 0.186
    forearm: float = 0.146
    hand: float = 0.108
    foot_length: float = 0.152
    hip_width: float = 0.191
    shoulder_width: float = 0.259
    head_height: float = 0.130
    hip_joint_spacing: float = 0.50
    girth: float = 1.0
    arm_abduction: float = float(np.radians(12.0))
    colours: tuple[tuple[str, Rgb], ...] = palette(
        (46, 112, 190), (28, 66, 120), (200, 70, 60), (235, 190, 60), (70, 80, 70), (120, 125, 110),
        (60, 40, 25), (35, 30, 30), (15, 15, 15), (226, 180, 150), (70, 45, 25), (20, 25, 40), (160, 70, 70),
    )

    def colour(self, region: str) -> Rgb:
        """RGB of a named region; ``KeyError`` naming the known regions if absent."""
        table = dict(self.colours)
        if region not in table:
            raise KeyError(f"character {self.name!r}: no colour {region!r}; known: {sorted(table)}")
        return table[region]

    def __post_init__(self) -> None:
        positive = ("height", "upper_arm", "forearm", "hand", "foot_length", "hip_width", "shoulder_width",
                    "head_height", "girth")
        for field_name in positive:
            value = getattr(self, field_name)
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"CharacterSpec {self.name!r}: {field_name} must be > 0, got {value}")
        if not 0.0 < self.hip_joint_spacing < 1.0:
            raise ValueError(f"CharacterSpec {self.name!r}: hip_joint_spacing must be in (0, 1), "
                             f"got {self.hip_joint_spacing}")
        if not 0.0 <= self.arm_abduction <= np.pi / 3:
            raise ValueError(f"CharacterSpec {self.name!r}: arm_abduction must be in [0, pi/3] radians, "
                             f"got {self.arm_abduction}")
        missing = sorted(set(COLOUR_REGIONS) - {region for region, _ in self.colours})
        if missing:
            raise ValueError(f"CharacterSpec {self.name!r}: colours lack the regions {missing}")
        chain = (self.ankle_height, self.knee_height, self.hip_height, self.shoulder_height,
                 1.0 - self.head_height)
        if not all(a < b for a, b in zip(chain[:-1], chain[1:], strict=True)) or chain[0] <= 0:
            raise ValueError(f"CharacterSpec {self.name!r}: need 0 < ankle < knee < hip < shoulder "
                             f"< chin heights, got {chain}")


ADULT = CharacterSpec(name="adult", height=1.75)
"""Average adult, 1.75 m, Drillis & Contini proportions."""

CHILD = CharacterSpec(
    name="child",
    height=1.25,
    hip_height=0.490,
    knee_height=0.265,
    ankle_height=0.040,
    shoulder_height=0.790,
    upper_arm=0.180,
    forearm=0.142,
    hand=0.100,
    foot_length=0.150,
    hip_width=0.185,
    shoulder_width=0.250,
    head_height=0.160,
    girth=0.95,
    colours=palette(
        (220, 90, 40), (150, 55, 25), (60, 150, 80), (240, 220, 90), (40, 70, 140), (90, 130, 200),
        (40, 40, 40), (120, 30, 40), (230, 230, 230), (240, 200, 170), (200, 160, 80), (20, 40, 60),
        (180, 80, 80),
    ),
)
"""A child of about 8 years, 1.25 m: larger head, shorter legs relative to height."""

TALL = CharacterSpec(
    name="tall",
    height=1.92,
    hip_height=0.545,
    knee_height=0.292,
    shoulder_height=0.822,
    upper_arm=0.188,
    forearm=0.148,
    hip_width=0.172,
    shoulder_width=0.240,
    head_height=0.122,
    girth=0.85,
    arm_abduction=float(np.radians(10.0)),
    colours=palette(
        (240, 240, 235), (150, 150, 160), (130, 40, 130), (40, 160, 160), (25, 30, 45), (70, 75, 95),
        (110, 70, 30), (90, 55, 30), (30, 20, 10), (150, 105, 75), (25, 20, 20), (10, 10, 10), (120, 50, 50),
    ),
)
"""A tall slim adult, 1.92 m: longer legs relative to height, narrower hips and shoulders."""

CHARACTERS: dict[str, CharacterSpec] = {s.name: s for s in (ADULT, CHILD, TALL)}
"""The characters shipped in ``assets/characters``, by name."""

HEEL_BEHIND_ANKLE = 0.23
"""Heel back to ankle, as a fraction of the foot length (the ankle sits over the rear foot)."""

BALL_FROM_HEEL = 0.72
"""Heel back to the ball of the foot, as a fraction of the foot length."""


def joint_positions(spec: CharacterSpec) -> dict[str, np.ndarray]:
    """Rest-pose model-space position ``(3,)`` of every canonical joint, metres.

    Placement: ``hips`` midway between the hip joints; ``spine`` a quarter and
    ``chest`` 62 % of the way from hip to shoulder height; ``neck`` (C7) just
    above the shoulder joints; ``head`` (atlas) 2.5 % H above the chin;
    ``shoulder`` at the sterno-clavicular joint; ``upper_arm`` at the
    gleno-humeral joint, one deltoid thickness inside the shoulder breadth;
    ``forearm`` elbow, ``hand`` wrist, along arms hanging ``arm_abduction``
    out from vertical; ``thigh`` hip joint, ``shin`` knee, ``foot`` ankle, all
    on a vertical line; ``toe`` the ball of the foot.
    """
    h = spec.height
    hip_y, shoulder_y = spec.hip_height * h, spec.shoulder_height * h
    hip_z = 0.5 * spec.hip_joint_spacing * spec.hip_width * h
    arm_z = (0.5 * spec.shoulder_width - limb_radii(spec)["shoulder"]) * h
    down_out = np.array([0.0, -np.cos(spec.arm_abduction), np.sin(spec.arm_abduction)])
    heel_x = -HEEL_BEHIND_ANKLE * spec.foot_length * h
    pos: dict[str, np.ndarray] = {
        "hips": np.array([0.0, hip_y, 0.0]),
        "spine": np.array([0.0, hip_y + 0.25 * (shoulder_y - hip_y), 0.0]),
        "chest": np.array([0.0, hip_y + 0.62 * (shoulder_y - hip_y), 0.0]),
        "neck": np.array([0.0, shoulder_y + 0.012 * h, 0.0]),
        "head": np.array([0.0, (1.0 - spec.head_height + 0.025) * h, 0.0]),
    }
    for side, sign in (("L", -1.0), ("R", 1.0)):
        mirror = np.array([1.0, 1.0, sign])
        shoulder = np.array([0.0, shoulder_y, arm_z])
        elbow = shoulder + spec.upper_arm * h * down_out
        wrist = elbow + spec.forearm * h * down_out
        pos[f"shoulder.{side}"] = mirror * np.array([0.01 * h, shoulder_y - 0.012 * h, 0.022 * h])
        pos[f"upper_arm.{side}"] = mirror * shoulder
        pos[f"forearm.{side}"] = mirror * elbow
        pos[f"hand.{side}"] = mirror * wrist
        pos[f"thigh.{side}"] = mirror * np.array([0.0, hip_y, hip_z])
        pos[f"shin.{side}"] = mirror * np.array([0.0, spec.knee_height * h, hip_z])
        pos[f"foot.{side}"] = mirror * np.array([0.0, spec.ankle_height * h, hip_z])
        pos[f"toe.{side}"] = mirror * np.array(
            [heel_x + BALL_FROM_HEEL * spec.foot_length * h, 0.3 * spec.ankle_height * h, hip_z])
    return {name: pos[name] for name in CANONICAL_JOINTS}


def fingertip(spec: CharacterSpec, side: str) -> np.ndarray:
    """End of the hand bone ``(3,)``: wrist plus the hand length along the hanging arm."""
    pos = joint_positions(spec)
    wrist, elbow = pos[f"hand.{side}"], pos[f"forearm.{side}"]
    return wrist + spec.hand * spec.height * (wrist - elbow) / np.linalg.norm(wrist - elbow)


def limb_radii(spec: CharacterSpec) -> dict[str, float]:
    """Body thickness (radius, fraction of H) at named places along the limbs.

    These set the mesh and the skin weight envelopes alike.
    """
    g = spec.girth
    thigh_top = 0.5 * spec.hip_width * (1.0 - spec.hip_joint_spacing)
    return {
        "thigh_top": thigh_top * g, "thigh_mid": 0.86 * thigh_top * g, "knee": 0.031 * g,
        "calf": 0.034 * g, "ankle": 0.019 * g,
        "shoulder": 0.028 * g, "upper_arm": 0.024 * g, "elbow": 0.019 * g, "forearm": 0.021 * g,
        "wrist": 0.0145 * g, "palm": 0.025 * g, "palm_thick": 0.0095 * g,
        "neck": 0.033 * g,
    }
