# SPDX-License-Identifier: GPL-3.0-or-later
"""The "Pencilvox" tab of the 3D View sidebar.

Pencilvox       draw on the sheet, tool buttons, Bake / Preview / Render, status
  Paper         preset, size, depth, seed, voxel size
    Fibers and Talc   the preset's primitives, overridable
  Pencils       the palette
  Tools         pencil, water and eraser settings for new strokes; fills: hatch or leave out
  Layers        each Grease Pencil layer's tool (gp_strokes.layer_tool's rule)
  Canvas        import a .vdb, shading, render preset
"""
import bpy

from . import bake, drawing, native
from .core import sheet_memory, viewport
from .core import gp_strokes as gs
from .gpencil import api as gp


def _wrapped(col, text, context, icon='NONE'):
    """Labels of a long line, wrapped to the sidebar's width (the icon on the first)."""
    import textwrap
    scale = context.preferences.system.ui_scale
    width = context.region.width if context.region is not None else 300
    chars = max(16, int((width - (24 if icon != 'NONE' else 0)) / (6.5 * scale)) - 2)
    for i, line in enumerate(textwrap.wrap(text, chars)):
        col.label(text=line, icon=icon if i == 0 else 'NONE')


# The sidebar's fixed texts, each short enough for its default width (the UI
# test measures them there; longer messages go through _wrapped).
TEXT = {
    "start": ("Set the paper and pencils,", "then draw."),
    "no_pencil_yet": ("Draw on the Sheet adds", "Red and Blue."),
    "no_pencil": ("Add a pencil (+)", "to draw with."),
    "width": (("Brush Radius = full stroke", "width, in voxels") if gp.VERSION == "v2"
              else ("Stroke width (voxels) is", "twice the point radius")),
    "paper_color": "Paper color",
}


def _lines(layout, key, icon='INFO'):
    col = layout.column(align=True)
    for i, line in enumerate(TEXT[key]):
        col.label(text=line, icon=icon if i == 0 else 'BLANK1')


def skip_lines(skipped):
    """One line per reason: "3 strokes skipped: layer 'Guides' is set to Ignore"."""
    return [m for m in gs.skip_message(skipped).split("; ") if m]


class _Panel:
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Pencilvox"


# How often the main panel was drawn: the UI test learns from it that the
# sidebar shows the Pencilvox tab (Blender 3.4 has no API for the active tab).
DRAWN = {"main": 0}


