#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh), then runs the linter and the whole
# test suite. GL tests run off-screen through pyglet's headless EGL mode when
# there is no display, so this works on a machine without one.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
if [ -z "${DISPLAY:-}" ]; then
  export PYGLET_HEADLESS=true PYOPENGL_PLATFORM=egl
fi
.venv/bin/python -m ruff check .
set +e
.venv/bin/python -m pytest -q -rs --durations=15 "$@"
rc=$?
set -e
if [ "$rc" = "5" ]; then
  echo "test: pytest collected no tests; that is a failure here" >&2
  exit 1
fi
exit "$rc"
