#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The paper example: a table1-1 sheet, and a Cycles image of a corner of it
# under raking light, two pixels per voxel so fibers and talc are visible.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
pencilvox="${PENCILVOX:-$here/../../build/native/cli/pencilvox}"
"$pencilvox" draw "$here/paper.json" -o "$here/paper.vdb"
"$pencilvox" info "$here/paper.vdb"
"$pencilvox" render "$here/paper.vdb" -o "$here/paper.png" --preset raking --resolution 640x480 --samples 16
