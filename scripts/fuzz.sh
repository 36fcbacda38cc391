#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Builds the libFuzzer targets (clang++, ASan + UBSan, PENCILVOX_FUZZ) into
# build-fuzz/ and runs each for SECONDS (default 60). Fails on the first
# crash, sanitizer report, leak, timeout or escaped non-InputError, leaving
# the input in build-fuzz/fuzz-artifacts/. New inputs that reach new code go
# to build-fuzz/fuzz-corpus/ (kept between runs; the committed seeds in
# native/fuzz/corpus stay as they are). docs/TESTING.md.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     TARGET: document, vdb_reader
#   FUZZ_BUILD_DIR  build folder (default build-fuzz)
#   FUZZ_FLAGS      extra libFuzzer flags, e.g. "-fork=2" or "-seed=1"
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-60}
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=(document vdb_reader)
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
# CMakePresets.json's `fuzz`.
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  cmake --preset fuzz -B "$BUILD_DIR"
fi
if [ "$BUILD_DIR" = build-fuzz ]; then
  cmake --build --preset fuzz --parallel "${JOBS:-$(nproc)}" --target "${TARGETS[@]/#/fuzz_}"
else
  cmake --build "$BUILD_DIR" --parallel "${JOBS:-$(nproc)}" --target "${TARGETS[@]/#/fuzz_}"
fi

# OpenVDB's own leaks when a damaged tree fails to read are known (see the file).
export LSAN_OPTIONS="suppressions=$PWD/native/fuzz/lsan_suppressions.txt:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for target in "${TARGETS[@]}"; do
  case "$target" in
    document) corpus=document; extra=(-dict=native/fuzz/document.dict) ;;
    # OpenVDB leaks the nodes of a damaged tree it fails to read (~270 KB each
    # time; native/fuzz/lsan_suppressions.txt): in one process they add up to
    # the RSS limit within minutes, so a long run goes in fork mode, whose
    # short-lived children give the memory back. Fork mode's start-up costs
    # most of a short run, though (CI's 60 s: 74 inputs forked against 2000
    # in one process, which peaked at 616 MB), so up to 90 s stays in one.
    vdb_reader) corpus=vdb; extra=(); [ "$SECONDS_PER_TARGET" -gt 90 ] && extra=(-fork=1) ;;
    *) echo "fuzz.sh: unknown target '$target' (document, vdb_reader)" >&2; exit 2 ;;
  esac
  work="$BUILD_DIR/fuzz-corpus/$corpus"
  artifacts="$BUILD_DIR/fuzz-artifacts"
  mkdir -p "$work" "$artifacts"
  echo "== fuzz_$target for ${SECONDS_PER_TARGET} s"
  # libFuzzer's progress lines (thousands) go to a log so that a CI log's end
  # stays readable; its final stats, or the report of a failure, are printed.
  log="$BUILD_DIR/fuzz-$target.log"
  # shellcheck disable=SC2086
  if ! "$BUILD_DIR/native/fuzz/fuzz_$target" -max_total_time="$SECONDS_PER_TARGET" -timeout=30 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/$target-" "${extra[@]}" \
      ${FUZZ_FLAGS:-} "$work" "native/fuzz/corpus/$corpus" "native/fuzz/regressions/$corpus" >"$log" 2>&1; then
    grep -v -E '^#[0-9]+[[:space:]]+(NEW|REDUCE|pulse)' "$log" | tail -n 80 >&2
    echo "fuzz.sh: fuzz_$target failed; the input is in $artifacts/, the whole log in $log (see docs/TESTING.md)" >&2
    # A CI machine's files are gone with it: the log keeps the inputs
    # (recover one with `base64 -d > input`).
    for f in "$artifacts/$target"-*; do
      if [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 65536 ]; then
        echo "fuzz.sh: $f, base64: $(base64 -w0 "$f")" >&2
      fi
    done
    status=1
    break
  fi
  grep -E '^(#[0-9]+[[:space:]]+DONE|Done |stat::)' "$log" || true
done
exit $status
