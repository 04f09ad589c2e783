"""Print the loader attack corpus as a Markdown table: case, what is wrong, outcome, verdict.

Usage: ``python -m tests.robustness.corpus_report [name-substring ...]``. Every
case is built in a fresh temporary folder and loaded twice (timed, then traced
for peak memory), including the open loader bugs left out of the default tests.
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from tests.robustness.loader_corpus import CASES, OPEN_LOADER_BUGS
from tests.robustness.loader_limits import run_loader
from tests.robustness.verdict import case_problems


def main(argv: list[str]) -> int:
    """Run the selected cases and print one table row each; exit 1 if any case fails."""
    selected = [c for c in CASES if not argv or any(a in c.name for a in argv)]
    print("| case | kind | what is wrong | expected | outcome | verdict |")
    print("|---|---|---|---|---|---|")
    failures = 0
    for case in selected:
        with tempfile.TemporaryDirectory() as tmp:
            path = case.build(Path(tmp))
            outcome = run_loader(path)
            problems = case_problems(case, path, outcome)
            result = outcome.describe().replace(tmp, "<tmp>").replace("|", "\\|").replace("\n", " ")
        failures += bool(problems)
        verdict = "ok" if not problems else "FAIL: " + "; ".join(problems).replace(tmp, "<tmp>")
        if case.name in OPEN_LOADER_BUGS:
            verdict += " (open loader bug)"
        print(
            f"| `{case.name}` | {case.group} | {case.what} | {case.expect} | {result[:300]} | "
            f"{verdict.replace('|', '/')[:300]} |"
        )
    print(f"\n{len(selected)} cases, {failures} failing")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
