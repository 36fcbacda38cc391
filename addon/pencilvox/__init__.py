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
    "location": "View3D > Sidebar > Pencilvox; File > Import / Export > Pencilvox drawing (.json)",
    "description": "Volumetric colored-pencil drawing: Grease Pencil strokes baked on a voxel paper, rendered with Cycles",
    "category": "Import-Export",
}

try:
    import bpy
except ImportError:  # plain Python: only pencilvox.core
    bpy = None


_NATIVE_OVERRIDE = {"module": None}


def native():
    """The native _pencilvox module, or None: one set with ``set_native()``
    (tests, development), else the one shipped inside the package (the legacy
    add-on zip), else the top-level one that Blender 4.2+ installed from the
    extension's bundled wheel into its extension site-packages."""
    if _NATIVE_OVERRIDE["module"] is not None:
        return _NATIVE_OVERRIDE["module"]
    try:
        from . import _pencilvox
    except ImportError:
        try:
            import _pencilvox
        except ImportError:
            return None
    return _pencilvox


def set_native(module):
    """Use this _pencilvox module (None: back to the packaged one)."""
    _NATIVE_OVERRIDE["module"] = module


if bpy is not None:
    if "operators" in locals():  # add-on re-enabled / F3 "Reload Scripts"
        import importlib
        for _m in (reporting, properties, prefs, shading, volumes, scene_setup, drawing,  # noqa: F821
                   preview, bake, operators, drawing_ops, ui):  # noqa: F821
            importlib.reload(_m)
    from . import (reporting, properties, prefs, shading, volumes, scene_setup, drawing, preview, bake,
                   operators, drawing_ops, ui)
    from bpy.app.handlers import persistent

    classes = (properties.CLASSES + [prefs.PencilvoxPreferences]
               + operators.CLASSES + drawing_ops.CLASSES + ui.CLASSES)

    @persistent
    def _on_load(_dummy=None):
        """After opening a .blend: forget canvases of the previous file and say
        when a scene's canvas cache is missing (Rebuild in the panel)."""
        from .core import bake_job
        bake_job.forget_canvas()
        for scene in bpy.data.scenes:
            try:
                drawing.ensure_pencil_ids(scene)
                n = drawing.restore_legacy_strokes(scene)
                if n:
                    print("Pencilvox: %d Grease Pencil strokes of %s brought from v2 to v3" % (n, scene.name))
                if bake.canvas_missing(scene):
                    scene.pencilvox.bake.status = "Canvas cache missing: press Rebuild Canvas"
            except AttributeError:
                pass

    _RESAVING = {"on": False}

    def _adopt(blend):
        try:
            return bake.adopt_unsaved_caches(blend)
        except Exception as exc:   # a save must not fail because of the cache
            print("Pencilvox: could not move the canvas cache beside %s: %s" % (blend, exc))
            return []

    @persistent
    def _on_save(filepath=None, *_args):
        """Before the .blend is written: flush canvases that are ahead of their
        canvas.vdb, pack the preview image (a reopened file shows the baked
        sheet at once), and at the first save move a cache baked while the file
        was unsaved beside it (Blender 4.x names the file here; 3.4 does not,
        see _after_save)."""
        if _RESAVING["on"]:
            return
        from .core import bake_job
        pv = native()
        if pv is not None:
            try:
                bake_job.flush_canvases(pv)
            except Exception as exc:   # a save must not fail because of the cache
                print("Pencilvox: could not write the canvas cache: %s" % exc)
        preview.pack_preview_image()
        if isinstance(filepath, str) and filepath:
            _adopt(filepath)

    @persistent
    def _after_save(filepath=None, *_args):
        """Blender 3.4 does not tell save_pre the new file's path: a cache still in
        the temporary folder moves now, and the file is written once more with
        the new paths."""
        if _RESAVING["on"] or not bpy.data.filepath:
            return
        if _adopt(bpy.data.filepath):
            _RESAVING["on"] = True
            try:
                bpy.ops.wm.save_mainfile(filepath=bpy.data.filepath)
            finally:
                _RESAVING["on"] = False

    HANDLERS = (("depsgraph_update_post", drawing.on_depsgraph_update), ("load_post", _on_load),
                ("save_pre", _on_save), ("save_post", _after_save))
    MENUS = ((lambda: bpy.types.TOPBAR_MT_file_import, operators.menu_func_import),
             (lambda: bpy.types.TOPBAR_MT_file_import, drawing_ops.menu_import),
             (lambda: bpy.types.TOPBAR_MT_file_export, drawing_ops.menu_export))

    def register():
        volumes.ensure_openvdb_module()     # canvas files are read with OpenVDB's Python module
        for cls in classes:
            bpy.utils.register_class(cls)
        bpy.types.Scene.pencilvox = bpy.props.PointerProperty(type=properties.PencilvoxSettings)
        for menu, func in MENUS:
            menu().append(func)
        for name, func in HANDLERS:
            getattr(bpy.app.handlers, name).append(func)

    def unregister():
        bake.cancel_running()
        for name, func in HANDLERS:
            handlers = getattr(bpy.app.handlers, name)
            while func in handlers:
                handlers.remove(func)
        for menu, func in reversed(MENUS):
            menu().remove(func)
        del bpy.types.Scene.pencilvox
        for cls in reversed(classes):
            bpy.utils.unregister_class(cls)
        from .core import bake_job
        bake_job.forget_canvas()
