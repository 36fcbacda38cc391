#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Every test, in three stages:
#   1. builds build/ if needed, then runs through ctest the GoogleTest
#      suites, the Python tests of the module and of the add-on's bpy-free
#      code, the CLI contract and the tests inside Blender (blender -b);
#   2. scripts/sanitize.sh: the core and I/O libraries and their GoogleTest
#      suites built with ASan + UBSan in build-asan/, run with the fuzz
#      corpus replays;
#   3. scripts/fuzz.sh: each libFuzzer target for PENCILVOX_FUZZ_SECONDS
#      (default 60) in build-fuzz/.
# Every stage runs even if an earlier one failed; the exit status is 1 if any
# failed. PENCILVOX_QUICK=1 runs stage 1 only (a quick local run; CI and a
# finished change run all three). Extra arguments go to stage 1's ctest.
# docs/TESTING.md.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
failed=()
times=()
stage() {  # stage NAME COMMAND...
  local name=$1 start=$SECONDS
  shift
  echo "== run-tests.sh: $name"
  if ! "$@"; then failed+=("$name"); fi
  times+=("$name $(((SECONDS - start) / 60))m$(((SECONDS - start) % 60))s")
}
main_tests() {
  bash scripts/build.sh && ctest --test-dir "$BUILD_DIR" --output-on-failure --timeout 1800 "$@"
}
stage "build and ctest ($BUILD_DIR)" main_tests "$@"
if [ "${PENCILVOX_QUICK:-0}" = 1 ]; then
  echo "run-tests.sh: PENCILVOX_QUICK=1: sanitizer suite and fuzzing skipped"
else
  stage "sanitizers (build-asan)" bash scripts/sanitize.sh
  stage "fuzzing, ${PENCILVOX_FUZZ_SECONDS:-60} s per target (build-fuzz)" \
    bash scripts/fuzz.sh "${PENCILVOX_FUZZ_SECONDS:-60}"
fi
join() { local IFS=';' s; s="$*"; echo "${s//;/; }"; }
# A CI log is read from its end: name the ctest tests that failed there and
# run them once more with their output, which tells a flaky test (passes
# again) from a broken one. Their status stays failed either way.
failed_log="$BUILD_DIR/Testing/Temporary/LastTestsFailed.log"
if [[ " ${failed[*]} " == *" build and ctest "* ]] && [ -s "$failed_log" ]; then
  echo "== run-tests.sh: ctest tests that failed: $(cut -d: -f2 "$failed_log" | tr '\n' ' ')"
  ctest --test-dir "$BUILD_DIR" --rerun-failed --output-on-failure --timeout 1800 || true
fi
echo "run-tests.sh: wall times: $(join "${times[@]}")"
if [ ${#failed[@]} -ne 0 ]; then
  echo "run-tests.sh: FAILED: $(join "${failed[@]}")" >&2
  exit 1
fi
echo "run-tests.sh: all passed"
