# SPDX-License-Identifier: GPL-3.0-or-later
"""(a) The add-on registers and unregisters cleanly."""
import bpy
import pytest

OPERATORS = ("import_vdb", "reload_vdb", "setup_render", "new_drawing", "use_tool", "pencil_add",
             "pencil_remove", "import_document", "export_document", "bake", "bake_cancel",
             "restore_canvas", "preview", "render", "clear_imported")
TYPES = ("PENCILVOX_OT_import_vdb", "PENCILVOX_OT_reload_vdb", "PENCILVOX_OT_setup_render",
         "PENCILVOX_OT_new_drawing", "PENCILVOX_OT_bake", "PENCILVOX_OT_preview",
         "PENCILVOX_OT_import_document", "PENCILVOX_OT_export_document",
         "PENCILVOX_PT_main", "PENCILVOX_PT_paper", "PENCILVOX_PT_pencils", "PENCILVOX_PT_tools",
         "PENCILVOX_PT_canvas", "PENCILVOX_UL_pencils")


def _operator_exists(name):
    try:
        getattr(bpy.ops.pencilvox, name).get_rna_type()
        return True
    except (KeyError, AttributeError):
        return False


def _import_menu_funcs():
    draw = bpy.types.TOPBAR_MT_file_import.draw
    return list(getattr(draw, "_draw_funcs", []))


def _export_menu_funcs():
    draw = bpy.types.TOPBAR_MT_file_export.draw
    return list(getattr(draw, "_draw_funcs", []))


def _handler_counts():
    return {name: len(getattr(bpy.app.handlers, name)) for name in dir(bpy.app.handlers)
            if not name.startswith("_") and isinstance(getattr(bpy.app.handlers, name), list)}


def _state(pencilvox):
    return {
        "operators": [n for n in OPERATORS if _operator_exists(n)],
        "types": [t for t in TYPES if hasattr(bpy.types, t)],
        "menu": pencilvox.operators.menu_func_import in _import_menu_funcs(),
        "scene_prop": "pencilvox" in bpy.types.Scene.bl_rna.properties.keys(),
        "classes": [c.__name__ for c in pencilvox.classes if c.is_registered],
    }


def test_bl_info():
    import pencilvox
    info = pencilvox.bl_info
    assert info["name"] == "Pencilvox"
    assert tuple(info["blender"]) == (3, 4, 0)
    assert info["category"] in ("Render", "Import-Export")
    assert list(pencilvox.classes) == sorted(set(pencilvox.classes), key=pencilvox.classes.index)


def test_register_unregister_register_again():
    import pencilvox
    handlers_before = _handler_counts()
    menu_before = len(_import_menu_funcs())
    export_before = len(_export_menu_funcs())
    nothing = {"operators": [], "types": [], "menu": False, "scene_prop": False, "classes": []}
    assert _state(pencilvox) == nothing

    for _round in range(2):  # registering again after unregister works
        pencilvox.register()
        try:
            s = _state(pencilvox)
            assert s["operators"] == list(OPERATORS)
            assert s["types"] == list(TYPES)
            assert s["menu"] and s["scene_prop"]
            assert s["classes"] == [c.__name__ for c in pencilvox.classes]
            assert bpy.context.scene.pencilvox.preset == "scan"
            assert len(_import_menu_funcs()) == menu_before + 2       # canvas .vdb, drawing .json
            assert len(_export_menu_funcs()) == export_before + 1
            assert pencilvox.drawing.on_depsgraph_update in bpy.app.handlers.depsgraph_update_post
            assert len(bpy.app.handlers.load_post) == handlers_before["load_post"] + 1
            assert len(bpy.app.handlers.save_pre) == handlers_before["save_pre"] + 1
        finally:
            pencilvox.unregister()
        assert _state(pencilvox) == nothing
        assert len(_import_menu_funcs()) == menu_before
        assert len(_export_menu_funcs()) == export_before
        assert _handler_counts() == handlers_before


def test_native_module_is_optional(addon):
    # From the source tree there is no _pencilvox inside the package: None, no error.
    import os
    pkg = os.path.dirname(addon.__file__)
    if not any(f.startswith("_pencilvox") for f in os.listdir(pkg)):
        assert addon.native() is None


def test_panel_draws_without_error(addon):
    # The panel's draw() only touches registered properties; poll() of the
    # operators must not raise on an empty scene.
    assert not bpy.ops.pencilvox.reload_vdb.poll()
    assert not bpy.ops.pencilvox.setup_render.poll()
    assert not bpy.ops.pencilvox.render.poll()
    assert not bpy.ops.pencilvox.bake_cancel.poll()
    assert bpy.ops.pencilvox.bake.poll()


def test_without_the_solver_bake_is_an_error_report(addon):
    if addon.native() is not None:
        return
    with pytest.raises(RuntimeError, match="_pencilvox"):
        bpy.ops.pencilvox.bake()
    assert "_pencilvox" in bpy.context.scene.pencilvox.bake.status


def test_sidebar_render_settings_switch_denoising(addon, standin):
    """The sidebar's Denoise checkbox (on by default) reaches Cycles through
    Set Up Render and Render; where Blender has no OIDN it stays off."""
    from pencilvox import scene_setup, volumes
    ob, _ = volumes.import_canvas(standin.path)
    scene = bpy.context.scene
    s = scene.pencilvox
    assert s.denoise is True
    s.samples = 1
    s.resolution_x = 32
    assert bpy.ops.pencilvox.setup_render() == {'FINISHED'}
    assert scene.cycles.use_denoising == scene_setup.oidn_available()
    s.denoise = False
    assert bpy.ops.pencilvox.setup_render() == {'FINISHED'}
    assert not scene.cycles.use_denoising
    s.denoise = True
    s.paper_object = ob
    assert bpy.ops.pencilvox.render() == {'FINISHED'}      # -b: sets up, does not render
    assert scene.cycles.use_denoising == scene_setup.oidn_available()
    if scene.cycles.use_denoising:
        assert scene.cycles.denoising_input_passes == 'RGB_ALBEDO_NORMAL'
