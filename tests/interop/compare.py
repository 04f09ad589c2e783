"""Our loader against Blender's reading of the same file: joints, rest heads, vertex counts, a posed frame.

Blender (``bpy``, in its own environment: ``scripts/interop.sh`` makes ``.venv-bpy``) reads each file
through :mod:`tests.interop.blender_reader`; :func:`compare` loads it with
:func:`engine.assets.load_model` and measures, in the engine's world axes:

* joints: names (ours are the nodes' names, ``metadata["joint_node_names"]`` for COLLADA), the bones
  only Blender has and the joints only we have, and matched joints whose nearest matched ancestor
  differs;
* rest heads of the matched joints, the largest gap over the model's height (bound 1e-4);
* vertex and skinned-vertex counts, as distinct positions (our vertices are split where normals or
  uvs differ, Blender's are not);
* the test pose of :mod:`tests.interop.pose` skinned by both, each of our skinned vertices against
  Blender's vertex at the same rest place, the largest gap over the height.

Usage: ``python -m tests.interop.compare [MODEL ...]`` (default: every model file of the corpus
and the shared models) prints one line per file and exits 1 if any file breaks a bound.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from engine.assets import Model, ModelLoadError, load_model
from engine.skinning import skin_vertices
from tests.interop.pose import skinning_matrices

REPO = Path(__file__).resolve().parents[2]
BLENDER_PYTHON = Path(os.environ.get("GAIT_BLENDER_PYTHON", REPO / ".venv-bpy" / "bin" / "python"))
"""The Python that has ``bpy`` (Blender 4.5 as a module)."""

REST_BOUND = 1e-4
"""Largest rest-head gap, as a fraction of the model's height."""

POSED_BOUND = 1e-3
"""Largest posed-vertex gap, as a fraction of the height, for files with at most 4 influences per
vertex (we keep the 4 largest, Blender all of them)."""

MODEL_SUFFIXES = (".dae", ".zae", ".gltf", ".glb")


def blender_available() -> bool:
    """Whether :data:`BLENDER_PYTHON` exists and imports ``bpy``."""
    if not BLENDER_PYTHON.is_file():
        return False
    probe = subprocess.run([str(BLENDER_PYTHON), "-c", "import bpy"], capture_output=True, timeout=120)
    return probe.returncode == 0


def model_files() -> list[Path]:
    """Every model file of the corpus (``tests/data/``), the shipped characters and the shared models
    (``../shared/models``)."""
    roots = [REPO / "tests" / "data", REPO / "assets" / "characters", REPO.parent / "shared" / "models"]
    return [p for root in roots if root.is_dir() for p in sorted(root.rglob("*"))
            if p.suffix.lower() in MODEL_SUFFIXES]


def blender_reading(path: Path, cache: Path = REPO / "out" / "interop") -> dict:
    """Blender's reading of ``path`` (cached by the file's and the reader's content)."""
    reader = Path(__file__).with_name("blender_reader.py")
    digest = hashlib.sha1(path.read_bytes() + reader.read_bytes()
                          + Path(__file__).with_name("pose.py").read_bytes()).hexdigest()[:16]
    out = cache / f"{path.stem}-{digest}.npz"
    if not out.is_file():
        cache.mkdir(parents=True, exist_ok=True)
        run = subprocess.run([str(BLENDER_PYTHON), str(reader), str(path.resolve()), str(out)],
                             capture_output=True, text=True, timeout=600, cwd=cache)
        if run.returncode != 0 or not out.is_file():
            raise RuntimeError(f"Blender's reader failed on {path}: {run.stderr[-2000:]}")
    with np.load(out) as data:
        found = {k: data[k] for k in data.files}
    if not bool(found["ok"]):
        return {"ok": False, "problem": str(found["problem"])}
    return {"ok": True, **json.loads(str(found["info"])), "heads": found["heads"], "rest": found["rest"],
            "posed": found["posed"], "deformed": found["deformed"]}


