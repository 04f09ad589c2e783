#!/usr/bin/env bash
# Blender as the reference reader (issue 19): makes .venv-bpy with Blender 4.5 as a Python module
# (bpy needs Python 3.11; about 350 MB, once), then runs the tests marked interop, which compare
# our loader with Blender's on every model of tests/data/ and ../shared/models/.
# Figures per file: .venv/bin/python -m tests.interop.compare
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
PYTHON_BPY=${PYTHON_BPY:-python3.11}
command -v "$PYTHON_BPY" >/dev/null 2>&1 || PYTHON_BPY=python3
if [ ! -x .venv-bpy/bin/python ]; then
  "$PYTHON_BPY" -m venv .venv-bpy
  .venv-bpy/bin/python -m pip install -q --upgrade pip >/dev/null
  .venv-bpy/bin/python -m pip install -q "bpy==4.5.*"
fi
exec .venv/bin/python -m pytest -q -m interop tests/interop "$@"
