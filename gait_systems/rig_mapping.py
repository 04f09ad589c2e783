"""Map any humanoid skeleton's joints onto the canonical gait joints (:mod:`gait_systems.canonical`).

Names first, topology second, geometry last:

1. Every joint name is split into tokens (``mixamorig:LeftUpLeg`` -> mixamorig,
   left, up, leg; ``Skeleton_arm_joint_L__4_`` -> skeleton, arm, joint, l, 4;
   ``UpperLegL`` -> upper, leg, l). Side tokens (``l``/``left``/``r``/``right``)
   give the side; tool prefixes (``mixamorig``, ``DEF``, ``ORG``, ``Bip01``,
   ...) are dropped; rig helpers (IK/FK, pole, target, control, orient,
   tweak, twist, ``_end`` leaves) are never candidates.
2. The rest (``upleg``, ``thigh``, ``upperleg``, ``calf``, ``lowerleg``,
   ``clavicle``, ``humerus``, ...) names a limb role. Rigify/Blender metarig,
   Mixamo, CMU/MakeHuman, the Unreal mannequin, KayKit, the Godot demo robot,
   COLLADA-CTS and RobotExpressive names are covered; numbered chains without
   role words (``leg_joint_L_1`` .. ``_5``, ``arm_joint_L_1`` ..: the CesiumMan
   family) are cut into thigh/shin/foot/toe and (shoulder)/upper arm/forearm/hand
   by their order from the body outward.
3. Topology chooses among candidates (shin under thigh, foot under shin, toe
   under foot, the hand that is the forearm's direct child) and places the
   trunk: ``hips`` = the lowest common ancestor of the thighs, ``chest`` = that
   of the two arms, ``spine`` the joint between (a spine-like name preferred),
   ``neck``/``head`` above the chest.
4. Geometry: the facing direction comes from the toes (foot -> toe), else the
   ``forward_axis`` hint, else the named sides; it gives the side when names do
   not, and swaps the named sides when they contradict it (a rig named from the
   viewer's side).

Required: hips and both legs' thigh, shin, foot. Everything else is optional
here; the gait rig (:func:`gait_systems.rig.build_gait_rig`) places virtual
joints for the ones it can do without (:data:`gait_systems.rig.OPTIONAL_JOINTS`)
and names any other it lacks.
An explicit JSON map ``{canonical: model_joint}`` (:func:`load_joint_map`)
overrides any automatic choice.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from engine.assets.model import Model
from engine.skeleton import Skeleton
from gait_systems.canonical import CANONICAL_JOINTS, SIDES

Array = np.ndarray
JointMapSource = Mapping[str, str] | str | os.PathLike[str] | None
"""An explicit joint map: ``{canonical: model_joint}``, a JSON file of one, or None."""

REQUIRED_JOINTS: tuple[str, ...] = ("hips",) + tuple(
    f"{role}.{s}" for s in SIDES for role in ("thigh", "shin", "foot"))
"""Canonical joints without which a model cannot walk."""


_AXES = {"+X": (1, 0, 0), "-X": (-1, 0, 0), "+Y": (0, 1, 0), "-Y": (0, -1, 0),
         "+Z": (0, 0, 1), "-Z": (0, 0, -1)}
_UP = np.array([0.0, 1.0, 0.0])
_PREFIXES = {"mixamorig", "def", "org", "bip01", "bip001", "bip", "b", "bn", "jnt", "skeleton", "armature",
             "character", "cc", "base", "joint", "bone", "rig", "null"}
_HELPER_TOKENS = {"ik", "fk", "mch", "end", "nub", "pole", "target", "ctrl", "control", "orient", "tweak",
                  "twist", "roll", "helper", "socket", "slot", "tracker", "prop", "weapon", "aim", "look"}
_HELPER_SUBSTRINGS = ("control", "orient", "target", "tracker", "handslot", "twist", "helper", "pole",
                      "corrective")
_SIDE_TOKENS = {"l": "L", "left": "L", "r": "R", "right": "R"}

# (role, regex on the joined role word): checked in this order, first match wins.
_ROLE_PATTERNS: tuple[tuple[str, re.Pattern[str]], ...] = tuple((role, re.compile(p)) for role, p in (
    ("toe", r"toe|ball"),
    ("foot", r"foot|ankle|tarsal"),
    ("thigh", r"thigh|upleg|upperleg|femur|^hip$"),
    ("shin", r"shin|calf|lowerleg|loleg|knee|tibia|crus|^leg$"),
    ("shoulder", r"clavicle|shoulder|collar|scapula"),
    ("forearm", r"forearm|lowerarm|loarm|ulna|radius|elbow"),
    ("upper_arm", r"upperarm|uparm|humerus|^arm$"),
    ("hand", r"^(hand|wrist)$"),
    ("leg_chain", r"leg"),
    ("arm_chain", r"arm"),
    ("neck", r"neck"),
    ("head", r"head"),
    ("spine_like", r"spine|abdomen|waist|torso|lumbar|belly|stomach|back|chest|thorax|ribcage"),
))


@dataclass(frozen=True)
class JointName:
    """What a joint's name says.

    Attributes:
        side: ``"L"``, ``"R"`` or None.
        role: a role of :data:`_ROLE_PATTERNS` or None.
        helper: a rig helper (IK target, pole, control, ``_end`` leaf, ...).
        deform: the name carries Blender's ``DEF`` (deforming bone) prefix.
        weak: the role comes from a word that other rigs use for a helper bone
            (a sided ``hip``: the thigh in COLLADA-CTS, CMU's ``LHipJoint`` above it).
    """

    side: str | None
    role: str | None
    helper: bool
    deform: bool
    weak: bool = False


def read_joint_name(name: str) -> JointName:
    """Side, limb role and helper flag of one joint name (see the module docstring)."""
    spaced = re.sub(r"([a-z0-9])([A-Z])", r"\1 \2", name)
    spaced = re.sub(r"([A-Z]+)([A-Z][a-z])", r"\1 \2", spaced)
    tokens = [t.lower() for t in re.split(r"[^A-Za-z0-9]+|(?<=[A-Za-z])(?=[0-9])|(?<=[0-9])(?=[A-Za-z])",
                                          spaced) if t]
    compact = "".join(tokens)
    helper = any(t in _HELPER_TOKENS for t in tokens) or any(s in compact for s in _HELPER_SUBSTRINGS)
    sides = {_SIDE_TOKENS[t] for t in tokens if t in _SIDE_TOKENS}
    side = sides.pop() if len(sides) == 1 else None
    word = "".join(t for t in tokens if t not in _SIDE_TOKENS and t not in _PREFIXES and not t.isdigit())
    role = next((r for r, pattern in _ROLE_PATTERNS if pattern.search(word)), None)
    if word in ("leg", "arm") and ("joint" in tokens or any(t.isdigit() for t in tokens)):
        role = f"{word}_chain"  # leg_joint_L_1, arm_joint_L_2: a numbered chain, not a shin or upper arm
    if role == "thigh" and word == "hip" and side is None:
        role = None  # an unsided "hip" is the pelvis
    return JointName(side, role, helper, "def" in tokens[:1], word == "hip")


@dataclass(frozen=True)
class RigMapping:
    """The result of :func:`find_humanoid_joints`.

    Attributes:
        joints: canonical joint name -> model joint name, for every joint found.
        missing_optional: canonical joints the model lacks (none of them required).
        forward_ms: ``(3,)`` unit horizontal direction the character faces in model space.
        sides_from: ``"names"``, ``"geometry"`` (names do not say), or ``"geometry
            (names mirrored)"``: the joints named left sit on the character's right
            (the Godot demo robot's ``l-thigh``), so the sides were swapped.
    """

    joints: dict[str, str]
    missing_optional: tuple[str, ...]
    forward_ms: Array = field(repr=False)
    sides_from: str


def map_humanoid_joints(skeleton: Skeleton, mapping: JointMapSource = None, *,
                        forward_axis: str | None = None) -> dict[str, str]:
    """Canonical joint name -> model joint name (see :func:`find_humanoid_joints`)."""
    return find_humanoid_joints(skeleton, mapping, forward_axis=forward_axis).joints


def find_humanoid_joints(skeleton: Skeleton, mapping: JointMapSource = None, *,
                         forward_axis: str | None = None) -> RigMapping:
    """Find the canonical joints in a humanoid skeleton.

    Args:
        skeleton: the model's skeleton (rest pose in model space, Y up).
        mapping: explicit ``{canonical: model_joint}`` entries (or a JSON file of
            them) that override the automatic choice.
        forward_axis: the way the character faces (``"+Z"`` for glTF files, see
            ``Model.metadata["forward_axis"]``), or None to infer it.

    Returns:
        The mapping, the optional joints it lacks, the forward direction, and
        where the sides came from.

    Raises:
        ValueError: a required joint is missing (the message lists what is
            missing and the model's joint names), or the explicit mapping is bad.
    """
    explicit = _explicit_map(skeleton, mapping)
    if forward_axis is not None and forward_axis not in _AXES:
        raise ValueError(f"rig mapping: forward_axis must be one of {sorted(_AXES)}, got {forward_axis!r}")
    pos = skeleton.rest_global()[:, :3, 3]
    parsed = [read_joint_name(n) for n in skeleton.names]
    given_forward = np.array(_AXES[forward_axis], dtype=float) if forward_axis else None
    sides, sides_from = _sides(skeleton, parsed, pos, given_forward)
    found: dict[str, int] = {}
    for side in SIDES:
        found.update(_limb(skeleton, parsed, sides, side, "leg", ("thigh", "shin", "foot", "toe")))
        found.update(_limb(skeleton, parsed, sides, side, "arm",
                           ("shoulder", "upper_arm", "forearm", "hand")))
    found.update({c: skeleton.index(n) for c, n in explicit.items()})
    found.update(_trunk(skeleton, parsed, found))
    found.update({c: skeleton.index(n) for c, n in explicit.items()})
    missing = [c for c in REQUIRED_JOINTS if c not in found]
    if missing:
        raise ValueError(f"rig mapping: cannot find the required joints {missing} (found {sorted(found)}); "
                         f"give them in a joint map file {{canonical: model_joint}} (load_joint_map). "
                         f"The model's joints are {list(skeleton.names)}")
    forward = _forward_from_toes(pos, found)
    forward = given_forward if forward is None else forward
    if forward is None:
        d = np.cross(_left_offset(pos, found), _UP)
        forward = d / max(float(np.linalg.norm(d)), 1e-12)
    elif sides_from == "names" and _left_offset(pos, found) @ np.cross(_UP, forward) < 0:
        found, sides_from = _swap_sides(found), "geometry (names mirrored)"
    joints = {c: skeleton.names[found[c]] for c in CANONICAL_JOINTS if c in found}
    return RigMapping(joints, tuple(c for c in CANONICAL_JOINTS if c not in found), forward, sides_from)


def load_joint_map(path: str | os.PathLike[str]) -> dict[str, str]:
    """Read a JSON joint map ``{canonical joint: model joint}``.

    Raises:
        ValueError: unreadable file, not a JSON object of strings, unknown canonical names.
    """
    path = os.fspath(path)
    try:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
    except (OSError, ValueError) as exc:
        raise ValueError(f"joint map {path}: cannot be read as JSON ({exc})") from None
    if not isinstance(data, dict) or not all(isinstance(v, str) for v in data.values()):
        raise ValueError(f"joint map {path}: must be a JSON object of canonical joint -> model joint strings")
    unknown = sorted(set(data) - set(CANONICAL_JOINTS))
    if unknown:
        raise ValueError(f"joint map {path}: unknown canonical joints {unknown}; "
                         f"canonical joints are {list(CANONICAL_JOINTS)}")
    return dict(data)


def _explicit_map(skeleton: Skeleton, mapping: JointMapSource) -> dict[str, str]:
    """Checked explicit entries: canonical keys, joints present in the skeleton."""
    if mapping is None:
        return {}
    if isinstance(mapping, str | os.PathLike):
        mapping = load_joint_map(mapping)
    unknown = sorted(set(mapping) - set(CANONICAL_JOINTS))
    if unknown:
        raise ValueError(f"rig mapping: unknown canonical joints {unknown} in the joint map")
    absent = sorted(v for v in mapping.values() if skeleton.find(v) is None)
    if absent:
        raise ValueError(f"rig mapping: the joint map names joints the model lacks {absent}; "
                         f"the model's joints are {list(skeleton.names)}")
    return dict(mapping)


def _sides(skeleton: Skeleton, parsed: list[JointName], pos: Array,
           forward: Array | None) -> tuple[list[str | None], str]:
    """Side per joint: from names when any limb joint is sided, else from geometry."""
    named = [p.side for p in parsed]
    if any(s is not None and p.role is not None for s, p in zip(named, parsed, strict=True)):
        return named, "names"
    if forward is None:
        return named, "names"
    left = np.cross(_UP, forward)
    centre = float(np.median(pos @ left))
    return ["L" if float(pos[j] @ left) > centre + 1e-6 else "R" if float(pos[j] @ left) < centre - 1e-6
            else None for j in range(skeleton.joint_count)], "geometry"


def _is_ancestor(skeleton: Skeleton, a: int, b: int) -> bool:
    """Whether joint ``a`` is a proper ancestor of joint ``b``."""
    p = int(skeleton.parents[b])
    while p >= 0:
        if p == a:
            return True
        p = int(skeleton.parents[p])
    return False


def _depth(skeleton: Skeleton, j: int) -> int:
    d = 0
    while skeleton.parents[j] >= 0:
        j, d = int(skeleton.parents[j]), d + 1
    return d


def _limb(skeleton: Skeleton, parsed: list[JointName], sides: list[str | None], side: str, limb: str,
          roles: tuple[str, ...]) -> dict[str, int]:
    """One side's leg or arm: named roles chained by topology, numbered chains cut by order."""
    usable = [j for j, p in enumerate(parsed) if sides[j] == side and not p.helper]
    chosen: dict[str, int] = {}
    previous: int | None = None
    for role in roles:
        cands = [j for j in usable if parsed[j].role == role]
        cands = [j for j in cands if not parsed[j].weak] or cands
        if previous is not None:
            below = [j for j in cands if _is_ancestor(skeleton, previous, j)]
            cands = below or cands
            direct = [j for j in cands if skeleton.parents[j] == previous]
            cands = direct or cands
        if cands:
            best = min(cands, key=lambda j: (not parsed[j].deform, _depth(skeleton, j), j))
            chosen[role] = best
            previous = best
    chain = sorted((j for j in usable if parsed[j].role == f"{limb}_chain"),
                   key=lambda j: _depth(skeleton, j))
    if chain and len(chain) >= 2:
        named = roles if len(chain) >= 4 else roles[1:] if limb == "arm" else roles[:len(chain)]
        for role, j in zip(named, chain, strict=False):
            chosen.setdefault(role, j)
    return {f"{role}.{side}": j for role, j in chosen.items()}


def _lca(skeleton: Skeleton, a: int, b: int) -> int:
    """Lowest common ancestor of joints ``a`` and ``b`` (-1 in different trees)."""
    up = set()
    while a >= 0:
        up.add(a)
        a = int(skeleton.parents[a])
    while b >= 0 and b not in up:
        b = int(skeleton.parents[b])
    return b


def _path(skeleton: Skeleton, top: int, bottom: int) -> list[int]:
    """Joints strictly below ``top`` down to ``bottom`` (inclusive), top first."""
    out = []
    while bottom >= 0 and bottom != top:
        out.append(bottom)
        bottom = int(skeleton.parents[bottom])
    return out[::-1]


def _trunk(skeleton: Skeleton, parsed: list[JointName], found: dict[str, int]) -> dict[str, int]:
    """Hips, spine, chest, neck and head from where the legs and arms branch off."""
    out: dict[str, int] = {}
    if "thigh.L" not in found or "thigh.R" not in found:
        return out
    hips = _lca(skeleton, found["thigh.L"], found["thigh.R"])
    if hips < 0:
        return out
    out["hips"] = hips
    arm_roots = [found.get(f"shoulder.{s}", found.get(f"upper_arm.{s}")) for s in SIDES]
    heads = [j for j, p in enumerate(parsed) if p.role == "head" and not p.helper
             and _is_ancestor(skeleton, hips, j)]
    necks = [j for j, p in enumerate(parsed) if p.role == "neck" and not p.helper
             and _is_ancestor(skeleton, hips, j)]
    chest = -1
    if None not in arm_roots:
        chest = _lca(skeleton, arm_roots[0], arm_roots[1])
    elif heads or necks:
        chest = int(skeleton.parents[min(necks or heads, key=lambda j: _depth(skeleton, j))])
    if chest < 0 or chest == hips or not _is_ancestor(skeleton, hips, chest):
        return out
    between = _path(skeleton, hips, chest)
    spine_named = [j for j in between[:-1] if parsed[j].role == "spine_like"]
    if len(between) >= 2:
        out["spine"] = spine_named[0] if spine_named else between[0]
        out["chest"] = chest
    else:
        out["spine"] = chest
    necks = [j for j in necks if _is_ancestor(skeleton, chest, j)]
    heads = [j for j in heads if _is_ancestor(skeleton, chest, j)]
    neck = min(necks, key=lambda j: _depth(skeleton, j)) if necks else None
    head = min(heads, key=lambda j: _depth(skeleton, j)) if heads else None
    if head is None and neck is not None:
        deeper = [j for j in necks if _is_ancestor(skeleton, neck, j)]
        head = min(deeper, key=lambda j: _depth(skeleton, j)) if deeper else None
    if neck is None and head is None:
        neck, head = _unnamed_neck_and_head(skeleton, parsed, chest)
    if neck is None and head is not None and skeleton.parents[head] not in (chest, -1):
        parent = int(skeleton.parents[head])
        neck = parent if _is_ancestor(skeleton, chest, parent) else None
    if neck is not None and neck != head:
        out["neck"] = neck
    if head is not None:
        out["head"] = head
    return out


def _left_offset(pos: Array, found: dict[str, int]) -> Array:
    """``(3,)`` left hip joint minus right hip joint."""
    return pos[found["thigh.L"]] - pos[found["thigh.R"]]


def _unnamed_neck_and_head(skeleton: Skeleton, parsed: list[JointName],
                           chest: int) -> tuple[int | None, int | None]:
    """Rigify-style ``spine.004`` .. ``spine.006``: the spine-named chain above the chest is neck .. head."""
    chain: list[int] = []
    j = chest
    while True:
        kids = [k for k in skeleton.children(j) if parsed[k].role == "spine_like" and not parsed[k].helper]
        if len(kids) != 1:
            break
        j = kids[0]
        chain.append(j)
    if not chain:
        return None, None
    return (chain[0], chain[-1]) if len(chain) >= 2 else (None, chain[0])


def _forward_from_toes(pos: Array, found: dict[str, int]) -> Array | None:
    """Horizontal foot -> toe direction of both feet, or None without clearly forward toes."""
    if not all(f"toe.{s}" in found for s in SIDES):
        return None
    d = sum(pos[found[f"toe.{s}"]] - pos[found[f"foot.{s}"]] for s in SIDES)
    foot = sum(np.linalg.norm(pos[found[f"toe.{s}"]] - pos[found[f"foot.{s}"]]) for s in SIDES)
    d = np.array([d[0], 0.0, d[2]])
    n = float(np.linalg.norm(d))
    return d / n if n > 0.2 * foot else None


def _swap_sides(found: dict[str, int]) -> dict[str, int]:
    """The same mapping with every ``.L`` and ``.R`` exchanged."""
    swap = {"L": "R", "R": "L"}
    return {(f"{c[:-1]}{swap[c[-1]]}" if c[-2:] in (".L", ".R") else c): j for c, j in found.items()}


def joint_map_for(model: Model) -> dict[str, str] | None:
    """None for a model with every required canonical joint name, else its automatic joint map.

    The map comes from :func:`find_humanoid_joints` with the loader's
    ``metadata["forward_axis"]`` as the facing hint.

    Raises:
        ValueError: required joints missing (naming them, the model file and its joints).
    """
    if all(model.skeleton.find(name) is not None for name in REQUIRED_JOINTS):
        return None
    try:
        return map_humanoid_joints(model.skeleton, forward_axis=model.metadata.get("forward_axis"))
    except ValueError as exc:
        raise ValueError(f"{model.path}: {exc}") from None
