# SPDX-License-Identifier: GPL-3.0-or-later
"""A stand-in Pencilvox canvas written with pyopenvdb, following docs/FILE_FORMAT.md.

Used by the Blender tests when no solver CLI is given (``--cli``), and handy to
try the add-on without a native build::

    /usr/bin/python3 blender_tests/standin_canvas.py -o standin.vdb [--seed 3]

The paper is a random net of fibers (cylinders along the machine direction x
with a local spread, partial-coverage densities, accumulated and clamped) plus
talc disks in the space the pulp leaves free, like ARCHITECTURE 4.1 but far cruder.
A short band of quinacridone-rose pigment lies on top so the pigment shader has
something to show.  Needs only numpy and pyopenvdb (no bpy).

The file is format 2 (one ``paper`` grid, pulp + talc in steps of 1/256 with
each voxel's solid class kept, as native/io/render_paper.h) unless
``file_format=1`` asks for format 1's ``pulp``, ``talc`` and ``density``, which
readers still accept.

Difference from the solver's files that pyopenvdb cannot avoid: Python floats
become *double* metadata (the format says float); readers get a Python float
either way.
"""
import argparse
import json
import math
import os
import sys

import numpy as np

FORMAT_NAME = "pencilvox.vdb"
FORMAT_VERSION = 2
FORMAT = "%s/%d" % (FORMAT_NAME, FORMAT_VERSION)
RENDER_PAPER_STEPS = 256.0   # native/io/render_paper.h
FORMAT_GRIDS = {1: ("pulp", "talc", "pigment", "density"), 2: ("paper", "pigment")}
PIGMENT_DATA_GRIDS = ("pigment_k", "pigment_s", "pigment_soluble", "pigment_binder")
QUINACRIDONE_ROSE_K = (0.22, 1.47, 0.57)
QUINACRIDONE_ROSE_S = (0.05, 0.003, 0.03)


def _fibers(pulp, rng, count, depth):
    nx, ny, nz = pulp.shape
    for _ in range(count):
        length = rng.uniform(50.0, 110.0)
        radius = rng.uniform(1.0, 2.2)
        angle = rng.normal(0.0, math.radians(25.0))
        strength = rng.uniform(0.25, 0.6)
        cx, cy = rng.uniform(0, nx), rng.uniform(0, ny)
        cz = rng.uniform(min(radius * 0.5, depth / 2.0), max(depth - radius * 0.5, depth / 2.0))
        dx, dy = math.cos(angle), math.sin(angle)
        tilt = rng.normal(0.0, 0.01)
        p0 = np.array([cx - dx * length / 2, cy - dy * length / 2, cz - tilt * length / 2])
        p1 = np.array([cx + dx * length / 2, cy + dy * length / 2, cz + tilt * length / 2])
        lo = np.floor(np.minimum(p0, p1) - radius - 1).astype(int)
        hi = np.ceil(np.maximum(p0, p1) + radius + 1).astype(int)
        lo = np.maximum(lo, 0)
        hi = np.minimum(hi, [nx, ny, nz])
        if np.any(hi <= lo):
            continue
        # Voxel centres at index + 0.5 (voxel i covers [i, i + 1)).
        gx, gy, gz = np.meshgrid(
            np.arange(lo[0], hi[0]) + 0.5,
            np.arange(lo[1], hi[1]) + 0.5,
            np.arange(lo[2], hi[2]) + 0.5,
            indexing="ij",
        )
        pts = np.stack([gx, gy, gz], axis=-1)
        seg = p1 - p0
        t = np.clip(((pts - p0) @ seg) / float(seg @ seg), 0.0, 1.0)
        dist = np.linalg.norm(pts - (p0 + t[..., None] * seg), axis=-1)
        # Constriction: the radius wobbles along the fiber.
        phase = rng.uniform(0, 2 * math.pi)
        r_local = radius * (1.0 + 0.3 * np.sin(t * length / 6.0 + phase))
        cover = np.clip(r_local + 0.5 - dist, 0.0, 1.0)
        pulp[lo[0]:hi[0], lo[1]:hi[1], lo[2]:hi[2]] += strength * cover
    np.clip(pulp, 0.0, 1.0, out=pulp)


