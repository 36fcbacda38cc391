#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The figure gallery (docs/FIGURES.md): our renders of the model paper's
figures 11 to 14, each made with the figure's own parameters, and the facts
the paper's text quotes beside ours.

    /usr/bin/python3 scripts/make-figures.py [--quick] [--only 11a,12b] [--no-cycles]
        [--cli build/native/cli/pencilvox] [--blender .venvs/bpy-4.5/bin/python]
        [--width 600] [--samples 16] [--out docs/images/figures] [--work build/figures]

What it makes (Takagi, Fujishiro and Nakajima 1999, section 4):
  11a-c  bare paper volumes No. 1 to 3 of Table 1 (presets table1-1 to
         table1-3), 2048 x 1536 x 6, white look;
  11d-f  the pumpkin (examples/pumpkin: 304 red, 340 orange, 325 yellow and
         143 brown strokes of width 8) on each of them, 2480 x 1536;
  12a    the canvas of 11e with the brown look;
  12b    the canvas of 11e after its 52 wet-brush strokes (width 30, kernel
         60, probe radius 2), white look;
  13     volume No. 2 (11b) with the washi look;
  14a-c  the washi plant with figure 14's numbers (make_washi_plant.py
         --figure14: 2,403 strokes of width 6 on volume No. 2, then 98
         wet-brush strokes of width 15, kernel 60, probe radius 2, then an
         eraser pat of probe radius 8 on a leaf tip), washi look.
Each canvas is drawn with the `pencilvox` CLI (`draw --report`; a later
stage continues the earlier canvas with `draw --from`), previewed natively
(`pencilvox preview`) and rendered with Cycles through the add-on's own
batch entry point and scan preset (`pencilvox render --blender`, bpy 4.5:
denoised with OpenImageDenoise) at --width pixels, --samples samples and
volume step rate 1, the default (a step of 2 at 3 to 4 columns per pixel
clips bare paper to white: ARCHITECTURE 8b). `PENCILVOX_BATCH_SCRIPT` defaults to
this tree's addon/pencilvox/batch_render.py.

It prints, per figure, the facts the paper quotes and ours beside them
(Table 1's volume shares, volume sizes, stroke counts, times) and what we
measure besides: pigment amounts, the watering's ledger and how it evens the
pigment over the brushes' footprint (ARCHITECTURE 4.4's measures), the
eraser's removal, and how far the preview and Cycles differ (CIEDE2000 of
8 x 8 pixel blocks over pigment and over bare paper). The images go to --out
as figNN_preview.png, figNN_cycles.png and figNN_detail.png (400 x 300
columns of the preview at one pixel per column: the sheet's middle, the
pumpkin's central lobe where 12b waters, the plant's leaf tip under the
eraser), re-saved with at most 256 colours when a PNG would pass 300 KB (the
measurements use the full renders in --work); every fact to
--out/figures.json. A run with --only updates its figures there field by
field, so `--only ... --no-cycles` re-measures and keeps the Cycles facts.

