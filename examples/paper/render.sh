#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The paper example: a 320 x 240 table1-1 sheet, and a Cycles image of it
# under raking light, two pixels per voxel so fibers and talc are visible.
# The render takes about 2.5 minutes on 2 cores (16 samples; the add-on's
# batch script then applies its 0.5-voxel reconstruction filter).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
pencilvox="${PENCILVOX:-$here/../../build/native/cli/pencilvox}"
"$pencilvox" draw "$here/paper.json" -o "$here/paper.vdb"
"$pencilvox" info "$here/paper.vdb"
"$pencilvox" render "$here/paper.vdb" -o "$here/paper.png" --preset raking --resolution 640x480 --samples 16
