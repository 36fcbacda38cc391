#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes the washi plant: a plant on washi paper in the spirit of the model
paper's figure 14, in three stages, each a whole drawing document:

  plant_pencil.json   watercolour-pencil strokes of width 6: a curving stem,
                      leaves hatched along their veins, two flowers;
  plant_watered.json  the same, then about 100 wet-brush strokes of width 15
                      along the leaves and petals (kernel 60, probe radius 2);
  plant_erased.json   the same, then an eraser tint lifted around the tip of
                      the largest leaf (probe radius 8).

The paper is table1-2 (the volume of figure 11(b), which figure 13 renders as
washi): the washi look is the renderer's transfer function, not other voxels.

    python3 examples/washi_plant/make_washi_plant.py [--seed 5] [--figure14]

`--figure14` writes the same plant with the figure's own numbers instead
(docs/FIGURES.md): on the whole 2048 x 1536 sheet of figure 11(b), the plant
scaled by 2048 / 1200, 2,403 pencil strokes of width 6 and 98 wet-brush
strokes of width 15 (figure14_pencil.json, figure14_watered.json,
figure14_erased.json).
"""
import argparse
import json
import math
import random
from pathlib import Path

SHEET = (1200, 900)
# The layout at scale 1 and the stroke counts of the example (1,316 pencil
# strokes, 100 waterings); FIGURE14 is the model paper's figure 14: its sheet
# (the volume of figure 11(b)), 2,403 pencil strokes and 98 waterings.
EXAMPLE = {"sheet": SHEET, "scale": 1.0, "stem": 60, "hatching": 170, "stem_waterings": 4, "stem_water_width": 10,
           "prefix": "plant"}
FIGURE14 = {"sheet": (2048, 1536), "scale": 2048 / 1200, "stem": 61, "hatching": 351, "stem_waterings": 2,
            "stem_water_width": 15, "prefix": "figure14"}
PENCILS = {
    "leaf": {"color": "#3f7f32", "hardness": 0.4, "binder": 0.45, "water_soluble": 0.85},
    "leaf_dark": {"color": "#24502a", "hardness": 0.35, "binder": 0.45, "water_soluble": 0.85},
    "stem": {"color": "#5d6b2a", "hardness": 0.45, "binder": 0.5, "water_soluble": 0.8},
    "petal": {"color": "#c2407a", "hardness": 0.35, "binder": 0.45, "water_soluble": 0.9},
    "heart": {"color": "#e9b42a", "hardness": 0.4, "binder": 0.5, "water_soluble": 0.8},
}
WATER = {"tool": "water", "width": 15, "thickness": 4, "water": 0.6, "pressure": 0.5, "speed": 0.5,
         "kernel_length": 60}

# Leaves: where they join the stem (fraction along it), direction (degrees,
# 0 = +x, y up), length and half-width.
LEAVES = [(0.18, 200, 300, 70), (0.30, -20, 330, 75), (0.45, 160, 280, 62), (0.58, 15, 260, 58),
          (0.70, 190, 210, 48), (0.80, -10, 190, 44)]
FLOWERS = [((600, 770), 70), ((760, 690), 52)]


SCALE = 1.0  # the layout's scale (set by main)


def stem_point(f):
    """The stem from the bottom of the sheet up to the first flower, y up."""
    x = 560 + 60 * math.sin(2.6 * f) + 40 * f
    y = 60 + 690 * f
    return x * SCALE, y * SCALE


def r2(v):
    return round(v, 2)


def scaled(v):
    """A length of the layout at its scale (unchanged, an int stays an int, at 1)."""
    return v if SCALE == 1.0 else r2(v * SCALE)


def pencil(name, points, width=6):
    return {"tool": "pencil", "pencil": name, "width": width,
            "points": [[r2(x), r2(y), round(p, 3)] for x, y, p in points]}


def tapered(points, pressure):
    """Pressure rising and falling along the stroke, as a hand does."""
    n = len(points)
    return [(x, y, pressure * (0.55 + 0.45 * math.sin(math.pi * (0.15 + 0.7 * k / (n - 1)))))
            for k, (x, y) in enumerate(points)]


def leaf_frame(leaf):
    f, angle, length, half = leaf
    bx, by = stem_point(f)
    a = math.radians(angle)
    return bx, by, math.cos(a), math.sin(a), length * SCALE, half * SCALE


def leaf_outline(u):
    """Half-width of a leaf at u in [0, 1] from base to tip."""
    return math.sin(math.pi * u) ** 0.8 * (1.0 - 0.25 * u)


def leaf_point(leaf, u, s):
    bx, by, cx, cy, length, half = leaf_frame(leaf)
    # The midrib bends a little toward the tip.
    bend = 0.12 * length * u * u
    return bx + cx * length * u - cy * (s * half * leaf_outline(u) + bend), \
        by + cy * length * u + cx * (s * half * leaf_outline(u) + bend)


def flowers():
    return [((x * SCALE, y * SCALE), radius * SCALE) for (x, y), radius in FLOWERS]


def strokes(rng, layout=EXAMPLE):
    ops = []
    # Stem: long strokes up the stem, side by side.
    for n in range(layout["stem"]):
        off = rng.uniform(-7, 7) * SCALE
        f0, f1 = rng.uniform(0.0, 0.5), rng.uniform(0.55, 1.0)
        pts = []
        for k in range(10):
            f = f0 + (f1 - f0) * k / 9
            x, y = stem_point(f)
            pts.append((x + off, y))
        ops.append(pencil("stem", tapered(pts, rng.uniform(0.45, 0.7))))
    # Leaves: hatching from the midrib outwards along the veins, darker at the base.
    for leaf in LEAVES:
        for n in range(layout["hatching"]):
            side = rng.choice((-1.0, 1.0))
            u0 = rng.uniform(0.02, 0.9)
            u1 = min(1.0, u0 + rng.uniform(0.08, 0.2))
            s0, s1 = side * rng.uniform(0.0, 0.2), side * rng.uniform(0.75, 1.0)
            pts = [leaf_point(leaf, u0 + (u1 - u0) * k / 4, s0 + (s1 - s0) * k / 4) for k in range(5)]
            ops.append(pencil("leaf_dark" if n % 4 == 0 and u0 < 0.5 else "leaf",
                              tapered(pts, rng.uniform(0.4, 0.65))))
        # The midrib.
        pts = [leaf_point(leaf, 0.02 + 0.9 * k / 7, 0.0) for k in range(8)]
        ops.append(pencil("leaf_dark", tapered(pts, 0.6), width=4))
    # Flowers: petals stroked from the heart outwards, then the heart.
    for (fx, fy), radius in flowers():
        for n in range(90):
            petal = n % 6
            a = 2 * math.pi * petal / 6 + rng.uniform(-0.32, 0.32)
            r0, r1 = rng.uniform(0.15, 0.35) * radius, rng.uniform(0.7, 1.0) * radius
            pts = [(fx + math.cos(a) * (r0 + (r1 - r0) * k / 3), fy + math.sin(a) * (r0 + (r1 - r0) * k / 3))
                   for k in range(4)]
            ops.append(pencil("petal", tapered(pts, rng.uniform(0.45, 0.7))))
        for n in range(25):
            a = rng.uniform(0, 2 * math.pi)
            r = rng.uniform(0, 0.25) * radius
            x, y = fx + math.cos(a) * r, fy + math.sin(a) * r
            dx, dy = 8 * SCALE, 5 * SCALE
            ops.append(pencil("heart", tapered([(x - dx, y - dy), (x, y), (x + dx, y + dy)], rng.uniform(0.5, 0.7))))
    return ops


def waterings(rng, layout=EXAMPLE):
    """About 100 wet-brush strokes: along each leaf from base to tip, and
    from each flower's heart out along the petals."""
    ops = []
    for leaf in LEAVES:
        for n in range(12):
            # Brush strokes start and end at different places along the leaf,
            # as a hand's do; a shared start would wash one spot twelve times.
            s = rng.uniform(-0.7, 0.7)
            u0 = rng.uniform(0.05, 0.4)
            u1 = rng.uniform(max(u0 + 0.3, 0.6), 0.95)
            pts = [leaf_point(leaf, u0 + (u1 - u0) * k / 4, s) for k in range(5)]
            ops.append(dict(WATER, points=[[r2(x), r2(y)] for x, y in pts]))
    for (fx, fy), radius in flowers():
        for n in range(12):
            a = 2 * math.pi * n / 12 + rng.uniform(-0.1, 0.1)
            ops.append(dict(WATER, points=[[r2(fx + math.cos(a) * 0.1 * radius), r2(fy + math.sin(a) * 0.1 * radius)],
                                           [r2(fx + math.cos(a) * 1.1 * radius), r2(fy + math.sin(a) * 1.1 * radius)]]))
    for n in range(layout["stem_waterings"]):
        pts = [stem_point(0.05 + 0.9 * k / 5) for k in range(6)]
        ops.append(dict(WATER, width=layout["stem_water_width"],
                        points=[[r2(x + rng.uniform(-3, 3) * SCALE), r2(y)] for x, y in pts]))
    return ops


