# SPDX-License-Identifier: GPL-3.0-or-later
"""Grease Pencil strokes to operations (core/gp_strokes.py)."""
import math

import pytest

from pencilvox.core import gp_strokes as gs

VS = 2e-5   # 0.02 mm


def _drawing_matrix(z=1.2e-4, scale=None):
    s = scale if scale is not None else gs.drawing_scale(VS)[0]
    return gs.matmul(gs.translation(0.0, 0.0, z), gs.scaling(s))


def _stroke(tool, vox_points, pressures, line_width=8, pencil="Red", matrix=None, pf=None):
    m = matrix or _drawing_matrix()
    pf = gs.drawing_scale(VS)[1] if pf is None else pf
    inv = gs.inverse(m)
    co = [gs.transform(inv, (x * VS, y * VS, 1.2e-4)) for x, y in vox_points]
    return gs.StrokeIn(tool, co, pressures, line_width, 0, pf, m, pencil if tool == "pencil" else None)


def test_drawing_scale_makes_line_width_one_voxel():
    for vs in (2e-5, 1e-4, 5e-4, 1e-3):
        scale, pf = gs.drawing_scale(vs)
        assert gs.MIN_PIXEL_FACTOR <= pf <= gs.MAX_PIXEL_FACTOR
        assert scale * pf / 1000.0 == pytest.approx(vs)
        m = gs.scaling(scale)
        assert gs.stroke_width_m(1, 0, pf, m) == pytest.approx(vs)


def test_pencil_stroke_coordinates_pressure_width():
    sheet = gs.Sheet(VS)
    st = _stroke("pencil", [(10, 20), (50.5, 20.25), (90, 60)], [0.2, 0.6, 1.0], line_width=8)
    op = gs.convert_stroke(st, sheet)
    assert op["tool"] == "pencil" and op["pencil"] == "Red"
    assert op["width"] == pytest.approx(8.0)
    assert op["points"] == [[10.0, 20.0, 0.2], [50.5, 20.25, 0.6], [90.0, 60.0, 1.0]]


def test_layer_line_change_object_scale_and_sheet_transform():
    # Layer thickness change adds to the line width; a paper object moved
    # and scaled by 2 halves the voxel coordinates and width.
    m = _drawing_matrix()
    sheet_matrix = gs.matmul(gs.translation(1e-3, 0.0, 0.0), gs.scaling(2.0))
    sheet = gs.Sheet(VS, gs.inverse(sheet_matrix))
    inv = gs.inverse(m)
    world = [(1e-3 + 2 * 40 * VS, 2 * 30 * VS, 0.0), (1e-3 + 2 * 80 * VS, 2 * 30 * VS, 0.0)]
    co = [gs.transform(inv, w) for w in world]
    st = gs.StrokeIn("pencil", co, [0.5, 0.5], 6, 2, gs.drawing_scale(VS)[1], m, "Red")
    op = gs.convert_stroke(st, sheet)
    assert op["points"] == [[40.0, 30.0, 0.5], [80.0, 30.0, 0.5]]
    assert op["width"] == pytest.approx(4.0)   # (6 + 2) voxels of world width / scale 2


def test_height_above_sheet_does_not_matter():
    sheet = gs.Sheet(VS)
    a = gs.convert_stroke(_stroke("pencil", [(5, 5), (30, 9)], [0.5, 0.5],
                                  matrix=_drawing_matrix(z=0.0)), sheet)
    b = gs.convert_stroke(_stroke("pencil", [(5, 5), (30, 9)], [0.5, 0.5],
                                  matrix=_drawing_matrix(z=0.05)), sheet)
    assert a == b


def test_pressure_factor_and_clamping_and_no_pressure():
    sheet = gs.Sheet(VS)
    st = _stroke("pencil", [(0, 0), (10, 0)], [0.5, 0.9])
    op = gs.convert_stroke(st, sheet, {"pencil": {"pressure_factor": 1.5}})
    assert [p[2] for p in op["points"]] == [0.75, 1.0]
    op = gs.convert_stroke(st, sheet, {"pencil": {"use_pressure": False, "pressure": 0.3}})
    assert op["points"] == [[0.0, 0.0], [10.0, 0.0]] and op["pressure"] == 0.3


