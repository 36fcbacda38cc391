# SPDX-License-Identifier: GPL-3.0-or-later
"""Monte Carlo noise and paper grain of denoised and raw Cycles renders (issue 10).

    python3 examples/pumpkin/make_pumpkin.py
    build/native/cli/pencilvox draw examples/pumpkin/pumpkin.json -o /tmp/pumpkin.vdb
    nice .venvs/bpy-4.5/bin/python scripts/measure-denoise.py --vdb /tmp/pumpkin.vdb

Renders go through the batch entry point (addon/pencilvox/batch_render.py,
called as ``PYTHON batch_render.py ARGS`` with this interpreter, one at a
time) to linear half-float EXRs in --work (kept: a rerun renders only what is
missing, so the 256-sample reference is paid once), scan preset, 800 x 600,
``--smooth 0`` (the post-filter is applied here, in numpy, when asked for).

Measures, on the luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of the linear
image (Standard view: pixel = reflectance):

* paper mask: pixels whose footprint on the sheet (3.1 x 3.1 columns at
  800 x 600) holds no pigment in any voxel of the canvas's ``pigment`` grid,
  with a margin of MARGIN_PX pixels to the nearest pigment and to the sheet's
  edges.  It is made from the canvas, not from a render, so every render is
  judged on the same pixels.
* noise = std over the mask of (render(seed 1) - render(seed 2)) / sqrt(2).
* grain = variance over the mask of Y - G_sigma * Y (Gaussian blur,
  sigma = GRAIN_SIGMA_PX): the high-frequency energy; "kept" = grain of the
  seed-1 render / grain of the 256-sample reference.  For raw renders this
  includes their noise; the noise-free grain of a pair is the covariance of
  the two high-passes (printed as "grain (cov)"), the reference's estimate
  of the converged grain as well.

Prints one table and the targets: denoised 8 samples noise < raw 64 samples
noise; denoised grain >= 80 % of the 256-sample reference's.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
BATCH = os.path.join(REPO, "addon", "pencilvox", "batch_render.py")
sys.path.insert(0, os.path.join(REPO, "addon"))

MARGIN_PX = 8
GRAIN_SIGMA_PX = 2.0
GRAIN_TARGET = 0.80


def render(work, vdb, resolution, samples, denoise, seed, prefilter="ACCURATE", extra=()):
    tag = "s%d_%s_seed%d%s" % (samples, ("dn-" + prefilter.lower()) if denoise else "raw", seed,
                               "".join("_" + e.strip("-") for e in extra))
    out = os.path.join(work, tag + ".exr")
    meta = out + ".json"
    if os.path.isfile(out) and os.path.isfile(meta):
        return out, json.load(open(meta))
    cmd = [sys.executable, BATCH, "--vdb", vdb, "-o", out, "--resolution", resolution,
           "--samples", str(samples), "--seed", str(seed), "--smooth", "0",
           "--denoise-prefilter", prefilter] + ([] if denoise else ["--no-denoise"]) + list(extra)
    print("rendering %s ..." % tag, flush=True)
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.time() - t0
    if p.returncode != 0 or not os.path.isfile(out):
        sys.stdout.write(p.stdout[-3000:])
        raise SystemExit("render %s failed (exit %d)" % (tag, p.returncode))
    lines = [l for l in p.stdout.splitlines() if l.startswith("pencilvox-render:")]
    info = {"tag": tag, "wall_s": round(dt, 1), "log": lines}
    json.dump(info, open(meta, "w"), indent=1)
    print("  %.0f s wall" % dt, flush=True)
    return out, info


def load_linear(path):
    """(H, W, 3) float array, row 0 = bottom of the image (Blender's order)."""
    import bpy
    import numpy as np
    img = bpy.data.images.load(path, check_existing=False)
    try:
        w, h = img.size
        px = np.empty(w * h * 4, np.float32)
        img.pixels.foreach_get(px)
    finally:
        bpy.data.images.remove(img)
    return px.reshape(h, w, 4)[:, :, :3].astype(np.float64)


def luminance(rgb):
    return rgb @ [0.2126, 0.7152, 0.0722]


def _openvdb():
    try:
        import pyopenvdb as vdb
        return vdb
    except ImportError:
        pass
    from pencilvox import volumes
    volumes.ensure_openvdb_module()
    import pyopenvdb as vdb
    return vdb


def paper_mask(vdb_path, width, height, margin=MARGIN_PX):
    """Boolean (H, W) mask, row 0 = bottom: pixels with no pigment within ``margin`` px."""
    import numpy as np
    from pencilvox.core import canvas_info
    vdb = _openvdb()
    info = canvas_info.read_canvas_info(vdb_path)
    sx, sy, sz = info.size_x, info.size_y, info.size_z
    grid = vdb.read(vdb_path, "pigment")
    dense = np.zeros((sx, sy, sz), np.float32)
    grid.copyToArray(dense, ijk=(0, 0, 0))
    pig = (dense > 0).any(axis=2)                       # (x, y): any pigment in the column
    del dense
    # Scan camera (core/framing.scan_camera): ortho_scale = sheet width, sensor
    # fit AUTO (the wider image side spans it), image centred on the sheet.
    scale = sx / float(max(width, height))              # voxels per pixel
    cx, cy = sx / 2.0, sy / 2.0
    # Integral image of "pigment or outside the sheet" over columns.
    pad = int(math.ceil(max(width, height) * scale))
    blocked = np.ones((sx + 2 * pad, sy + 2 * pad), np.int64)
    blocked[pad:pad + sx, pad:pad + sy] = pig
    ii = np.zeros((blocked.shape[0] + 1, blocked.shape[1] + 1), np.int64)
    ii[1:, 1:] = blocked.cumsum(0).cumsum(1)
    px = np.arange(width)
    py = np.arange(height)
    x0 = np.floor(cx + (px - margin - width / 2.0) * scale).astype(int) + pad
    x1 = np.ceil(cx + (px + 1 + margin - width / 2.0) * scale).astype(int) + pad
    y0 = np.floor(cy + (py - margin - height / 2.0) * scale).astype(int) + pad
    y1 = np.ceil(cy + (py + 1 + margin - height / 2.0) * scale).astype(int) + pad
    x0, x1 = np.clip(x0, 0, blocked.shape[0]), np.clip(x1, 0, blocked.shape[0])
    y0, y1 = np.clip(y0, 0, blocked.shape[1]), np.clip(y1, 0, blocked.shape[1])
    X0, Y0 = np.meshgrid(x0, y0)
    X1, Y1 = np.meshgrid(x1, y1)
    count = ii[X1, Y1] - ii[X0, Y1] - ii[X1, Y0] + ii[X0, Y0]
    return count == 0                                   # (H, W), row 0 = y low = image bottom


def highpass(y, sigma=GRAIN_SIGMA_PX):
    from pencilvox.core import postfilter
    return y - postfilter.blur(y[:, :, None], sigma)[:, :, 0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vdb", default="/tmp/pumpkin.vdb")
    ap.add_argument("--work", default="/tmp/pencilvox-denoise")
    ap.add_argument("--resolution", default="800x600")
    ap.add_argument("--prefilter", default="ACCURATE", choices=("ACCURATE", "FAST", "NONE"),
                    help="OIDN prefilter of the denoised renders")
    ap.add_argument("--reference-samples", type=int, default=256)
    ap.add_argument("--tuning", action="store_true",
                    help="also seed-1 denoised renders with the other prefilters and at 32 "
                         "samples (grain only: one seed each)")
    ap.add_argument("--no-reference", action="store_true",
                    help="skip the 256-sample reference (grain from the 64-sample covariance)")
    a = ap.parse_args(sys.argv[1:])
    import numpy as np
    from pencilvox.core import framing, postfilter
    os.makedirs(a.work, exist_ok=True)
    w, h = framing.parse_resolution(a.resolution)
    import bpy
    print("Blender %s, %s, %s" % (bpy.app.version_string, a.vdb, a.resolution), flush=True)

    plan = [("8 denoised", 8, True), ("8 raw", 8, False), ("64 raw", 64, False)]
    files = {}
    for label, n, dn in plan:
        files[label] = [render(a.work, a.vdb, a.resolution, n, dn, seed, a.prefilter)
                        for seed in (1, 2)]
    if not a.no_reference:
        files["%d raw" % a.reference_samples] = [
            render(a.work, a.vdb, a.resolution, a.reference_samples, False, 1)]

    if a.tuning:
        for pf in ("FAST", "NONE"):
            if pf != a.prefilter:
                files["8 denoised %s" % pf] = [render(a.work, a.vdb, a.resolution, 8, True, 1, pf)]
        files["32 denoised"] = [render(a.work, a.vdb, a.resolution, 32, True, 1, a.prefilter)]

    mask = paper_mask(a.vdb, w, h)
    if not mask.any():
        raise SystemExit("the paper mask is empty")
    ys = {k: [luminance(load_linear(p)) for p, _ in v] for k, v in files.items()}
    # 3.4's path: the raw 8-sample render through core/postfilter.py; and the
    # post-filter on top of the denoiser (what batch_render skips by default).
    from pencilvox.core import canvas_info
    ci = canvas_info.read_canvas_info(a.vdb)
    sigma = postfilter.sigma_pixels(postfilter.SMOOTH_VOXELS, ci.size_x, ci.size_y, w, h)
    if sigma > 0:
        for k in ("8 raw", "8 denoised"):
            ys[k + " + postfilter"] = [postfilter.blur(y[:, :, None], sigma)[:, :, 0]
                                       for y in ys[k]]
    print("paper mask: %d of %d pixels (%.1f %%), margin %d px; paper Y mean %.3f"
          % (mask.sum(), mask.size, 100.0 * mask.mean(), MARGIN_PX, ys["64 raw"][0][mask].mean()))
    ppv = postfilter.pixels_per_voxel(ci.size_x, ci.size_y, w, h)
    if sigma <= 0:
        print("post-filter: sigma %.2f px at %.2f px per voxel < %.1f px: a no-op here"
              % (postfilter.SMOOTH_VOXELS * ppv, ppv, postfilter.MIN_SIGMA_PX))
    else:
        print("post-filter: sigma %.2f px (%.2f px per voxel)" % (sigma, ppv))
    hp = {k: [highpass(y) for y in v] for k, v in ys.items()}
    ref_key = None if a.no_reference else "%d raw" % a.reference_samples
    ref_grain = hp[ref_key][0][mask].var() if ref_key else None
    conv = float(np.mean(hp["64 raw"][0][mask] * hp["64 raw"][1][mask]))   # noise-free estimate
    print("%-20s %9s %11s %9s %11s %9s" % ("render", "noise", "grain", "kept", "grain(cov)",
                                           "time"))
    rows = {}
    for k in ys:
        v = ys[k]
        noise = float(np.std((v[0] - v[1])[mask]) / math.sqrt(2)) if len(v) == 2 else float("nan")
        g = float(hp[k][0][mask].var())
        gcov = float(np.mean(hp[k][0][mask] * hp[k][1][mask])) if len(v) == 2 else float("nan")
        kept = g / ref_grain if ref_grain else float("nan")
        base = k.replace(" + postfilter", "")
        t = files[base][0][1].get("wall_s", float("nan")) if base in files else float("nan")
        rows[k] = dict(noise=noise, grain=g, kept=kept, grain_cov=gcov, wall_s=t)
        print("%-20s %9.5f %11.3e %8.1f%% %11.3e %8.0fs" % (k, noise, g, 100 * kept, gcov, t))
    print("converged grain estimate (cov of the 64-sample pair's high-passes): %.3e" % conv)
    if ref_grain:
        print("reference grain / converged estimate: %.2f (the rest is the reference's own noise)"
              % (ref_grain / conv))
    d, r64 = rows["8 denoised"], rows["64 raw"]
    print("target 1: noise(8 denoised) %.5f < noise(64 raw) %.5f: %s"
          % (d["noise"], r64["noise"], "met" if d["noise"] < r64["noise"] else "MISSED"))
    if ref_grain:
        print("target 2: grain kept (8 denoised) %.1f %% >= %.0f %%: %s"
              % (100 * d["kept"], 100 * GRAIN_TARGET,
                 "met" if d["kept"] >= GRAIN_TARGET else "MISSED"))
    print("denoised grain vs converged estimate: %.1f %%" % (100 * d["grain"] / conv))
    json.dump(rows, open(os.path.join(a.work, "figures-%s.json" % a.prefilter.lower()), "w"),
              indent=1)


if __name__ == "__main__":
    main()
