"""Read-only runtime skeleton: flat joint arrays in parent-before-child order.

Built once from a loaded joint tree (after ozz-animation's runtime skeleton);
all checks happen in :meth:`Skeleton.build`, the arrays are then frozen.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from engine.maths.transforms import identity

Array = np.ndarray


@dataclass(frozen=True, eq=False)
class Skeleton:
    """Joints of one rig.

    Attributes:
        names: joint names, ``(J,)``, unique.
        parents: parent index per joint, ``(J,)`` int, ``-1`` for roots, always ``< i``.
        rest_local: rest pose, each joint relative to its parent, ``(J, 4, 4)``,
            model space for roots.
        inverse_bind: inverse bind matrices, model space -> joint space at bind,
            ``(J, 4, 4)``; the bind shape matrix is already folded into the mesh.
    """

    names: tuple[str, ...]
    parents: Array
    rest_local: Array
    inverse_bind: Array

    @classmethod
    def build(
        cls,
        names: Sequence[str],
        parents: Sequence[int],
        rest_local: Array,
        inverse_bind: Array | None = None,
    ) -> tuple[Skeleton, Array]:
        """Validate a joint tree given in any order and sort it parent-before-child.

        Args:
            names: joint names ``(J,)``.
            parents: parent index per joint in the *given* order, ``-1`` for roots.
            rest_local: ``(J, 4, 4)`` local rest transforms in the given order.
            inverse_bind: ``(J, 4, 4)`` or None (then derived from the rest pose).

        Returns:
            The skeleton and ``order``: ``order[new] = old`` index, so callers can
            remap per-joint data (``remap[old] = new`` is ``argsort(order)``).

        Raises:
            ValueError: duplicate names, bad parent indices, cycles, wrong shapes,
                non-finite matrices.
        """
        names = [str(n) for n in names]
        count = len(names)
        parents_in = np.asarray(parents, dtype=int).reshape(-1)
        rest_local = np.asarray(rest_local, dtype=float)
        if parents_in.shape != (count,):
            raise ValueError(f"skeleton: {count} names but {parents_in.shape[0]} parents")
        if rest_local.shape != (count, 4, 4):
            raise ValueError(f"skeleton: rest_local must be ({count}, 4, 4), got {rest_local.shape}")
        if len(set(names)) != count:
            dup = sorted({n for n in names if names.count(n) > 1})
            raise ValueError(f"skeleton: duplicate joint names {dup}")
        bad = [(names[i], int(p)) for i, p in enumerate(parents_in) if p < -1 or p >= count]
        if bad:
            raise ValueError(f"skeleton: parent index out of range for {bad}")
        if not np.all(np.isfinite(rest_local)):
            raise ValueError("skeleton: rest_local holds NaN or infinity")
        order: list[int] = []
        children: list[list[int]] = [[] for _ in range(count)]
        for i, p in enumerate(parents_in):
            if p >= 0:
                children[p].append(i)
        stack = [i for i in range(count) if parents_in[i] < 0][::-1]
        while stack:
            i = stack.pop()
            order.append(i)
            stack.extend(children[i][::-1])
        if len(order) != count:
            stuck = sorted(set(range(count)) - set(order))
            raise ValueError(f"skeleton: cycle in the joint tree at {[names[i] for i in stuck]}")
        order_arr = np.asarray(order, dtype=int)
        remap = np.empty(count, dtype=int)
        remap[order_arr] = np.arange(count)
        new_parents = np.array([remap[parents_in[o]] if parents_in[o] >= 0 else -1 for o in order])
        local = rest_local[order_arr].copy()
        if inverse_bind is None:
            ibm = np.linalg.inv(_globals(new_parents, local))
        else:
            inverse_bind = np.asarray(inverse_bind, dtype=float)
            if inverse_bind.shape != (count, 4, 4):
                raise ValueError(
                    f"skeleton: inverse_bind must be ({count}, 4, 4), got {inverse_bind.shape}")
            if not np.all(np.isfinite(inverse_bind)):
                raise ValueError("skeleton: inverse_bind holds NaN or infinity")
            ibm = inverse_bind[order_arr].copy()
        for arr in (new_parents, local, ibm):
            arr.setflags(write=False)
        skel = cls(tuple(names[o] for o in order), new_parents, local, ibm)
        return skel, order_arr

    @property
    def joint_count(self) -> int:
        """Number of joints J."""
        return len(self.names)

    def index(self, name: str) -> int:
        """Index of the joint called ``name``; ``KeyError`` naming the known joints if absent."""
        try:
            return self._index_map[name]
        except KeyError:
            raise KeyError(f"no joint {name!r}; joints are {list(self.names)}") from None

    def find(self, name: str) -> int | None:
        """Index of ``name`` or None."""
        return self._index_map.get(name)

    @property
    def _index_map(self) -> dict[str, int]:
        cached = self.__dict__.get("_index_cache")
        if cached is None:
            cached = {n: i for i, n in enumerate(self.names)}
            object.__setattr__(self, "_index_cache", cached)
        return cached

    def children(self, joint: int) -> list[int]:
        """Direct children of ``joint``."""
        return [int(i) for i in np.nonzero(self.parents == joint)[0]]

    def rest_global(self) -> Array:
        """Model-space rest transforms ``(J, 4, 4)``."""
        return _globals(self.parents, self.rest_local)

    def bind_global(self) -> Array:
        """Model-space bind transforms ``(J, 4, 4)`` (inverse of the inverse bind matrices)."""
        return np.linalg.inv(self.inverse_bind)

    def forward_kinematics(self, local: Array, root: Array | None = None) -> Array:
        """Global transforms for W poses at once.

        Args:
            local: local joint transforms ``(W, J, 4, 4)`` (or ``(J, 4, 4)``).
            root: optional world transforms of each skeleton ``(W, 4, 4)``,
                applied on top of the roots' locals.

        Returns:
            ``(W, J, 4, 4)`` (or ``(J, 4, 4)``): ``global = parent_global @ local``.
        """
        local = np.asarray(local, dtype=float)
        if local.shape[-3:] != (self.joint_count, 4, 4):
            raise ValueError(
                f"forward_kinematics: local must be (W, {self.joint_count}, 4, 4), got {local.shape}")
        out = np.empty_like(local)
        for j, p in enumerate(self.parents):
            if p < 0:
                out[..., j, :, :] = local[..., j, :, :] if root is None else root @ local[..., j, :, :]
            else:
                out[..., j, :, :] = out[..., p, :, :] @ local[..., j, :, :]
        return out


def _globals(parents: Array, local: Array) -> Array:
    out = identity((len(parents),))
    for j, p in enumerate(parents):
        out[j] = local[j] if p < 0 else out[p] @ local[j]
    return out
