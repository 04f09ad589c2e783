"""Build the shipped characters from their parameters and write them to ``assets/characters``.

``python -m assets.generate_characters`` rewrites ``<name>.dae`` and
``<name>_D.png`` for every spec in :data:`assets.character_spec.CHARACTERS`;
the output is deterministic, so rerunning it reproduces the committed files
byte for byte. :func:`build_character` gives the same character in memory.

A body is smooth closed tubes around the bones (trunk, neck, ellipsoid head
and nose, one tube per arm from shoulder to fingertips, one per leg from hip to
ankle, a rounded box-like foot with heel and toe), joined into one mesh with
one material, textured through an atlas, and skinned by bone envelopes.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence

import numpy as np

from assets import CHARACTER_DIR
from assets.body_parts import Part, ellipsoid, path_through, sweep_tube
from assets.character_spec import (
    BALL_FROM_HEEL,
    CHARACTERS,
    HEEL_BEHIND_ANKLE,
    CharacterSpec,
    fingertip,
    joint_positions,
    limb_radii,
)
from assets.character_texture import atlas_uvs, paint_atlas
from assets.envelope_weights import Envelope, envelope_weights
from engine.assets.collada_writer import write_collada
from engine.assets.model import Material, MeshPrimitive, Model
from engine.assets.png import write_png
from engine.maths.transforms import translation
from engine.skeleton import Skeleton
from gait_systems.canonical import CANONICAL_JOINTS, CANONICAL_PARENTS

Array = np.ndarray

RING_SPACING = 0.018
"""Distance between rings along limbs and trunk, fraction of H."""

ENVELOPE_BLEND = 1.0
"""Fall-off band of each bone envelope, in units of its local inner radius."""


def build_character(spec: CharacterSpec, folder: str = CHARACTER_DIR) -> Model:
    """The skinned character described by ``spec``, in memory.

    Args:
        spec: height, proportions and colours.
        folder: where :func:`write_character` puts the files; the model's
            ``path`` and texture path point there.

    Returns:
        A :class:`Model` on the canonical skeleton (rest orientations identity,
        bind pose = rest pose) with one mesh primitive and one textured material.
    """
    parts = body_parts(spec)
    skeleton = canonical_skeleton(spec)
    envelopes = bone_envelopes(spec)
    positions = np.concatenate([p.positions for p in parts])
    allowed = np.zeros((positions.shape[0], len(CANONICAL_JOINTS)), bool)
    start = 0
    for p in parts:
        cols = [CANONICAL_JOINTS.index(b) for b in p.bones]
        allowed[start:start + p.positions.shape[0], cols] = True
        start += p.positions.shape[0]
    joints, weights = envelope_weights(positions, [envelopes[j] for j in CANONICAL_JOINTS], allowed)
    offsets = np.cumsum([0] + [p.positions.shape[0] for p in parts])[:-1]
    mesh = MeshPrimitive(
        name=spec.name,
        positions=positions.astype(np.float32),
        normals=np.concatenate([p.normals for p in parts]).astype(np.float32),
        uvs=np.concatenate([atlas_uvs(p) for p in parts]).astype(np.float32),
        indices=np.concatenate([p.indices + o for p, o in zip(parts, offsets, strict=True)]
                               ).astype(np.uint32),
        joints=joints,
        weights=weights,
        material=0,
    )
    texture = os.path.join(folder, f"{spec.name}_D.png")
    material = Material(spec.name, (1.0, 1.0, 1.0, 1.0), texture)
    return Model(os.path.join(folder, f"{spec.name}.dae"), skeleton, [mesh], [material],
                 {"format": "generated", "character": spec.name, "height": spec.height})


def character_texture(spec: CharacterSpec) -> Array:
    """The ``(512, 512, 4)`` uint8 texture atlas of ``spec`` (row 0 at the top)."""
    return paint_atlas(spec, body_parts(spec))


def write_character(spec: CharacterSpec, folder: str = CHARACTER_DIR) -> str:
    """Write ``<name>.dae`` and ``<name>_D.png`` into ``folder``; returns the .dae path."""
    os.makedirs(folder, exist_ok=True)
    model = build_character(spec, folder)
    write_png(model.materials[0].texture_path, character_texture(spec))
    write_collada(model, model.path)
    return model.path


def canonical_skeleton(spec: CharacterSpec) -> Skeleton:
    """The canonical joints at :func:`joint_positions`, identity rest orientations, bind = rest."""
    pos = joint_positions(spec)
    parents = [CANONICAL_JOINTS.index(p) if p else -1 for p in CANONICAL_PARENTS.values()]
    local = np.stack([translation(pos[n] - (pos[p] if p else 0.0)) for n, p in CANONICAL_PARENTS.items()])
    skeleton, _ = Skeleton.build(CANONICAL_JOINTS, parents, local)
    return skeleton


def _trunk_heights(spec: CharacterSpec) -> dict[str, float]:
    pos = joint_positions(spec)
    h = spec.height
    return {"bottom": pos["hips"][1] - 0.035 * h, "hip": pos["hips"][1], "spine": pos["spine"][1],
            "chest": pos["chest"][1], "armpit": spec.shoulder_height * h - 0.03 * h,
            "shoulder": spec.shoulder_height * h, "top": spec.shoulder_height * h + 0.02 * h}


def body_parts(spec: CharacterSpec) -> list[Part]:
    """The closed primitives of the body, in atlas tile order."""
    parts = [_trunk(spec)]
    parts += [_leg(spec, s) for s in "LR"]
    parts += [_arm(spec, s) for s in "LR"]
    parts += [_foot(spec, s) for s in "LR"]
    parts += _neck_and_head(spec)
    return parts


def _interp_radii(arc: Array, keys: Sequence[tuple[float, float, float]]) -> Array:
    """``(K, 2)`` radii at arc lengths ``arc`` from ``(arc, front radius, side radius)`` keys."""
    k = np.array(keys)
    return np.stack([np.interp(arc, k[:, 0], k[:, 1]), np.interp(arc, k[:, 0], k[:, 2])], axis=1)


def _arc_lengths(centres: Array) -> Array:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(centres, axis=0), axis=1))])


def _trunk(spec: CharacterSpec) -> Part:
    h, g = spec.height, spec.girth
    y = _trunk_heights(spec)
    half_hip, half_sh = 0.5 * spec.hip_width * h, 0.5 * spec.shoulder_width * h
    keys = [  # height, half depth (x), half width (z)
        (y["bottom"], 0.052 * g * h, 0.80 * half_hip),
        (y["hip"], 0.062 * g * h, half_hip),
        (y["spine"], 0.055 * g * h, 0.82 * half_hip),
        (y["chest"], 0.064 * g * h, 0.68 * half_sh),
        (y["armpit"], 0.062 * g * h, 0.76 * half_sh),
        (y["shoulder"], 0.054 * g * h, 0.78 * half_sh),
        (y["top"], 0.042 * g * h, 0.50 * half_sh),
    ]
    heights, _ = path_through(np.array([[0.0, y["bottom"], 0.0], [0.0, y["top"], 0.0]]), RING_SPACING * h)
    radii = _interp_radii(heights[:, 1], keys)
    marks = {"chest": y["chest"] + 0.02 * h, "belt_low": y["hip"] + 0.02 * h,
             "belt_high": y["hip"] + 0.045 * h}
    return sweep_tube("trunk", heights, np.array([1.0, 0.0, 0.0]), radii,
                      ("hips", "spine", "chest", "neck", "shoulder.L", "shoulder.R", "thigh.L", "thigh.R"),
                      sides=28, exponent=2.4, cap_length=(0.03 * h, 0.03 * h),
                      landmarks={k: v - y["bottom"] for k, v in marks.items()})


def _leg(spec: CharacterSpec, side: str) -> Part:
    h = spec.height
    pos = joint_positions(spec)
    r = {k: v * h for k, v in limb_radii(spec).items()}
    hip, knee, ankle = pos[f"thigh.{side}"], pos[f"shin.{side}"], pos[f"foot.{side}"]
    top = hip + np.array([0.0, 0.02 * h, 0.0])
    centres, arcs = path_through(np.stack([top, hip, knee, ankle]), RING_SPACING * h)
    a_hip, a_knee, a_ankle = arcs[1], arcs[2], arcs[3]
    thigh, shin = a_knee - a_hip, a_ankle - a_knee
    keys = [(0.0, r["thigh_top"], r["thigh_top"]), (a_hip, r["thigh_top"], r["thigh_top"]),
            (a_hip + 0.45 * thigh, r["thigh_mid"], r["thigh_mid"]),
            (a_knee - 0.12 * thigh, 1.06 * r["knee"], 1.06 * r["knee"]), (a_knee, r["knee"], r["knee"]),
            (a_knee + 0.3 * shin, r["calf"], 0.95 * r["calf"]), (a_ankle, r["ankle"], r["ankle"])]
    radii = _interp_radii(_arc_lengths(centres), keys)
    return sweep_tube(f"leg.{side}", centres, np.array([1.0, 0.0, 0.0]), radii,
                      ("hips", f"thigh.{side}", f"shin.{side}", f"foot.{side}"),
                      sides=20, cap_length=(0.5 * r["thigh_top"], r["ankle"]))


def _arm(spec: CharacterSpec, side: str) -> Part:
    h = spec.height
    pos = joint_positions(spec)
    r = {k: v * h for k, v in limb_radii(spec).items()}
    shoulder, elbow, wrist = pos[f"upper_arm.{side}"], pos[f"forearm.{side}"], pos[f"hand.{side}"]
    tip = fingertip(spec, side)
    down = (elbow - shoulder) / np.linalg.norm(elbow - shoulder)
    top = shoulder - 0.01 * h * down
    tip_cap = 0.2 * r["palm"]  # the rounded end reaches exactly to the fingertip
    centres, arcs = path_through(np.stack([top, shoulder, elbow, wrist, tip - tip_cap * down]),
                                 0.8 * RING_SPACING * h)
    a_sh, a_el, a_wr, a_tip = arcs[1:]
    upper, fore, hand = a_el - a_sh, a_wr - a_el, a_tip - a_wr
    keys = [(0.0, r["shoulder"], r["shoulder"]), (a_sh, r["shoulder"], r["shoulder"]),
            (a_sh + 0.4 * upper, r["upper_arm"], r["upper_arm"]), (a_el, r["elbow"], r["elbow"]),
            (a_el + 0.25 * fore, r["forearm"], r["forearm"]), (a_wr, 1.2 * r["wrist"], r["wrist"]),
            (a_wr + 0.4 * hand, r["palm"], r["palm_thick"]),
            (a_wr + 0.8 * hand, 0.75 * r["palm"], 0.8 * r["palm_thick"]),
            (a_tip, 0.55 * r["palm"], 0.7 * r["palm_thick"])]
    radii = _interp_radii(_arc_lengths(centres), keys)
    return sweep_tube(f"arm.{side}", centres, np.array([1.0, 0.0, 0.0]), radii,
                      (f"shoulder.{side}", f"upper_arm.{side}", f"forearm.{side}", f"hand.{side}"),
                      sides=14, cap_length=(0.6 * r["shoulder"], tip_cap),
                      landmarks={"wrist": a_wr})


FOOT_PROFILE = (  # fraction of foot length from the heel, height, half width (fractions of H)
    (0.06, 0.050, 0.026), (0.23, 0.068, 0.030), (0.45, 0.052, 0.035),
    (0.72, 0.030, 0.040), (0.85, 0.025, 0.038), (0.95, 0.021, 0.032))
"""Shoe cross-sections from heel to toe; the ends are closed by rounded caps."""


def _foot(spec: CharacterSpec, side: str) -> Part:
    h, g = spec.height, spec.girth
    length = spec.foot_length * h
    ankle = joint_positions(spec)[f"foot.{side}"]
    heel_x = -HEEL_BEHIND_ANKLE * length
    prof = np.array(FOOT_PROFILE)
    t = np.linspace(prof[0, 0], prof[-1, 0], FOOT_RINGS)
    height = np.interp(t, prof[:, 0], prof[:, 1]) * h
    half_w = np.interp(t, prof[:, 0], prof[:, 2]) * h * g
    centres = np.stack([heel_x + t * length, 0.5 * height, np.full_like(t, ankle[2])], axis=1)
    radii = np.stack([0.5 * height, half_w], axis=1)
    return sweep_tube(f"foot.{side}", centres, np.array([0.0, 1.0, 0.0]), radii,
                      (f"shin.{side}", f"foot.{side}", f"toe.{side}"), sides=16, exponent=3.0,
                      cap_length=(prof[0, 0] * length, (1.0 - prof[-1, 0]) * length),
                      landmarks={"ball": (BALL_FROM_HEEL - prof[0, 0]) * length},
                      direction=np.array([1.0, 0.0, 0.0]))


def _head_centre(spec: CharacterSpec) -> tuple[Array, Array]:
    hh = spec.head_height * spec.height
    centre = np.array([0.006 * spec.height, spec.height - 0.5 * hh, 0.0])
    return centre, np.array([0.44 * hh, 0.5 * hh, 0.35 * hh])


def _neck_and_head(spec: CharacterSpec) -> list[Part]:
    h = spec.height
    r = limb_radii(spec)["neck"] * h
    chin = (1.0 - spec.head_height) * h
    centres, _ = path_through(np.array([[0.0, spec.shoulder_height * h - 0.005 * h, 0.0],
                                        [0.0, chin + 0.03 * h, 0.0]]), RING_SPACING * h)
    neck = sweep_tube("neck", centres, np.array([1.0, 0.0, 0.0]), np.full((len(centres), 2), r),
                      ("chest", "neck", "head"), sides=18, cap_length=(0.5 * r, 0.5 * r))
    centre, semi = _head_centre(spec)
    head = ellipsoid("head", centre, semi, ("neck", "head"), sides=24, rings=16)
    hh = spec.head_height * h
    nose_c = centre + np.array([0.93 * semi[0], -0.08 * hh, 0.0])
    nose = ellipsoid("nose", nose_c, np.array([0.09, 0.12, 0.07]) * hh, ("head",), sides=10, rings=5)
    return [neck, head, nose]


THIGH_TOP_ENVELOPE = 1.3
"""Thigh envelope radius at the hip joint, in units of the thigh's radius there."""

