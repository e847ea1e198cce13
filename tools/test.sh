#!/usr/bin/env bash
# Builds ember with its tests and runs the whole suite (needs tools/install-deps.sh first).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build
ctest --test-dir build --output-on-failure -j2
bash tools/check_layering.sh
