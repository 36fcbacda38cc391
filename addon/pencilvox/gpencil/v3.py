# SPDX-License-Identifier: GPL-3.0-or-later
"""Grease Pencil v3 (Blender 4.3 and later) behind the adapter interface.

A frame holds a drawing: curves with point attributes ``position``,
``radius`` (object units, the brush's size times its pressure curve) and
``opacity`` (the brush's strength times the tablet pressure), a curve
attribute ``material_index``, and ``curve_offsets`` where each stroke's
points start.  There is no pressure attribute: a point's pressure is read
from its opacity, and the stroke's width (the document's full-pressure
width) from its widest point.  The layer's ``radius_offset`` adds to every
radius.  Strokes written here get radius = width / 2 and opacity = pressure,
so they read back as they were written.

Blender 4.3 to 4.5 keep the legacy data in ``bpy.data.grease_pencils`` and
the new in ``grease_pencils_v3`` (type ``GreasePencilv3``); 5.0 names the
new ones ``grease_pencils`` (type ``GreasePencil``).
"""
import bpy
import numpy as np

from ..core import gp_strokes as gs
from .layers import active_layer, get_layer, new_layer, remove_layer, set_active_layer  # noqa: F401
from .types import RawStroke

VERSION = "v3"
OBJECT_TYPE = 'GREASEPENCIL'
PAINT_MODE = 'PAINT_GREASE_PENCIL'
DATA_TYPE = getattr(bpy.types, "GreasePencilv3", None) or bpy.types.GreasePencil
DEFAULT_RADIUS = 0.01        # what Blender reads where a drawing has no radius attribute
DEFAULT_OPACITY = 1.0
# point attributes a written stroke sets: name -> (type, foreach key, default)
_POINT_ATTRIBUTES = {"position": ('FLOAT_VECTOR', "vector", 0.0),
                     "radius": ('FLOAT', "value", DEFAULT_RADIUS),
                     "opacity": ('FLOAT', "value", DEFAULT_OPACITY)}


def _collection():
    # (not ``getattr(...) or ...``: an empty collection is false)
    return bpy.data.grease_pencils_v3 if hasattr(bpy.data, "grease_pencils_v3") else bpy.data.grease_pencils


def new_data(name):
    return _collection().new(name)


def is_data(idb):
    return isinstance(idb, DATA_TYPE)


def setup_data(gpd, pixel_factor):
    """v3 thickness is a radius in object units: nothing to set."""


def layer_name(layer):
    return layer.name


def layer_matrix(ob, layer):
    if layer.parent is not None:
        parent = layer.parent.matrix_world
        if layer.parent_bone and layer.parent.type == 'ARMATURE':
            bone = layer.parent.pose.bones.get(layer.parent_bone)
            if bone is not None:
                parent = parent @ bone.matrix
        return parent @ layer.matrix_parent_inverse @ layer.matrix_local
    return ob.matrix_world @ layer.matrix_local


def _current_frame(layer):
    frame = layer.current_frame()
    if frame is None and len(layer.frames):
        frame = layer.frames[0]
    return frame


def ensure_frame(layer, number):
    return _current_frame(layer) or layer.frames.new(number)


def _drawing(layer):
    frame = _current_frame(layer)
    return frame.drawing if frame is not None else None


def stroke_count(layer):
    d = _drawing(layer)
    return len(d.strokes) if d is not None else 0


def attribute_values(attributes, name, key, size, width, default, dtype=np.float32):
    """An attribute's values, or ``default`` where the drawing lacks it."""
    a = np.full(size * width, default, dtype)
    attr = attributes.get(name)
    if attr is not None and size:
        attr.data.foreach_get(key, a)
    return a