@dataclass
class Agreement:
    """How our reading of one file compares with Blender's (gaps as fractions of the height)."""

    path: Path
    blender_problem: str | None = None
    our_problem: str | None = None
    only_ours: list[str] = field(default_factory=list)
    only_blender: list[str] = field(default_factory=list)
    parents_differ: list[str] = field(default_factory=list)
    rest_gap: float = 0.0
    vertices: tuple[int, int] = (0, 0)
    skinned_vertices: tuple[int, int] = (0, 0)
    posed_gap: float = 0.0
    unmatched_vertices: int = 0
    unmatched_rigid: int = 0
    max_influences: int = 0
    unweighted: int = 0
    height: float = 0.0
    alignment: tuple[float, float, float] = (1.0, 0.0, 0.0)
    worst: tuple = ()
    """Our vertex farthest from Blender's when posed: rest position, joints, weights."""

    def problems(self, posed_bound: float = POSED_BOUND, placement_scale: float = 1.0,
                 placement_turn: float = 0.0, rigid_parts_elsewhere: bool = False) -> list[str]:
        """The bounds this file breaks (empty: we agree with Blender).

        Args:
            posed_bound: the posed-vertex bound for this file (a documented exception may widen it).
            placement_scale: the scale Blender's placement of the model may differ from ours by.
            placement_turn: the turn (degrees) Blender's placement may differ from ours by.
            rigid_parts_elsewhere: whether Blender may show the rigid parts elsewhere at rest.
        """
        if self.blender_problem is not None:
            return []  # Blender refuses it: ours may refuse it too or read it
        if self.our_problem is not None:
            return [f"Blender reads it, we refuse it: {self.our_problem}"]
        out = []
        if self.only_blender:
            out.append(f"bones only Blender has: {self.only_blender[:8]}")
        if self.parents_differ:
            out.append(f"parents differ: {self.parents_differ[:8]}")
        if self.rest_gap > REST_BOUND:
            out.append(f"rest heads {self.rest_gap:.2e} of the height apart (bound {REST_BOUND:g})")
        if self.vertices[0] != self.vertices[1]:
            out.append(f"distinct vertex positions: ours {self.vertices[0]}, Blender {self.vertices[1]}")
        if not 0 <= self.skinned_vertices[0] - self.skinned_vertices[1] <= self.unweighted:
            out.append(f"skinned vertex positions: ours {self.skinned_vertices[0]}, "
                       f"Blender {self.skinned_vertices[1]}")
        if self.unmatched_vertices:
            out.append(f"{self.unmatched_vertices} of our skinned vertices have no Blender vertex at rest")
        if self.unmatched_rigid and not rigid_parts_elsewhere:
            out.append(f"{self.unmatched_rigid} vertices of our rigid parts have no Blender vertex at rest")
        scale, turn, offset = self.alignment
        if (abs(scale / placement_scale - 1.0) > 1e-4 or abs(turn - placement_turn) > 0.01
                or offset > REST_BOUND):
            out.append(f"Blender places the model otherwise: scale {scale:.4g}, turn {turn:.2f} deg, "
                       f"offset {offset:.2g} heights")
        if self.max_influences <= 4 and self.posed_gap > posed_bound:
            out.append(f"posed vertices {self.posed_gap:.2e} of the height apart (bound {posed_bound:g})")
        return out

    def line(self) -> str:
        """One line of figures for the report."""
        if self.blender_problem or self.our_problem:
            blender = f"refuses: {self.blender_problem}" if self.blender_problem else "reads"
            ours = f"refuses: {self.our_problem}" if self.our_problem else "reads"
            return f"{self.path.name}: Blender {blender}; ours {ours}"
        scale, turn, offset = self.alignment
        return (f"{self.path.name}: joints only ours {len(self.only_ours)}, only Blender "
                f"{len(self.only_blender)}, parents differ {len(self.parents_differ)}; "
                f"rest {self.rest_gap:.1e}; "
                f"vertices {self.vertices[0]}/{self.vertices[1]}, skinned {self.skinned_vertices[0]}/"
                f"{self.skinned_vertices[1]} ({self.unweighted} unweighted); posed {self.posed_gap:.1e} "
                f"(max influences {self.max_influences}); placement to Blender's: scale {scale:.4g}, "
                f"turn {turn:.1f} deg, offset {offset:.2g} heights")


