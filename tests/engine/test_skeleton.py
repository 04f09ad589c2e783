"""Runtime skeleton: ordering, lookup, batched forward kinematics, skinning reference."""

import numpy as np
import pytest

from engine.maths.transforms import rotation_axis_angle, translation
from engine.skeleton import Skeleton
from engine.skinning import skin_vertices, skin_vertices_dual_quaternion, skinning_palette


def chain_unsorted():
    # given order: c (child of b), a (root), b (child of a)
    names = ["c", "a", "b"]
    parents = [2, -1, 1]
    local = np.stack([translation([0, 1, 0]), translation([1, 0, 0]), translation([0, 2, 0])])
    return names, parents, local


def test_build_sorts_parent_before_child_and_reports_order():
    skel, order = Skeleton.build(*chain_unsorted())
    assert skel.names == ("a", "b", "c")
    assert list(order) == [1, 2, 0]
    assert all(p < i for i, p in enumerate(skel.parents))
    np.testing.assert_allclose(skel.rest_global()[2, :3, 3], [1, 3, 0])
    assert skel.index("c") == 2
    with pytest.raises(KeyError, match="joints are"):
        skel.index("nope")


def test_arrays_are_read_only():
    skel, _ = Skeleton.build(*chain_unsorted())
    with pytest.raises(ValueError):
        skel.rest_local[0, 0, 0] = 5


def test_cycles_and_bad_parents_are_refused():
    local = np.stack([np.eye(4)] * 2)
    with pytest.raises(ValueError, match="cycle"):
        Skeleton.build(["a", "b"], [1, 0], local)
    with pytest.raises(ValueError, match="out of range"):
        Skeleton.build(["a", "b"], [-1, 7], local)
    with pytest.raises(ValueError, match="duplicate"):
        Skeleton.build(["a", "a"], [-1, 0], local)


def test_batched_forward_kinematics_equals_loop():
    skel, _ = Skeleton.build(*chain_unsorted())
    rng = np.random.default_rng(0)
    local = np.broadcast_to(skel.rest_local, (5, 3, 4, 4)) @ rotation_axis_angle(
        rng.normal(size=(5, 3, 3)), rng.uniform(-1, 1, (5, 3)))
    root = translation(rng.normal(size=(5, 3)))
    batched = skel.forward_kinematics(local, root)
    for w in range(5):
        single = skel.forward_kinematics(local[w], root[w])
        np.testing.assert_allclose(batched[w], single)
        np.testing.assert_allclose(single[2], root[w] @ local[w, 0] @ local[w, 1] @ local[w, 2])


def test_skinning_bind_pose_is_identity_and_dq_matches_lbs_for_rigid():
    skel, _ = Skeleton.build(*chain_unsorted())
    rng = np.random.default_rng(1)
    pos = rng.normal(size=(40, 3))
    joints = rng.integers(0, 3, (40, 4))
    w = rng.uniform(0, 1, (40, 4))
    w /= w.sum(1, keepdims=True)
    pal = skinning_palette(skel.bind_global(), skel.inverse_bind)
    np.testing.assert_allclose(skin_vertices(pos, joints, w, pal), pos, atol=1e-12)
    # one shared rigid motion: LBS and DQS agree exactly
    motion = translation([0.3, 0.1, -2]) @ rotation_axis_angle([1, 2, 3], 0.7)
    pal2 = motion @ pal
    np.testing.assert_allclose(skin_vertices_dual_quaternion(pos, joints, w, pal2),
                               skin_vertices(pos, joints, w, pal2), atol=1e-9)