def read_strokes(ob, layer):
    d = _drawing(layer)
    if d is None or not len(d.strokes):
        return []
    offsets = np.zeros(len(d.curve_offsets), np.int32)
    d.curve_offsets.foreach_get("value", offsets)
    n = int(offsets[-1])
    pos = attribute_values(d.attributes, "position", "vector", n, 3, 0.0).reshape(-1, 3)
    radius = attribute_values(d.attributes, "radius", "value", n, 1, DEFAULT_RADIUS)
    opacity = attribute_values(d.attributes, "opacity", "value", n, 1, DEFAULT_OPACITY)
    mats = attribute_values(d.attributes, "material_index", "value", len(offsets) - 1, 1, 0, np.int32)
    vcol = attribute_values(d.attributes, "vertex_color", "color", n, 4, 0.0).reshape(-1, 4)
    fcol = attribute_values(d.attributes, "fill_color", "color", len(offsets) - 1, 4, 0.0).reshape(-1, 4)
    offset = float(layer.radius_offset)
    out = []
    for i in range(len(offsets) - 1):
        a, b = int(offsets[i]), int(offsets[i + 1])
        r = float(radius[a:b].max()) if b > a else 0.0
        # line_width + line_change, at pixel factor 1: the diameter in millimetres
        # of object units (gp_strokes.stroke_width_m divides by 1000).
        out.append(RawStroke(pos[a:b].tolist(), np.clip(opacity[a:b], 0.0, 1.0).tolist(),
                             2000.0 * r, 2000.0 * offset, 1.0, int(mats[i]),
                             tuple(float(c) for c in vcol[a:b].mean(axis=0)) if b > a else (0.0,) * 4,
                             tuple(float(c) for c in fcol[i])))
    return out


def ensure_attribute(d, name, data_type, domain, default, old_size, width):
    """The attribute ``name``, created with Blender's default for existing elements."""
    attr = d.attributes.get(name)
    if attr is None:
        attr = d.attributes.new(name, data_type, domain)
        if old_size and default:
            key = "vector" if width == 3 else "value"
            attr.data.foreach_set(key, np.full(old_size * width, default, np.float32))
    return attr


def _set_tail(attr, key, width, old_size, values, dtype):
    total = len(attr.data)
    a = np.empty(total * width, dtype)
    if total:
        attr.data.foreach_get(key, a)
    a[old_size * width:] = np.asarray(values, dtype).ravel()
    attr.data.foreach_set(key, a)


def clear_strokes(layer):
    d = _drawing(layer)
    if d is not None and len(d.strokes):
        d.remove_strokes()


def write_strokes(ob, layer, strokes, clear=False):
    if clear:
        clear_strokes(layer)
    d = ensure_frame(layer, bpy.context.scene.frame_current).drawing
    strokes = [s for s in strokes if len(s.co)]
    if not strokes:
        return
    old_curves = len(d.strokes)
    old_points = len(d.attributes["position"].data) if old_curves else 0
    scale = gs.xy_scale(layer_matrix(ob, layer))
    for name, (data_type, _key, default) in _POINT_ATTRIBUTES.items():
        ensure_attribute(d, name, data_type, 'POINT', default, old_points, 3 if name == "position" else 1)
    ensure_attribute(d, "material_index", 'INT', 'CURVE', 0, old_curves, 1)
    d.add_strokes([len(s.co) for s in strokes])
    radius = [s.width_m / 2.0 / scale if scale > 0 else DEFAULT_RADIUS for s in strokes]
    _set_tail(d.attributes["position"], "vector", 3, old_points,
              [c for s in strokes for c in s.co], np.float32)
    _set_tail(d.attributes["radius"], "value", 1, old_points,
              [r for s, r in zip(strokes, radius) for _ in s.co], np.float32)
    _set_tail(d.attributes["opacity"], "value", 1, old_points,
              [min(1.0, max(0.0, float(p))) for s in strokes for p in s.pressure], np.float32)
    _set_tail(d.attributes["material_index"], "value", 1, old_curves,
              [s.material_index for s in strokes], np.int32)
    d.tag_positions_changed()