def _joint_names(model: Model) -> list[str]:
    """Our joints as Blender names its bones: COLLADA nodes by name; glTF's unnamed nodes, which we
    call ``node<i>``, Blender calls ``Node_<i>``."""
    names = model.metadata.get("joint_node_names")
    if names is not None:
        return list(names)
    return [re.sub(r"^node(\d+)$", r"Node_\1", n) for n in model.skeleton.names]


def similarity(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(4, 4)`` scale, rotation and offset taking points ``a`` (N, 3) closest to ``b`` (Umeyama 1991)."""
    ma, mb = a.mean(axis=0), b.mean(axis=0)
    da, db = a - ma, b - mb
    u, sigma, vt = np.linalg.svd(db.T @ da / len(a))
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(u @ vt))])
    rotation = u @ d @ vt
    scale = float(np.trace(np.diag(sigma) @ d) / max(np.mean(np.sum(da * da, axis=1)), 1e-30))
    m = np.eye(4)
    m[:3, :3] = scale * rotation
    m[:3, 3] = mb - scale * rotation @ ma
    return m


def _moved(m: np.ndarray, points: np.ndarray) -> np.ndarray:
    return points @ m[:3, :3].T + m[:3, 3]


def _distinct(points: np.ndarray, cell: float) -> int:
    return int(np.unique(np.round(points / cell).astype(np.int64), axis=0).shape[0]) if len(points) else 0


def _matched_ancestors(parents: list[int], names: list[str], matched: set[str]) -> dict[str, str | None]:
    out = {}
    for j, name in enumerate(names):
        p = parents[j]
        while p >= 0 and names[p] not in matched:
            p = parents[p]
        out[name] = names[p] if p >= 0 else None
    return out


def compare(path: Path) -> Agreement:
    """Our reading of ``path`` against Blender's."""
    result = Agreement(path)
    theirs = blender_reading(path)
    if not theirs["ok"]:
        result.blender_problem = theirs["problem"]
    try:
        model = load_model(path)
    except ModelLoadError as exc:
        result.our_problem = str(exc)
    if result.blender_problem or result.our_problem:
        return result
    skel = model.skeleton
    names = _joint_names(model)
    rest = skel.rest_global()
    lo, hi = model.bounds()
    result.height = height = float(max(hi[1] - lo[1], 1e-6))
    matched = set(names) & set(theirs["bones"])
    result.only_ours = sorted(set(names) - matched)
    result.only_blender = sorted(set(theirs["bones"]) - matched)
    ours_up = _matched_ancestors(list(skel.parents), names, matched)
    theirs_up = _matched_ancestors(theirs["parents"], theirs["bones"], matched)
    result.parents_differ = sorted(n for n in matched if ours_up[n] != theirs_up[n])
    index = {n: i for i, n in enumerate(theirs["bones"])}
    # Our model space to Blender's world: the similarity that best lays our matched heads on
    # Blender's, reported apart (identity where both place the model alike: every file but one).
    heads = rest[:, :3, 3]
    pairs = sorted(matched)
    ours_pts = np.array([heads[names.index(n)] for n in pairs]).reshape(-1, 3)
    their_pts = np.array([theirs["heads"][index[n]] for n in pairs]).reshape(-1, 3)
    align = np.eye(4)
    if len(pairs) >= 3 and np.linalg.matrix_rank(ours_pts - ours_pts.mean(axis=0), tol=1e-6 * height) >= 2:
        align = similarity(ours_pts, their_pts)
    to_world = align
    scale = float(np.cbrt(abs(np.linalg.det(align[:3, :3]))))
    turn = np.degrees(np.arccos(np.clip((np.trace(align[:3, :3] / scale) - 1.0) / 2.0, -1.0, 1.0)))
    result.alignment = (scale, float(turn), float(np.linalg.norm(align[:3, 3])) / height)
    heads = _moved(to_world, rest[:, :3, 3])
    height *= scale
    if pairs:
        result.rest_gap = float(max(np.linalg.norm(heads[names.index(n)] - theirs["heads"][index[n]])
                                    for n in pairs)) / height
    # Vertices at rest: stored in the bind pose, so through the rest palette (identity if rest = bind).
    rest_palette = skel.forward_kinematics(skel.rest_local) @ skel.inverse_bind
    world = [_moved(to_world, skin_vertices(m.positions, m.joints, m.weights, rest_palette))
             for m in model.meshes]
    cell = 1e-5 * height
    ours_all = np.concatenate(world or [np.zeros((0, 3))])
    ours_skinned = np.concatenate([w for w, m in zip(world, model.meshes, strict=True) if m.skinned]
                                  or [np.zeros((0, 3))])
    result.vertices = (_distinct(ours_all, cell), _distinct(theirs["rest"], cell))
    result.skinned_vertices = (_distinct(ours_skinned, cell),
                               _distinct(theirs["rest"][theirs["deformed"]], cell))
    result.unweighted = int(model.metadata.get("unweighted_vertices", 0) or 0)
    result.max_influences = int(model.metadata.get("max_influences_in_file", 4) or 4)
    # The test pose through our skeleton: turns in Blender's world, carried into our model space.
    turns = skinning_matrices(names, list(skel.parents), heads, matched)
    posed_global = np.linalg.inv(to_world) @ turns @ to_world @ rest
    local = posed_global.copy()
    for j, p in enumerate(skel.parents):
        if p >= 0:
            local[j] = np.linalg.inv(posed_global[p]) @ posed_global[j]
    palette = skel.forward_kinematics(local) @ skel.inverse_bind
    gaps, unmatched = [], 0
    finder = _RestFinder(theirs["rest"], 1e-4 * height)
    for m, w in zip(model.meshes, world, strict=True):
        if not m.skinned:  # a rigid part: only where it is at rest
            result.unmatched_rigid += sum(1 for candidates in finder.near(w) if not candidates)
            continue
        posed = _moved(to_world, skin_vertices(m.positions, m.joints, m.weights, palette))
        for k, candidates in enumerate(finder.near(w)):
            if not candidates:
                unmatched += 1
                continue
            apart = {c: np.linalg.norm(theirs["rest"][c] - w[k]) for c in candidates}
            twins = [c for c in candidates if apart[c] <= min(apart.values()) + 1e-7 * height]
            deformed = [c for c in twins if theirs["deformed"][c]]
            if deformed:  # where Blender leaves a vertex unweighted, we bind it to a joint: not compared
                gap = min(np.linalg.norm(theirs["posed"][c] - posed[k]) for c in deformed)
                if gap > max(gaps, default=0.0):
                    result.worst = (w[k].round(4).tolist(), [names[j] for j in m.joints[k]],
                                    m.weights[k].round(3).tolist())
                gaps.append(gap)
    result.unmatched_vertices = unmatched
    result.posed_gap = float(max(gaps, default=0.0)) / height
    return result


class _RestFinder:
    """Blender's vertices within ``radius`` of a point, through a grid of ``radius`` cells."""

    def __init__(self, points: np.ndarray, radius: float) -> None:
        self.points = points
        self.radius = radius
        self.cells: dict[tuple[int, int, int], list[int]] = {}
        for i, key in enumerate(map(tuple, np.floor(points / radius).astype(np.int64))):
            self.cells.setdefault(key, []).append(i)

    def near(self, queries: np.ndarray) -> list[list[int]]:
        out = []
        offsets = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)])
        for q, key in zip(queries, np.floor(queries / self.radius).astype(np.int64), strict=True):
            found = [i for cell in map(tuple, key + offsets) for i in self.cells.get(cell, ())]
            out.append([i for i in found if np.linalg.norm(self.points[i] - q) <= self.radius])
        return out


def main(argv: list[str]) -> int:
    """Print one line per file; exit 1 where a file breaks a bound."""
    if not blender_available():
        print(f"no bpy at {BLENDER_PYTHON}: run scripts/interop.sh (it makes .venv-bpy)", file=sys.stderr)
        return 2
    failures = 0
    for path in [Path(a) for a in argv] or model_files():
        agreement = compare(path)
        problems = agreement.problems()
        failures += bool(problems)
        print(agreement.line())
        for problem in problems:
            print(f"    DISAGREES: {problem}")
    print(f"{failures} file(s) disagree with Blender")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
