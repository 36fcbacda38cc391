# SPDX-License-Identifier: GPL-3.0-or-later
"""Pencilvox: volumetric colored-pencil drawings as Cycles volumes.

Imports a Pencilvox canvas (.vdb written by the solver) as a volume object at
the sheet's real size, builds its Cycles material and sets up render presets.
The native solver module (_pencilvox) is optional and imported lazily: import
and render work without it.  Without bpy (plain Python, for the tests) only
the bpy-free ``pencilvox.core`` package is usable.
"""

bl_info = {
    "name": "Pencilvox",
    "author": "Pencilvox developers",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > Pencilvox canvas (.vdb); View3D > Sidebar > Pencilvox",
    "description": "Volumetric colored-pencil canvases: import, shade and render with Cycles",
    "category": "Import-Export",
}

try:
    import bpy
except ImportError:  # plain Python: only pencilvox.core
    bpy = None


def native():
    """The native _pencilvox module shipped inside the package, or None."""
    try:
        from . import _pencilvox
    except ImportError:
        return None
    return _pencilvox


if bpy is not None:
    if "operators" in locals():  # add-on re-enabled / F3 "Reload Scripts"
        import importlib
        for _m in (properties, shading, volumes, scene_setup, operators, ui):  # noqa: F821
            importlib.reload(_m)
    from . import properties, shading, volumes, scene_setup, operators, ui

    classes = [
        properties.PencilvoxSettings,
        operators.PENCILVOX_OT_import_vdb,
        operators.PENCILVOX_OT_reload_vdb,
        operators.PENCILVOX_OT_setup_render,
        ui.PENCILVOX_PT_canvas,
    ]

    def register():
        for cls in classes:
            bpy.utils.register_class(cls)
        bpy.types.Scene.pencilvox = bpy.props.PointerProperty(type=properties.PencilvoxSettings)
        bpy.types.TOPBAR_MT_file_import.append(operators.menu_func_import)

    def unregister():
        bpy.types.TOPBAR_MT_file_import.remove(operators.menu_func_import)
        del bpy.types.Scene.pencilvox
        for cls in reversed(classes):
            bpy.utils.unregister_class(cls)
