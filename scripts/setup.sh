#!/usr/bin/env bash
# Sets up everything pyglet-gait needs: the Debian packages for off-screen
# OpenGL (Mesa's llvmpipe through EGL) and a virtual environment in .venv with
# the package and its test tools. Safe to run again; does only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

DEB_PACKAGES=(libegl1 libegl-mesa0 libgl1-mesa-dri libgl1 libglu1-mesa)
missing=()
if command -v dpkg-query >/dev/null 2>&1; then
  for p in "${DEB_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
fi
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = "0" ]; then
    echo "setup: installing Debian packages: ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  else
    echo "setup: missing Debian packages for off-screen OpenGL. Run:" >&2
    echo "  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

PYTHON=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$PYTHON" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null
.venv/bin/python -m pip install -q -e ".[test]"
# Compile the walking's numba kernels into the cache now, with a progress bar, so that the first
# game starts in seconds (about 1.5 min once per version of the sources on 2 cores; a few seconds when
# they are cached already). SETUP_SKIP_WARMUP=1 leaves it to the first start.
if [ -z "${SETUP_SKIP_WARMUP:-}" ]; then
  .venv/bin/python -m game_demo.warmup
fi
