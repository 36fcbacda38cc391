#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The newcomer's first command: install the Debian packages, build
# everything, and render the paper example to examples/paper/paper.png.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup-debian.sh
bash scripts/setup-blenders.sh
bash scripts/build.sh
bash examples/paper/render.sh
echo "Rendered examples/paper/paper.png"
