# SPDX-License-Identifier: GPL-3.0-or-later
"""Operators of the drawing: create it, pick a tool, the palette, and the
drawing document's import / export (File menu).

The operators of the Grease Pencil drawing and its .json document are here,
those of the canvas in operators.py (its docstring has the rule); failures
are reported through reporting.py."""
import json
import os

import bpy
from bpy_extras.io_utils import ExportHelper, ImportHelper

from . import drawing, native
from .core import drawing_doc as dd
from .core import gp_strokes as gs
from .gpencil import api as gp
from .reporting import OperatorFailure, fail_on, reports_failure


def _view3d(context):
    screen = context.window.screen if context.window else None
    if screen is None:
        return None, None
    for area in screen.areas:
        if area.type == 'VIEW_3D':
            region = next((r for r in area.regions if r.type == 'WINDOW'), None)
            return area, region
    return None, None


def frame_sheet(context):
    """Top orthographic view on the sheet, clipping fit for a few-mm sheet."""
    area, region = _view3d(context)
    if area is None:
        return
    space = area.spaces.active
    s = context.scene.pencilvox.sheet
    size = max(s.size_x, s.size_y) * s.voxel_size_mm / 1000.0
    space.clip_start = size / 1000.0
    space.clip_end = size * 1000.0
    space.shading.type = 'SOLID'
    space.shading.color_type = 'TEXTURE'      # the baked sheet (preview texture) under the strokes
    space.shading.light = 'FLAT'              # ... in the preview's own colors
    r3d = space.region_3d
    with context.temp_override(area=area, region=region):
        bpy.ops.view3d.view_axis(type='TOP')
    import mathutils
    sx, sy = s.size_x * s.voxel_size_mm / 1000.0, s.size_y * s.voxel_size_mm / 1000.0
    m = drawing.sheet_matrix(context.scene)
    centre = mathutils.Matrix(m) @ mathutils.Vector((sx / 2, sy / 2, 0.0))
    r3d.view_location = centre
    r3d.view_distance = size * 1.2
    r3d.view_perspective = 'ORTHO'


class PENCILVOX_OT_new_drawing(bpy.types.Operator):
    """Create the Grease Pencil drawing on the sheet (layers Pencil, Water, Eraser; one material per pencil) and start drawing"""
    bl_idname = "pencilvox.new_drawing"
    bl_label = "Draw on the Sheet"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        if context.mode != 'OBJECT' and context.active_object is not None:
            bpy.ops.object.mode_set(mode='OBJECT')
        ob = drawing.create_drawing(context)
        for other in context.view_layer.objects:
            other.select_set(False)
        ob.select_set(True)
        context.view_layer.objects.active = ob
        return {'FINISHED'}

    def invoke(self, context, event):
        result = self.execute(context)
        enter_draw_mode(context)
        return result


def enter_draw_mode(context):
    """What Draw on the Sheet does after creating the drawing (its invoke; in
    background mode Blender calls execute() only): the view on the sheet,
    Grease Pencil's draw mode, the Pencil tool."""
    frame_sheet(context)
    bpy.ops.object.mode_set(mode=gp.PAINT_MODE)
    use_tool(context, "pencil")


def use_tool(context, tool):
    scene = context.scene
    ob = drawing.find_drawing(scene)
    if ob is None:
        return None
    layer = gp.get_layer(ob.data, gs.LAYER_NAMES[tool])
    if layer is None:
        return None
    gp.set_active_layer(ob.data, layer)
    if tool == "pencil":
        drawing.select_active_pencil(scene)
    else:
        drawing.select_tool_material(ob, tool)
    return layer


class PENCILVOX_OT_use_tool(bpy.types.Operator):
    """Draw with this tool: makes its layer (and material) active"""
    bl_idname = "pencilvox.use_tool"
    bl_label = "Use Tool"
    bl_options = {'REGISTER', 'UNDO'}

    tool: bpy.props.EnumProperty(items=[(t, t.title(), "") for t in gs.TOOLS])

    @classmethod
    def poll(cls, context):
        return drawing.find_drawing(context.scene) is not None

    @reports_failure
    def execute(self, context):
        if use_tool(context, self.tool) is None:
            raise OperatorFailure("The drawing has no %s layer" % gs.LAYER_NAMES[self.tool])
        return {'FINISHED'}