def test_close_points_merge_and_dab():
    sheet = gs.Sheet(VS)
    st = _stroke("pencil", [(0, 0), (0.05, 0), (0.1, 0), (5, 0), (5.1, 0)], [0.1, 0.2, 0.3, 0.4, 0.5])
    op = gs.convert_stroke(st, sheet)
    assert [p[:2] for p in op["points"]] == [[0.0, 0.0], [5.1, 0.0]]
    tap = gs.convert_stroke(_stroke("pencil", [(7, 7)], [0.4]), sheet)   # the solver makes it a dot
    assert tap["points"] == [[7.0, 7.0, 0.4]]
    dab = gs.convert_stroke(_stroke("water", [(7, 7)], [0.4]), sheet)     # water needs two points
    assert len(dab["points"]) == 2 and dab["points"][0][:2] != dab["points"][1][:2]
    assert gs.convert_stroke(_stroke("pencil", [], []), sheet) is None


def test_water_and_eraser_operations():
    sheet = gs.Sheet(VS)
    w = gs.convert_stroke(_stroke("water", [(0, 0), (40, 0)], [0.5, 0.7], line_width=30), sheet,
                          {"water": {"water": 0.9, "kernel_length": 50}})
    assert set(w) == {"tool", "width", "thickness", "water", "pressure", "speed",
                      "kernel_length", "points"}
    assert w["tool"] == "water" and w["width"] == pytest.approx(30) and w["water"] == 0.9
    assert w["kernel_length"] == 50 and w["points"][1] == [40.0, 0.0, 0.7]
    e = gs.convert_stroke(_stroke("eraser", [(0, 0), (20, 0)], [0.4, 0.8], line_width=20), sheet,
                          {"eraser": {"aspect": 0.5, "softness": 0.9}})
    assert e["tool"] == "eraser" and e["axes"] == [10.0, 5.0]
    assert e["pressure"] == 0.5 and e["softness"] == 0.9   # for points without their own
    assert e["points"] == [[0.0, 0.0, 0.4], [20.0, 0.0, 0.8]]   # the tablet's pressure, point by point
    e = gs.convert_stroke(_stroke("eraser", [(0, 0), (20, 0)], [0.4, 0.8], line_width=20), sheet,
                          {"eraser": {"use_pressure": False, "pressure": 0.3}})
    assert e["pressure"] == 0.3 and e["points"] == [[0.0, 0.0], [20.0, 0.0]]


def test_pencil_stroke_needs_a_pencil():
    with pytest.raises(ValueError, match="material"):
        gs.convert_stroke(_stroke("pencil", [(0, 0), (4, 0)], [1, 1], pencil=None), gs.Sheet(VS))


def test_order_log_interleaves_layers():
    assert gs.sync_log("", {"pencil": 2, "water": 1}) == "PPW"
    assert gs.sync_log("PWP", {"pencil": 2, "water": 1, "eraser": 1}) == "PWPE"
    assert gs.sync_log("PWPE", {"pencil": 1, "water": 1, "eraser": 1}) == "PWE"
    assert gs.drawing_order("PWPE", {"pencil": 2, "water": 1, "eraser": 1}) == \
        [("pencil", 0), ("water", 0), ("pencil", 1), ("eraser", 0)]


def test_convert_drawing_keeps_ops_of_known_strokes():
    sheet = gs.Sheet(VS)
    layers = {"pencil": [_stroke("pencil", [(0, 0), (9, 9)], [0.5, 0.5])],
              "eraser": [_stroke("eraser", [(3, 3), (6, 6)], [0.5, 0.5])]}
    ops, ledger, _ = gs.convert_drawing(layers, sheet, {"eraser": {"softness": 0.2}}, "EP")
    assert [o["tool"] for o in ops] == ["eraser", "pencil"]
    assert ops[0]["softness"] == 0.2
    layers["pencil"].append(_stroke("pencil", [(1, 0), (9, 1)], [0.5, 0.5]))
    ops2, _, _ = gs.convert_drawing(layers, sheet, {"eraser": {"softness": 0.9}}, "EPP", ledger)
    assert ops2[:2] == ops           # the old eraser keeps softness 0.2
    assert len(ops2) == 3


def test_matrix_inverse():
    m = gs.matmul(gs.translation(1, 2, 3), gs.scaling(0.5))
    mi = gs.inverse(m)
    p = (0.3, -4.0, 2.0)
    assert gs.transform(mi, gs.transform(m, p)) == pytest.approx(p)
    with pytest.raises(ValueError):
        gs.inverse(gs.scaling(0.0))


