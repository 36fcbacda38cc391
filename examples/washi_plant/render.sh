#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# The washi plant in its three stages (pencil, watered, erased): writes the
# documents, draws each canvas, renders each with Cycles on the washi look
# (scan preset, 600 x 450) and puts the three side by side in stages.png.
# About a minute per render on 2 idle cores at the default 8 samples.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
pencilvox="${PENCILVOX:-$here/../../build/native/cli/pencilvox}"
out="${OUT:-$here}"
python3 "$here/make_washi_plant.py" -d "$here"
for stage in pencil watered erased; do
  "$pencilvox" -q draw "$here/plant_$stage.json" -o "$out/plant_$stage.vdb" --report "$out/plant_$stage.report.json"
  "$pencilvox" render "$out/plant_$stage.vdb" -o "$out/plant_$stage.png" --paper washi --resolution 600x450 "$@"
done
/usr/bin/python3 "$here/side_by_side.py" -o "$out/stages.png" "$out/plant_pencil.png" "$out/plant_watered.png" \
  "$out/plant_erased.png"
# The leaf tip the eraser lifted, watered and erased, enlarged.
/usr/bin/python3 "$here/side_by_side.py" -o "$out/tip.png" --crop 380,300,150,90 --scale 3 \
  "$out/plant_watered.png" "$out/plant_erased.png"
echo "Wrote $out/stages.png and $out/tip.png"
