#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Measures Cycles' response to the paper tint of each paper look and stores
it in data/paper_looks.json ("cycles_response"), which the add-on inverts so
that bare paper renders its look's color (core/transfer.tint_response_curve).

    build/native/cli/pencilvox draw ... (done here) ; then
    .venvs/bpy-4.5/bin/python scripts/calibrate-paper-looks.py [--samples 32]

For each look a blank table1-1 sheet (96 x 96 columns) is rendered with the
scan preset, the render options' default volume bounces, uncalibrated tint
colors PROBES (each channel one probe value), and the mean linear value of
its centre per channel is recorded: pairs (tint color, rendered value).
Why it is needed: the Kubelka-Munk R_inf that the preview shows is a diffuse
reflectance; Cycles renders the radiance that leaves the volume straight up,
which for a scattering medium is brighter (up to ~1.2x here).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "addon"))

PROBES = [(0.97, 0.92, 0.86), (0.80, 0.74, 0.68), (0.62, 0.56, 0.50), (0.44, 0.38, 0.32),
          (0.26, 0.20, 0.15), (0.11, 0.07, 0.04), (0.025, 0.012, 0.006)]
SHEET = 96
MARGIN = 12


def blank_canvas(cli, work):
    doc = os.path.join(work, "blank.json")
    with open(doc, "w") as f:
        json.dump({"format": "pencilvox.drawing/1", "seed": 1,
                   "paper": {"preset": "table1-1", "size": [SHEET, SHEET]},
                   "pencils": {}, "operations": []}, f)
    vdb = os.path.join(work, "blank.vdb")
    subprocess.run([cli, "-q", "draw", doc, "-o", vdb], check=True)
    return vdb


def render_probe(vdb, look, probe, samples, exr):
    import bpy
    import numpy as np
    from pencilvox import scene_setup, shading, volumes
    from pencilvox.core import facts
    bpy.ops.wm.read_factory_settings(use_empty=True)
    ob, info = volumes.import_canvas(vdb, paper=look, calibrated=False)
    shading.set_paper_color(ob.data.materials[0], probe)
    bounces = next(o["default"] for o in facts.load("render_options")["options"] if o["name"] == "volume-bounces")
    scene_setup.apply_preset(bpy.context.scene, ob, preset="scan", samples=samples,
                             resolution=(SHEET, SHEET), volume_bounces=bounces)
    scene = bpy.context.scene
    scene.render.image_settings.file_format = 'OPEN_EXR'
    scene.render.filepath = exr
    scene.render.use_file_extension = False
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(exr)
    px = np.array(img.pixels[:], dtype=np.float64).reshape(SHEET, SHEET, -1)[MARGIN:-MARGIN, MARGIN:-MARGIN, :3]
    return px.reshape(-1, 3).mean(axis=0)


def write_looks(path, data):
    """data/paper_looks.json in its own layout: one look per two lines."""
    out = ["{"]
    keys = [k for k in data if k != "looks"]
    for k in keys:
        if k == "about":
            out.append('  "about": [')
            out.append(",\n".join("    " + json.dumps(line) for line in data[k]))
            out.append("  ],")
        else:
            out.append("  %s: %s," % (json.dumps(k), json.dumps(data[k])))
    out.append('  "looks": [')
    rows = []
    for look in data["looks"]:
        head = {k: v for k, v in look.items() if k != "cycles_response"}
        text = "    " + json.dumps(head)[:-1]
        if "cycles_response" in look:
            text += ',\n     "cycles_response": ' + json.dumps(look["cycles_response"])
        rows.append(text + "}")
    out.append(",\n".join(rows))
    out.append("  ]")
    out.append("}")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=os.path.join(REPO, "build", "native", "cli", "pencilvox"))
    ap.add_argument("--samples", type=int, default=32)
    ap.add_argument("--looks", default=None, help="comma-separated; default all")
    ap.add_argument("--dry-run", action="store_true", help="print, do not write data/")
    args = ap.parse_args(argv)
    from pencilvox.core import facts
    path = facts.path("paper_looks")
    data = json.load(open(path))
    wanted = args.looks.split(",") if args.looks else [l["name"] for l in data["looks"]]
    with tempfile.TemporaryDirectory() as work:
        vdb = blank_canvas(args.cli, work)
        for look in data["looks"]:
            if look["name"] not in wanted:
                continue
            pairs = []
            for n, probe in enumerate(PROBES):
                got = render_probe(vdb, look["name"], probe, args.samples, os.path.join(work, "p%d.exr" % n))
                pairs += [[round(t, 4), round(float(g), 4)] for t, g in zip(probe, got)]
                print("%s: tint %s renders %s" % (look["name"], probe, [round(float(g), 4) for g in got]),
                      flush=True)
            look["cycles_response"] = sorted(pairs)
    if not args.dry_run:
        write_looks(path, data)
        print("wrote", path)


if __name__ == "__main__":
    main()
