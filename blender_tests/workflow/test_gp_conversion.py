# SPDX-License-Identifier: GPL-3.0-or-later
"""Grease Pencil strokes to document operations, read from real GP data."""
import bpy
import pytest
from mathutils import Matrix

from conftest import GPV3, add_stroke, blue_material, layer_names, red_material


def _ops(scene):
    from pencilvox import drawing
    doc, _ = drawing.build_document(scene)
    return doc


def test_drawing_layout(sheet):
    from pencilvox import drawing
    ob = drawing.find_drawing(sheet)
    assert layer_names(ob) == ["Sheet", "Pencil", "Water", "Eraser"]
    assert ob.data.layers["Sheet"].lock
    vs = 2e-5
    scale = ob.matrix_world.to_scale()[0]
    if GPV3:
        # the outline is one voxel wide: radius (object units) * scale = half a voxel
        outline = ob.data.layers["Sheet"].frames[0].drawing.strokes[0]
        assert outline.points[0].radius * scale == pytest.approx(vs / 2, rel=1e-5)
        assert len(outline.points) == 5
    else:
        # line width 1 draws one voxel wide: pixel_factor / 1000 * object scale = voxel size
        assert ob.data.pixel_factor / 1000.0 * scale == pytest.approx(vs, rel=1e-5)
    assert ob.matrix_world.translation.z == pytest.approx(6 * vs)   # a voxel above the 5 paper layers
    assert sheet.tool_settings.gpencil_sculpt.lock_axis == 'AXIS_Z'


def test_pressure_width_pencil_coordinates(sheet):
    add_stroke(sheet, "pencil", [(10.0, 12.0), (40.5, 20.25), (80.0, 50.0)], [0.25, 0.5, 1.0],
               line_width=7, material=blue_material())
    doc = _ops(sheet)
    (op,) = doc["operations"]
    assert op["tool"] == "pencil" and op["pencil"] == "Blue"
    assert op["width"] == pytest.approx(7.0, abs=1e-3)
    assert [p[:2] for p in op["points"]] == [[10.0, 12.0], [40.5, 20.25], [80.0, 50.0]]
    assert [p[2] for p in op["points"]] == [0.25, 0.5, 1.0]
    assert list(doc["pencils"]) == ["Blue"]
    assert doc["pencils"]["Blue"]["color"] == "#274699"


def test_layer_thickness_change_adds_to_width(sheet):
    from pencilvox import drawing
    ob = drawing.find_drawing(sheet)
    if GPV3:   # the layer's radius offset, object units: 1.5 voxels
        ob.data.layers["Pencil"].radius_offset = 1.5 * 2e-5 / ob.matrix_world.to_scale()[0]
    else:
        ob.data.layers["Pencil"].line_change = 3
    add_stroke(sheet, "pencil", [(5, 5), (30, 5)], line_width=5, material=red_material())
    assert _ops(sheet)["operations"][0]["width"] == pytest.approx(8.0, abs=1e-3)


@pytest.mark.skipif(not GPV3, reason="Blender %s: Grease Pencil v2 strokes have one line width"
                    % bpy.app.version_string)
def test_v3_width_is_the_widest_point(sheet):
    """v3 points carry their own radius (the brush's size times its pressure
    curve): the operation's width is the widest point's diameter, and each
    point's pressure its opacity."""
    add_stroke(sheet, "pencil", [(10, 10), (30, 12), (50, 14)], [0.3, 0.9, 0.6],
               radii=[2.0, 4.5, 3.0], material=red_material())
    (op,) = _ops(sheet)["operations"]
    assert op["width"] == pytest.approx(9.0, abs=1e-3)
    assert [p[2] for p in op["points"]] == pytest.approx([0.3, 0.9, 0.6], abs=1e-4)


def test_moved_sheet_and_drawing(sheet):
    """Both objects moved: points are projected into the sheet's own frame."""
    from pencilvox import drawing
    from pencilvox.core import gp_strokes as gs
    paper = bpy.data.objects.new("fake paper", None)
    sheet.collection.objects.link(paper)
    paper.matrix_world = Matrix.Translation((0.01, 0.02, 0.0)) @ Matrix.Rotation(0.5, 4, 'Z')
    sheet.pencilvox.paper_object = paper
    ob = drawing.find_drawing(sheet)
    ob.location.z += 0.003          # further above the sheet: no effect
    bpy.context.view_layer.update()
    add_stroke(sheet, "pencil", [(20, 30), (70, 35)], [0.6, 0.7], material=red_material())
    op = _ops(sheet)["operations"][0]
    assert [p[:2] for p in op["points"]] == [[20.0, 30.0], [70.0, 35.0]]
    assert op["width"] == pytest.approx(6.0, abs=1e-3)
    assert gs.LAYER_NAMES["pencil"] == "Pencil"


def test_water_and_eraser_layers(sheet):
    s = sheet.pencilvox
    s.water_tool.water = 0.9
    s.water_tool.kernel_length = 40
    s.eraser_tool.softness = 0.8
    add_stroke(sheet, "water", [(10, 10), (50, 10)], [0.4, 0.8], line_width=20)
    add_stroke(sheet, "eraser", [(20, 20), (30, 25)], [0.5, 0.7], line_width=12)
    ops = _ops(sheet)["operations"]
    w, e = ops
    assert w == {"tool": "water", "width": 20.0, "thickness": 4.0, "water": 0.9, "pressure": 0.5,
                 "speed": 0.5, "kernel_length": 40.0, "points": [[10.0, 10.0, 0.4], [50.0, 10.0, 0.8]]}
    assert e["tool"] == "eraser" and e["axes"] == [6.0, 3.6] and e["softness"] == 0.8
    # each point keeps its pressure (the pats between take the pressure of their place)
    assert e["pressure"] == pytest.approx(0.5) and e["points"] == [[20.0, 20.0, 0.5], [30.0, 25.0, 0.7]]


