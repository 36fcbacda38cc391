#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Cross-sections of a pencil patch: how the fixing operators (ARCHITECTURE
4.3, the paper's figure 8) leave pigment on the paper. Draws a patch of 16
overlapping strokes on the `small` sheet with the native module, writes x-z
slices of it (air dark, pulp grey, talc blue, pigment red) as one PNG, and
prints the patch's coverage and pore structure:

- coverage: share of the patch's columns that hold pigment;
- pores: share of the voxels between the paper's own surface and a column's
  highest pigment voxel that hold no pigment and are not solid (air under
  pigment: the overhangs attach leaves; drop fills a column from its top up,
  so it leaves none), and the share of the columns with pigment that have
  such a pore;
- mean height: amount-weighted mean height of the pigment above the paper's
  own surface, in voxels (negative: in the top solid voxel's free space);
- mean pigment: pigment amount per column with pigment.

    /usr/bin/python3 scripts/fixing-cross-sections.py --label after

writes docs/images/fixing-after.png. Needs numpy and PIL (python3-pil); the
module comes from PENCILVOX_MODULE_DIR, else build/native/python.
"""
import argparse
import json
import os
import sys

import numpy as np
from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.environ.get("PENCILVOX_MODULE_DIR", os.path.join(ROOT, "build", "native", "python")))
import _pencilvox  # noqa: E402

X0, X1, Y0, Y1 = 24, 232, 64, 128  # the patch's inside, clear of the strokes' ends and sides
SX0, SX1 = 60, 188                  # x range of the cross-sections
SLICES = (84, 96, 108)              # y of the cross-sections
SCALE = 5                           # pixels per voxel edge
AIR, PULP, TALC, PIGMENT = (np.array(c, float) for c in ((20, 24, 40), (235, 232, 222), (120, 170, 235), (200, 30, 40)))


def document(pressure):
    ops = [{"tool": "pencil", "pencil": "red", "width": 8, "pressure": pressure,
            "points": [[20, 60 + 4.5 * n], [236, 62 + 4.5 * n]]} for n in range(16)]
    return {"format": "pencilvox.drawing/1", "seed": 3, "paper": {"preset": "small"},
            "pencils": {"red": {"color": "#c0282d", "hardness": 0.3}}, "operations": ops}


def figures(d):
    pulp, talc = d.pulp, d.talc
    pigment = d.pigment()
    nz = pigment.shape[2]
    paper = np.zeros(pigment.shape, np.float32)
    paper[:, :, :pulp.shape[2]] = pulp + talc
    occupancy = paper + pigment
    solid = occupancy >= d.solid_threshold
    ks = np.arange(nz)
    # The paper's own height field, before any pigment: 1 + its highest solid voxel.
    paper_solid = paper >= d.solid_threshold
    h0 = np.where(paper_solid.any(2), nz - np.argmax(paper_solid[:, :, ::-1], axis=2), 0)
    has = pigment > 0
    top = np.where(has.any(2), nz - 1 - np.argmax(has[:, :, ::-1], axis=2), -1)  # highest pigment voxel
    win = (slice(X0, X1), slice(Y0, Y1))
    h0, top, solid, pig = h0[win], top[win], solid[win], pigment[win]
    drawn = top >= 0
    between = (ks[None, None, :] >= h0[:, :, None]) & (ks[None, None, :] < top[:, :, None])
    pore = between & ~solid & (pig <= 0)
    above = ks[None, None, :] + 0.5 - h0[:, :, None]
    return {"coverage": float(drawn.mean()),
            "pores": float(pore.sum() / max(1, between.sum())),
            "columns_with_pores": float(pore.any(2)[drawn].mean()),
            "mean_height": float((pig * above).sum() / pig.sum()),
            "mean_pigment": float(pig.sum(2)[drawn].mean()),
            "total_pigment": float(pig.sum())}


def cross_sections(d):
    pulp, talc = d.pulp, d.talc
    pigment = d.pigment()
    nz = pigment.shape[2]
    rows = []
    for y in SLICES:
        p = np.zeros((SX1 - SX0, nz)), np.zeros((SX1 - SX0, nz))
        p[0][:, :pulp.shape[2]] = pulp[SX0:SX1, y]
        p[1][:, :talc.shape[2]] = talc[SX0:SX1, y]
        g = pigment[SX0:SX1, y]
        air = np.clip(1 - p[0] - p[1], 0, 1)
        paper = air[..., None] * AIR + p[0][..., None] * PULP + p[1][..., None] * TALC
        # Pigment over the paper by the square root of its amount, so that the
        # thin layers a stroke leaves (a few tenths of a voxel) show.
        w = np.sqrt(np.clip(g, 0, 1))[..., None]
        rgb = paper * (1 - w) + PIGMENT * w
        img = np.clip(rgb, 0, 255).astype(np.uint8).transpose(1, 0, 2)[::-1]  # rows: z from the top down
        rows.append(np.repeat(np.repeat(img, SCALE, 0), SCALE, 1))
        rows.append(np.full((SCALE * 2, rows[-1].shape[1], 3), 255, np.uint8))
    return np.concatenate(rows[:-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--label", default="after", help="names the image docs/images/fixing-LABEL.png")
    ap.add_argument("--pressure", type=float, default=0.6)
    ap.add_argument("--out-dir", default=os.path.join(ROOT, "docs", "images"))
    args = ap.parse_args()
    d = _pencilvox.draw(json.dumps(document(args.pressure)))
    os.makedirs(args.out_dir, exist_ok=True)
    path = os.path.join(args.out_dir, "fixing-%s.png" % args.label)
    Image.fromarray(cross_sections(d)).save(path)
    print(json.dumps({"label": args.label, "pressure": args.pressure, "image": os.path.relpath(path, ROOT),
                      **{k: round(v, 4) for k, v in figures(d).items()}}))


if __name__ == "__main__":
    main()
