# SPDX-License-Identifier: GPL-3.0-or-later
"""Sidebar panel (View3D > Sidebar > Pencilvox)."""
import bpy


class PENCILVOX_PT_canvas(bpy.types.Panel):
    bl_idname = "PENCILVOX_PT_canvas"
    bl_label = "Canvas"
    bl_space_type = 'VIEW_3D'
    bl_region_type = 'UI'
    bl_category = "Pencilvox"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.pencilvox
        layout.operator("pencilvox.import_vdb", icon='IMPORT')
        layout.operator("pencilvox.reload_vdb", icon='FILE_REFRESH')
        col = layout.column(align=True)
        col.prop(settings, "paper")
        col.prop(settings, "paper_density")
        col.prop(settings, "pigment_strength")
        col = layout.column(align=True)
        col.prop(settings, "preset")
        col.prop(settings, "sun_azimuth")
        col.prop(settings, "samples")
        col.prop(settings, "resolution_x")
        layout.operator("pencilvox.setup_render", icon='SCENE')