class PENCILVOX_OT_pencil_add(bpy.types.Operator):
    """Add a pencil to the palette"""
    bl_idname = "pencilvox.pencil_add"
    bl_label = "Add Pencil"
    bl_options = {'REGISTER', 'UNDO'}

    def execute(self, context):
        s = context.scene.pencilvox
        drawing.new_pencil(context.scene, "Pencil")
        s.active_pencil = len(s.pencils) - 1      # its update selects the pencil's material
        return {'FINISHED'}


class PENCILVOX_OT_pencil_remove(bpy.types.Operator):
    """Remove the active pencil from the palette (strokes drawn with it keep its material and bake as it was)"""
    bl_idname = "pencilvox.pencil_remove"
    bl_label = "Remove Pencil"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        s = context.scene.pencilvox
        return 0 <= s.active_pencil < len(s.pencils)

    def execute(self, context):
        drawing.remove_pencil(context.scene, context.scene.pencilvox.active_pencil)
        return {'FINISHED'}


def apply_document(context, doc):
    """Sidebar settings, palette and imported operations from a document."""
    scene = context.scene
    s = scene.pencilvox
    paper = doc.get("paper", {})
    ps = dd.paper_settings(paper)
    sh = s.sheet
    sh.preset = ps["preset"]
    sh.size_x, sh.size_y = ps["size"]
    sh.depth = ps["depth"]
    sh.voxel_size_mm = ps["voxel_size_mm"]
    sh.seed = int(doc.get("seed", 1))
    sh.custom_fibers = ps["fibers"] is not None
    for k, v in (ps["fibers"] or {}).items():
        setattr(sh.fibers, k, v)
    sh.custom_talc = ps["talc"] is not None
    for k, v in (ps["talc"] or {}).items():
        setattr(sh.talc, k, v)
    for name, definition in doc.get("pencils", {}).items():
        p = s.pencils.get(name) or drawing.new_pencil(scene, name)
        if "color" in definition:
            p.color_mode = 'COLOR'
            p.color = dd.hex_srgb(definition["color"])
        elif "pigment" in definition:
            p.color_mode = 'PIGMENT'
            p.pigment = definition["pigment"]
        elif "k" in definition and "s" in definition:
            p.color_mode = 'KS'
            p.k = definition["k"]
            p.s = definition["s"]
        p.hardness = definition.get("hardness", 0.5)
        p.binder = definition.get("binder", 0.5)
        p.water_soluble = definition.get("water_soluble", 0.0)
    s.bake.base_document = json.dumps({"paper": paper, "pencils": doc.get("pencils", {}),
                                       "operations": doc.get("operations", [])},
                                      separators=(",", ":"))
    drawing.show_imported(context, doc)


class PENCILVOX_OT_import_document(bpy.types.Operator, ImportHelper):
    """Import a Pencilvox drawing document (.json): paper, palette and strokes (shown on the drawing's Imported layer)"""
    bl_idname = "pencilvox.import_document"
    bl_label = "Import Pencilvox Drawing"
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = ".json"
    filter_glob: bpy.props.StringProperty(default="*.json", options={'HIDDEN'})

    @reports_failure
    def execute(self, context):
        with fail_on(OSError, ValueError,
                     message=lambda exc: "%s: %s" % (os.path.basename(self.filepath), exc)):
            with open(self.filepath, encoding="utf-8") as f:
                text = f.read()
            doc = json.loads(text)
            pv = native()
            if pv is not None:
                pv.validate_document(text)
            elif not isinstance(doc, dict) or doc.get("format") != dd.FORMAT:
                raise ValueError("format: not a %s document" % dd.FORMAT)
        apply_document(context, doc)
        self.report({'INFO'}, "Imported %d operations from %s"
                    % (len(doc.get("operations", [])), os.path.basename(self.filepath)))
        return {'FINISHED'}


