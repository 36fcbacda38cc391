#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Debug build with AddressSanitizer and UBSan (PENCILVOX_SANITIZE) of the core
# and I/O libraries and their GoogleTest suites, in build-asan/, then runs
# those suites and the fuzz corpus replays under ctest. Any sanitizer report
# fails its test. SANITIZE_BUILD_DIR overrides the folder; extra arguments go
# to ctest (e.g. -R CanvasFile). docs/TESTING.md.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${SANITIZE_BUILD_DIR:-build-asan}
# CMakePresets.json's `asan`: clang, for its ignorelist: UBSan leaves
# OpenVDB's and oneTBB's headers alone (their UB on damaged files is theirs;
# native/fuzz/sanitizer_ignorelist.txt), as the fuzz build does. ASan still
# checks them.
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake --preset asan -B "$BUILD_DIR"
fi
if [ "$BUILD_DIR" = build-asan ]; then
  cmake --build --preset asan --parallel "${JOBS:-$(nproc)}"
else
  cmake --build "$BUILD_DIR" --parallel "${JOBS:-$(nproc)}" --target \
    pencilvox_tests pencilvox_io_tests fuzz_document_replay fuzz_vdb_reader_replay
fi
# OpenVDB's own leaks when a damaged tree fails to read are known (see the file).
export LSAN_OPTIONS="suppressions=$PWD/native/fuzz/lsan_suppressions.txt:print_suppressions=0"
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
# Without the Python module only the GoogleTest cases and the replays are
# registered; the exclusion keeps it so should that change.
ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 1800 -E '^(python_|blender_|cli_contract)' "$@"
