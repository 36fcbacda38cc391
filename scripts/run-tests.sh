#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Every test: builds if needed, then runs through ctest the GoogleTest
# suites, the Python tests of the module and of the add-on's bpy-free code,
# and the tests inside Blender (blender -b).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
BUILD_DIR=${BUILD_DIR:-build}
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 1800 "$@"