def eraser():
    """A soft tint lifted around the tip of the largest leaf: one light pat of
    a soft eraser. After watering the pigment there is a thin film, and the
    eraser empties whole voxels (ARCHITECTURE 4.5: round(4 pressure (0.4 + 0.6
    softness)(1 - r^2)) top layers), so a light touch takes the top pigment
    voxel of the accessible columns in the inner part of the pat and leaves
    the rim: pressure 0.2 takes about a tenth of the pat's pigment. (Pressure
    0.08, used before, rounds to no layer anywhere: that pat erased nothing.)"""
    leaf = LEAVES[1]
    x, y = leaf_point(leaf, 0.84, 0.0)
    return [{"tool": "eraser", "center": [r2(x), r2(y)], "axes": [scaled(44), scaled(28)],
             "angle_deg": leaf[1],
             "softness": 0.8, "pressure": 0.2, "probe_radius": 8}]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("-d", "--directory", default=str(Path(__file__).parent))
    ap.add_argument("--figure14", action="store_true",
                    help="the model paper's figure 14: its sheet and stroke counts (figure14_*.json)")
    args = ap.parse_args()
    for name, doc in documents(args.seed, FIGURE14 if args.figure14 else EXAMPLE).items():
        path = Path(args.directory) / name
        path.write_text(json.dumps(doc, separators=(",", ":")) + "\n")
        tools = {}
        for op in doc["operations"]:
            tools[op["tool"]] = tools.get(op["tool"], 0) + 1
        print(f"{path}: {tools}")


def documents(seed=5, layout=EXAMPLE):
    """The three stages as documents: {file name: document}."""
    global SCALE
    SCALE = layout["scale"]
    rng = random.Random(seed)
    base = {"format": "pencilvox.drawing/1", "seed": seed,
            "paper": {"preset": "table1-2", "size": list(layout["sheet"]), "depth": 6, "headroom": 4},
            "pencils": PENCILS}
    pencil_ops = strokes(rng, layout)
    water_ops = waterings(rng, layout)
    p = layout["prefix"]
    stages = {p + "_pencil.json": pencil_ops,
              p + "_watered.json": pencil_ops + water_ops,
              p + "_erased.json": pencil_ops + water_ops + eraser()}
    return {name: dict(base, operations=ops) for name, ops in stages.items()}


if __name__ == "__main__":
    main()
