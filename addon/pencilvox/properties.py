# SPDX-License-Identifier: GPL-3.0-or-later
"""Scene settings of the add-on (bpy.types.Scene.pencilvox)."""
import math

import bpy

from .core import framing, transfer

PAPER_ITEMS = [(key,) + transfer.PAPER_LABELS[key] for key in transfer.PAPER_PRESETS]
PRESET_ITEMS = [
    ("scan", "Scan", "Top-down orthographic camera, scanner-like light (45 degrees)"),
    ("raking", "Raking light", "Top-down orthographic camera, grazing sun (10 degrees) shows the relief"),
]


class PencilvoxSettings(bpy.types.PropertyGroup):
    paper: bpy.props.EnumProperty(name="Paper", items=PAPER_ITEMS, default=transfer.DEFAULT_PAPER,
                                  description="Paper color of newly imported canvases")
    paper_density: bpy.props.FloatProperty(
        name="Paper density", min=0.0, soft_max=50.0, default=transfer.SOLID_DENSITY,
        description="Scattering optical depth of one solid paper voxel "
                    "(Solid Density of the Pencilvox Paper node group)")
    pigment_strength: bpy.props.FloatProperty(
        name="Pigment strength", min=0.0, soft_max=10.0, default=1.0,
        description="Multiplier on the Kubelka-Munk K and S of the pigment")
    preset: bpy.props.EnumProperty(name="Preset", items=PRESET_ITEMS, default="scan")
    sun_azimuth: bpy.props.FloatProperty(
        name="Sun azimuth", subtype='ANGLE', default=math.radians(framing.DEFAULT_SUN_AZIMUTH_DEG),
        description="Direction the light comes from, counter-clockwise from +X")
    samples: bpy.props.IntProperty(name="Samples", min=1, soft_max=1024, default=16)
    resolution_x: bpy.props.IntProperty(
        name="Width", min=1, max=framing.MAX_SIDE, default=framing.DEFAULT_WIDTH,
        description="Image width in pixels; the height follows the sheet's aspect ratio")