def test_drawing_order_across_layers(sheet):
    """The order log, kept by the depsgraph handler while drawing, interleaves the layers."""
    add_stroke(sheet, "eraser", [(20, 20), (30, 25)])
    add_stroke(sheet, "pencil", [(5, 5), (30, 5)], material=red_material())
    add_stroke(sheet, "water", [(5, 5), (30, 5)])
    add_stroke(sheet, "pencil", [(5, 9), (30, 9)], material=blue_material())
    ops = _ops(sheet)["operations"]
    assert [o["tool"] for o in ops] == ["eraser", "pencil", "water", "pencil"]
    assert [o.get("pencil") for o in ops] == [None, "Red", None, "Blue"]


def test_foreign_material_becomes_a_pencil(sheet):
    from pencilvox import drawing
    mat = bpy.data.materials.new("Moss")
    bpy.data.materials.create_gpencil_data(mat)
    mat.grease_pencil.color = (0.2, 0.5, 0.1, 1.0)     # linear
    ob = drawing.find_drawing(sheet)
    ob.data.materials.append(mat)
    add_stroke(sheet, "pencil", [(5, 5), (30, 5)], material=mat)
    doc = _ops(sheet)
    assert doc["operations"][0]["pencil"] == "Moss"
    assert doc["pencils"]["Moss"]["color"] == "#7cbc59"


def test_old_strokes_keep_the_settings_they_were_baked_with(sheet, pv):
    s = sheet.pencilvox
    s.eraser_tool.softness = 0.2
    add_stroke(sheet, "eraser", [(20, 20), (30, 25)])
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    s.eraser_tool.softness = 0.9
    add_stroke(sheet, "eraser", [(40, 20), (50, 25)])
    ops = _ops(sheet)["operations"]
    assert [o["softness"] for o in ops] == [0.2, 0.9]


def test_new_drawing_enters_draw_mode_with_the_active_pencil(addon, tmp_path):
    """The sidebar's Draw on the Sheet: this Blender's Grease Pencil draw mode,
    on the Pencil layer, with the active palette pencil's material and strokes
    placed on the sheet's plane.  (Background mode runs an operator's
    execute() only, so the test calls what its invoke adds; the real UI test,
    ctest blender_ui, clicks the button in 3.4.)"""
    from pencilvox import drawing, drawing_ops
    scene = bpy.context.scene
    scene.pencilvox.sheet.size_x, scene.pencilvox.sheet.size_y = 96, 64
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    drawing_ops.enter_draw_mode(bpy.context)
    ob = drawing.find_drawing(scene)
    try:
        assert ob.type == ('GREASEPENCIL' if GPV3 else 'GPENCIL')
        assert ob.mode == ('PAINT_GREASE_PENCIL' if GPV3 else 'PAINT_GPENCIL')
        active = ob.data.layers.active
        assert (active.name if GPV3 else active.info) == "Pencil"
        s = scene.pencilvox
        assert ob.active_material.name == "PV " + s.pencils[s.active_pencil].name
        assert ob.active_material.is_grease_pencil and not ob.active_material.grease_pencil.show_fill
        assert [m.name for m in ob.data.materials if m.name.startswith("PV ")][:3] == \
            ["PV Sheet outline", "PV Water", "PV Eraser"]
        ts = scene.tool_settings
        assert ts.gpencil_stroke_placement_view3d == 'ORIGIN'
        assert ts.gpencil_sculpt.lock_axis == 'AXIS_Z'
        assert bpy.ops.pencilvox.use_tool(tool="water") == {'FINISHED'}
        active = ob.data.layers.active
        assert (active.name if GPV3 else active.info) == "Water"
        assert ob.active_material.name == "PV Water"
    finally:
        bpy.ops.object.mode_set(mode='OBJECT')


def test_clear_strokes_then_bake_gives_the_blank_sheet(sheet, pv):
    from pencilvox import bake, drawing
    from pencilvox.core import bake_job
    import numpy as np
    import os
    add_stroke(sheet, "pencil", [(10, 10), (80, 12)], [0.9, 0.9], material=red_material())
    add_stroke(sheet, "water", [(10, 10), (80, 12)], [0.5, 0.5], line_width=12)
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    path = os.path.join(bake.cache_dir(sheet), "canvas.vdb")
    assert (bake_job.cached_canvas(path) or pv.read_vdb(path)).pigment().sum() > 0
    assert bpy.ops.pencilvox.clear_strokes() == {'FINISHED'}
    ob = drawing.find_drawing(sheet)
    assert drawing.stroke_counts(ob) == {"pencil": 0, "water": 0, "eraser": 0}
    assert _ops(sheet)["operations"] == []
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    canvas = bake_job.cached_canvas(path) or pv.read_vdb(path)
    assert float(np.asarray(canvas.pigment()).sum()) == 0.0
    # the outline stays
    outline = ob.data.layers["Sheet"]
    n = len(outline.frames[0].drawing.strokes) if GPV3 else len(outline.frames[0].strokes)
    assert n == 1
