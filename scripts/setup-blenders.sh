#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs each Blender that PyPI ships as a Python module (bpy) into its own
# virtual environment made from /usr/bin/python3: one per requirements file in
# scripts/blenders/ (bpy-4.5.txt -> .venvs/bpy-4.5), exact pinned versions.
# Debian's Blender 3.4 binary comes from scripts/setup-debian.sh.
# A version marked "# optional" in its file that does not install here is
# recorded in .venvs/bpy-X.failed with pip's last lines, and its tests skip
# with that reason; any other version that fails to install fails this script.
# Safe to run again: an environment that already satisfies its file is kept.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p .venvs
status=0
for req in scripts/blenders/bpy-*.txt; do
  name=$(basename "$req" .txt)
  venv=.venvs/$name
  stamp=$venv/.requirements
  if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && cmp -s "$req" "$stamp"; then
    echo "setup-blenders.sh: $venv is up to date"
    continue
  fi
  rm -rf "$venv" ".venvs/$name.failed"
  echo "setup-blenders.sh: installing $(grep -m1 '^bpy==' "$req") into $venv"
  /usr/bin/python3 -m venv "$venv"
  if "$venv/bin/python" -m pip install -q --disable-pip-version-check -r "$req" > ".venvs/$name.log" 2>&1 \
     && "$venv/bin/python" -c "import bpy" >> ".venvs/$name.log" 2>&1; then
    cp "$req" "$stamp"
    "$venv/bin/python" -c "import bpy; print('setup-blenders.sh: ' + bpy.app.version_string + ' ready in $venv')" 2>/dev/null | tail -1
  else
    tail -5 ".venvs/$name.log" > ".venvs/$name.failed"
    rm -rf "$venv"
    if grep -q '^# optional' "$req"; then
      echo "setup-blenders.sh: $name did not install (see .venvs/$name.failed); its tests will skip" >&2
    else
      echo "setup-blenders.sh: $name did not install:" >&2
      cat ".venvs/$name.failed" >&2
      status=1
    fi
  fi
done
exit $status
