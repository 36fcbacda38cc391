# SPDX-License-Identifier: GPL-3.0-or-later
"""Legacy Grease Pencil (v2: Blender 3.4 to 4.2) behind the adapter interface.

A stroke's thickness is ``line_width`` (pixels) per stroke, scaled by the
datablock's ``pixel_factor`` in world-space thickness mode; the layer adds
``line_change``; each point has its tablet ``pressure``.
"""
import bpy
import numpy as np

from ..core import gp_strokes as gs
from .layers import active_layer, get_layer, new_layer, remove_layer, set_active_layer  # noqa: F401
from .types import RawStroke

VERSION = "v2"
OBJECT_TYPE = 'GPENCIL'
PAINT_MODE = 'PAINT_GPENCIL'


def new_data(name):
    return bpy.data.grease_pencils.new(name)


def is_data(idb):
    return isinstance(idb, bpy.types.GreasePencil)


def setup_data(gpd, pixel_factor):
    gpd.stroke_thickness_space = 'WORLDSPACE'
    gpd.pixel_factor = pixel_factor


def layer_name(layer):
    return layer.info


def layer_matrix(ob, layer):
    return ob.matrix_world @ layer.matrix_layer


def _current_frame(layer):
    if not layer.frames:
        return None
    return layer.active_frame or layer.frames[0]


def ensure_frame(layer, number):
    return _current_frame(layer) or layer.frames.new(number)


def stroke_count(layer):
    frame = _current_frame(layer)
    return len(frame.strokes) if frame is not None else 0


def read_strokes(ob, layer):
    frame = _current_frame(layer)
    if frame is None:
        return []
    out = []
    for st in frame.strokes:
        n = len(st.points)
        co = np.empty(3 * n, np.float32)
        pr = np.empty(n, np.float32)
        vc = np.zeros(4 * n, np.float32)
        if n:
            st.points.foreach_get("co", co)
            st.points.foreach_get("pressure", pr)
            st.points.foreach_get("vertex_color", vc)
        mean = tuple(float(c) for c in vc.reshape(-1, 4).mean(axis=0)) if n else (0.0, 0.0, 0.0, 0.0)
        out.append(RawStroke(co.reshape(-1, 3).tolist(), pr.tolist(), st.line_width,
                             layer.line_change, ob.data.pixel_factor, st.material_index,
                             mean, tuple(st.vertex_color_fill)))
    return out


def clear_strokes(layer):
    frame = _current_frame(layer)
    if frame is not None:
        frame.clear()


def write_strokes(ob, layer, strokes, clear=False):
    if clear:
        clear_strokes(layer)
    frame = ensure_frame(layer, bpy.context.scene.frame_current)
    px = ob.data.pixel_factor / 1000.0 * gs.xy_scale(layer_matrix(ob, layer))
    for s in strokes:
        if not len(s.co):
            continue
        st = frame.strokes.new()
        st.points.add(len(s.co))
        st.points.foreach_set("co", [c for p in s.co for c in p])
        st.points.foreach_set("pressure", [float(p) for p in s.pressure])
        st.line_width = max(1, int(round(s.width_m / px))) if px > 0 else 1
        st.material_index = s.material_index