def _talc(talc, pulp, rng, count, depth):
    nx, ny, nz = talc.shape
    for _ in range(count):
        radius = rng.uniform(2.0, 7.0)
        thick = rng.uniform(0.8, 2.0)
        strength = rng.uniform(0.2, 0.5)
        cx, cy = rng.uniform(0, nx), rng.uniform(0, ny)
        cz = rng.uniform(0.5, depth - 0.5)
        x0, x1 = max(int(cx - radius - 1), 0), min(int(cx + radius + 2), nx)
        y0, y1 = max(int(cy - radius - 1), 0), min(int(cy + radius + 2), ny)
        z0, z1 = max(int(cz - thick - 1), 0), min(int(cz + thick + 2), nz)
        if x1 <= x0 or y1 <= y0 or z1 <= z0:
            continue
        gx, gy, gz = np.meshgrid(
            np.arange(x0, x1) + 0.5, np.arange(y0, y1) + 0.5, np.arange(z0, z1) + 0.5,
            indexing="ij")
        rr = np.hypot(gx - cx, gy - cy)
        cover = np.clip(radius + 0.5 - rr, 0, 1) * np.clip(thick / 2 + 0.5 - np.abs(gz - cz), 0, 1)
        talc[x0:x1, y0:y1, z0:z1] += strength * cover
    # (L - P) U P: talc only fills what the pulp leaves free.
    np.minimum(talc, 1.0 - pulp, out=talc)
    np.clip(talc, 0.0, 1.0, out=talc)


def km_from_srgb(hex_color, scattering=1.0):
    """(K, S) per unit amount of an sRGB pencil color, as the solver's ``color`` pencils:
    K / S = (1 - R)^2 / (2 R) on linear reflectance."""
    rgb = [int(hex_color.lstrip("#")[i:i + 2], 16) / 255.0 for i in (0, 2, 4)]
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgb]
    lin = [min(max(c, 0.001), 0.999) for c in lin]
    return (tuple(scattering * (1 - r) ** 2 / (2 * r) for r in lin), (scattering,) * 3)


def render_paper(paper, pigment, threshold):
    """Format 2's stored paper: ``paper`` (pulp + talc) rounded to 1/256, moved
    one step back where the rounding would change the voxel's solid class
    (paper + pigment >= threshold), as native/io/render_paper.h."""
    paper = paper.astype(np.float32)
    step = np.float32(1.0 / RENDER_PAPER_STEPS)
    q = (np.round(paper * np.float32(RENDER_PAPER_STEPS)) * step).astype(np.float32)
    solid = paper + pigment >= np.float32(threshold)
    flipped = (q + pigment >= np.float32(threshold)) != solid
    q[flipped & solid] += step
    q[flipped & ~solid] -= step
    return q


