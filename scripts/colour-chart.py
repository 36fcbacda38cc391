#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Colour agreement of the native preview and Cycles on the swatch chart
(issue 11), and how far each swatch is from the colour the pencil was given.

    /usr/bin/python3 scripts/colour-chart.py [--blender .venvs/bpy-4.5/bin/python]
        [--samples 64] [--looks white,brown,washi] [--work build/colour_chart]

Draws examples/colour_chart (make_chart.py: three pencils at light, medium
and burnished pressure) with the `pencilvox` CLI, previews it and renders it
with Cycles (scan preset, one pixel per column, denoised where the Blender
can) on each paper look, and prints per swatch:
  * CIEDE2000 between the preview and Cycles (mean colour of the swatch's
    centre, averaged in linear RGB, then to CIELAB D65);
  * on white paper, the burnished swatch against the pencil's sRGB colour;
  * the CIELCh hue of the light and medium swatches against the burnished one.
Images and a JSON of every figure go to --work; renders there are reused
when the canvas has not changed (delete the folder to start again).
Exit status 1 when a target is missed (--check) or a bound of --hold is
passed (the ctest colour_chart holds what is reached), 77 without Blender.
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys

import numpy as np
from PIL import Image
from skimage.color import deltaE_ciede2000, rgb2lab

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "examples", "colour_chart"))
import make_chart  # noqa: E402

CENTRE = 0.5          # share of the swatch's edge measured, around its centre
TARGETS = {"mean": 2.0, "max": 5.0, "chosen": 5.0, "hue": 12.0, "pumpkin": 3.0}
BLOCK = 8             # pixels per block edge on the pumpkin
PIGMENT_SHARE = 0.7   # of a block's columns holding pigment, for it to count as pigment


def srgb_to_linear(c):
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * c ** (1 / 2.4) - 0.055)


def lab(srgb):
    return rgb2lab(np.asarray(srgb, dtype=np.float64).reshape(1, 1, 3)).reshape(3)


def de2000(a_srgb, b_srgb):
    return float(deltaE_ciede2000(lab(a_srgb), lab(b_srgb)))


def hue_deg(srgb):
    l, a, b = lab(srgb)
    return float(np.degrees(np.arctan2(b, a)) % 360.0)


def hue_diff(h1, h2):
    d = abs(h1 - h2) % 360.0
    return min(d, 360.0 - d)


def swatch_means(png, swatches, sheet):
    """Mean sRGB (averaged in linear) of each swatch's centre; the image has
    one pixel per column, row 0 at the sheet's far edge (y max)."""
    img = np.asarray(Image.open(png).convert("RGB"), dtype=np.float64) / 255.0
    assert img.shape[:2] == (sheet[1], sheet[0]), (png, img.shape, sheet)
    out = []
    for s in swatches:
        x0, y0, x1, y1 = s["box"]
        cx, cy, half = (x0 + x1) / 2, (y0 + y1) / 2, CENTRE * (x1 - x0) / 2
        c0, c1 = int(cx - half), int(cx + half)
        r0, r1 = sheet[1] - int(cy + half), sheet[1] - int(cy - half)
        lin = srgb_to_linear(img[r0:r1, c0:c1].reshape(-1, 3)).mean(axis=0)
        out.append(linear_to_srgb(lin))
    return out


def run(cmd):
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if proc.returncode:
        sys.exit("failed (%d): %s\n%s" % (proc.returncode, " ".join(cmd), proc.stdout))
    return proc.stdout


def inputs_digest(cli, doc_path):
    """What a render depends on: the document, the solver and the add-on's
    shading and data (a .vdb is not byte-stable: it records when it was written)."""
    h = hashlib.sha256()
    paths = [doc_path, os.path.realpath(cli)]
    for folder in (os.path.join(REPO, "addon", "pencilvox"), os.path.join(REPO, "addon", "pencilvox", "core"),
                   os.path.join(REPO, "data")):
        paths += sorted(os.path.join(folder, n) for n in os.listdir(folder) if n.endswith((".py", ".json")))
    for p in paths:
        h.update(open(p, "rb").read())
    return h.hexdigest()[:16]


