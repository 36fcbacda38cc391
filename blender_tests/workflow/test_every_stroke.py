# SPDX-License-Identifier: GPL-3.0-or-later
"""Issue 12: no stroke dropped, no wrong pencil.  Strokes on any layer bake by
the layer rule, taps make dots, imported SVG drawings keep their colours and
fills (hatched or counted), and the panel counts what it will not bake."""
import os

import bpy
import numpy as np
import pytest

from conftest import GPV3, add_stroke, red_material

# An SVG shipped by a Debian package (postgresql-common): graphviz boxes
# filled in colour with black outlines, and arrows.
SVG = "/usr/share/doc/postgresql-common/dependencies.svg"
LOGO = "/usr/share/icons/hicolor/scalable/apps/blender.svg"   # blender-data: wherever Debian's Blender is


def _doc(scene):
    from pencilvox import drawing
    return drawing.build_document(scene)[0]


def _pigment(pv, scene):
    from pencilvox import bake
    from pencilvox.core import bake_job
    path = os.path.join(bake.cache_dir(scene), "canvas.vdb")
    return (bake_job.cached_canvas(path) or pv.read_vdb(path)).pigment()


def test_strokes_on_other_layers_bake_by_their_material(sheet):
    from pencilvox import drawing
    add_stroke(sheet, "pencil", [(5, 5), (40, 5)], material=red_material(), layer="Sketch")
    add_stroke(sheet, "pencil", [(5, 20), (40, 20)], material=red_material(), layer="Guides")
    add_stroke(sheet, "pencil", [(5, 30), (40, 30)], material=red_material(), layer="Guides")
    add_stroke(sheet, "pencil", [(5, 40), (40, 40)], material=red_material())
    doc = _doc(sheet)
    assert [op["pencil"] for op in doc["operations"]] == ["Red"] * 4
    assert [op["points"][0][1] for op in doc["operations"]] == [5.0, 20.0, 30.0, 40.0]  # other layers first
    # The panel's Layers: every layer listed; Ignore is counted with its reason.
    s = sheet.pencilvox
    drawing.sync_layer_tools(sheet)
    assert {"Pencil", "Water", "Eraser", "Sketch", "Guides"} <= {e.name for e in s.layer_tools}
    assert "Sheet" not in s.layer_tools
    s.layer_tools["Guides"].tool = 'IGNORE'
    s.layer_tools["Sketch"].tool = 'ERASER'
    doc = _doc(sheet)
    assert [op["tool"] for op in doc["operations"]] == ["eraser", "pencil"]
    total, skipped = drawing.stroke_summary(sheet)
    from pencilvox import ui
    assert total == 2
    assert ui.skip_lines(skipped) == ["2 strokes skipped: layer 'Guides' is set to Ignore"]


