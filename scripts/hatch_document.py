#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""A drawing document of hatched patches: `strokes` pencil strokes of one
width, hatched in `patches` square patches that together cover `coverage`
of the sheet. The shape of issue 13's A4 drawing (20,000 width-8 strokes in
80 patches over ~40 % of the sheet), at any size: the memory estimate's
accuracy runs (scripts/bench-scaling.py --series memory, native/tests/cli/
test_memory_guard.py) draw these. Deterministic: no randomness here, the
document's seed does the rest.

    /usr/bin/python3 scripts/hatch_document.py --size 5250x7425 --voxel-size 0.04 \\
        --strokes 20000 --patches 80 --coverage 0.4 -o a4.json
"""
import argparse
import json
import math
import sys


def hatch_document(size_x, size_y, strokes, patches, coverage, width=8.0, voxel_size_mm=None,
                   preset="table1-1", seed=7, pencils=("red", "umber")):
    """The document as a dict. Patches lie on a grid of cells, one square
    patch centred in each; the strokes of a patch run across it at an angle
    that turns from patch to patch, evenly spaced."""
    cols = max(1, int(math.ceil(math.sqrt(patches * size_x / size_y))))
    rows = max(1, int(math.ceil(patches / cols)))
    cell_x, cell_y = size_x / cols, size_y / rows
    side = min(math.sqrt(coverage * size_x * size_y / patches), cell_x, cell_y)
    ops = []
    for p in range(patches):
        cx, cy = (p % cols + 0.5) * cell_x, (p // cols + 0.5) * cell_y
        n = strokes // patches + (1 if p < strokes % patches else 0)
        angle = math.radians(15 + 37 * p % 150)
        ux, uy = math.cos(angle), math.sin(angle)
        half = 0.5 * side
        for s in range(n):
            # Offsets across the patch; each stroke clipped to the square.
            off = (s + 0.5) / n * side - half
            ox, oy = -uy * off, ux * off
            # Stay inside the square: the chord of the line at this offset.
            reach = half * 0.999
            a = (cx + ox - ux * reach, cy + oy - uy * reach)
            b = (cx + ox + ux * reach, cy + oy + uy * reach)
            clamp = lambda v, hi: min(max(v, cx - half if hi == "x" else cy - half),
                                      cx + half if hi == "x" else cy + half)
            ops.append({"tool": "pencil", "pencil": pencils[(p + s) % len(pencils)], "width": width,
                        "pressure": 0.6,
                        "points": [[round(clamp(a[0], "x"), 2), round(clamp(a[1], "y"), 2)],
                                   [round(clamp(b[0], "x"), 2), round(clamp(b[1], "y"), 2), 0.8]]})
    paper = {"preset": preset, "size": [size_x, size_y]}
    if voxel_size_mm is not None:
        paper["voxel_size_mm"] = voxel_size_mm
    return {"format": "pencilvox.drawing/1", "seed": seed, "paper": paper,
            "pencils": {"red": {"color": "#c0282d", "hardness": 0.4, "binder": 0.5, "water_soluble": 0.8},
                        "umber": {"pigment": "burnt_umber"}},
            "operations": ops}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--size", default="1024x768", help="WxH in voxels")
    ap.add_argument("--voxel-size", type=float, default=None, help="mm (default: the preset's)")
    ap.add_argument("--strokes", type=int, default=1000)
    ap.add_argument("--patches", type=int, default=8)
    ap.add_argument("--coverage", type=float, default=0.4)
    ap.add_argument("--width", type=float, default=8.0)
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    w, h = (int(v) for v in a.size.split("x"))
    doc = hatch_document(w, h, a.strokes, a.patches, a.coverage, a.width, a.voxel_size)
    with open(a.output, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
