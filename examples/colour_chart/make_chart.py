#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes chart.json: the colour chart of issue 11, each example pencil at
light, medium and burnished pressure, on table1-1 paper.

Rows are pencils (the pumpkin's red, a blue and its yellow), columns are
pressures. A swatch is SWATCH x SWATCH columns, hatched the way an artist
lays a tone:
  light      one pass of parallel strokes at pressure 0.35 (scratchy);
  medium     one pass at pressure 0.6, strokes overlapping;
  burnished  crossing passes at pressure 0.9, dense.
The measuring script (scripts/colour-chart.py) imports build() for the
swatch boxes, so the two never disagree.

    python3 examples/colour_chart/make_chart.py [-o examples/colour_chart/chart.json]
"""
import argparse
import json
from pathlib import Path

SWATCH = 96       # columns per swatch edge
GAP = 24          # paper between swatches and around the chart
PENCILS = {
    "red": {"color": "#b3262a", "hardness": 0.35},
    "blue": {"color": "#2a4fb3", "hardness": 0.35},
    "yellow": {"color": "#f2c12e", "hardness": 0.35},
}
# name: (pressure, stroke spacing in columns, passes: stroke directions in degrees)
PRESSURES = {
    "light": (0.35, 6, (0,)),
    "medium": (0.6, 4, (0,)),
    "burnished": (0.9, 3, (0, 90, 45, 135)),
}
WIDTH = 8


def hatch(x0, y0, size, spacing, angle):
    """Parallel strokes over the square [x0, x0+size)^2 at `angle` degrees
    (0: along x), each clipped to the square with a stroke-width margin."""
    strokes = []
    lo, hi = WIDTH / 2, size - WIDTH / 2
    n = int((hi - lo) / spacing) + 1
    for s in range(n):
        c = lo + s * spacing
        if angle == 0:
            a, b = (x0 + lo, y0 + c), (x0 + hi, y0 + c)
        elif angle == 90:
            a, b = (x0 + c, y0 + lo), (x0 + c, y0 + hi)
        else:
            continue
        strokes.append([list(a), list(b)])
    if angle in (45, 135):
        # diagonals: x - y = d (45) or x + y = d (135), clipped to the square
        for s in range(-int(size / spacing), int(2 * size / spacing) + 1):
            d = s * spacing
            pts = []
            for t in (lo, hi):
                if angle == 45:
                    x, y = t, t - d
                else:
                    x, y = t, d - t
                pts.append((x, y))
            (xa, ya), (xb, yb) = pts
            # clip the segment to [lo, hi] in y
            def clip(p, q):
                (x1, y1), (x2, y2) = p, q
                if y1 == y2:
                    return p
                for edge in (lo, hi):
                    if (y1 - edge) * (y2 - edge) < 0 and not lo <= y1 <= hi:
                        t = (edge - y1) / (y2 - y1)
                        return (x1 + t * (x2 - x1), edge)
                return p
            a = clip((xa, ya), (xb, yb))
            b = clip((xb, yb), a)
            if not (lo <= a[1] <= hi and lo <= b[1] <= hi):
                continue
            if abs(a[0] - b[0]) < 2 * spacing:
                continue
            strokes.append([[x0 + a[0], y0 + a[1]], [x0 + b[0], y0 + b[1]]])
    return strokes


def build(seed=1, swatch=SWATCH):
    """(document, swatches): each swatch a dict with pencil, color, level and
    box [x0, y0, x1, y1] in columns (sheet coordinates, y up); ``swatch``
    columns per swatch edge (smaller: a quicker chart for tests)."""
    ops, boxes = [], []
    names = list(PENCILS)
    for row, pencil in enumerate(names):
        for col, (level, (pressure, spacing, passes)) in enumerate(PRESSURES.items()):
            x0 = GAP + col * (swatch + GAP)
            # row 0 at the top of the image: sheet y grows upward
            y0 = GAP + (len(names) - 1 - row) * (swatch + GAP)
            for angle in passes:
                for a, b in hatch(x0, y0, swatch, spacing, angle):
                    ops.append({"tool": "pencil", "pencil": pencil, "width": WIDTH, "pressure": pressure,
                                "points": [a, b]})
            boxes.append({"pencil": pencil, "color": PENCILS[pencil]["color"], "level": level,
                          "box": [x0, y0, x0 + swatch, y0 + swatch]})
    size = (GAP + len(PRESSURES) * (swatch + GAP), GAP + len(names) * (swatch + GAP))
    return {
        "format": "pencilvox.drawing/1",
        "seed": seed,
        "paper": {"preset": "table1-1", "size": list(size)},
        "pencils": PENCILS,
        "operations": ops,
    }, boxes


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", default=str(Path(__file__).with_name("chart.json")))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--swatch", type=int, default=SWATCH, help="columns per swatch edge")
    args = ap.parse_args()
    doc, swatches = build(args.seed, args.swatch)
    with open(args.output, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print("wrote %s: %d strokes, %d swatches, %d x %d columns"
          % (args.output, len(doc["operations"]), len(swatches),
             *doc["paper"]["size"]))


if __name__ == "__main__":
    main()
