# SPDX-License-Identifier: GPL-3.0-or-later
"""Operators: import a canvas, reload it, set up a render preset."""
import math

import bpy
from bpy_extras.io_utils import ImportHelper

from . import scene_setup, volumes
from .core import framing
from .core.canvas_info import CanvasFileError


class PENCILVOX_OT_import_vdb(bpy.types.Operator, ImportHelper):
    """Import a Pencilvox canvas (.vdb) as a volume object with its Cycles material"""
    bl_idname = "pencilvox.import_vdb"
    bl_label = "Import Pencilvox Canvas"
    bl_options = {'REGISTER', 'UNDO'}

    filename_ext = ".vdb"
    filter_glob: bpy.props.StringProperty(default="*.vdb", options={'HIDDEN'})
    setup_render: bpy.props.BoolProperty(
        name="Set up render", default=True,
        description="Camera, light and Cycles settings of the scene's Pencilvox preset")

    def execute(self, context):
        settings = context.scene.pencilvox
        try:
            ob, info = volumes.import_canvas(
                self.filepath, collection=context.collection, paper=settings.paper,
                paper_density=settings.paper_density,
                pigment_strength=settings.pigment_strength)
        except (CanvasFileError, ValueError) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        for other in context.view_layer.objects:
            other.select_set(False)
        ob.select_set(True)
        context.view_layer.objects.active = ob
        if self.setup_render:
            try:
                _apply(context.scene, ob, settings)
            except (CanvasFileError, ValueError) as exc:
                self.report({'WARNING'}, "Imported, but the render set-up failed: %s" % exc)
        self.report({'INFO'}, "Imported %s: %s" % (ob.name, info.describe()))
        return {'FINISHED'}


def _apply(scene, ob, settings):
    info = volumes.canvas_info_of(ob)
    res = framing.render_resolution(info.size_x, info.size_y, settings.resolution_x)
    # Denoise: None = with OIDN where this Blender has it; the checkbox turns it off.
    denoise = None if getattr(settings, "denoise", True) else False
    return scene_setup.apply_preset(scene, ob, preset=settings.preset, samples=settings.samples,
                                    resolution=res,
                                    sun_azimuth_deg=math.degrees(settings.sun_azimuth),
                                    denoise=denoise)


class PENCILVOX_OT_reload_vdb(bpy.types.Operator):
    """Reload the active canvas's .vdb from disk (after the solver rewrote it)"""
    bl_idname = "pencilvox.reload_vdb"
    bl_label = "Reload Canvas"
    bl_options = {'REGISTER'}

    @classmethod
    def poll(cls, context):
        return volumes.is_canvas(context.active_object)

    def execute(self, context):
        try:
            info = volumes.reload_canvas(context.active_object, context.view_layer)
        except CanvasFileError as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        self.report({'INFO'}, "Reloaded: " + info.describe())
        return {'FINISHED'}


class PENCILVOX_OT_setup_render(bpy.types.Operator):
    """Set up camera, light and Cycles for the canvas with the chosen preset"""
    bl_idname = "pencilvox.setup_render"
    bl_label = "Set Up Render"
    bl_options = {'REGISTER', 'UNDO'}

    @classmethod
    def poll(cls, context):
        return volumes.find_canvas(context.scene) is not None

    def execute(self, context):
        ob = volumes.find_canvas(context.scene)
        try:
            _apply(context.scene, ob, context.scene.pencilvox)
        except (CanvasFileError, ValueError) as exc:
            self.report({'ERROR'}, str(exc))
            return {'CANCELLED'}
        return {'FINISHED'}


def menu_func_import(self, context):
    self.layout.operator(PENCILVOX_OT_import_vdb.bl_idname, text="Pencilvox canvas (.vdb)")
