"""Shared fixtures of the gait tests: a canonical skeleton-only body and simulations.

``canonical_model`` places the canonical joints by Drillis & Contini's
segment proportions on a 1.75 m body standing on y = 0, facing +X; with
``random_rest=True`` every joint gets a random rest orientation (same joint
positions), which the gait must not care about.
"""

from __future__ import annotations

import numpy as np
import pytest

from engine.assets.model import Model
from engine.skeleton import Skeleton
from gait_systems.canonical import CANONICAL_JOINTS, CANONICAL_PARENTS

# Joint positions as fractions of body height (x forward, y up, z right; left side mirrored).
_PLACEMENT = {
    "hips": (0.0, 0.530, 0.0), "spine": (0.0, 0.600, 0.0), "chest": (0.0, 0.720, 0.0),
    "neck": (0.0, 0.818, 0.0), "head": (0.0, 0.870, 0.0),
    "shoulder": (0.0, 0.800, 0.030), "upper_arm": (0.0, 0.818, 0.129),
    "forearm": (-0.005, 0.630, 0.129), "hand": (0.005, 0.485, 0.129),
    "thigh": (0.0, 0.530, 0.050), "shin": (0.004, 0.285, 0.050),
    "foot": (0.0, 0.039, 0.052), "toe": (0.085, 0.012, 0.056),
}


def _random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    return q


def canonical_model(height: float = 1.75, random_rest: bool = False, seed: int = 3) -> Model:
    """A skeleton-only Model with the canonical joints (see the module docstring)."""
    rng = np.random.default_rng(seed)
    names = list(CANONICAL_JOINTS)
    globals_ = []
    for name in names:
        base, _, side = name.partition(".")
        x, y, z = _PLACEMENT[base]
        if side == "L":
            z = -z
        g = np.eye(4)
        g[:3, 3] = np.array([x, y, z]) * height
        if random_rest:
            g[:3, :3] = _random_rotation(rng)
        globals_.append(g)
    globals_ = np.array(globals_)
    parents = [names.index(CANONICAL_PARENTS[n]) if CANONICAL_PARENTS[n] else -1 for n in names]
    local = np.array([globals_[j] if p < 0 else np.linalg.inv(globals_[p]) @ globals_[j]
                      for j, p in enumerate(parents)])
    skel, _ = Skeleton.build(names, parents, local)
    return Model(path=f"<canonical fixture {height} m{' random rest' if random_rest else ''}>",
                 skeleton=skel, meshes=[], materials=[])


@pytest.fixture(scope="session")
def adult_model() -> Model:
    """The 1.75 m canonical fixture body with identity rest orientations."""
    return canonical_model()


@pytest.fixture(scope="session")
def twisted_model() -> Model:
    """The same body with random rest orientations."""
    return canonical_model(random_rest=True)


@pytest.fixture(scope="session")
def adult_character() -> Model:
    """The shipped adult character (assets/characters/adult.dae) when present, else the fixture body."""
    try:
        from assets import character_path
        from engine.assets import load_model

        return load_model(character_path("adult"))
    except (ImportError, OSError, ValueError):
        return canonical_model()


@pytest.fixture
def flat_world(request: pytest.FixtureRequest):
    """A fresh esper world of its own with the gait systems on flat ground (its GaitWorld)."""
    import esper

    import gait_systems as gs
    from engine.terrain import flat_profile

    name = f"flat-{request.node.name}"
    esper.switch_world(name)
    yield gs.install_gait_systems(flat_profile())
    esper.switch_world("default")
    esper.delete_world(name)
