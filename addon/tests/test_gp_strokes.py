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
    dab = gs.convert_stroke(_stroke("pencil", [(7, 7)], [0.4]), sheet)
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
    assert e["pressure"] == pytest.approx(0.6) and e["softness"] == 0.9
    assert e["points"] == [[0.0, 0.0], [20.0, 0.0]]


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
