# SPDX-License-Identifier: GPL-3.0-or-later
"""Add-on preferences: solver threads, canvas cache folder, memory limit."""
import bpy


class PencilvoxPreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    threads: bpy.props.IntProperty(
        name="Threads", min=0, max=1024, default=0,
        description="Worker threads of the solver (0: all cores); the result does not depend on it")
    cache_folder: bpy.props.StringProperty(
        name="Cache folder", subtype='DIR_PATH', default="",
        description="Where baked canvases go (empty: a folder beside the .blend, <name>_pencilvox)")
    max_memory_gib: bpy.props.FloatProperty(
        name="Memory limit (GiB)", min=0.01, soft_max=64.0, default=16.0,
        description="A bake refuses a canvas that would need more")

    def draw(self, context):
        col = self.layout.column()
        col.prop(self, "threads")
        col.prop(self, "cache_folder")
        col.prop(self, "max_memory_gib")