class PENCILVOX_OT_export_document(bpy.types.Operator, ExportHelper):
    """Export the drawing as a Pencilvox document (.json) for the CLI (`pencilvox draw`) and batch renders"""
    bl_idname = "pencilvox.export_document"
    bl_label = "Export Pencilvox Drawing"

    filename_ext = ".json"
    filter_glob: bpy.props.StringProperty(default="*.json", options={'HIDDEN'})

    @reports_failure
    def execute(self, context):
        with fail_on(OSError, ValueError):
            doc, _ledger = drawing.build_document(context.scene)
            text = json.dumps(doc, indent=1, allow_nan=False)
            tmp = self.filepath + ".tmp-%d" % os.getpid()
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(text + "\n")
            os.replace(tmp, self.filepath)
        self.report({'INFO'}, "Exported %d operations to %s"
                    % (len(doc["operations"]), os.path.basename(self.filepath)))
        return {'FINISHED'}


class PENCILVOX_OT_clear_imported(bpy.types.Operator):
    """Forget the imported document's operations (and its Imported layer); the Grease Pencil strokes stay"""
    bl_idname = "pencilvox.clear_imported"
    bl_label = "Clear Imported Strokes"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return bool(context.scene.pencilvox.bake.base_document)

    def execute(self, context):
        s = context.scene.pencilvox
        n = len(json.loads(s.bake.base_document).get("operations", []))
        s.bake.base_document = ""
        ob = drawing.find_drawing(context.scene)
        layer = gp.get_layer(ob.data, gs.IMPORTED_LAYER) if ob is not None else None
        if layer is not None:
            gp.remove_layer(ob.data, layer)
        self.report({'INFO'}, "Cleared %d imported operations" % n)
        return {'FINISHED'}


class PENCILVOX_OT_clear_strokes(bpy.types.Operator):
    """Remove every stroke of the Pencil, Water and Eraser layers: the next bake draws the blank sheet (and the imported document's operations, if any)"""
    bl_idname = "pencilvox.clear_strokes"
    bl_label = "Clear Strokes"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return drawing.find_drawing(context.scene) is not None

    def invoke(self, context, event):
        return context.window_manager.invoke_confirm(self, event)

    def execute(self, context):
        ob = drawing.find_drawing(context.scene)
        n = sum(drawing.stroke_counts(ob).values())
        for tool in gs.TOOLS:
            layer = gp.get_layer(ob.data, gs.LAYER_NAMES[tool])
            if layer is not None:
                gp.clear_strokes(layer)
        drawing.update_order_log(ob)
        ob.data.update_tag()
        self.report({'INFO'}, "Cleared %d strokes" % n)
        return {'FINISHED'}


class PENCILVOX_OT_sync_layers(bpy.types.Operator):
    """List every layer of the drawing in the panel's Layers, so that its tool can be set"""
    bl_idname = "pencilvox.sync_layers"
    bl_label = "List the Layers"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return drawing.find_drawing(context.scene) is not None

    def execute(self, context):
        drawing.sync_layer_tools(context.scene)
        return {'FINISHED'}


def menu_import(self, context):
    self.layout.operator(PENCILVOX_OT_import_document.bl_idname, text="Pencilvox drawing (.json)")


def menu_export(self, context):
    self.layout.operator(PENCILVOX_OT_export_document.bl_idname, text="Pencilvox drawing (.json)")


CLASSES = [PENCILVOX_OT_new_drawing, PENCILVOX_OT_use_tool, PENCILVOX_OT_pencil_add,
           PENCILVOX_OT_pencil_remove, PENCILVOX_OT_import_document, PENCILVOX_OT_export_document,
           PENCILVOX_OT_clear_imported, PENCILVOX_OT_clear_strokes, PENCILVOX_OT_sync_layers]