def pumpkin(args):
    """The pumpkin (examples/pumpkin) previewed and rendered at 800 x 496:
    CIEDE2000 between the two over its pigment, on blocks of BLOCK x BLOCK
    pixels (their mean colours, averaged in linear RGB, so that Monte Carlo
    noise does not count as a difference); a block counts as pigment when
    PIGMENT_SHARE of the sheet columns under it hold pigment."""
    import pyopenvdb
    doc = os.path.join(REPO, "examples", "pumpkin", "pumpkin.json")
    vdb = os.path.join(args.work, "pumpkin.vdb")
    run([args.cli, "-q", "draw", doc, "-o", vdb])
    size = "800x496"
    prev = os.path.join(args.work, "pumpkin_preview.png")
    run([args.cli, "-q", "preview", vdb, "-o", prev, "--size", size])
    cyc = os.path.join(args.work, "pumpkin_cycles_%s_s%d%s.png" % (
        inputs_digest(args.cli, doc), args.samples, "".join("_" + a.strip("-") for a in args.render_arg)))
    if not os.path.isfile(cyc):
        run([args.cli, "-q", "render", vdb, "-o", cyc, "--samples", str(args.samples), "--resolution", size,
             "--blender", args.blender] + args.render_arg)
    grids, meta = pyopenvdb.readAll(vdb)  # (the whole file: the pumpkin is 10 layers)
    grid = next(g for g in grids if g.name == "pigment")
    nx, ny = int(meta["pencilvox_size_x"]), int(meta["pencilvox_size_y"])
    dense = np.zeros((nx, ny, int(meta["pencilvox_size_z"])), dtype=np.float32)
    grid.copyToArray(dense, ijk=(0, 0, 0))
    columns = dense.sum(axis=2) > 0
    p = srgb_to_linear(np.asarray(Image.open(prev).convert("RGB"), dtype=np.float64) / 255.0)
    c = srgb_to_linear(np.asarray(Image.open(cyc).convert("RGB"), dtype=np.float64) / 255.0)
    h, w = p.shape[:2]
    des = []
    for by in range(0, h - BLOCK + 1, BLOCK):
        for bx in range(0, w - BLOCK + 1, BLOCK):
            # the block's sheet columns (row 0 is the far edge, y max)
            i0, i1 = bx * nx // w, (bx + BLOCK) * nx // w
            j1, j0 = ny - by * ny // h, ny - (by + BLOCK) * ny // h
            if columns[i0:i1, j0:j1].mean() < PIGMENT_SHARE:
                continue
            a = linear_to_srgb(p[by:by + BLOCK, bx:bx + BLOCK].reshape(-1, 3).mean(axis=0))
            b = linear_to_srgb(c[by:by + BLOCK, bx:bx + BLOCK].reshape(-1, 3).mean(axis=0))
            des.append(de2000(a, b))
    des = np.array(des)
    print("pumpkin: preview vs Cycles CIEDE2000 over %d pigment blocks of %d x %d px: mean %.2f, "
          "95th percentile %.2f, max %.2f (target: mean %.0f)"
          % (len(des), BLOCK, BLOCK, des.mean(), np.percentile(des, 95), des.max(), TARGETS["pumpkin"]))
    return float(des.mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "native", "cli", "pencilvox"))
    ap.add_argument("--blender", default=os.path.join(REPO, ".venvs", "bpy-4.5", "bin", "python"),
                    help="passed to `pencilvox render --blender`")
    ap.add_argument("--samples", type=int, default=64)
    ap.add_argument("--looks", default="white,brown,washi")
    ap.add_argument("--work", default=os.path.join(REPO, "build", "colour_chart"))
    ap.add_argument("--swatch", type=int, default=make_chart.SWATCH, help="columns per swatch edge")
    ap.add_argument("--render-arg", action="append", default=[], help="extra `pencilvox render` argument")
    ap.add_argument("--pumpkin", action="store_true", help="measure the pumpkin instead of the chart")
    ap.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    ap.add_argument("--hold", default=None,
                    help="exit 1 when a figure passes these bounds, e.g. mean=3,max=6,chosen=5,hue=15 "
                         "(the test's, where a target is not met yet)")
    args = ap.parse_args()
    if not os.path.exists(args.blender):
        print("skipped: no Blender at %s (scripts/setup-blenders.sh makes .venvs/bpy-4.5)" % args.blender)
        return 77
    os.makedirs(args.work, exist_ok=True)
    if args.pumpkin:
        mean = pumpkin(args)
        return 1 if (args.check and mean > TARGETS["pumpkin"]) else 0

    doc, swatches = make_chart.build(swatch=args.swatch)
    sheet = doc["paper"]["size"]
    doc_path = os.path.join(args.work, "chart.json")
    with open(doc_path, "w") as f:
        json.dump(doc, f)
    vdb = os.path.join(args.work, "chart.vdb")
    run([args.cli, "-q", "draw", doc_path, "-o", vdb])
    tag = inputs_digest(args.cli, doc_path) + "_s%d" % args.samples + "".join("_" + a.strip("-") for a in args.render_arg)

    rows, results = [], {"samples": args.samples, "looks": {}}
    worst = {"mean": 0.0, "max": 0.0, "chosen": 0.0, "hue": 0.0}
    for look in args.looks.split(","):
        prev = os.path.join(args.work, "preview_%s.png" % look)
        run([args.cli, "-q", "preview", vdb, "-o", prev, "--paper", look])
        cyc = os.path.join(args.work, "cycles_%s_%s.png" % (look, tag))
        if not os.path.isfile(cyc):
            run([args.cli, "-q", "render", vdb, "-o", cyc, "--paper", look, "--samples", str(args.samples),
                 "--blender", args.blender] + args.render_arg)
        p, c = swatch_means(prev, swatches, sheet), swatch_means(cyc, swatches, sheet)
        des = [de2000(a, b) for a, b in zip(p, c)]
        entry = {"mean": float(np.mean(des)), "max": float(np.max(des)), "swatches": []}
        for s, a, b, d in zip(swatches, p, c, des):
            e = {"pencil": s["pencil"], "level": s["level"], "preview": [round(float(v), 4) for v in a],
                 "cycles": [round(float(v), 4) for v in b], "de2000": round(d, 2)}
            entry["swatches"].append(e)
        results["looks"][look] = entry
        worst["mean"], worst["max"] = max(worst["mean"], entry["mean"]), max(worst["max"], entry["max"])
        print("%s paper: preview vs Cycles CIEDE2000 mean %.2f, max %.2f" % (look, entry["mean"], entry["max"]))
        for e in entry["swatches"]:
            print("  %-6s %-9s preview %s  Cycles %s  dE %.2f"
                  % (e["pencil"], e["level"], _hex(e["preview"]), _hex(e["cycles"]), e["de2000"]))
        if look == "white":
            print("  the colour chosen against the burnished swatch, and the hue of lighter pressures:")
            for pencil in make_chart.PENCILS:
                chosen = np.array([int(make_chart.PENCILS[pencil]["color"][i:i + 2], 16) for i in (1, 3, 5)]) / 255.
                by_level = {e["level"]: e for e in entry["swatches"] if e["pencil"] == pencil}
                for renderer in ("preview", "cycles"):
                    burn = by_level["burnished"][renderer]
                    d = de2000(chosen, burn)
                    hues = {lv: hue_diff(hue_deg(by_level[lv][renderer]), hue_deg(burn)) for lv in ("light", "medium")}
                    worst["chosen"] = max(worst["chosen"], d)
                    worst["hue"] = max(worst["hue"], *hues.values())
                    results.setdefault("chosen", []).append(
                        {"pencil": pencil, "renderer": renderer, "de2000": round(d, 2),
                         "hue_light": round(hues["light"], 1), "hue_medium": round(hues["medium"], 1)})
                    print("    %-6s %-7s chosen %s, burnished %s: dE %.2f; hue light %+.1f deg, medium %+.1f deg"
                          % (pencil, renderer, make_chart.PENCILS[pencil]["color"], _hex(burn), d,
                             hues["light"], hues["medium"]))
    results["worst"] = worst
    with open(os.path.join(args.work, "colour_chart.json"), "w") as f:
        json.dump(results, f, indent=1)
    missed = [k for k in worst if worst[k] > TARGETS[k]]
    print("worst: mean %.2f (target %.0f), max %.2f (%.0f), chosen %.2f (%.0f), hue %.1f deg (%.0f)%s"
          % (worst["mean"], TARGETS["mean"], worst["max"], TARGETS["max"], worst["chosen"], TARGETS["chosen"],
             worst["hue"], TARGETS["hue"], "; missed: " + ", ".join(missed) if missed else "; all met"))
    if args.hold:
        bounds = {k: float(v) for k, v in (item.split("=") for item in args.hold.split(","))}
        broken = ["%s %.2f > %.2f" % (k, worst[k], b) for k, b in bounds.items() if worst[k] > b]
        print("held bounds %s: %s" % (args.hold, "broken: " + ", ".join(broken) if broken else "held"))
        if broken:
            return 1
    return 1 if (args.check and missed) else 0


def _hex(srgb):
    return "#" + "".join("%02x" % int(round(255 * min(max(v, 0.0), 1.0))) for v in srgb)


if __name__ == "__main__":
    sys.exit(main())
