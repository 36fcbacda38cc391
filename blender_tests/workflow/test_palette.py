# SPDX-License-Identifier: GPL-3.0-or-later
"""The pencil selected is the pencil drawn: adding, renaming and removing
palette pencils, and what each stroke then bakes as (the document's pencil of
each operation and its definition)."""
import json

import bpy

from conftest import add_stroke


def _baked_pencils(scene, pv):
    """[(pencil name, its document definition)] per pencil operation, in order."""
    from pencilvox import drawing
    doc, _ledger = drawing.build_document(scene)
    pv.validate_document(json.dumps(doc))
    return [(op["pencil"], doc["pencils"][op["pencil"]])
            for op in doc["operations"] if op["tool"] == "pencil"]


def _draw(scene, y):
    """A stroke with whatever the drawing's active material is (what the artist draws with)."""
    add_stroke(scene, "pencil", [(10, y), (80, y)])


def test_renamed_pencil_is_the_one_drawn(sheet, pv):
    scene = sheet
    s = scene.pencilvox
    assert bpy.ops.pencilvox.pencil_add() == {'FINISHED'}
    p = s.pencils[s.active_pencil]
    assert p.name == "Pencil"
    p.name = "Umber"
    p.color_mode, p.pigment, p.hardness = 'PIGMENT', "burnt_umber", 0.8
    ob = s.drawing
    assert ob.material_slots[ob.active_material_index].material.name == "PV Umber"
    assert "PV Pencil" not in bpy.data.materials
    _draw(scene, 10)
    umber = {"pigment": "burnt_umber", "hardness": 0.8, "binder": 0.5, "water_soluble": 0.0}
    assert _baked_pencils(scene, pv) == [("Umber", umber)]
    # renamed again after drawing: the stroke follows its pencil
    p.name = "Raw Umber"
    assert _baked_pencils(scene, pv) == [("Raw Umber", umber)]


def test_names_stay_unique_and_non_empty(sheet):
    s = sheet.pencilvox
    bpy.ops.pencilvox.pencil_add()
    p = s.pencils[s.active_pencil]
    p.name = "Red"                   # taken by the default palette
    assert p.name == "Red 2"
    p.name = "   "
    assert p.name == "Pencil"
    assert sorted(m.name for m in bpy.data.materials if m.name.startswith("PV ") and
                  m.get("pencilvox_pencil_uid")) == ["PV Blue", "PV Pencil", "PV Red"]


def test_add_rename_remove_sequence_bakes_what_was_drawn(sheet, pv):
    scene = sheet
    s = scene.pencilvox
    red = {"color": "#c0282d", "hardness": 0.4, "binder": 0.5, "water_soluble": 0.0}
    _draw(scene, 5)                                      # Red, the default active pencil
    bpy.ops.pencilvox.pencil_add()
    umber = s.pencils[s.active_pencil]
    umber.name = "Umber"
    umber.color_mode, umber.pigment, umber.hardness = 'PIGMENT', "burnt_umber", 0.8
    _draw(scene, 15)
    bpy.ops.pencilvox.pencil_add()
    s.pencils[s.active_pencil].name = "Green"
    s.pencils[s.active_pencil].color = (0.0, 0.6, 0.0)
    _draw(scene, 25)
    s.active_pencil = 0                                  # back to Red
    _draw(scene, 35)
    got = _baked_pencils(scene, pv)
    assert [n for n, _d in got] == ["Red", "Umber", "Green", "Red"]
    assert got[0][1] == red and got[1][1]["pigment"] == "burnt_umber"
    assert got[2][1]["color"] == "#009900"

    # Remove Umber: its stroke still bakes as the Umber it was drawn with.
    s.active_pencil = [p.name for p in s.pencils].index("Umber")
    assert bpy.ops.pencilvox.pencil_remove() == {'FINISHED'}
    assert "Umber" not in s.pencils
    ob = s.drawing
    active = ob.material_slots[ob.active_material_index].material
    assert active.get("pencilvox_pencil") == s.pencils[s.active_pencil].name
    got = _baked_pencils(scene, pv)
    assert got[1] == ("Umber", {"pigment": "burnt_umber", "hardness": 0.8, "binder": 0.5,
                                "water_soluble": 0.0})

    # A new pencil takes the name Umber: the old stroke keeps the old Umber
    # (under another name), the new stroke is the new one.
    bpy.ops.pencilvox.pencil_add()
    new = s.pencils[s.active_pencil]
    new.name = "Umber"
    assert new.name == "Umber"
    new.hardness = 0.2
    _draw(scene, 45)
    got = _baked_pencils(scene, pv)
    assert got[1][0] != "Umber" and got[1][1]["pigment"] == "burnt_umber" \
        and got[1][1]["hardness"] == 0.8
    assert got[4][0] == "Umber" and got[4][1]["hardness"] == 0.2 and "color" in got[4][1]

    # Renaming Red renames what its strokes bake as.
    s.pencils[0].name = "Crimson"
    got = _baked_pencils(scene, pv)
    assert got[0] == ("Crimson", red) and got[3] == ("Crimson", red)
    assert "Red" not in {n for n, _d in got}


def test_a_file_from_before_pencil_ids_renames_right(sheet, pv, tmp_path):
    """A .blend saved before pencils had ids: opening it ties each pencil to
    its material by name, so a rename afterwards keeps the strokes' pencil."""
    scene = sheet
    s = scene.pencilvox
    _draw(scene, 10)                                       # with Red
    for p in s.pencils:                                    # as an older add-on left them
        p.uid = ""
    for mat in bpy.data.materials:
        mat.pop("pencilvox_pencil_uid", None)
    path = str(tmp_path / "old.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    s = scene.pencilvox
    assert all(p.uid for p in s.pencils)
    assert bpy.data.materials["PV Red"]["pencilvox_pencil_uid"] == s.pencils["Red"].uid
    s.pencils["Red"].name = "Carmine"
    assert "PV Carmine" in bpy.data.materials and "PV Red" not in bpy.data.materials
    assert [n for n, _d in _baked_pencils(scene, pv)] == ["Carmine"]