def test_layer_tools_survive_save_and_reopen(sheet, tmp_path):
    from pencilvox import drawing
    add_stroke(sheet, "pencil", [(5, 5), (40, 5)], material=red_material(), layer="Guides")
    drawing.sync_layer_tools(sheet)
    sheet.pencilvox.layer_tools["Guides"].tool = 'IGNORE'
    path = str(tmp_path / "layers.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    assert scene.pencilvox.layer_tools["Guides"].tool == 'IGNORE'
    assert _doc(scene)["operations"] == []
    assert drawing.stroke_summary(scene)[1] == {("stroke", "layer 'Guides' is set to Ignore"): 1}


def test_a_tap_bakes_a_dot(sheet, pv):
    """A one-point stroke drawn through the real GP API, and one shorter than 2 voxels."""
    add_stroke(sheet, "pencil", [(30.0, 30.0)], [0.8], line_width=12, material=red_material())
    add_stroke(sheet, "pencil", [(70.0, 30.0), (70.8, 30.3)], [0.8, 0.8], line_width=12,
               material=red_material())
    ops = _doc(sheet)["operations"]
    assert len(ops[0]["points"]) == 1 and ops[0]["width"] == pytest.approx(12.0, abs=1e-3)
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    column = _pigment(pv, sheet).sum(axis=2)
    for cx in (30, 70):
        near = column[cx - 8:cx + 8, 22:38].sum()
        assert near > 1.0, (cx, near)
    assert column.sum() == pytest.approx(column[22:78, 22:38].sum())   # nothing but the two dots


def _import_svg(scene, join=True, path=SVG):
    """Blender's own SVG import, laid flat on the sheet and joined into the
    drawing (``join``=False: the imported object as it comes)."""
    from pencilvox import drawing
    d, f = os.path.split(path)
    if GPV3:
        if not hasattr(bpy.ops.wm, "grease_pencil_import_svg"):
            pytest.skip("Blender %s has no Grease Pencil SVG import" % bpy.app.version_string)
        result = bpy.ops.wm.grease_pencil_import_svg(filepath=path, directory=d + "/", files=[{"name": f}])
    else:
        result = bpy.ops.wm.gpencil_import_svg(filepath=path, directory=d + "/", files=[{"name": f}])
    assert result == {'FINISHED'}
    svg = bpy.context.view_layer.objects.active
    ob = drawing.find_drawing(scene)
    assert svg is not None and svg != ob and svg.type == ob.type
    if not join:
        return svg
    # The import stands in the X-Z plane: lay it on the sheet, scaled into it.
    from mathutils import Matrix, Vector
    from pencilvox.gpencil import api as gp
    local = [Vector(c) for layer in svg.data.layers for st in gp.read_strokes(svg, layer) for c in st.co]
    flat = Matrix.Rotation(np.pi / 2, 4, 'X')        # the SVG's up (+z) becomes the sheet's +y
    pts = [flat @ c for c in local]
    x0, x1 = min(p.x for p in pts), max(p.x for p in pts)
    y0 = min(p.y for p in pts)
    sheet_w = 96 * 2e-5
    k = 0.9 * sheet_w / (x1 - x0)
    to_world = Matrix.Translation((0.05 * sheet_w - k * x0, 0.05 * sheet_w - k * y0, 0.0)) @ \
        Matrix.Scale(k, 4) @ flat
    # the points moved in the SVG's data, in the drawing's object space (joins keep them)
    svg.matrix_world = ob.matrix_world.copy()
    m = ob.matrix_world.inverted() @ Matrix.Translation((0, 0, 7 * 2e-5)) @ to_world
    for layer in svg.data.layers:
        if GPV3:
            for frame in layer.frames:
                attr = frame.drawing.attributes["position"]
                for pt in attr.data:
                    pt.vector = m @ Vector(pt.vector)
        else:
            for frame in layer.frames:
                for st in frame.strokes:
                    for pt in st.points:
                        pt.co = m @ Vector(pt.co)
    svg.data.update_tag()
    bpy.context.view_layer.update()
    for o in bpy.context.view_layer.objects:
        o.select_set(o == svg)
    bpy.context.view_layer.objects.active = svg
    assert bpy.ops.object.transform_apply(location=False, rotation=True, scale=True) == {'FINISHED'}
    for o in bpy.context.view_layer.objects:
        o.select_set(o in (svg, ob))
    bpy.context.view_layer.objects.active = ob
    assert bpy.ops.object.join() == {'FINISHED'}
    bpy.context.view_layer.update()
    return svg


@pytest.mark.skipif(not os.path.exists(LOGO), reason="%s (blender-data) is not installed" % LOGO)
def test_a_drawing_not_joined_is_counted_not_dropped(sheet):
    """An SVG imported beside the drawing is not baked until it is joined
    into it; the panel says how many strokes wait there, and where."""
    from pencilvox import drawing
    from pencilvox.gpencil import api as gp
    scene = bpy.context.scene
    before, skipped = drawing.stroke_summary(scene)
    assert not skipped
    svg = _import_svg(scene, join=False, path=LOGO)
    bpy.context.view_layer.update()   # the depsgraph handler counts the objects apart
    n = sum(gp.stroke_count(layer) for layer in svg.data.layers)
    total, skipped = drawing.stroke_summary(scene)
    assert n > 0 and total == before
    assert [(k, v) for k, v in skipped.items() if svg.name in k[1] and "join" in k[1]] and \
        sum(v for k, v in skipped.items() if svg.name in k[1]) == n, skipped
    bpy.data.objects.remove(svg)
    bpy.context.view_layer.update()
    assert drawing.stroke_summary(scene)[1] == {}


@pytest.mark.skipif(not os.path.exists(SVG), reason="%s (postgresql-common) is not installed" % SVG)
def test_an_imported_svg_keeps_its_colours_and_fills(sheet, pv):
    from pencilvox import drawing, ui
    _import_svg(sheet)
    doc = _doc(sheet)
    ops = doc["operations"]
    assert len(ops) > 20, "the joined SVG's strokes are baked"
    pencils = doc["pencils"]
    colours = {pencils[op["pencil"]]["color"] for op in ops}
    assert len(colours) >= 3, colours          # the boxes' fill colours and the black lines
    fills = [op for op in ops if " fill " in op["pencil"]]
    lines = [op for op in ops if " fill " not in op["pencil"]]
    assert fills and lines
    assert all(op["width"] == 4.0 for op in fills)        # hatched at the default spacing
    assert max(op["width"] for op in lines) > 1.0         # not 1-voxel outlines
    total, skipped = drawing.stroke_summary(sheet)
    assert total > 20 and skipped == {}
    # Fills left out are counted, never silently dropped.
    sheet.pencilvox.pencil_tool.fills = 'LEAVE_OUT'
    left = _doc(sheet)["operations"]
    assert len(left) == len(ops) - len(fills)
    total, skipped = drawing.stroke_summary(sheet)
    (line,) = ui.skip_lines(skipped)
    assert line.endswith("fills left out: Fills is set to Leave out") and int(line.split()[0]) > 5
    sheet.pencilvox.pencil_tool.fills = 'HATCH'
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    pts = np.array([p[:2] for op in _doc(sheet)["operations"] for p in op["points"]])
    assert _pigment(pv, sheet).sum() > 10.0, (sheet.pencilvox.bake.status, pts.min(axis=0), pts.max(axis=0))
