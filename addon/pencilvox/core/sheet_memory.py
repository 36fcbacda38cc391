# SPDX-License-Identifier: GPL-3.0-or-later
"""What a blank sheet costs to bake, in the panel's words.  No bpy.

The figure is the native memory guard's own estimate (core/memory_estimate.h,
through ``_pencilvox.estimate_memory``) of baking the sheet with no strokes:
its paper, the paper generator's scratch and the file's export. The sheet
presets' tooltips and the Paper panel show it, so that an artist sees what
an A4 sheet asks of the machine before baking one."""
import json

from . import drawing_doc

_CACHE = {}


def blank_bake_bytes(pv, preset, size, depth, voxel_size_mm):
    """Bytes a bake of this blank sheet adds at its peak, or None without the
    native module or for a sheet the document refuses."""
    if pv is None:
        return None
    key = (preset, tuple(int(v) for v in size), int(depth), round(float(voxel_size_mm), 6))
    if key not in _CACHE:
        try:
            paper = drawing_doc.paper_dict(preset, size, depth, voxel_size_mm)
            doc = {"format": drawing_doc.FORMAT, "paper": paper}
            _CACHE[key] = pv.estimate_memory(json.dumps(doc), export_pigment=False)["peak"]
        except ValueError:
            _CACHE[key] = None
    return _CACHE[key]


def in_words(nbytes):
    """'2.7 GiB', '412 MiB'."""
    if nbytes >= 2 ** 30:
        return "%.1f GiB" % (nbytes / 2 ** 30)
    return "%d MiB" % max(1, round(nbytes / 2 ** 20))


def preset_tooltip(pv, name, size, description):
    """A sheet preset's tooltip: what it is, the sheet it sets and its blank bake's memory."""
    voxel = drawing_doc.PRESET_VOXEL_SIZES[name]
    text = "%s. Sets the sheet to %d x %d voxels of %g mm" % (description, size[0], size[1], voxel)
    need = blank_bake_bytes(pv, name, size, drawing_doc.SHEET_FIELDS["depth"]["default"], voxel)
    if need is not None:
        text += "; a blank bake needs about %s" % in_words(need)
    return text
