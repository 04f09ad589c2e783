"""Derive ``gait_systems/normative/fukuchi_running_kinematics.csv`` from the BMC/RIC running data set.

The source is the repository github.com/regifukuchi/BMC-RIC-running-biomechanics (CC-BY 4.0) at commit
``72bc4cee1e369329eb51a7abcd36d84c34b741a8``: ``data/metadata.csv`` and one ``data/<ID>angs.txt`` per
runner (46 runners: 23 of the BMC laboratory, whose 2.5 m/s trials are those of Fukuchi, Fukuchi & Duarte
2017, PeerJ 5:e3298, and 23 of the Running Injury Clinic, Calgary, at about 2.5 m/s). Each file holds the
right leg's hip, knee and ankle angles of every stride, 101 points from touchdown to touchdown, relative
to the runner's standing posture; the sagittal axis is Z, with hip extension, knee flexion and ankle
plantarflexion positive (the data set's notebook, "Coordinate system conventions").

Per runner the stride median at each point (as the authors do), in this project's signs (hip flexion =
-Hip_Z, knee flexion = Knee_Z, ankle dorsiflexion = -Ankle_Z); then the mean and sample SD over the
runners at 0, 2, ..., 100 % (every other point). Run with a clone of that repository::

    python scripts/derive_running_normative.py /path/to/BMC-RIC-running-biomechanics [--commit HASH]
"""

from __future__ import annotations

import argparse
import csv
import io
import subprocess
from pathlib import Path

import numpy as np

COMMIT = "72bc4cee1e369329eb51a7abcd36d84c34b741a8"
OUT = Path(__file__).resolve().parents[1] / "gait_systems" / "normative" / "fukuchi_running_kinematics.csv"

COLUMNS = {"hip_flexion": ("Hip_Z", -1.0), "knee_flexion": ("Knee_Z", 1.0),
           "ankle_dorsiflexion": ("Ankle_Z", -1.0)}
"""Our variable -> the data set's column stem and the sign that turns it into ours."""


def _show(repo: Path, commit: str, path: str) -> str:
    return subprocess.run(["git", "-C", str(repo), "show", f"{commit}:{path}"], check=True,
                          capture_output=True, text=True).stdout


def runner_curves(text: str) -> dict[str, np.ndarray]:
    """One runner's stride-median curve ``(101,)`` of each variable of :data:`COLUMNS`, our signs."""
    header = text.splitlines()[0].split("\t")
    values = np.loadtxt(io.StringIO(text), skiprows=1)
    if values.shape[0] != 101:
        raise ValueError(f"expected 101 points a stride, got {values.shape[0]}")
    out = {}
    for name, (stem, sign) in COLUMNS.items():
        cols = [i for i, h in enumerate(header) if h.rsplit("_", 1)[0] == stem]
        out[name] = sign * np.nanmedian(values[:, cols], axis=1)
    return out


def main(argv: list[str] | None = None) -> int:
    """Write :data:`OUT`; returns the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("repo", type=Path, help="a clone (or bare git directory) of the source repository")
    parser.add_argument("--commit", default=COMMIT)
    args = parser.parse_args(argv)
    meta = list(csv.DictReader(io.StringIO(_show(args.repo, args.commit, "data/metadata.csv"))))
    runners = [runner_curves(_show(args.repo, args.commit, f"data/{row['Filename']}")) for row in meta]
    speed = float(np.mean([float(row["Speed"]) for row in meta]))
    with OUT.open("w", encoding="utf-8", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["variable", "speed_m_s", "percent_cycle", "mean_deg", "sd_deg", "runners"])
        for name in COLUMNS:
            curves = np.array([r[name] for r in runners])[:, ::2]
            mean, sd = curves.mean(axis=0), curves.std(axis=0, ddof=1)
            for k in range(curves.shape[1]):
                w.writerow([name, f"{speed:.2f}", 2 * k, f"{mean[k]:.3f}", f"{sd[k]:.3f}", len(runners)])
    print(f"wrote {OUT}: {len(runners)} runners at {speed:.2f} m/s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
