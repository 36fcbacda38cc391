# SPDX-License-Identifier: GPL-3.0-or-later
"""Drawings made with Grease Pencil v2 (Blender 3.4) opened in v3 (4.3+).

Blender converts a v2 stroke on load: each point's radius becomes
``line_width * pressure / 2000`` object units (the datablock's pixel factor
is dropped) and its opacity the v2 point strength.  Read as v3.py reads
(width from the widest radius, pressure from opacity), a Pencilvox drawing
would come back with a width of ``line_width * max pressure / pixel_factor``
voxels and every pressure 1.  ``restore(ob, scene)`` undoes that once per
drawing, where the v2 values can be recovered:

- a stroke that was baked before is found in the scene's stroke ledger by its
  points: its operation gives the width and each point's pressure exactly;
- any other stroke keeps its shape: width from the widest point, pressure
  relative to it (exact for mouse and script strokes, whose pressure is 1).

The drawing is then marked (``MARK``) and left alone after.
"""
import json

import numpy as np

from ..core import gp_strokes as gs
from . import v3

MARK = "pencilvox_gp_v3"            # object property: strokes follow v3.py's convention


def _ledger_index(ledger_text):
    """{rounded sheet points: operation} of the ledger's operations."""
    index = {}
    for op in (json.loads(ledger_text).values() if ledger_text else ()):
        pts = op.get("points")
        if pts:
            index[tuple((p[0], p[1]) for p in pts)] = op
    return index


def _restored(op, xy, radius):
    """(width in voxels, pressure per point) of a converted stroke."""
    r_max = float(radius.max()) if len(radius) else 0.0
    if op is not None:
        # an eraser's width is its pat's long axis; its points carry their
        # pressures as a pencil's do (older documents: the stroke's pressure)
        width = 2.0 * float(op["axes"][0]) if op.get("tool") == "eraser" else float(op["width"])
        kept = [(p[0], p[1], p[2] if len(p) > 2 else float(op.get("pressure", 0.5)))
                for p in op["points"]]
        # merged points (gp_strokes.MIN_STEP) take the pressure of the nearest kept one
        out = []
        for x, y in xy:
            q = min(kept, key=lambda k: (k[0] - x) ** 2 + (k[1] - y) ** 2)
            out.append(q[2])
        return width, out
    if r_max <= 0.0:
        return 0.0, [1.0] * len(xy)
    return 2000.0 * r_max, (radius / r_max).tolist()


def restore(ob, scene, sheet, voxel_size_m, ledger_text, layer_matrix_tuple):
    """Bring a drawing converted from v2 to v3.py's convention; returns the
    number of strokes rewritten.  ``sheet``: a gp_strokes.Sheet;
    ``layer_matrix_tuple(layer)``: that layer's world matrix as a tuple."""
    if ob.get(MARK):
        return 0
    index = _ledger_index(ledger_text)
    n = 0
    for layer in ob.data.layers:
        tool = gs.TOOL_OF_LAYER.get(v3.layer_name(layer))
        m = layer_matrix_tuple(layer)
        scale = gs.xy_scale(m)
        for frame in layer.frames:
            d = frame.drawing
            if not len(d.strokes):
                continue
            offsets = np.zeros(len(d.curve_offsets), np.int32)
            d.curve_offsets.foreach_get("value", offsets)
            total = int(offsets[-1])
            pos = v3.attribute_values(d.attributes, "position", "vector", total, 3, 0.0).reshape(-1, 3)
            radius = v3.attribute_values(d.attributes, "radius", "value", total, 1, v3.DEFAULT_RADIUS)
            opacity = v3.attribute_values(d.attributes, "opacity", "value", total, 1, v3.DEFAULT_OPACITY)
            new_r, new_o = radius.copy(), opacity.copy()
            for i in range(len(offsets) - 1):
                a, b = int(offsets[i]), int(offsets[i + 1])
                co = pos[a:b].tolist()
                op = None
                if tool is not None:
                    probe = gs.StrokeIn(tool, co, [1.0] * len(co), 1.0, 0, 1.0, m, "?")
                    # rounded as operations are (+ 0.0: no -0.0)
                    key = tuple((round(x, gs.COORD_DIGITS) + 0.0, round(y, gs.COORD_DIGITS) + 0.0)
                                for x, y, _p in gs.sheet_points(probe, sheet))
                    op = index.get(key)
                xy = [sheet.to_voxels(gs.transform(m, c)) for c in co]
                width, pressure = _restored(op, xy, radius[a:b])
                new_r[a:b] = width * voxel_size_m / 2.0 / scale if scale > 0 else v3.DEFAULT_RADIUS
                new_o[a:b] = np.clip(np.asarray(pressure, np.float32) * opacity[a:b], 0.0, 1.0)
                n += 1
            for name, values in (("radius", new_r), ("opacity", new_o)):
                v3.ensure_attribute(d, name, 'FLOAT', 'POINT', 0.0, 0, 1).data.foreach_set("value", values)
    ob[MARK] = True
    return n
