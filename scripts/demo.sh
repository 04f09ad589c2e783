#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh) and starts the demo game in a window.
# Extra arguments go to the game (see `python -m game_demo --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec .venv/bin/python -m game_demo "$@"