class PENCILVOX_PT_main(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_main"
    bl_label = "Pencilvox"

    def draw(self, context):
        DRAWN["main"] += 1
        layout = self.layout
        scene = context.scene
        s = scene.pencilvox
        ob = drawing.find_drawing(scene)
        if ob is None:
            col = layout.column()
            col.scale_y = 1.4
            col.operator("pencilvox.new_drawing", text="Draw on the Sheet", icon='GREASEPENCIL')
            _lines(layout, "start")
        else:
            layer = gp.active_layer(ob.data)
            active = gp.layer_name(layer) if layer is not None else ""
            row = layout.row(align=True)
            for tool, icon in (("pencil", 'GREASEPENCIL'), ("water", 'MOD_FLUIDSIM'),
                               ("eraser", 'BRUSH_DATA')):
                row.operator("pencilvox.use_tool", text=tool.title(), icon=icon,
                             depress=active == gs.LAYER_NAMES[tool]).tool = tool
            total, skipped = drawing.stroke_summary(scene)
            row = layout.row()
            row.label(text="%d strokes, %d baked" % (total, s.bake.baked_strokes), icon='STROKE')
            row.operator("pencilvox.clear_strokes", text="", icon='TRASH')
            for line in skip_lines(skipped):     # never a stroke dropped silently
                layout.label(text=line, icon='ERROR')
            if s.bake.base_document:
                row = layout.row()
                row.label(text="Imported strokes come first", icon='IMPORT')
                row.operator("pencilvox.clear_imported", text="", icon='X')
        if s.bake.is_baking or bake.running_job() is not None:
            col = layout.column(align=True)
            col.prop(s.bake, "progress", text="Baking", slider=True)
            col.operator("pencilvox.bake_cancel", text="Cancel (Esc)", icon='CANCEL')
        else:
            col = layout.column()
            col.scale_y = 1.5
            col.operator("pencilvox.bake", text="Bake", icon='RENDER_STILL')
        row = layout.row(align=True)
        row.operator("pencilvox.preview", text="Preview", icon='IMAGE_DATA')
        row.operator("pencilvox.render", text="Render", icon='RENDER_ANIMATION')
        if bake.canvas_missing(scene):
            box = layout.box()
            box.label(text="The canvas cache is missing", icon='ERROR')
            box.operator("pencilvox.restore_canvas", icon='FILE_REFRESH')
        if s.bake.status:
            _wrapped(layout.column(align=True), s.bake.status, context)


class PENCILVOX_PT_paper(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_paper"
    bl_label = "Paper"
    bl_parent_id = "PENCILVOX_PT_main"

    def draw(self, context):
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        sh = context.scene.pencilvox.sheet
        layout.prop(sh, "preset")
        col = layout.column(align=True)
        col.prop(sh, "size_x", text="Voxels X")
        col.prop(sh, "size_y", text="Y")
        layout.prop(sh, "voxel_size_mm", text="Voxel size")
        row = layout.row()
        row.alignment = 'RIGHT'
        row.label(text="%.1f x %.1f mm" % (sh.size_x * sh.voxel_size_mm, sh.size_y * sh.voxel_size_mm))
        need = sheet_memory.blank_bake_bytes(native(), sh.preset, (sh.size_x, sh.size_y), sh.depth, sh.voxel_size_mm)
        if need is not None:
            row = layout.row()
            row.alignment = 'RIGHT'
            row.label(text="Blank sheet: about %s to bake" % sheet_memory.in_words(need), icon='MEMORY')
        line = viewport.too_big_line(sh.size_x, sh.size_y, sh.depth)
        if line:
            _wrapped(layout.column(align=True), line, context)
        layout.prop(sh, "depth")
        layout.prop(sh, "seed")
        # Full width: the looks' names do not fit the split layout's value column.
        col = layout.column(align=True)
        col.use_property_split = False
        col.label(text=TEXT["paper_color"])
        col.prop(context.scene.pencilvox, "paper", text="")


class PENCILVOX_PT_paper_fibers(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_paper_fibers"
    bl_label = "Fibers and Talc"
    bl_parent_id = "PENCILVOX_PT_paper"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        from .core import drawing_doc as dd
        layout = self.layout
        layout.use_property_split = True
        layout.use_property_decorate = False
        sh = context.scene.pencilvox.sheet
        layout.prop(sh, "custom_fibers")
        col = layout.column(align=True)
        col.active = sh.custom_fibers
        for f in dd.FIBER_FIELDS:
            col.prop(sh.fibers, f[0])
        layout.prop(sh, "custom_talc")
        col = layout.column(align=True)
        col.active = sh.custom_talc
        for f in dd.TALC_FIELDS:
            col.prop(sh.talc, f[0])


class PENCILVOX_UL_pencils(bpy.types.UIList):
    def draw_item(self, context, layout, data, item, icon, active_data, active_propname, index=0):
        row = layout.row(align=True)
        if item.color_mode == 'COLOR':
            sub = row.row()
            sub.ui_units_x = 1.2
            sub.prop(item, "color", text="")
        else:
            row.label(text="", icon='SHADING_TEXTURE')
        row.prop(item, "name", text="", emboss=False)
        if item.water_soluble > 0.0:
            row.label(text="", icon='MOD_FLUIDSIM')


class PENCILVOX_PT_pencils(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_pencils"
    bl_label = "Pencils"
    bl_parent_id = "PENCILVOX_PT_main"

    def draw(self, context):
        layout = self.layout
        s = context.scene.pencilvox
        row = layout.row()
        row.template_list("PENCILVOX_UL_pencils", "", s, "pencils", s, "active_pencil", rows=3)
        col = row.column(align=True)
        col.operator("pencilvox.pencil_add", text="", icon='ADD')
        col.operator("pencilvox.pencil_remove", text="", icon='REMOVE')
        if not (0 <= s.active_pencil < len(s.pencils)):
            # Draw on the Sheet makes the default palette when there is none.
            _lines(layout, "no_pencil" if drawing.find_drawing(context.scene) is not None
                   else "no_pencil_yet")
            return
        p = s.pencils[s.active_pencil]
        col = layout.column()
        col.use_property_split = True
        col.use_property_decorate = False
        col.prop(p, "color_mode")
        if p.color_mode == 'KS':
            col.prop(p, "k")
            col.prop(p, "s")
        else:
            col.prop(p, "color" if p.color_mode == 'COLOR' else "pigment")
        col.prop(p, "hardness", slider=True)
        col.prop(p, "binder", slider=True)
        col.prop(p, "water_soluble", text="Solubility", slider=True)   # "Water solubility" is cut


class PENCILVOX_PT_tools(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_tools"
    bl_label = "Tools"
    bl_parent_id = "PENCILVOX_PT_main"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        s = context.scene.pencilvox
        _lines(layout, "width")
        lw = drawing.line_width_voxels(context.scene)
        if lw is not None and abs(lw - 1.0) > 1e-4:
            # The voxel size changed under strokes: they keep their mm (drawing.sheet_changed).
            _wrapped(layout.column(align=True), "Line width 1 is now %.3g voxels (the strokes keep "
                     "their size in mm)" % lw, context, icon='ERROR')
        for title, icon, tool, extra in (
                ("Pencil", 'GREASEPENCIL', s.pencil_tool, ("fills", "hatch_spacing", "hatch_angle_deg")),
                ("Water", 'MOD_FLUIDSIM', s.water_tool, ("water", "thickness", "speed", "kernel_length")),
                ("Eraser", 'BRUSH_DATA', s.eraser_tool, ("softness", "aspect", "angle_deg"))):
            box = layout.box()
            box.label(text=title, icon=icon)
            col = box.column(align=True)
            col.use_property_split = True
            col.use_property_decorate = False
            col.prop(tool, "use_pressure")
            if tool.use_pressure:
                col.prop(tool, "pressure_factor")
            else:
                col.prop(tool, "pressure")
            for name in extra:
                col.prop(tool, name)


class PENCILVOX_PT_layers(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_layers"
    bl_label = "Layers"
    bl_parent_id = "PENCILVOX_PT_main"
    bl_options = {'DEFAULT_CLOSED'}

    @classmethod
    def poll(cls, context):
        return drawing.find_drawing(context.scene) is not None

    def draw(self, context):
        layout = self.layout
        scene = context.scene
        ob = drawing.find_drawing(scene)
        entries = scene.pencilvox.layer_tools
        missing = False
        for layer in ob.data.layers:
            name = gp.layer_name(layer)
            if name in gs.RESERVED_LAYERS:
                continue
            row = layout.row()
            row.label(text="%s (%d)" % (name, gp.stroke_count(layer)))
            entry = entries.get(name)
            tool, _reason = gs.layer_tool(name, entry.tool if entry is not None else "AUTO")
            if entry is None:
                missing = True
                row.label(text="Auto: %s" % tool.title())
            else:
                sub = row.row()
                sub.prop(entry, "tool", text="")
                if entry.tool == 'AUTO':
                    sub.label(text=tool.title())
        if missing:
            layout.operator("pencilvox.sync_layers", icon='FILE_REFRESH')
        _wrapped(layout.column(align=True), gs.LAYER_RULE + ".", context)


class PENCILVOX_PT_canvas(_Panel, bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_canvas"
    bl_label = "Canvas"
    bl_parent_id = "PENCILVOX_PT_main"
    bl_options = {'DEFAULT_CLOSED'}

    def draw(self, context):
        layout = self.layout
        settings = context.scene.pencilvox
        layout.operator("pencilvox.import_vdb", icon='IMPORT')
        layout.operator("pencilvox.reload_vdb", icon='FILE_REFRESH')
        col = layout.column(align=True)
        col.prop(settings, "paper_density")
        col.prop(settings, "pigment_strength")
        col = layout.column(align=True)
        col.prop(settings, "preset")
        col.prop(settings, "sun_azimuth")
        col.prop(settings, "samples")
        col.prop(settings, "resolution_x")
        from . import scene_setup
        row = layout.row()
        if scene_setup.oidn_available():
            row.prop(settings, "denoise")
        else:
            row.enabled = False
            row.prop(settings, "denoise", text="Denoise (no OpenImageDenoise here)")
        layout.operator("pencilvox.setup_render", icon='SCENE')


CLASSES = [PENCILVOX_PT_main, PENCILVOX_PT_paper, PENCILVOX_PT_paper_fibers, PENCILVOX_UL_pencils,
           PENCILVOX_PT_pencils, PENCILVOX_PT_tools, PENCILVOX_PT_layers, PENCILVOX_PT_canvas]
