"""The canonical gait skeleton: the joints the walking method is written for.

Names follow the source's Blender metarig. ``hips`` is the pelvis and the root
of the tree. Every other rig is mapped onto these names (see the rig mapping);
the shipped characters use them directly. Placement of each joint (where its
origin sits on the body, in the rest pose):

==============  ==========  =======================================================
joint           parent      placement
==============  ==========  =======================================================
hips            (root)      pelvis centre, between the two hip joints
spine           hips        lumbar spine, just above the pelvis (~ navel height)
chest           spine       thoracic spine, lower chest (~ bottom of the sternum)
neck            chest       base of the neck, between the shoulders (C7)
head            neck        top of the neck / base of the skull (atlas)
shoulder.L/R    chest       sterno-clavicular end of the clavicle
upper_arm.L/R   shoulder    shoulder joint (gleno-humeral, head of the humerus)
forearm.L/R     upper_arm   elbow
hand.L/R        forearm     wrist
thigh.L/R       hips        hip joint (head of the femur)
shin.L/R        thigh       knee
foot.L/R        shin        ankle (talocrural joint)
toe.L/R         foot        ball of the foot (metatarsophalangeal joints)
==============  ==========  =======================================================

``.L`` is the character's left, which is -Z in model space (characters face +X,
see :mod:`engine`).
"""

from __future__ import annotations

CANONICAL_PARENTS: dict[str, str | None] = {
    "hips": None,
    "spine": "hips",
    "chest": "spine",
    "neck": "chest",
    "head": "neck",
    "shoulder.L": "chest",
    "upper_arm.L": "shoulder.L",
    "forearm.L": "upper_arm.L",
    "hand.L": "forearm.L",
    "shoulder.R": "chest",
    "upper_arm.R": "shoulder.R",
    "forearm.R": "upper_arm.R",
    "hand.R": "forearm.R",
    "thigh.L": "hips",
    "shin.L": "thigh.L",
    "foot.L": "shin.L",
    "toe.L": "foot.L",
    "thigh.R": "hips",
    "shin.R": "thigh.R",
    "foot.R": "shin.R",
    "toe.R": "foot.R",
}
"""Parent of every canonical joint, in parent-before-child order."""

CANONICAL_JOINTS: tuple[str, ...] = tuple(CANONICAL_PARENTS)
"""The canonical joint names in parent-before-child order (21 joints)."""

SIDES: tuple[str, str] = ("L", "R")
"""Limb sides in the order used by every per-leg or per-arm array (left, then right)."""

CANONICAL_INDEX: dict[str, int] = {name: i for i, name in enumerate(CANONICAL_JOINTS)}
"""Canonical joint name -> position in :data:`CANONICAL_JOINTS` (the order of per-joint gait arrays)."""
