"""A short coverage-guided fuzz run of every reader, in CI (issue 19, item 6).

Each target of :mod:`tests.robustness.fuzz_atheris` runs :data:`RUNS` inputs from its seeds in a fresh
folder, with libFuzzer's random seed fixed (:data:`SEED`) and Python's hash seed too, so a commit's run
is the same on every machine: a failure in CI is one anyone can reproduce, not the luck of a clock-
seeded search (the last CI failed on an input a 10 s run found once and never again here). The
random, long searches are for the engineers: ``python -m tests.robustness.fuzz_atheris TARGET
--seconds N`` (docs/RELIABILITY.md, with their figures). libFuzzer's exit status is 0 only where no
input broke a rule (an exception other than the allowed refusal, a refusal not naming the file, a
model off the data contract, an input over 2 s of CPU, or the memory bound).
"""

from __future__ import annotations

import base64
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("atheris", reason="atheris has no build for this Python")

from tests.robustness.fuzz_atheris import TARGETS  # noqa: E402  (imports atheris)

REPO = Path(__file__).resolve().parents[2]
RUNS = 8000
"""Inputs run per target (about 5-10 s each here)."""

SEED = 1
"""libFuzzer's ``-seed``."""

SECONDS = 120
"""A target stops after this long even short of :data:`RUNS` (a slow machine): then its run is no
longer the same everywhere."""


def _finding(stdout: str, stderr: str, artifacts: Path) -> str:
    """What a failed run found: atheris prints the Python exception on stdout and libFuzzer its seed,
    the input's mutations and the artifact on stderr; the input itself, base64, to turn into a test
    (CI keeps no files)."""
    uncaught = stdout.find("Uncaught Python exception")
    exception = stdout[uncaught:uncaught + 3000] if uncaught >= 0 else stdout[-1500:]
    seed = re.search(r"INFO: Seed: \d+", stderr)
    inputs = "".join(f"\n{path.name} ({path.stat().st_size} bytes), base64:\n"
                     f"{base64.b64encode(path.read_bytes()[:6000]).decode()}"
                     for path in sorted(artifacts.iterdir())[:1]) if artifacts.is_dir() else ""
    return f"{stderr[-1500:]}{inputs}\n{seed.group(0) if seed else 'seed not printed'}\n{exception}"


@pytest.mark.slow
@pytest.mark.parametrize("target", TARGETS)
def test_a_short_fuzz_run_finds_nothing(target: str, tmp_path: Path) -> None:
    # Run in tmp_path with a relative work folder: the same paths (which the fuzzer sees in refusals)
    # on every machine.
    path = os.pathsep.join([str(REPO), *filter(None, [os.environ.get("PYTHONPATH")])])
    run = subprocess.run([sys.executable, "-m", "tests.robustness.fuzz_atheris", target, "--seconds",
                          str(SECONDS), "--work", "fuzz", f"-seed={SEED}", f"-runs={RUNS}"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=SECONDS + 240,
                         env={**os.environ, "PYTHONHASHSEED": "0", "PYTHONPATH": path})
    log = run.stdout + run.stderr
    artifacts = tmp_path / "fuzz" / target / "artifacts"
    assert run.returncode == 0, _finding(run.stdout, run.stderr, artifacts)
    executed = re.search(r"stat::number_of_executed_units: (\d+)", log)
    assert executed is not None and int(executed.group(1)) > 20, log[-2000:]
    assert not list(artifacts.iterdir())