def make_canvas(size=(256, 192), depth=6, headroom=2, voxel_size_mm=0.02, seed=3,
                pigment=True, pigment_k=QUINACRIDONE_ROSE_K, pigment_s=QUINACRIDONE_ROSE_S,
                band=None, solid_threshold=0.5, file_format=FORMAT_VERSION):
    """Return (grids dict of numpy arrays, metadata dict) for a stand-in canvas.

    The arrays hold both formats' paper grids (``paper``; ``pulp``, ``talc``,
    ``density``); the metadata names ``file_format``'s version.

    ``band``: (x0, x1, y0, y1) voxel bounds of the pigment patch (default: a
    band across the sheet at a third of its height).
    """
    nx, ny = size
    nz = depth + headroom
    rng = np.random.default_rng(seed)
    pulp = np.zeros((nx, ny, nz), np.float32)
    talc = np.zeros((nx, ny, nz), np.float32)
    area = nx * ny
    # Dense enough that light does not shine through (like the solver: ~0.85
    # occupancy inside, ~0.5 in the top layer).
    _fibers(pulp, rng, count=max(1, int(area * depth / 200)), depth=depth)
    _talc(talc, pulp, rng, count=max(1, int(area / 60)), depth=depth)
    pulp[:, :, depth:] = 0.0  # the paper occupies 0 <= k < depth
    talc[:, :, depth:] = 0.0
    amount = np.zeros((nx, ny, nz), np.float32)
    if pigment:
        # A band across the sheet lying on the paper's top surface (+1 layer).
        solid = (pulp + talc) >= 0.5
        kk = np.arange(nz)[None, None, :]
        top = np.where(solid.any(axis=2), nz - 1 - np.argmax(solid[:, :, ::-1], axis=2), -1)
        x0, x1, y0, y1 = band or (nx // 8, nx - nx // 8, ny // 3, ny // 3 + max(ny // 6, 1))
        band = np.zeros((nx, ny), bool)
        band[x0:x1, y0:y1] = True
        layer = (kk >= top[..., None] + 0) & (kk <= top[..., None] + 1) & band[..., None]
        free = np.clip(1.0 - pulp - talc, 0.0, 1.0)
        amount = np.where(layer, free * rng.uniform(0.5, 1.0, free.shape), 0).astype(np.float32)
    pk = amount[..., None] * np.array(pigment_k, np.float32)
    ps = amount[..., None] * np.array(pigment_s, np.float32)
    density = np.clip(pulp + talc + amount, 0.0, 1.0)
    document = {
        "format": "pencilvox.drawing/1",
        "seed": seed,
        "paper": {"preset": "standin", "size": [nx, ny], "depth": depth,
                  "voxel_size_mm": voxel_size_mm},
        "pencils": {},
        "operations": [],
    }
    metadata = {
        "pencilvox_format": "%s/%d" % (FORMAT_NAME, file_format),
        "pencilvox_size_x": int(nx),
        "pencilvox_size_y": int(ny),
        "pencilvox_size_z": int(nz),
        "pencilvox_paper_depth": int(depth),
        "pencilvox_voxel_size_mm": float(voxel_size_mm),
        "pencilvox_solid_threshold": float(solid_threshold),
        "pencilvox_document": json.dumps(document),
        "pencilvox_applied_operations": 0,
    }
    grids = {"pulp": pulp, "talc": talc, "pigment": amount, "density": density,
             "paper": render_paper(pulp + talc, amount, solid_threshold),
             "pigment_k": pk.astype(np.float32), "pigment_s": ps.astype(np.float32),
             # A dry pencil with a medium binder: solubility 0, binder 0.5 per unit.
             "pigment_soluble": np.zeros_like(amount), "pigment_binder": (0.5 * amount).astype(np.float32)}
    return grids, metadata


def openvdb_module():
    """OpenVDB's Python module: ``pyopenvdb`` (Debian's, in Blender 3.4) or
    ``openvdb`` (the name Blender 4+ ships it under, in PyPI's bpy too)."""
    try:
        import pyopenvdb as vdb
    except ImportError:
        import openvdb as vdb
    return vdb


def write_canvas(path, **kwargs):
    """Write a stand-in canvas to ``path`` (via a temporary name + rename)."""
    vdb = openvdb_module()

    arrays, metadata = make_canvas(**kwargs)
    vs_m = metadata["pencilvox_voxel_size_mm"] / 1000.0
    xform = vdb.createLinearTransform(voxelSize=vs_m)
    grids = []
    version = kwargs.get("file_format", FORMAT_VERSION)
    for name in FORMAT_GRIDS[version] + PIGMENT_DATA_GRIDS:
        arr = arrays[name]
        grid = vdb.Vec3SGrid() if arr.ndim == 4 else vdb.FloatGrid()
        tol = (0.0, 0.0, 0.0) if arr.ndim == 4 else 0.0
        grid.copyFromArray(arr, ijk=(0, 0, 0), tolerance=tol)
        grid.name = name
        grid.transform = xform
        grid.gridClass = vdb.GridClass.FOG_VOLUME
        grids.append(grid)
    tmp = "%s.tmp-%d" % (path, os.getpid())
    vdb.write(tmp, grids=grids, metadata=metadata)
    os.replace(tmp, path)
    return metadata


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--size", default="256x192", help="WxH voxels")
    ap.add_argument("--depth", type=int, default=6)
    ap.add_argument("--voxel-size-mm", type=float, default=0.02)
    ap.add_argument("--no-pigment", action="store_true")
    ap.add_argument("--format", type=int, choices=sorted(FORMAT_GRIDS), default=FORMAT_VERSION,
                    help="file format version (1: pulp, talc, density)")
    a = ap.parse_args(argv)
    w, h = (int(v) for v in a.size.lower().split("x"))
    write_canvas(a.output, size=(w, h), depth=a.depth, voxel_size_mm=a.voxel_size_mm,
                 seed=a.seed, pigment=not a.no_pigment, file_format=a.format)
    print("wrote", a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
