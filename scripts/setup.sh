#!/usr/bin/env bash
# Sets up camsync on a fresh Debian machine: Eigen 3 and ffmpeg from apt (when missing), a venv in .venv,
# and the package with its test extras. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

# Eigen for the C++ core; ffmpeg for the commands that cut synchronized videos (and their test).
MISSING=""
[ -f /usr/include/eigen3/Eigen/Core ] || MISSING="$MISSING libeigen3-dev"
command -v ffmpeg > /dev/null || MISSING="$MISSING ffmpeg"
if [ -n "$MISSING" ]; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $MISSING
fi

PYTHON="${PYTHON:-python3}"
[ -x .venv/bin/python ] || "$PYTHON" -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
# The build tools in the venv and no build isolation: the build folder (build/<wheel tag>) is then
# kept between runs, and a run after a change recompiles only what changed.
.venv/bin/python -m pip install -q "scikit-build-core>=0.10" "nanobind>=2.0" cmake ninja
.venv/bin/python -m pip install -q --no-build-isolation ".[test]"