TRUNK_BLEND = 0.6
"""Fall-off of the three trunk bones: they lie end to end inside one thick body, so a shorter band
keeps the chest's influence above the waist and the hips' below it."""

FOOT_ENVELOPE = (0.035, 0.015, 2.0, 0.016)
"""Foot bone envelope: heel and ball radius, blend, ribbon half width (fractions of H except blend)."""

TOE_ENVELOPE = (0.015, 0.010, 2.0, 0.022)
"""Toe bone envelope: ball and tip radius, blend, ribbon half width."""

FOOT_RINGS = 16
"""Rings along the shoe between its end caps."""


def bone_envelopes(spec: CharacterSpec) -> dict[str, Envelope]:
    """The envelope of every canonical joint's bone.

    Segments run from a joint to its child; the leaves run to the crown
    (``head``), the fingertips (``hand``) and the toe tip (``toe``); ``foot``
    runs from above the heel to the ball of the foot so the whole heel follows
    the foot, and foot and toe are ribbons as wide as the shoe. Inner radii are
    the body's thickness there, except the thigh's top, which is
    :data:`THIGH_TOP_ENVELOPE` times thicker so the buttock and groin blend
    over a longer distance (a hip flexing 70 degrees folds no triangle). The
    fall-off band is :data:`ENVELOPE_BLEND` times the local inner radius
    (:data:`TRUNK_BLEND` for spine and chest, the foot and toe values in
    :data:`FOOT_ENVELOPE` and :data:`TOE_ENVELOPE`).
    """
    h, g = spec.height, spec.girth
    pos = joint_positions(spec)
    r = {k: v * h for k, v in limb_radii(spec).items()}
    centre, semi = _head_centre(spec)
    length = spec.foot_length * h
    segs: dict[str, tuple[Array, Array, float, float]] = {
        "hips": (pos["hips"], pos["spine"], 0.062 * g * h, 0.055 * g * h),
        "spine": (pos["spine"], pos["chest"], 0.055 * g * h, 0.064 * g * h),
        "chest": (pos["chest"], pos["neck"], 0.064 * g * h, 0.052 * g * h),
        "neck": (pos["neck"], pos["head"], r["neck"], r["neck"]),
        "head": (pos["head"], np.array([centre[0], h, 0.0]), r["neck"], semi[2]),
    }
    for s in "LR":
        segs |= {
            f"shoulder.{s}": (pos[f"shoulder.{s}"], pos[f"upper_arm.{s}"], 0.03 * g * h, r["shoulder"]),
            f"upper_arm.{s}": (pos[f"upper_arm.{s}"], pos[f"forearm.{s}"], r["shoulder"], r["elbow"]),
            f"forearm.{s}": (pos[f"forearm.{s}"], pos[f"hand.{s}"], r["forearm"], r["wrist"]),
            f"hand.{s}": (pos[f"hand.{s}"], fingertip(spec, s), r["palm"], 0.7 * r["palm"]),
            f"thigh.{s}": (pos[f"thigh.{s}"], pos[f"shin.{s}"], THIGH_TOP_ENVELOPE * r["thigh_top"],
                           r["knee"]),
            f"shin.{s}": (pos[f"shin.{s}"], pos[f"foot.{s}"], r["calf"], r["ankle"]),
        }
    envelopes = {name: Envelope(a, b, ra, rb, TRUNK_BLEND if name in ("spine", "chest") else ENVELOPE_BLEND)
                 for name, (a, b, ra, rb) in segs.items()}
    across = np.array([0.0, 0.0, 1.0])
    for s in "LR":  # flat bones: a thin ribbon as wide as the shoe, so the bend stays at the ball
        ball = pos[f"toe.{s}"]
        heel = np.array([(0.1 - HEEL_BEHIND_ANKLE) * length, 0.025 * h, ball[2]])
        toe_tip = np.array([(1.0 - HEEL_BEHIND_ANKLE) * length, ball[1], ball[2]])
        envelopes[f"foot.{s}"] = Envelope(heel, ball, FOOT_ENVELOPE[0] * h, FOOT_ENVELOPE[1] * h,
                                          FOOT_ENVELOPE[2], across, FOOT_ENVELOPE[3] * g * h)
        envelopes[f"toe.{s}"] = Envelope(ball, toe_tip, TOE_ENVELOPE[0] * h, TOE_ENVELOPE[1] * h,
                                         TOE_ENVELOPE[2], across, TOE_ENVELOPE[3] * g * h)
    return {name: envelopes[name] for name in CANONICAL_JOINTS}


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: regenerate the shipped characters (or some of them) into a folder."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", default=sorted(CHARACTERS), help="characters to write")
    parser.add_argument("--out", default=CHARACTER_DIR, help="output folder (default: assets/characters)")
    args = parser.parse_args(argv)
    unknown = [n for n in args.names if n not in CHARACTERS]
    if unknown:  # before writing anything
        parser.error(f"unknown character {unknown[0]!r}; known: {sorted(CHARACTERS)}")
    for name in args.names:
        print(f"wrote {write_character(CHARACTERS[name], args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