def test_operation_polyline_round_trip_coordinates():
    m = _drawing_matrix()
    op = {"tool": "pencil", "pencil": "Red", "width": 6, "points": [[10, 11, 0.3], [40.5, 12]],
          "pressure": 0.7}
    pts, prs, width = gs.operation_polyline(op)
    assert prs == [0.3, 0.7] and width == 6
    local = gs.voxels_to_local(pts, gs.IDENTITY, gs.inverse(m), VS, 1.2e-4)
    st = gs.StrokeIn("pencil", local, prs, 6, 0, gs.drawing_scale(VS)[1], m, "Red")
    back = gs.convert_stroke(st, gs.Sheet(VS))
    assert back["points"] == [[10.0, 11.0, 0.3], [40.5, 12.0, 0.7]]
    assert math.isclose(back["width"], 6)


# -- every stroke accounted for: layers, fills, skips ---------------------------

def test_layer_rule():
    assert gs.layer_tool("Pencil") == ("pencil", None)
    assert gs.layer_tool("Water") == ("water", None)
    assert gs.layer_tool("Eraser") == ("eraser", None)
    assert gs.layer_tool("dependencies.svg") == ("pencil", None)      # a joined drawing's layer
    assert gs.layer_tool("Guides", "IGNORE") == (None, "layer 'Guides' is set to Ignore")
    assert gs.layer_tool("Guides", "WATER") == ("water", None)
    assert gs.layer_tool("Pencil", "ERASER") == ("eraser", None)
    assert gs.layer_tool("Sheet") == (None, None) and gs.layer_tool("Imported", "PENCIL") == (None, None)


def test_hatch_lines_are_clipped_to_the_polygon():
    square = [(0, 0), (10, 0), (10, 10), (0, 10)]
    lines = gs.hatch_polygon(square, 2.0, 0.0)
    assert [l[0][1] for l in lines] == [1.0, 3.0, 5.0, 7.0, 9.0]
    assert all(l[0][0] == pytest.approx(0.0) and l[1][0] == pytest.approx(10.0) for l in lines)
    # an L shape (concave): lines through both arms are cut in two where it is open
    ell = [(0, 0), (10, 0), (10, 4), (4, 4), (4, 10), (0, 10)]
    for (x0, y0), (x1, y1) in gs.hatch_polygon(ell, 1.0, 90.0):
        assert y0 == pytest.approx(0.0) and x0 == pytest.approx(x1)
        assert y1 == pytest.approx(10.0 if x0 < 4 else 4.0)
    # at 45 degrees every end lies on the outline, every middle inside it
    for (x0, y0), (x1, y1) in gs.hatch_polygon(square, 1.5, 45.0):
        for x, y in ((x0, y0), (x1, y1)):
            assert min(abs(x), abs(x - 10), abs(y), abs(y - 10)) < 1e-9
        mx, my = (x0 + x1) / 2, (y0 + y1) / 2
        assert 0 < mx < 10 and 0 < my < 10
    assert gs.hatch_polygon([(0, 0), (5, 5)], 1.0) == []          # a line has no inside