--quick is a smoke run (ctest `make_figures_quick`): every figure on sheets
shrunk 16 times, 64 pixels wide, 2 samples, into build/figures-quick; it
checks that every step runs and every fact is there, not the values.
Exit status: 0, 1 when a step fails, 77 (skip) without the Blender when
Cycles is asked for.
"""
import argparse
import copy
import io
import json
import os
import re
import subprocess
import sys
import time

import numpy as np
from PIL import Image
from skimage.color import deltaE_ciede2000, rgb2lab

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "examples", "washi_plant"))
import make_washi_plant  # noqa: E402

QUICK_SHRINK = 16      # --quick: sheets and strokes this many times smaller
BLOCK = 8              # pixels per block edge of the preview / Cycles comparison
PIGMENT_SHARE = 0.7    # of a block's columns holding pigment, for it to count as pigment
MAX_PNG_BYTES = 300 * 1024
DETAIL = (400, 300)    # columns of each figure's one-pixel-per-column detail (preview)
# Where the detail lies (its lower left column, on the full sheet): the pumpkin's
# central lobe and its left neighbour, where the 52 waterings of 12b run over
# red, orange and brown; the plant's leaf tip under the eraser pat (centred on
# it); the bare sheets' middle.
PUMPKIN_DETAIL_AT = (960, 480)

# What the paper says (section 4 and Table 1), quoted beside our figures.
PAPER = {
    "machine": "SGI O2, R5000 at 180 MHz, 256 MB; rendered with VolVis 2.1",
    "image": "800 x 600",
    "table1": {1: {"pulp": 81.106, "talc": 18.221, "fibers": "40,000 r 4 L 400", "disks": "20,054 r 20 t 6"},
               2: {"pulp": 70.500, "talc": 29.343, "fibers": "25,000 r 4 L 500", "disks": "14,582 r 30 t 6"},
               3: {"pulp": 67.994, "talc": None, "fibers": "illegible", "disks": "illegible"}},
    "paper_volume": [2048, 1536, 6],
    "compose_minutes": {1: 6, 2: 6, 3: 18},
    "pumpkin_volume": [2480, 1536, 10],
    "pumpkin_strokes": {"red": 304, "orange": 340, "yellow": 325, "brown": 143},
    "watered_volume": [2480, 1536, 12],
    "render_minutes": {"11": "9-10", "12": "9-10", "13": "10-11", "14": "10-11"},
}

# The canvases: each a document, drawn on new paper or continuing another canvas.
# The figures: a canvas seen with a paper look.
FIGURES = [
    ("11a", "paper1", "white", "Paper volume No. 1 (Table 1), 2048 x 1536 x 6"),
    ("11b", "paper2", "white", "Paper volume No. 2"),
    ("11c", "paper3", "white", "Paper volume No. 3"),
    ("11d", "pumpkin1", "white", "The pumpkin on paper No. 1"),
    ("11e", "pumpkin2", "white", "The pumpkin on paper No. 2"),
    ("11f", "pumpkin3", "white", "The pumpkin on paper No. 3"),
    ("12a", "pumpkin2", "brown", "Drawn on brown paper: the volume of 11e, another transfer function"),
    ("12b", "pumpkin2_watered", "white", "After watering: 11e and 52 wet-brush strokes on red and brown"),
    ("13", "paper2", "washi", "Washi: the volume of 11b, another transfer function"),
    ("14a", "plant_pencil", "washi", "The plant on washi: 2,403 strokes of width 6"),
    ("14b", "plant_watered", "washi", "After watering: 98 wet-brush strokes of width 15"),
    ("14c", "plant_erased", "washi", "Adding eraser effects: a pat of probe radius 8 at a leaf tip"),
]


def log(msg):
    print(msg, flush=True)


def run(cmd, env=None):
    t0 = time.time()
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    if proc.returncode:
        raise SystemExit("make-figures: failed (exit %d): %s\n%s" % (proc.returncode, " ".join(cmd),
                                                                      proc.stdout[-3000:]))
    return proc.stdout, time.time() - t0


# --- documents ---------------------------------------------------------------

def load(path):
    with open(os.path.join(REPO, path)) as f:
        return json.load(f)


def with_ops(doc, ops):
    out = dict(doc)
    out["operations"] = ops
    return out


def shrink(doc, f):
    """The document on a sheet f times smaller (--quick): points, widths and
    eraser ellipses scaled, widths kept at 2 voxels or more."""
    doc = copy.deepcopy(doc)
    paper = doc["paper"]
    size = paper.get("size") or PAPER["paper_volume"][:2]
    paper["size"] = [max(16, round(s / f)) for s in size]
    for op in doc.get("operations", []):
        if "points" in op:
            op["points"] = [[p[0] / f, p[1] / f, *p[2:]] for p in op["points"]]
        if "width" in op:
            op["width"] = max(2.0, op["width"] * 4 / f)
        if "center" in op:
            op["center"] = [c / f for c in op["center"]]
            op["axes"] = [max(2.0, a * 4 / f) for a in op["axes"]]
    return doc


def canvases():
    """{name: (document, canvas it continues or None)}: the figures' canvases,
    in the order they are drawn."""
    out = {}
    for n in (1, 2, 3):
        out["paper%d" % n] = ({"format": "pencilvox.drawing/1", "seed": 1,
                               "paper": {"preset": "table1-%d" % n, "depth": 6, "headroom": 0}}, None)
    pumpkin = load("examples/pumpkin/pumpkin.json")
    watered = load("examples/pumpkin/pumpkin_watered.json")
    assert watered["operations"][:len(pumpkin["operations"])] == pumpkin["operations"]
    for n in (1, 2, 3):
        doc = copy.deepcopy(pumpkin)
        doc["paper"]["preset"] = "table1-%d" % n
        out["pumpkin%d" % n] = (doc, None)
    doc = copy.deepcopy(watered)
    doc["paper"]["preset"] = "table1-2"
    out["pumpkin2_watered"] = (with_ops(doc, doc["operations"][len(pumpkin["operations"]):]), "pumpkin2")
    stages = make_washi_plant.documents(layout=make_washi_plant.FIGURE14)
    pencil = stages["figure14_pencil.json"]
    water = stages["figure14_watered.json"]
    erased = stages["figure14_erased.json"]
    n_pencil, n_water = len(pencil["operations"]), len(water["operations"])
    out["plant_pencil"] = (pencil, None)
    out["plant_watered"] = (with_ops(water, water["operations"][n_pencil:]), "plant_pencil")
    out["plant_erased"] = (with_ops(erased, erased["operations"][n_water:]), "plant_watered")
    return out


def detail_rect(name, docs, nx, ny, f):
    """The detail's columns (x0, y0, w, h), y0 its lowest row (y up), on a sheet
    of nx x ny columns drawn f times smaller than the figure's."""
    w, h = min(DETAIL[0], nx), min(DETAIL[1], ny)
    if name.startswith("pumpkin"):
        cx, cy = PUMPKIN_DETAIL_AT[0] / f + w / 2, PUMPKIN_DETAIL_AT[1] / f + h / 2
    elif name.startswith("plant"):
        pat = [op for op in docs["plant_erased"][0]["operations"] if op["tool"] == "eraser"][-1]
        cx, cy = pat["center"][0] / f, pat["center"][1] / f
    else:
        cx, cy = nx / 2, ny / 2
    x0 = int(min(max(0, round(cx - w / 2)), nx - w))
    y0 = int(min(max(0, round(cy - h / 2)), ny - h))
    return x0, y0, w, h


