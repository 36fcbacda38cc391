# SPDX-License-Identifier: GPL-3.0-or-later
"""Changing the voxel size or the sheet's size after drawing: the strokes stay
where they are on the paper, in millimetres (positions and widths), whether or
not Draw on the Sheet is pressed again; the sheet's outline follows the sheet."""
import re

import bpy
import pytest

from conftest import GPV3, add_stroke


def _pencil_ops(scene):
    from pencilvox import drawing
    doc, _ledger = drawing.build_document(scene)
    return [op for op in doc["operations"] if op["tool"] == "pencil"]


def _mm(scene, op):
    """(points in mm, width in mm) of an operation."""
    vs = scene.pencilvox.sheet.voxel_size_mm
    return [(p[0] * vs, p[1] * vs) for p in op["points"]], op["width"] * vs


def _outline_voxels(scene):
    """The corners of the Sheet layer's outline, in the sheet's voxels."""
    from pencilvox import drawing
    from pencilvox.core import gp_strokes as gs
    from pencilvox.gpencil import api as gp
    ob = drawing.find_drawing(scene)
    layer = gp.get_layer(ob.data, gs.SHEET_LAYER)
    m = drawing.matrix_tuple(gp.layer_matrix(ob, layer))
    sheet = gs.Sheet(drawing.voxel_size_m(scene), gs.inverse(drawing.sheet_matrix(scene)))
    (stroke,) = gp.read_strokes(ob, layer)
    return [tuple(round(c, 3) for c in sheet.to_voxels(gs.transform(m, co))) for co in stroke.co][:4]


def _same_mm(a, b):
    (pa, wa), (pb, wb) = a, b
    assert wa == pytest.approx(wb, rel=1e-3)
    assert len(pa) == len(pb)
    for (xa, ya), (xb, yb) in zip(pa, pb):
        assert xa == pytest.approx(xb, abs=1e-4) and ya == pytest.approx(yb, abs=1e-4)


def test_voxel_size_change_keeps_the_strokes_in_mm(sheet):
    from pencilvox import drawing
    scene = sheet
    s = scene.pencilvox
    add_stroke(scene, "pencil", [(10, 10), (60, 40)], line_width=10)
    (op,) = _pencil_ops(scene)
    assert op["width"] == pytest.approx(10) and op["points"][0][:2] == pytest.approx([10, 10])
    before = _mm(scene, op)
    assert _outline_voxels(scene) == [(0, 0), (96, 0), (96, 64), (0, 64)]

    s.sheet.voxel_size_mm = 0.04                 # coarser paper, same drawing
    (op,) = _pencil_ops(scene)
    _same_mm(_mm(scene, op), before)
    assert op["width"] == pytest.approx(5)       # 0.2 mm is 5 voxels of 0.04 mm
    # the sheet keeps its voxels (96 x 64): its outline is now 3.84 x 2.56 mm
    assert _outline_voxels(scene) == [(0, 0), (96, 0), (96, 64), (0, 64)]
    assert drawing.line_width_voxels(scene) == pytest.approx(0.5)

    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}   # Draw on the Sheet again
    (op,) = _pencil_ops(scene)
    _same_mm(_mm(scene, op), before)

    if not GPV3:   # v2: the brush's line width, in the drawing's units
        add_stroke(scene, "pencil", [(10, 50), (60, 50)], line_width=6)
        assert _pencil_ops(scene)[1]["width"] == pytest.approx(3)


def test_sheet_size_change_moves_the_outline_not_the_strokes(sheet):
    scene = sheet
    s = scene.pencilvox
    add_stroke(scene, "pencil", [(10, 10), (60, 40)], line_width=8)
    (op,) = _pencil_ops(scene)
    s.sheet.size_x, s.sheet.size_y = 200, 150
    assert _outline_voxels(scene) == [(0, 0), (200, 0), (200, 150), (0, 150)]
    (after,) = _pencil_ops(scene)
    assert after["points"] == op["points"] and after["width"] == op["width"]
    s.sheet.preset = "demo"                      # a preset brings its own size
    assert (s.sheet.size_x, s.sheet.size_y) == (1024, 768)
    assert _outline_voxels(scene) == [(0, 0), (1024, 0), (1024, 768), (0, 768)]
    (after,) = _pencil_ops(scene)
    assert after["points"] == op["points"]


def test_an_empty_drawing_takes_the_new_voxel_size(sheet):
    from pencilvox import drawing
    scene = sheet
    scene.pencilvox.sheet.voxel_size_mm = 0.05
    assert drawing.line_width_voxels(scene) == pytest.approx(1.0)
    assert _outline_voxels(scene) == [(0, 0), (96, 0), (96, 64), (0, 64)]
    add_stroke(scene, "pencil", [(10, 10), (60, 40)], line_width=6)
    assert _pencil_ops(scene)[0]["width"] == pytest.approx(6)


def test_choosing_a_preset_applies_its_size(addon):
    from pencilvox import properties
    from pencilvox.core import drawing_doc as dd
    sh = bpy.context.scene.pencilvox.sheet
    for name, _label, size, _desc in dd.PAPER_PRESETS:
        sh.preset = name
        assert (sh.size_x, sh.size_y) == tuple(size), name
        assert sh.voxel_size_mm == pytest.approx(dd.PRESET_VOXEL_SIZES[name]), name
        item = sh.bl_rna.properties["preset"].enum_items[name]
        # The sheet it sets and, from the native memory guard, what its blank bake needs.
        assert "Sets the sheet to %d x %d voxels of %g mm" % (tuple(size) + (dd.PRESET_VOXEL_SIZES[name],)) \
            in item.description
        assert re.search(r"a blank bake needs about \d+(\.\d)? (MiB|GiB)$", item.description), item.description
    sh.preset = "a4"
    assert (sh.size_x, sh.size_y, round(sh.voxel_size_mm, 3)) == (5250, 7425, 0.04)
    assert round(sh.size_x * sh.voxel_size_mm) == 210 and round(sh.size_y * sh.voxel_size_mm) == 297
    assert sh.bl_rna.properties["size_x"].subtype == 'NONE'
    assert properties.PRESET_SIZES["table1-1"] == (2048, 1536)


def test_the_imported_layer_follows_the_sheet(sheet):
    """An imported document's operations are in voxels: its layer is redrawn
    at the sheet's voxels after a voxel size change (Draw on the Sheet too)."""
    from pencilvox import drawing, drawing_ops
    from pencilvox.core import gp_strokes as gs
    from pencilvox.gpencil import api as gp
    scene = sheet
    doc, _ = drawing.build_document(scene)
    doc["operations"] = [{"tool": "pencil", "pencil": "Red", "width": 4, "pressure": 0.5,
                          "points": [[20, 10, 0.5], [70, 30, 0.5]]}]
    drawing_ops.apply_document(bpy.context, doc)

    def first_point():
        ob = drawing.find_drawing(scene)
        layer = gp.get_layer(ob.data, gs.IMPORTED_LAYER)
        m = drawing.matrix_tuple(gp.layer_matrix(ob, layer))
        sh = gs.Sheet(drawing.voxel_size_m(scene), gs.inverse(drawing.sheet_matrix(scene)))
        (st,) = gp.read_strokes(ob, layer)
        return sh.to_voxels(gs.transform(m, st.co[0]))

    assert first_point() == pytest.approx((20, 10), abs=1e-3)
    scene.pencilvox.sheet.voxel_size_mm = 0.05
    assert first_point() == pytest.approx((20, 10), abs=1e-3)
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    assert first_point() == pytest.approx((20, 10), abs=1e-3)
