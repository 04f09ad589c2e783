"""glTF 2.0 animations: read the clips of a file and sample them onto a loaded skeleton.

A clip is a set of channels, each animating one node's ``translation``,
``rotation`` or ``scale`` (morph ``weights`` are skipped) with ``LINEAR``
(rotations slerped), ``STEP`` or ``CUBICSPLINE`` (Hermite) interpolation;
times before the first key hold the first value, after the last the last
(glTF 2.0 §3.11). :func:`sample_clip` returns the local transforms of a
:class:`Skeleton` loaded from the same file, with non-joint ancestors folded
in exactly as :mod:`engine.assets.gltf_nodes` folds them, so
``skeleton.forward_kinematics(sample_clip(...))`` is the animated pose.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from engine.assets.gltf_accessors import GltfDocument
from engine.assets.gltf_container import read_gltf_file
from engine.assets.gltf_nodes import NodeTree, read_node_tree
from engine.maths.quaternions import quat_from_matrix, quat_normalize, quat_slerp, quat_to_matrix
from engine.maths.transforms import compose_trs, decompose_trs, identity
from engine.skeleton import Skeleton

Array = np.ndarray
_PATHS = {"translation": 3, "rotation": 4, "scale": 3}


@dataclass(frozen=True, eq=False)
class Channel:
    """One animated property of one node.

    Attributes:
        node: node index in the file.
        path: ``"translation"``, ``"rotation"`` or ``"scale"``.
        times: ``(K,)`` strictly increasing key times, seconds.
        values: ``(K, n)`` key values (``(K, 3, n)`` in-tangent, value, out-tangent for CUBICSPLINE).
        interpolation: ``"LINEAR"``, ``"STEP"`` or ``"CUBICSPLINE"``.
    """

    node: int
    path: str
    times: Array
    values: Array
    interpolation: str


@dataclass(frozen=True, eq=False)
class GltfClip:
    """A named animation and the node tree it animates.

    Attributes:
        name: the animation's name (``animation<i>`` when it has none).
        channels: its channels.
        tree: the file's node tree (rest transforms, parents, names).
        duration: the last key time, seconds.
    """

    name: str
    channels: tuple[Channel, ...]
    tree: NodeTree
    duration: float


def read_gltf_clips(path: str | os.PathLike[str]) -> dict[str, GltfClip]:
    """All animations of a ``.gltf`` / ``.glb`` file by name.

    Raises:
        ModelLoadError: malformed animations (bad references, times not
            increasing, value counts not matching the keys), naming the JSON path.
    """
    d = GltfDocument(read_gltf_file(os.fspath(path)))
    tree = read_node_tree(d)
    clips: dict[str, GltfClip] = {}
    for a, anim in enumerate(d.array("animations")):
        where = f"animations[{a}]"
        name = anim.get("name") if isinstance(anim.get("name"), str) else f"animation{a}"
        samplers, chans = anim.get("samplers"), anim.get("channels")
        if not isinstance(samplers, list) or not isinstance(chans, list):
            raise d.fail(where, "needs arrays 'samplers' and 'channels'")
        channels = []
        for c, chan in enumerate(chans):
            cwhere = f"{where}.channels[{c}]"
            target = chan.get("target") if isinstance(chan, dict) else None
            if not isinstance(target, dict):
                raise d.fail(f"{cwhere}.target", "must be an object")
            prop = target.get("path")
            if not (isinstance(prop, str) and prop in _PATHS) or "node" not in target:
                continue  # morph weights, or a target defined by an extension
            node = d.ref(target["node"], f"{cwhere}.target.node", "nodes")
            s = d.whole_number(chan.get("sampler"), f"{cwhere}.sampler")
            if s >= len(samplers) or not isinstance(samplers[s], dict):
                raise d.fail(f"{cwhere}.sampler", f"is {s} but there are {len(samplers)} samplers")
            channels.append(_read_channel(d, samplers[s], f"{where}.samplers[{s}]", node, target["path"]))
        duration = max((float(ch.times[-1]) for ch in channels), default=0.0)
        clips[name] = GltfClip(name, tuple(channels), tree, duration)
    return clips


def _read_channel(d: GltfDocument, sampler: dict, where: str, node: int, path: str) -> Channel:
    interpolation = sampler.get("interpolation", "LINEAR")
    if interpolation not in ("LINEAR", "STEP", "CUBICSPLINE"):
        raise d.fail(f"{where}.interpolation", f"{interpolation!r} is not LINEAR, STEP or CUBICSPLINE")
    times = d.accessor(d.index(sampler, "input", where, "accessors"), types=("SCALAR",),
                       components=(5126,))[:, 0]
    if np.any(np.diff(times) <= 0):
        raise d.fail(f"{where}.input", "key times must be strictly increasing")
    n = _PATHS[path]
    output = d.index(sampler, "output", where, "accessors")
    values = d.accessor(output, types=("VEC4",) if n == 4 else ("VEC3",))
    per_key = 3 if interpolation == "CUBICSPLINE" else 1
    if values.shape[0] != per_key * times.size:
        raise d.fail(f"{where}.output", f"has {values.shape[0]} values for {times.size} keys "
                     f"({interpolation} needs {per_key} per key)")
    if per_key == 3:
        values = values.reshape(times.size, 3, n)
    return Channel(node, path, times, values, interpolation)


def sample_clip(clip: GltfClip, skeleton: Skeleton, t: float) -> Array:
    """Local joint transforms ``(J, 4, 4)`` of ``skeleton`` (loaded from the clip's file) at time ``t`` s.

    Joints are matched to nodes by name; joints the clip does not animate keep
    their rest transform.

    Raises:
        KeyError: a skeleton joint that is no node of the clip's file.
    """
    tree = clip.tree
    trs = [list(_rest_trs(m)) for m in tree.local]
    for ch in clip.channels:
        trs[ch.node][("translation", "rotation", "scale").index(ch.path)] = _sample(ch, float(t))
    animated = {ch.node for ch in clip.channels}
    local = tree.local.copy()
    for n in animated:
        r = identity()
        r[:3, :3] = quat_to_matrix(quat_normalize(trs[n][1]))
        local[n] = compose_trs(trs[n][0], r, trs[n][2])
    node_of = {name: i for i, name in enumerate(tree.names)}
    joints = {node_of[name] for name in skeleton.names}
    out = identity((skeleton.joint_count,))
    for j, name in enumerate(skeleton.names):
        n = node_of[name]
        m = local[n]
        p = int(tree.parents[n])
        while p >= 0 and p not in joints:
            m = local[p] @ m
            p = int(tree.parents[p])
        out[j] = m
    return out


def _rest_trs(m: Array) -> tuple[Array, Array, Array]:
    t, r, s = decompose_trs(m)
    return t, quat_from_matrix(r), s


def _sample(ch: Channel, t: float) -> Array:
    """The channel's value at time ``t``."""
    times = ch.times
    cubic = ch.interpolation == "CUBICSPLINE"
    value = ch.values[:, 1] if cubic else ch.values
    if t <= times[0] or times.size == 1:
        return value[0]
    if t >= times[-1]:
        return value[-1]
    k = int(np.searchsorted(times, t, side="right")) - 1
    u = (t - times[k]) / (times[k + 1] - times[k])
    if ch.interpolation == "STEP":
        return value[k]
    if cubic:
        dt = times[k + 1] - times[k]
        u2, u3 = u * u, u * u * u
        out = ((2 * u3 - 3 * u2 + 1) * value[k] + (u3 - 2 * u2 + u) * dt * ch.values[k, 2]
               + (-2 * u3 + 3 * u2) * value[k + 1] + (u3 - u2) * dt * ch.values[k + 1, 0])
        return quat_normalize(out) if ch.path == "rotation" else out
    if ch.path == "rotation":
        return quat_slerp(value[k], value[k + 1], u)
    return (1 - u) * value[k] + u * value[k + 1]