# --- measuring ---------------------------------------------------------------

def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def read_linear(png):
    return srgb_to_linear(np.asarray(Image.open(png).convert("RGB"), dtype=np.float64) / 255.0)


def op_totals(report):
    """Sums of the report's per-operation figures, by tool."""
    out = {}
    for op in report["operations"]:
        t = out.setdefault(op["tool"], {"operations": 0})
        t["operations"] += 1
        for k, v in op.items():
            if k not in ("tool", "index", "pencil") and isinstance(v, (int, float)):
                t[k] = t.get(k, 0) + v
    return out


def columns_of(pv, vdb):
    """Pigment per column [x, y] and the canvas' pigment voxels (dense)."""
    c = pv.read_vdb(vdb)
    pig = c.pigment()
    return pig.sum(axis=2), pig


def compare(prev_png, cyc_png, column_pigment):
    """Preview against Cycles on BLOCK x BLOCK pixel blocks: CIEDE2000 of the
    blocks' mean colours (averaged in linear RGB), over pigment blocks and over
    bare-paper blocks, and each image's mean paper colour."""
    p, c = read_linear(prev_png), read_linear(cyc_png)
    h, w = p.shape[:2]
    nx, ny = column_pigment.shape
    drawn = column_pigment > 0
    pig, paper, paper_p, paper_c = [], [], [], []
    for by in range(0, h - BLOCK + 1, BLOCK):
        for bx in range(0, w - BLOCK + 1, BLOCK):
            i0, i1 = bx * nx // w, max(bx * nx // w + 1, (bx + BLOCK) * nx // w)
            j1, j0 = ny - by * ny // h, ny - (by + BLOCK) * ny // h  # row 0 is the far edge, y max
            share = drawn[i0:i1, j0:j1].mean()
            a = p[by:by + BLOCK, bx:bx + BLOCK].reshape(-1, 3).mean(axis=0)
            b = c[by:by + BLOCK, bx:bx + BLOCK].reshape(-1, 3).mean(axis=0)
            la = rgb2lab(linear_to_srgb(a).reshape(1, 1, 3)).reshape(3)
            lb = rgb2lab(linear_to_srgb(b).reshape(1, 1, 3)).reshape(3)
            de = float(deltaE_ciede2000(la, lb))
            if share >= PIGMENT_SHARE:
                pig.append(de)
            elif share == 0:
                paper.append(de)
                paper_p.append(a)
                paper_c.append(b)
    out = {"block_px": BLOCK}
    for name, des in (("pigment", pig), ("paper", paper)):
        des = np.array(des)
        out[name] = ({"blocks": int(des.size), "de2000_mean": round(float(des.mean()), 2),
                      "de2000_p95": round(float(np.percentile(des, 95)), 2)} if des.size else {"blocks": 0})
    if paper_p:
        out["paper_srgb"] = {"preview": [round(float(v), 3) for v in linear_to_srgb(np.mean(paper_p, axis=0))],
                             "cycles": [round(float(v), 3) for v in linear_to_srgb(np.mean(paper_c, axis=0))]}
        # Blotches: how much the bare paper's lightness varies from block to block.
        out["paper_block_lightness_std"] = {
            name: round(float(rgb2lab(linear_to_srgb(np.array(blocks)).reshape(1, -1, 3))[0, :, 0].std()), 2)
            for name, blocks in (("preview", paper_p), ("cycles", paper_c))}
    # Grain: the standard deviation of the luminance less its 3 x 3 box mean, over the whole image.
    for name, img in (("preview", p), ("cycles", c)):
        y = linear_to_srgb(img) @ np.array([0.2126, 0.7152, 0.0722])
        pad = np.pad(y, 1, mode="edge")
        box = sum(pad[i:i + y.shape[0], j:j + y.shape[1]] for i in range(3) for j in range(3)) / 9.0
        out.setdefault("grain_std", {})[name] = round(float((y - box).std()), 4)
    return out