def test_later_fills_cover_earlier_ones():
    """An SVG paints its shapes in order, the later over the earlier: a fill's
    hatching leaves out what a later fill covers (the Blender logo's blue eye
    stays blue, not blue over orange)."""
    square = [(0, 0), (10, 0), (10, 10), (0, 10)]
    eye = [(4, -1), (6, -1), (6, 11), (4, 11)]
    for (x0, y0), (x1, y1) in gs.hatch_polygon(square, 2.0, 0.0, occluders=[eye]):
        assert x1 <= 4.0 + 1e-9 or x0 >= 6.0 - 1e-9          # nothing inside the eye
    assert len(gs.hatch_polygon(square, 2.0, 0.0, occluders=[eye])) == 10   # each line cut in two
    sheet = gs.Sheet(VS)
    body = _stroke("pencil", [(10, 10), (30, 10), (30, 30), (10, 30)], [1.0] * 4)
    body.fill_pencil, body.line = "Body fill", False
    pupil = _stroke("pencil", [(18, 0), (22, 0), (22, 40), (18, 40)], [1.0] * 4)
    pupil.fill_pencil, pupil.line = "Eye fill", False
    tools = {"pencil": {"hatch_spacing": 2.0, "hatch_angle_deg": 0.0}}
    ops, ledger, _ = gs.convert_drawing({}, sheet, tools, others=[body, pupil])
    for op in ops:
        if op["pencil"] == "Body fill":
            xs = sorted(p[0] for p in op["points"])
            assert xs[1] <= 18.0 + 1e-6 or xs[0] >= 22.0 - 1e-6, op
    assert {op["pencil"] for op in ops} == {"Body fill", "Eye fill"}
    assert gs.ledger_stroke_count(ledger) == 2
    # An SVG path with a hole imports as two strokes of one material: one
    # region (nonzero winding), so the hole, wound the other way, stays open.
    outer = _stroke("pencil", [(10, 10), (30, 10), (30, 30), (10, 30)], [1.0] * 4)
    hole = _stroke("pencil", [(15, 15), (15, 25), (25, 25), (25, 15)], [1.0] * 4)      # clockwise
    for st in (outer, hole):
        st.fill_pencil, st.line = "Ring fill", False
    ring, ledger, _ = gs.convert_drawing({}, sheet, tools, others=[outer, hole])
    assert ring and gs.ledger_stroke_count(ledger) == 2
    for op in ring:
        (x0, y0), (x1, y1) = op["points"]
        if 15 < y0 < 25:
            assert sorted([x0, x1])[1] <= 15 + 1e-6 or sorted([x0, x1])[0] >= 25 - 1e-6, op
    # wound the same way it adds to the region instead (overlapping blobs of one colour)
    assert len(gs.hatch_region([[(0, 0), (10, 0), (10, 10), (0, 10)], [(2, 2), (8, 2), (8, 8), (2, 8)]],
                               2.0, 0.0)) == 5
    # the later fill does not change when an earlier one is drawn under it
    alone, _, _ = gs.convert_drawing({}, sheet, tools, others=[pupil])
    assert [op for op in ops if op["pencil"] == "Eye fill"] == alone


def test_fills_are_hatched_or_counted_and_hidden_lines_not_drawn():
    sheet = gs.Sheet(VS)
    box = [(10, 10), (30, 10), (30, 20), (10, 20), (10, 10)]
    filled = _stroke("pencil", box, [1.0] * 5)
    filled.fill_pencil, filled.line = "Fill #3b83eb", False
    empty = _stroke("pencil", [], [])
    tools = {"pencil": {"hatch_spacing": 2.0, "hatch_angle_deg": 0.0}}
    skipped = {}
    ops, ledger, _ = gs.convert_drawing({}, sheet, tools, others=[filled, empty], skipped=skipped)
    assert [op["pencil"] for op in ops] == ["Fill #3b83eb"] * 5       # no outline: the material hides it
    assert all(op["width"] == 2.0 and len(op["points"]) == 2 for op in ops)
    assert [op["points"][0][1] for op in ops] == [11.0, 13.0, 15.0, 17.0, 19.0]
    assert skipped == {("stroke", "fewer than 1 point"): 1}
    # the ledger keeps the hatching when the settings change later
    again, _, _ = gs.convert_drawing({}, sheet, {"pencil": {"hatch_spacing": 5.0}}, others=[filled],
                                     ledger=ledger)
    assert again == ops
    skipped = {}
    left, _, _ = gs.convert_drawing({}, sheet, {"pencil": {"fills": "LEAVE_OUT"}}, others=[filled],
                                    skipped=skipped)
    assert left == [] and skipped == {("fill", "Fills is set to Leave out"): 1}
    assert gs.skip_message({("stroke", "layer 'Guides' is set to Ignore"): 3,
                            ("stroke", "fewer than 1 point"): 1}) == \
        "3 strokes skipped: layer 'Guides' is set to Ignore; 1 stroke skipped: fewer than 1 point"


def test_other_layers_come_first_and_keep_their_signatures():
    sheet = gs.Sheet(VS)
    a = _stroke("pencil", [(1, 1), (20, 1)], [0.5, 0.5])
    b = _stroke("pencil", [(1, 5), (20, 5)], [0.5, 0.5])
    ops, _, sigs = gs.convert_drawing({"pencil": [a]}, sheet, others=[b])
    assert [op["points"][0][1] for op in ops] == [5.0, 1.0]
    assert sigs[1] == gs.stroke_signature(a, sheet)


def test_eraser_operation_polyline_keeps_point_pressures():
    op = {"tool": "eraser", "axes": [6, 4], "pressure": 0.5, "points": [[0, 0, 0.2], [10, 0]]}
    pts, prs, width = gs.operation_polyline(op)
    assert pts == [(0.0, 0.0), (10.0, 0.0)] and prs == [0.2, 0.5] and width == 12.0
