# SPDX-License-Identifier: GPL-3.0-or-later
"""Plain stroke data crossing the Grease Pencil adapters (no bpy)."""
from typing import NamedTuple, Sequence


class RawStroke(NamedTuple):
    """A stroke as read: what core/gp_strokes.StrokeIn needs but the matrix and pencil.

    ``line_width + line_change`` times ``pixel_factor / 1000`` is the stroke's
    diameter in the Grease Pencil object's units (gp_strokes.stroke_width_m)."""
    co: Sequence            # [(x, y, z)] in the object's space
    pressure: Sequence      # [0..1] per point
    line_width: float
    line_change: float
    pixel_factor: float
    material_index: int
    # Vertex colours (RGBA, linear; A: how much it replaces the material's colour),
    # as Blender's SVG import colours its strokes: the points' mean, and the fill's.
    vertex_color: Sequence = (0.0, 0.0, 0.0, 0.0)
    fill_color: Sequence = (0.0, 0.0, 0.0, 0.0)


class NewStroke(NamedTuple):
    """A stroke to write: points in the object's space, a width in world metres."""
    co: Sequence
    pressure: Sequence
    width_m: float
    material_index: int
