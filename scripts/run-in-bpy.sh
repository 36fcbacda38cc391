#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Runs a Python script in one of the Blender-as-a-module environments that
# scripts/setup-blenders.sh makes:
#     scripts/run-in-bpy.sh bpy-4.5 blender_tests/run.py -- ARGS...
# When that environment is missing, prints why (naming the Blender version)
# and exits 77, which ctest counts as a skip (SKIP_RETURN_CODE).
set -euo pipefail
name=$1
shift
here=$(cd "$(dirname "$0")/.." && pwd)
python=$here/.venvs/$name/bin/python
req=$here/scripts/blenders/$name.txt
if [ ! -x "$python" ]; then
  version=$(grep -m1 '^bpy==' "$req" 2>/dev/null || echo "$name")
  if [ -f "$here/.venvs/$name.failed" ]; then
    echo "$version (Blender ${name#bpy-}) did not install on this machine: skipped. pip said:"
    cat "$here/.venvs/$name.failed"
  else
    echo "$version (Blender ${name#bpy-}) is not installed (run scripts/setup-blenders.sh): skipped"
  fi
  exit 77
fi
exec "$python" "$@"
