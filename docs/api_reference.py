"""Build the API reference of every public module, class, function and constant from the docstrings.

Run ``python docs/api_reference.py`` (default output ``build/api/``; ``--out DIR`` elsewhere) and
open ``index.html``. It documents every module of ``engine``, ``gait_systems`` and ``assets`` with
pdoc (Google-style docstrings, reST roles such as ``:func:`` become links) and exits non-zero, naming
them, on any warning pdoc or an import gives. Drawing modules import pyglet's GL, so with no
``DISPLAY`` pyglet is put in headless mode first.
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import sys
import warnings
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("engine", "gait_systems", "assets")
"""The packages documented: the engine, the walking, the shipped characters."""


def public_modules(packages: tuple[str, ...] = PACKAGES) -> list[str]:
    """Every module of ``packages`` whose dotted name has no part starting with ``_``, sorted."""
    names = []
    for package in packages:
        module = importlib.import_module(package)
        names.append(package)
        for info in pkgutil.walk_packages(module.__path__, prefix=f"{package}."):
            if not any(part.startswith("_") for part in info.name.split(".")):
                names.append(info.name)
    return sorted(names)


def build(out: Path) -> list[str]:
    """Write the reference to ``out``; returns the warnings raised while building (empty: clean)."""
    import pdoc
    import pdoc.extract
    import pdoc.render

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        specs: list[str] = []
        covered: set[str] = set()
        for name in public_modules():  # pdoc walks a package's submodules only where its __all__ allows
            if name not in covered:
                specs.append(name)
                covered.update(pdoc.extract.walk_specs([name]))
        pdoc.render.configure(docformat="google", show_source=False,
                              footer_text="pyglet-gait API reference")
        pdoc.pdoc(*specs, output_directory=out)
    return [f"{w.filename}:{w.lineno}: {w.category.__name__}: {w.message}" for w in caught]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPO / "build" / "api", help="output folder")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(REPO))
    if not os.environ.get("DISPLAY"):
        import pyglet

        pyglet.options["headless"] = True
    problems = build(args.out)
    for problem in problems:
        print(f"api reference: {problem}", file=sys.stderr)
    if problems:
        return 1
    print(f"api reference: {len(public_modules())} modules written to {args.out / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
