#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds ember (Release) and runs the quick case, which
# writes its pictures to runs/quick/*.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
./build/ember run cases/quick/case.yaml -o runs/quick --overwrite
# Debian's python3 (with python3-matplotlib), not a python3 that a version manager put first on PATH.
/usr/bin/python3 tools/plot_run.py runs/quick
