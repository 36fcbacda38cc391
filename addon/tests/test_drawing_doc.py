# SPDX-License-Identifier: GPL-3.0-or-later
"""Documents from the add-on's settings and the bake plan (core/drawing_doc.py)."""
import json

import pytest

from pencilvox.core import drawing_doc as dd


def _doc(ops, seed=7, pencils=None, paper=None):
    paper = paper or dd.paper_dict("small", (128, 96), 6, 0.02)
    pencils = pencils or {"Red": dd.pencil_dict(color=(0.75, 0.15, 0.17)),
                          "Umber": dd.pencil_dict(pigment="burnt_umber", hardness=0.7)}
    return dd.build_document(paper, seed, pencils, ops)


def _stroke(y, pencil="Red"):
    return {"tool": "pencil", "pencil": pencil, "width": 8, "pressure": 0.5,
            "points": [[10, y, 0.8], [100, y + 3, 0.4]]}


def test_paper_dict_and_float32_noise():
    p = dd.paper_dict("table1-2", (300, 200), 8, 0.019999999552965164,
                      fibers={"radius": 3.0000001192092896, "fringe": 0.015},
                      talc={"thickness": 5.0})
    assert p == {"preset": "table1-2", "size": [300, 200], "depth": 8, "voxel_size_mm": 0.02,
                 "pulp": {"radius": 3.0, "fringe": 0.015}, "talc": {"thickness": 5.0}}
    with pytest.raises(ValueError, match="preset"):
        dd.paper_dict("napkin")
    with pytest.raises(ValueError, match="size"):
        dd.paper_dict("small", (0, 10))
    with pytest.raises(ValueError, match="unknown field"):
        dd.paper_dict("small", fibers={"colour": 1})


def test_fields_defaults_inside_their_ranges():
    for fields in (dd.FIBER_FIELDS, dd.TALC_FIELDS):
        for key, _label, default, lo, hi, _desc in fields:
            assert lo <= default <= hi, key


def test_pencil_dict_color_or_pigment():
    assert dd.pencil_dict(color=(1.0, 0.0, 0.5), hardness=0.25) == \
        {"color": "#ff0080", "hardness": 0.25, "binder": 0.5, "water_soluble": 0.0}
    assert dd.pencil_dict(pigment="cerulean_blue", water_soluble=0.8)["pigment"] == "cerulean_blue"
    with pytest.raises(ValueError):
        dd.pencil_dict(color=(1, 0, 0), pigment="cerulean_blue")
    with pytest.raises(ValueError):
        dd.pencil_dict(pigment="unobtainium")
    with pytest.raises(ValueError):
        dd.pencil_dict(color="#000000", binder=1.5)
    assert dd.hex_srgb(dd.srgb_hex((0.2, 0.4, 0.6))) == pytest.approx((0.2, 0.4, 0.6), abs=1 / 255)


def test_pigment_swatches_look_like_their_names():
    r, g, b = dd.pigment_display_srgb("cadmium_yellow")
    assert r > 0.6 and g > 0.5 and b < 0.2
    r, g, b = dd.pigment_display_srgb("french_ultramarine")
    assert b > r and b > g


def test_build_document_keeps_used_pencils_only():
    doc = _doc([_stroke(10)])
    assert list(doc["pencils"]) == ["Red"]
    assert doc["format"] == "pencilvox.drawing/1" and doc["seed"] == 7
    with pytest.raises(ValueError, match="Ghost"):
        _doc([_stroke(10, "Ghost")])
    assert "pencils" not in _doc([])


def test_plan_full_continue_none():
    a = _doc([_stroke(10), _stroke(20)])
    assert dd.plan_bake(None, a).kind == "full"
    baked = json.loads(json.dumps(a))
    assert dd.plan_bake(baked, a).kind == "none"
    b = _doc([_stroke(10), _stroke(20), _stroke(30, "Umber")])
    plan = dd.plan_bake(baked, b)
    assert plan.kind == "continue" and plan.new_operations == 1 and plan.total_operations == 3
    assert plan.document["operations"] == [_stroke(30, "Umber")]
    assert list(plan.document["pencils"]) == ["Umber"]
    assert plan.document["seed"] == 7 and plan.document["paper"] == a["paper"]


@pytest.mark.parametrize("change, reason", [
    (lambda: _doc([_stroke(20), _stroke(10)]), "removed or changed"),
    (lambda: _doc([_stroke(10)]), "removed or changed"),
    (lambda: _doc([_stroke(10), _stroke(20)], seed=8), "seed"),
    (lambda: _doc([_stroke(10), _stroke(20)], paper=dd.paper_dict("small", (128, 97))), "paper"),
    (lambda: _doc([_stroke(10), _stroke(20)],
                  pencils={"Red": dd.pencil_dict(color=(0.1, 0.15, 0.17))}), "pencil 'Red'"),
])
def test_plan_falls_back_to_full(change, reason):
    baked = _doc([_stroke(10), _stroke(20)])
    plan = dd.plan_bake(baked, change())
    assert plan.kind == "full" and reason in plan.reason
    assert plan.document["operations"] == change()["operations"]
