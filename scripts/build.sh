#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Configures (once) and builds everything into build/: core, I/O, CLI, the
# _pencilvox module for /usr/bin/python3 (Blender's Python), tests,
# benchmarks and the add-on zip. BUILD_DIR and BUILD_TYPE override.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
GENERATOR=()
command -v ninja >/dev/null && GENERATOR=(-G Ninja)
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake -S . -B "$BUILD_DIR" "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" \
    -DPython3_EXECUTABLE=/usr/bin/python3 "$@"
fi
cmake --build "$BUILD_DIR" --parallel "$(nproc)"