TILE = 16              # columns per edge of the tiles of the watering's grain measure


def water_footprint(ops, nx, ny):
    """The columns [x, y] of the wet-brush strokes' footprints: per segment A -> B
    of width w, the columns whose centres lie at along-distance t in [0, |AB|)
    and sideways offset s in [-w/2, w/2) (native/core/stroke_lanes.h)."""
    mask = np.zeros((nx, ny), dtype=bool)
    for op in ops:
        if op.get("tool") != "water":
            continue
        half = op["width"] / 2.0
        pts = [np.array(p[:2], dtype=np.float64) for p in op["points"]]
        for a, b in zip(pts, pts[1:]):
            d = b - a
            length = float(np.hypot(*d))
            if length <= 0:
                continue
            v = d / length
            lo, hi = np.floor(np.minimum(a, b) - half - 1), np.ceil(np.maximum(a, b) + half + 1)
            x0, x1 = int(max(0, lo[0])), int(min(nx, hi[0]))
            y0, y1 = int(max(0, lo[1])), int(min(ny, hi[1]))
            if x0 >= x1 or y0 >= y1:
                continue
            X, Y = np.meshgrid(np.arange(x0, x1) + 0.5 - a[0], np.arange(y0, y1) + 0.5 - a[1], indexing="ij")
            t = X * v[0] + Y * v[1]
            side = -X * v[1] + Y * v[0]
            mask[x0:x1, y0:y1] |= (t >= 0) & (t < length) & (side >= -half) & (side < half)
    return mask


def evenness(before_cols, after_cols, before_vox, after_vox, footprint=None):
    """How watering evens the pigment, or the eraser lifts it, over its columns
    (the brushes' footprint when given, else the columns it changed):
    coefficient of variation of the column amounts, of the amounts of pigment
    voxels, and of the column amounts within TILE x TILE tiles (the grain
    without the drawing's large-scale shading: the tiles wholly inside the
    footprint and drawn, a mean column pigment of 0.2 or more, before). With
    the footprint these are native/bench/bench_watering.cpp's measures
    (ARCHITECTURE 4.4)."""
    changed = np.abs(after_cols - before_cols) > 1e-6
    out = {"changed_columns": int(changed.sum())}
    if not changed.any():
        return out
    nx, ny = changed.shape
    if footprint is None:
        footprint = changed
    out["footprint_columns"] = int(footprint.sum())
    tx, ty = nx // TILE, ny // TILE
    cut = (slice(0, tx * TILE), slice(0, ty * TILE))

    def tiles(a):
        return a[cut].reshape(tx, TILE, ty, TILE).transpose(0, 2, 1, 3).reshape(tx, ty, TILE * TILE)

    inside = tiles(footprint).all(axis=2) & (tiles(before_cols).mean(axis=2) >= 0.2)
    out["tiles"] = int(inside.sum())
    for name, cols, vox in (("before", before_cols, before_vox), ("after", after_cols, after_vox)):
        col = cols[footprint]
        v = vox[footprint]
        v = v[v > 0]
        out[name] = {"column_mean": round(float(col.mean()), 4),
                     "column_cv": round(float(col.std() / col.mean()), 3) if col.mean() > 0 else None,
                     "pigment_voxels": int(v.size),
                     "voxel_mean": round(float(v.mean()), 4) if v.size else None,
                     "voxel_cv": round(float(v.std() / v.mean()), 3) if v.size else None}
        if inside.any():
            t = tiles(cols)[inside]
            out[name]["tile_cv"] = round(float(np.mean(t.std(axis=1) / np.maximum(t.mean(axis=1), 1e-12))), 3)
    return out


