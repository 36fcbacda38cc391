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
        name="Memory limit (GiB)", min=0.0, soft_max=64.0, default=0.0,
        description="0: what the machine has free. Otherwise a ceiling as well: a bake refuses, before it starts, "
                    "a drawing that would need more (the memory the machine has free is always one)")

    def draw(self, context):
        col = self.layout.column()
        col.prop(self, "threads")
        col.prop(self, "cache_folder")
        col.prop(self, "max_memory_gib")
