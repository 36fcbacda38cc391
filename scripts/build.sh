#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Configures (once) and builds everything into build/: core, I/O, CLI, the
# _pencilvox module for /usr/bin/python3 (Blender's Python), tests,
# benchmarks and the add-on zip, with CMakePresets.json's `release` preset
# (`bench` for BUILD_DIR=build-bench). BUILD_DIR, BUILD_TYPE and JOBS
# (parallel jobs, default every core) override.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
BUILD_TYPE=${BUILD_TYPE:-Release}
# CMakePresets.json: `release` in build/, `bench` in build-bench/ (the same
# cache); any other BUILD_DIR takes release's settings in that folder.
case "$BUILD_DIR" in
  build) PRESET=release ;;
  build-bench) PRESET=bench ;;
  *) PRESET=release ;;
esac
GENERATOR=()
command -v ninja >/dev/null || GENERATOR=(-G "Unix Makefiles")  # the presets say Ninja
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake --preset "$PRESET" -B "$BUILD_DIR" "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" "$@"
fi
if [ "$BUILD_DIR" = build ] || [ "$BUILD_DIR" = build-bench ]; then
  cmake --build --preset "$PRESET" --parallel "${JOBS:-$(nproc)}"
else
  cmake --build "$BUILD_DIR" --parallel "${JOBS:-$(nproc)}"
fi
# The Blender 4.2+ extension, build/pencilvox-extension.zip (its wheel builds
# in build/wheel; scripts/build-extension.sh): with the default BUILD_DIR
# only. PENCILVOX_EXTENSION=0 skips it, =1 forces it.
if [ "${PENCILVOX_EXTENSION:-$([ "$BUILD_DIR" = build ] && echo 1 || echo 0)}" = 1 ]; then
  bash scripts/build-extension.sh
fi
