#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Writes pumpkin.json: a pumpkin in the spirit of the model paper's figures 10
and 11, drawn with about 1,100 pencil strokes of width 8 (the paper used 304
red, 340 orange, 325 yellow and 143 brown) on table1-1 paper at
2480 x 1536 x 10 (6 paper layers and 4 of headroom).

The strokes hatch along the lobes' meridians, as an artist shapes a round
form: orange over the whole body, red on the turning edges and the shadowed
lower half, yellow in the light, brown for the stem, the creases between the
lobes and the cast shadow. Every stroke tapers in pressure at both ends.

    python3 examples/pumpkin/make_pumpkin.py [-o examples/pumpkin/pumpkin.json] [--seed 11]

It also writes pumpkin_watered.json: the same drawing followed by 52 wet-brush
strokes on the red and brown areas, as in the model paper's figure 12(b).
"""
import argparse
import json
import math
import random
from pathlib import Path

SHEET = (2480, 1536)
CENTER = (1240.0, 700.0)
# Lobes from left to right: centre offset, half-width, half-height.
LOBES = [(-470, 200, 360), (-270, 230, 430), (0, 270, 470), (270, 230, 430), (470, 200, 360)]
COUNTS = {"red": 304, "orange": 340, "yellow": 325, "brown": 143}
PENCILS = {
    "red": {"color": "#b3262a", "hardness": 0.35, "binder": 0.5, "water_soluble": 0.8},
    "orange": {"color": "#e8701a", "hardness": 0.4, "binder": 0.5, "water_soluble": 0.8},
    "yellow": {"color": "#f2c12e", "hardness": 0.45, "binder": 0.5, "water_soluble": 0.8},
    "brown": {"color": "#6b3e1e", "hardness": 0.3, "binder": 0.55, "water_soluble": 0.8},
}
# The watering of the model paper's figure 12(b): 52 wet-brush strokes of
# width 30 on the red and brown areas, probe radius 2, basic kernel 60.
WATER = {"tool": "water", "width": 30, "thickness": 4, "water": 0.6, "pressure": 0.5, "speed": 0.5,
         "kernel_length": 60}


def depth(lobe):
    """0 for the front lobe, larger further back (the outer lobes turn away)."""
    return abs(lobe[0])


def hidden(x, y, lobe):
    """True where a lobe nearer the viewer covers the point."""
    for other in LOBES:
        if depth(other) < depth(lobe):
            dx = (x - CENTER[0] - other[0]) / other[1]
            dy = (y - CENTER[1]) / other[2]
            if dx * dx + dy * dy < 1.0:
                return True
    return False


def meridian(rng, lobe, u, v0, v1, pressure, points=9):
    """A stroke along a lobe's meridian at sideways position u in [-1, 1],
    from height v0 to v1 in [-1, 1] (top to bottom), with a tapering pressure,
    cut to its longest run not hidden behind a nearer lobe (None if none)."""
    ox, rx, ry = lobe
    cx, cy = CENTER[0] + ox, CENTER[1]
    wobble = rng.uniform(-0.03, 0.03)
    samples = []
    for n in range(points):
        f = n / (points - 1)
        v = v0 + (v1 - v0) * f
        width_here = math.sqrt(max(0.0, 1.0 - v * v))
        x = cx + rx * (u + wobble * math.sin(3 * f)) * width_here
        y = cy + ry * v
        samples.append((x, y, not hidden(x, y, lobe)))
    best, run = [], []
    for x, y, visible in samples:
        run = run + [(x, y)] if visible else []
        if len(run) > len(best):
            best = run
    if len(best) < 2:
        return None
    out = []
    for n, (x, y) in enumerate(best):
        f = n / (len(best) - 1)
        taper = math.sin(math.pi * (0.15 + 0.7 * f))
        out.append([round(x, 2), round(SHEET[1] - y, 2), round(min(1.0, pressure * (0.55 + 0.45 * taper)), 3)])
    return out


def straight(x0, y0, x1, y1, pressure, points=4):
    out = []
    for n in range(points):
        f = n / (points - 1)
        taper = math.sin(math.pi * (0.15 + 0.7 * f))
        out.append([round(x0 + (x1 - x0) * f, 2), round(SHEET[1] - (y0 + (y1 - y0) * f), 2),
                    round(pressure * (0.55 + 0.45 * taper), 3)])
    return out


def strokes(rng):
    ops = []

    def add(pencil, points):
        ops.append({"tool": "pencil", "pencil": pencil, "width": 8, "points": points})

    def add_meridian(pencil, lobe, u, v0, v1, pressure, points=9):
        # Hidden strokes are drawn again elsewhere, so the counts hold.
        while True:
            stroke = meridian(rng, lobe, u, v0, v1, pressure, points)
            if stroke:
                return add(pencil, stroke)
            u = rng.uniform(-0.9, 0.9)

    # Orange: the whole body, meridians evenly across every lobe.
    for n in range(COUNTS["orange"]):
        lobe = LOBES[n % len(LOBES)]
        u = rng.uniform(-0.95, 0.95)
        v0, v1 = rng.uniform(-0.95, -0.6), rng.uniform(0.6, 0.95)
        add_meridian("orange", lobe, u, v0, v1, rng.uniform(0.45, 0.7))
    # Red: the turning edges of each lobe and the lower, shadowed half.
    for n in range(COUNTS["red"]):
        lobe = LOBES[n % len(LOBES)]
        side = rng.choice((-1.0, 1.0))
        u = side * rng.uniform(0.55, 0.98)
        if n % 3 == 0:
            u = rng.uniform(-0.9, 0.9)
            v0, v1 = rng.uniform(0.05, 0.4), rng.uniform(0.7, 0.95)
        else:
            v0, v1 = rng.uniform(-0.9, -0.4), rng.uniform(0.5, 0.95)
        add_meridian("red", lobe, u, v0, v1, rng.uniform(0.4, 0.65))
    # Yellow: the light from the upper left, shorter strokes near lobe centres.
    for n in range(COUNTS["yellow"]):
        lobe = LOBES[rng.randrange(len(LOBES) - 1)]
        u = rng.uniform(-0.55, 0.25)
        v0 = rng.uniform(-0.8, -0.2)
        v1 = v0 + rng.uniform(0.25, 0.6)
        add_meridian("yellow", lobe, u, v0, v1, rng.uniform(0.35, 0.6), points=6)
    # Brown: stem, creases between the lobes, cast shadow.
    brown = COUNTS["brown"]
    stem, creases = 40, 48
    top = CENTER[1] - 470
    for n in range(stem):
        x = CENTER[0] + rng.uniform(-45, 45)
        add("brown", straight(x + rng.uniform(-10, 10), top - 170 + rng.uniform(-10, 10),
                              x * 0.9 + CENTER[0] * 0.1, top + 30, rng.uniform(0.55, 0.8)))
    for n in range(creases):
        a, b = LOBES[n % 4], LOBES[n % 4 + 1]
        # The crease where lobe a's right rim meets lobe b's left rim.
        # The crease is the nearer lobe's rim on the side of the farther one.
        lobe = a if depth(a) < depth(b) else b
        u = 0.97 if lobe is a else -0.97
        v0, v1 = rng.uniform(-0.8, -0.3), rng.uniform(0.3, 0.85)
        add_meridian("brown", lobe, u, v0, v1, rng.uniform(0.3, 0.5))
    for n in range(brown - stem - creases):
        y = CENTER[1] + 470 + rng.uniform(0, 60)
        x0 = CENTER[0] + rng.uniform(-700, -200)
        add("brown", straight(x0, y, x0 + rng.uniform(350, 800), y + rng.uniform(-8, 8), rng.uniform(0.3, 0.55)))
    # Draw in the order an artist would: base colour, shading, light, accents.
    order = {"orange": 0, "red": 1, "yellow": 2, "brown": 3}
    ops.sort(key=lambda op: order[op["pencil"]])
    return ops


def waterings(rng):
    """52 wet-brush strokes: down the red, shadowed lower halves of the lobes,
    and along the brown cast shadow."""
    ops = []
    for n in range(40):
        lobe = LOBES[n % len(LOBES)]
        while True:
            stroke = meridian(rng, lobe, rng.uniform(-0.85, 0.85), rng.uniform(0.0, 0.3), rng.uniform(0.75, 0.95),
                              0.5, points=6)
            if stroke:
                break
        ops.append(dict(WATER, points=[p[:2] for p in stroke]))
    for n in range(12):
        y = CENTER[1] + 470 + rng.uniform(0, 60)
        x0 = CENTER[0] + rng.uniform(-650, -250)
        ops.append(dict(WATER, points=[p[:2] for p in straight(x0, y, x0 + rng.uniform(400, 700), y, 0.5, points=2)]))
    return ops


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-o", "--output", default=str(Path(__file__).with_name("pumpkin.json")))
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--watered", default=str(Path(__file__).with_name("pumpkin_watered.json")),
                    help="also write the pumpkin followed by its 52 waterings here")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    doc = {
        "format": "pencilvox.drawing/1",
        "seed": args.seed,
        "paper": {"preset": "table1-1", "size": list(SHEET), "depth": 6, "headroom": 4},
        "pencils": PENCILS,
        "operations": strokes(rng),
    }
    Path(args.output).write_text(json.dumps(doc, separators=(",", ":")) + "\n")
    counts = {}
    for op in doc["operations"]:
        counts[op["pencil"]] = counts.get(op["pencil"], 0) + 1
    print(f"{args.output}: {len(doc['operations'])} strokes {counts}")
    watered = dict(doc, operations=doc["operations"] + waterings(random.Random(args.seed + 1)))
    Path(args.watered).write_text(json.dumps(watered, separators=(",", ":")) + "\n")
    print(f"{args.watered}: the same and {len(watered['operations']) - len(doc['operations'])} waterings")


if __name__ == "__main__":
    main()