def save_png(src, dst):
    """Copies a PNG, optimised; with at most 256 colours when it would pass MAX_PNG_BYTES."""
    im = Image.open(src).convert("RGB")
    buf = io.BytesIO()
    im.save(buf, "PNG", optimize=True)
    quantized = False
    if buf.tell() > MAX_PNG_BYTES:
        buf = io.BytesIO()
        im.quantize(256, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(buf, "PNG", optimize=True)
        quantized = True
    with open(dst + ".tmp", "wb") as f:
        f.write(buf.getvalue())
    os.replace(dst + ".tmp", dst)
    return {"bytes": buf.tell(), "quantized": quantized}


# --- the run -----------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=os.environ.get("PENCILVOX_CLI", os.path.join(REPO, "build", "native", "cli",
                                                                                   "pencilvox")))
    ap.add_argument("--module-dir", default=os.environ.get("PENCILVOX_MODULE_DIR",
                                                           os.path.join(REPO, "build", "native", "python")))
    ap.add_argument("--blender", default=os.path.join(REPO, ".venvs", "bpy-4.5", "bin", "python"),
                    help="passed to `pencilvox render --blender`")
    ap.add_argument("--width", type=int, default=600, help="image width in pixels (height from the sheet)")
    ap.add_argument("--samples", type=int, default=16)
    ap.add_argument("--step-rate", type=float, default=1.0, help="Cycles volume step rate")
    ap.add_argument("--only", default=None, help="comma-separated figures, e.g. 11a,12b")
    ap.add_argument("--no-cycles", action="store_true", help="previews and facts only")
    ap.add_argument("--quick", action="store_true", help="smoke run: small sheets, 64 px, 2 samples")
    ap.add_argument("--out", default=None, help="gallery images (default docs/images/figures; --quick: in --work)")
    ap.add_argument("--work", default=None, help="canvases, reports, full renders (default build/figures[-quick])")
    args = ap.parse_args()
    if args.quick:
        args.width, args.samples = 64, 2
    work = args.work or os.path.join(REPO, "build", "figures-quick" if args.quick else "figures")
    out_dir = args.out or (os.path.join(work, "gallery") if args.quick else os.path.join(REPO, "docs", "images",
                                                                                         "figures"))
    only = set(args.only.split(",")) if args.only else None
    figures = [f for f in FIGURES if only is None or f[0] in only]
    if only and len(figures) != len(only):
        ap.error("unknown figure in --only: %s" % ", ".join(sorted(only - {f[0] for f in FIGURES})))
    if not os.path.exists(args.cli):
        ap.error("no pencilvox CLI at %s (build it, or give --cli)" % args.cli)
    cycles = not args.no_cycles
    if cycles and not os.path.exists(args.blender):
        print("skipped: no Blender at %s (scripts/setup-blenders.sh makes .venvs/bpy-4.5; or --no-cycles)"
              % args.blender)
        return 77
    sys.path.insert(0, args.module_dir)
    import _pencilvox as pv
    os.makedirs(work, exist_ok=True)
    os.makedirs(out_dir, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("PENCILVOX_BATCH_SCRIPT", os.path.join(REPO, "addon", "pencilvox", "batch_render.py"))
    t_start = time.time()

    # Draw the canvases the chosen figures need (and the ones they continue).
    docs = canvases()
    needed = []
    for _, name, _, _ in figures:
        chain = []
        while name and name not in needed and name not in chain:
            chain.append(name)
            name = docs[name][1]
        needed += reversed(chain)
    needed = [n for n in docs if n in needed]
    drawn, drawn_ops = {}, {}
    for name in needed:
        doc, base = docs[name]
        if args.quick:
            doc = shrink(doc, QUICK_SHRINK)
        drawn_ops[name] = doc.get("operations", [])
        doc_path = os.path.join(work, name + ".json")
        with open(doc_path, "w") as f:
            json.dump(doc, f)
        vdb, report_path = os.path.join(work, name + ".vdb"), os.path.join(work, name + ".report.json")
        cmd = [args.cli, "-q", "draw", doc_path, "-o", vdb, "--report", report_path]
        if base:
            cmd += ["--from", drawn[base]["vdb"]]
        _, wall = run(cmd)
        with open(report_path) as f:
            report = json.load(f)
        info, _ = run([args.cli, "info", "--json", vdb])
        info = json.loads(info)
        info["file"] = os.path.relpath(vdb, REPO)  # the record holds no machine's paths
        drawn[name] = {"vdb": vdb, "continues": base, "seconds": round(report["seconds"], 2), "wall_s": round(wall, 2),
                       "size": report["after"]["size"], "size_before": report["before"]["size"],
                       "pigment_total": round(report["after"]["pigment_total"], 1),
                       "pigment_voxels": report["after"]["pigment_voxels"], "tools": op_totals(report),
                       "info": info}
        log("drew %-17s %s in %.1f s: pigment %.0f in %d voxels" % (
            name, "x".join(map(str, drawn[name]["size"])), report["seconds"], report["after"]["pigment_total"],
            report["after"]["pigment_voxels"]))

    # Watering evens the pigment, the eraser lifts it: before / after, from the canvases.
    for name in ("pumpkin2_watered", "plant_watered", "plant_erased"):
        if name in drawn:
            b_cols, b_vox = columns_of(pv, drawn[drawn[name]["continues"]]["vdb"])
            a_cols, a_vox = columns_of(pv, drawn[name]["vdb"])
            pad = max(b_vox.shape[2], a_vox.shape[2])  # the canvas may have grown
            b_vox = np.pad(b_vox, ((0, 0), (0, 0), (0, pad - b_vox.shape[2])))
            a_vox = np.pad(a_vox, ((0, 0), (0, 0), (0, pad - a_vox.shape[2])))
            foot = water_footprint(drawn_ops[name], *a_cols.shape)
            drawn[name]["evenness"] = evenness(b_cols, a_cols, b_vox, a_vox, foot if foot.any() else None)
            del b_vox, a_vox

    # Preview and Cycles of each figure, side by side, and how far they differ.
    results = []
    for fig, name, look, caption in figures:
        c = drawn[name]
        nx, ny = c["size"][0], c["size"][1]
        size = "%dx%d" % (args.width, max(1, round(args.width * ny / nx)))
        prev = os.path.join(work, "fig%s_preview.png" % fig)
        _, t_prev = run([args.cli, "-q", "preview", c["vdb"], "-o", prev, "--size", size, "--paper", look])
        entry = {"figure": fig, "caption": caption, "canvas": name, "look": look, "image": size,
                 "preview_s": round(t_prev, 2), "preview_png": save_png(prev, os.path.join(out_dir,
                                                                                      "fig%s_preview.png" % fig))}
        # The texture at one pixel per column (preview only): DETAIL columns of the sheet.
        x0, y0, w, h = detail_rect(name, docs, nx, ny, QUICK_SHRINK if args.quick else 1)
        full = os.path.join(work, "fig%s_preview_full.png" % fig)
        run([args.cli, "-q", "preview", c["vdb"], "-o", full, "--paper", look])
        im = Image.open(full)
        im.crop((x0, ny - y0 - h, x0 + w, ny - y0)).save(os.path.join(work, "fig%s_detail.png" % fig))
        entry["detail"] = {"columns_xywh": [x0, y0, w, h],
                           "png": save_png(os.path.join(work, "fig%s_detail.png" % fig),
                                           os.path.join(out_dir, "fig%s_detail.png" % fig))}
        if cycles:
            cyc = os.path.join(work, "fig%s_cycles.png" % fig)
            cmd = [args.cli, "-q", "render", c["vdb"], "-o", cyc, "--resolution", size, "--samples", str(args.samples),
                   "--paper", look, "--step-rate", str(args.step_rate), "--blender", args.blender]
            text, wall = run(cmd, env=env)
            m = re.search(r"render time ([0-9.]+) s", text)
            entry.update({"cycles_wall_s": round(wall, 1), "cycles_render_s": float(m.group(1)) if m else None,
                          "samples": args.samples, "step_rate": args.step_rate,
                          "cycles_png": save_png(cyc, os.path.join(out_dir, "fig%s_cycles.png" % fig))})
            cols, _ = columns_of(pv, c["vdb"])
            entry["preview_vs_cycles"] = compare(prev, cyc, cols)
        results.append(entry)
        log_figure(entry, c)

    facts = {"paper": PAPER, "canvases": {k: {kk: vv for kk, vv in v.items() if kk != "vdb"} for k, v in drawn.items()},
             "figures": results, "quick": args.quick, "total_wall_s": round(time.time() - t_start, 1),
             "settings": {"width": args.width, "samples": args.samples, "step_rate": args.step_rate, "cycles": cycles}}
    facts_path = os.path.join(out_dir, "figures.json")
    merged = facts
    if only and os.path.exists(facts_path):
        # A partial run updates its figures and canvases in the gallery's record.
        with open(facts_path) as f:
            merged = json.load(f)
        merged["canvases"].update(facts["canvases"])
        by_id = {e["figure"]: e for e in merged["figures"]}
        for e in results:
            # Field by field: a --no-cycles run keeps the figure's Cycles facts (the canvases are the same
            # voxels whenever they are drawn).
            by_id.setdefault(e["figure"], {}).update(e)
        merged["figures"] = [by_id[f[0]] for f in FIGURES if f[0] in by_id]
        merged.setdefault("partial_runs", []).append({"figures": sorted(only), "wall_s": facts["total_wall_s"],
                                                      "settings": facts["settings"]})
    with open(facts_path + ".tmp", "w") as f:
        json.dump(merged, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(facts_path + ".tmp", facts_path)
    log("\n" + summary(facts))
    check(facts, figures, cycles)
    log("wrote %d figures to %s in %.0f s" % (len(results), out_dir, facts["total_wall_s"]))
    return 0


def log_figure(e, c):
    line = "fig %-3s %-16s %-5s %s: preview %.1f s" % (e["figure"], e["canvas"], e["look"], e["image"], e["preview_s"])
    if "cycles_wall_s" in e:
        v = e["preview_vs_cycles"]
        line += ", Cycles %.0f s; preview vs Cycles dE2000 pigment %s, paper %s" % (
            e["cycles_wall_s"], v["pigment"].get("de2000_mean", "-"), v["paper"].get("de2000_mean", "-"))
    log(line)


def summary(facts):
    """The measured facts, figure by figure, beside what the paper quotes."""
    P, cv = facts["paper"], facts["canvases"]
    lines = []

    def add(fig, text):
        lines.append("%-4s %s" % (fig, text))

    for n, fig in ((1, "11a"), (2, "11b"), (3, "11c")):
        c = cv.get("paper%d" % n)
        if not c:
            continue
        t, i = P["table1"][n], c["info"]
        add(fig, "volume %s (paper %s); Table 1 No. %d pulp / talc %s / %s %%, ours %.3f / %.3f %% of the primitives' "
            "volume; voxels pulp %.1f, talc %.1f, air %.1f %%; composed in %.1f s (paper: %d min)" % (
                "x".join(map(str, c["size"])), "x".join(map(str, P["paper_volume"])), n, t["pulp"],
                t["talc"] if t["talc"] is not None else "illegible", i["table1"]["measured_pulp_percent"],
                i["table1"]["measured_talc_percent"], 100 * i["composition"]["pulp"], 100 * i["composition"]["talc"],
                100 * i["composition"]["air"], c["seconds"], P["compose_minutes"][n]))
    for n, fig in ((1, "11d"), (2, "11e"), (3, "11f")):
        c = cv.get("pumpkin%d" % n)
        if not c:
            continue
        p = c["tools"].get("pencil", {})
        add(fig, "volume %s (paper %s); %d strokes of width 8 (paper %d); drawn in %.1f s; pigment %.0f in %d voxels; "
            "peeled %.0f, adhered %.0f; accessible %.1f %% of the footprint columns" % (
                "x".join(map(str, c["size"])), "x".join(map(str, P["pumpkin_volume"])), p.get("operations", 0),
                sum(P["pumpkin_strokes"].values()), c["seconds"], c["pigment_total"], c["pigment_voxels"],
                p.get("peeled", 0), p.get("adhered", 0),
                100 * p.get("accessible_columns", 0) / max(1, p.get("footprint_columns", 1))))
    c = cv.get("plant_pencil")
    if c:
        p = c["tools"].get("pencil", {})
        add("14a", "volume %s; %d strokes (paper 2,403 of width 6); drawn in %.1f s; pigment %.0f in %d voxels" % (
            "x".join(map(str, c["size"])), p.get("operations", 0), c["seconds"], c["pigment_total"],
            c["pigment_voxels"]))
    for name, fig in (("pumpkin2_watered", "12b"), ("plant_watered", "14b")):
        c = cv.get(name)
        if not c:
            continue
        w, e = c["tools"].get("water", {}), c.get("evenness", {})
        text = "volume %s%s; %d wet-brush strokes; in %.1f s; dissolved %.0f = redeposited %.0f + lifted %.0f + " \
               "lost %.0f; from %d source voxels" % (
                   "x".join(map(str, c["size"])),
                   " (paper %s)" % "x".join(map(str, P["watered_volume"])) if fig == "12b" else "",
                   w.get("operations", 0), c["seconds"], w.get("dissolved", 0), w.get("redeposited", 0),
                   w.get("lifted", 0), w.get("lost", 0), w.get("source_voxels", 0))
        if "before" in e:
            text += "; over the %d columns of its footprint (%d changed): column CV %.3f -> %.3f, pigment-voxel " \
                    "CV %.3f -> %.3f, pigment voxels %d -> %d" % (
                        e["footprint_columns"], e["changed_columns"], e["before"]["column_cv"], e["after"]["column_cv"],
                        e["before"]["voxel_cv"], e["after"]["voxel_cv"], e["before"]["pigment_voxels"],
                        e["after"]["pigment_voxels"])
            if "tile_cv" in e["before"]:
                text += "; column CV within %d drawn %dx%d tiles %.3f -> %.3f" % (
                    e["tiles"], TILE, TILE, e["before"]["tile_cv"], e["after"]["tile_cv"])
        add(fig, text)
    c = cv.get("plant_erased")
    if c:
        r, e = c["tools"].get("eraser", {}), c.get("evenness", {})
        text = "eraser pats %d; removed %.1f, emptying %d voxels in %d columns" % (
            r.get("pats", 0), r.get("removed", 0), r.get("emptied_voxels", 0), r.get("touched_columns", 0))
        if "before" in e:
            text += "; over the %d columns it changed: mean column pigment %.4f -> %.4f" % (
                e["changed_columns"], e["before"]["column_mean"], e["after"]["column_mean"])
        add("14c", text)
    for e in facts["figures"]:
        if "cycles_wall_s" in e:
            v = e["preview_vs_cycles"]
            paper = v.get("paper_srgb", {})
            add(e["figure"], "%s, %s: Cycles %d samples %.0f s wall (paper: %s min at %s); preview %.1f s; preview vs "
                "Cycles dE2000 pigment %s (p95 %s), paper %s; paper sRGB preview %s, Cycles %s; paper block L* std "
                "%s / %s; grain %s / %s" % (
                    e["look"], e["image"], e["samples"], e["cycles_wall_s"], P["render_minutes"][e["figure"][:2]],
                    P["image"], e["preview_s"], v["pigment"].get("de2000_mean", "-"),
                    v["pigment"].get("de2000_p95", "-"), v["paper"].get("de2000_mean", "-"),
                    paper.get("preview", "-"), paper.get("cycles", "-"),
                    v.get("paper_block_lightness_std", {}).get("preview", "-"),
                    v.get("paper_block_lightness_std", {}).get("cycles", "-"), v["grain_std"]["preview"],
                    v["grain_std"]["cycles"]))
    return "\n".join(lines)


def check(facts, figures, cycles):
    """Every figure has its images and facts (what --quick holds)."""
    missing = []
    for e in facts["figures"]:
        if e["preview_png"]["bytes"] <= 0:
            missing.append("%s preview" % e["figure"])
        if cycles and e.get("cycles_png", {}).get("bytes", 0) <= 0:
            missing.append("%s Cycles" % e["figure"])
    for name in ("pumpkin2_watered", "plant_watered", "plant_erased"):
        c = facts["canvases"].get(name)
        if c and "before" not in c.get("evenness", {}):
            missing.append("%s: nothing changed" % name)
    if len(facts["figures"]) != len(figures) or missing:
        raise SystemExit("make-figures: missing: %s" % ", ".join(missing))


if __name__ == "__main__":
    sys.exit(main())
