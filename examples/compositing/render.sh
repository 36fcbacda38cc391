#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The pumpkin on a desk beside a pencil, in compositing layers (README).
# Needs build/ (scripts/build.sh); about 5 minutes of Cycles on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/../.."
P=${PENCILVOX:-build/native/cli/pencilvox}
OUT=${1:-examples/compositing}
[ -f "$OUT/pumpkin.vdb" ] || "$P" -q draw examples/pumpkin/pumpkin.json -o "$OUT/pumpkin.vdb"
blender -b --factory-startup -noaudio --python-exit-code 1 \
  --python examples/compositing/desk_scene.py -- "$OUT/pumpkin.vdb" "$OUT" --samples 8 --resolution 800x500
