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
# The Blender 4.2+ extension, build/pencilvox-extension.zip (its wheel builds
# in build/wheel; scripts/build-extension.sh): with the default BUILD_DIR
# only. PENCILVOX_EXTENSION=0 skips it, =1 forces it.
if [ "${PENCILVOX_EXTENSION:-$([ "$BUILD_DIR" = build ] && echo 1 || echo 0)}" = 1 ]; then
  bash scripts/build-extension.sh
fi
