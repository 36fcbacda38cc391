# SPDX-License-Identifier: GPL-3.0-or-later
"""The Grease Pencil API of the running Blender, behind one small interface.

Blender 4.3 rewrote Grease Pencil (v3): new data (layers, frames, drawings
with attribute arrays), new object type and mode names.  ``v2.py`` speaks
the legacy API (Blender 3.4 to 4.2), ``v3.py`` the new one; both offer the
same functions, and the rest of the add-on calls only these.  The bpy-free
logic (core/gp_strokes.py) takes plain data from either.

The interface, each function in both modules:
    OBJECT_TYPE, PAINT_MODE     object type and draw-mode names
    new_data(name)              a new Grease Pencil datablock
    is_data(idb)                is an ID this API's Grease Pencil data?
    setup_data(gpd, pixel_factor)   world-space thickness (v2) / nothing (v3)
    get_layer(gpd, name), new_layer(gpd, name), remove_layer(gpd, layer)
    layer_name(layer), active_layer(gpd), set_active_layer(gpd, layer)
    layer_matrix(ob, layer)     world matrix of the layer's points
    stroke_count(layer)         strokes of the layer's current frame
    read_strokes(ob, layer)     [RawStroke] of that frame
    write_strokes(ob, layer, strokes, clear=False)   [NewStroke] appended
    clear_strokes(layer)        removes the strokes of the layer's current frame
    ensure_frame(layer, number) the frame strokes are drawn on
"""
import bpy

from .types import NewStroke, RawStroke  # noqa: F401  (part of the interface)

if bpy.app.version >= (4, 3, 0):
    from . import v3 as api
else:
    from . import v2 as api

VERSION = api.VERSION
