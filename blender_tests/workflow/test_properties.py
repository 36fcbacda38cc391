# SPDX-License-Identifier: GPL-3.0-or-later
"""Sidebar settings: PropertyGroups that become the document and are saved with the .blend."""
import bpy
import pytest

from conftest import add_stroke


def test_defaults_make_a_valid_document(addon, pv):
    from pencilvox import drawing
    scene = bpy.context.scene
    drawing.ensure_default_palette(scene)
    doc, _ledger = drawing.build_document(scene)
    assert doc["paper"] == {"preset": "table1-1", "size": [512, 384], "depth": 6, "voxel_size_mm": 0.02}
    assert doc["operations"] == [] and doc["seed"] == 1
    pv.validate_document(__import__("json").dumps(doc))
    s = scene.pencilvox
    assert [p.name for p in s.pencils] == ["Red", "Blue"]
    assert s.pencil_tool.use_pressure and s.water_tool.kernel_length == 60.0


def test_paper_overrides_and_pencils_reach_the_document(addon, pv):
    import json
    from pencilvox import drawing
    scene = bpy.context.scene
    s = scene.pencilvox
    sh = s.sheet
    sh.preset, sh.size_x, sh.size_y, sh.depth, sh.seed, sh.voxel_size_mm = "table1-2", 300, 200, 7, 42, 0.05
    sh.custom_fibers = True
    sh.fibers.radius = 3.0
    sh.custom_talc = True
    sh.talc.thickness = 4.0
    bpy.ops.pencilvox.pencil_add()
    p = s.pencils[s.active_pencil]
    p.name = "Umber"
    p.color_mode = 'PIGMENT'
    p.pigment = "burnt_umber"
    p.hardness, p.binder, p.water_soluble = 0.8, 0.3, 0.9
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    add_stroke(scene, "pencil", [(10, 10), (60, 40)], material=bpy.data.materials["PV Umber"])
    doc, _ = drawing.build_document(scene)
    paper = doc["paper"]
    assert paper["preset"] == "table1-2" and paper["size"] == [300, 200] and paper["depth"] == 7
    assert paper["voxel_size_mm"] == 0.05 and doc["seed"] == 42
    assert paper["pulp"]["radius"] == 3.0 and paper["pulp"]["length"] == 400.0
    assert paper["talc"]["thickness"] == 4.0
    assert doc["pencils"] == {"Umber": {"pigment": "burnt_umber", "hardness": 0.8, "binder": 0.3,
                                        "water_soluble": 0.9}}
    pv.validate_document(json.dumps(doc))


def test_a_paper_look_brings_its_own_density(addon):
    from pencilvox.core import transfer
    s = bpy.context.scene.pencilvox
    s.paper = "washi"                      # washi is a thinner, looser sheet
    assert s.paper_density == transfer.paper_look("washi").solid_density == 16.0
    s.paper_density = 20.0                 # the artist's own value stays until the next look
    s.paper = "brown"
    assert s.paper_density == transfer.paper_look("brown").solid_density


def test_palette_add_remove_and_materials_follow(addon):
    scene = bpy.context.scene
    s = scene.pencilvox
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    n = len(s.pencils)
    assert bpy.ops.pencilvox.pencil_add() == {'FINISHED'}
    assert len(s.pencils) == n + 1 and s.active_pencil == n
    new = s.pencils[n]
    mat = bpy.data.materials["PV " + new.name]
    assert mat.is_grease_pencil and mat["pencilvox_pencil"] == new.name
    new.color = (0.0, 1.0, 0.0)
    assert tuple(mat.grease_pencil.color)[:3] == pytest.approx((0.0, 1.0, 0.0), abs=1e-6)
    ob = s.drawing
    assert ob.material_slots[ob.active_material_index].material == mat
    assert bpy.ops.pencilvox.pencil_remove() == {'FINISHED'}
    assert len(s.pencils) == n


def test_settings_are_saved_with_the_blend(addon, tmp_path):
    scene = bpy.context.scene
    s = scene.pencilvox
    s.sheet.size_x = 321
    s.sheet.custom_talc = True
    s.sheet.talc.radius = 12.5
    s.eraser_tool.softness = 0.25
    s.water_tool.water = 0.33
    bpy.ops.pencilvox.pencil_add()
    s.pencils[-1].name = "Sky"
    s.pencils[-1].water_soluble = 0.6
    path = str(tmp_path / "saved.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert bpy.context.scene.pencilvox.sheet.size_x == 512
    bpy.ops.wm.open_mainfile(filepath=path)
    s = bpy.context.scene.pencilvox
    assert s.sheet.size_x == 321 and s.sheet.custom_talc and s.sheet.talc.radius == 12.5
    assert s.eraser_tool.softness == pytest.approx(0.25) and s.water_tool.water == pytest.approx(0.33)
    assert s.pencils[-1].name == "Sky" and s.pencils[-1].water_soluble == pytest.approx(0.6)


def test_preferences_class(addon):
    prefs = addon.prefs.PencilvoxPreferences
    assert prefs.bl_idname == "pencilvox"
    props = prefs.bl_rna.properties
    assert props["threads"].default == 0 and props["cache_folder"].subtype == 'DIR_PATH'
