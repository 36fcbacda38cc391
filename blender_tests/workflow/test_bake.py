# SPDX-License-Identifier: GPL-3.0-or-later
"""Bakes through the operators (-b runs execute(): the same job, in this thread)."""
import json
import os
import shutil

import bpy
import numpy as np
import pytest

from conftest import add_stroke, blue_material, red_material, small_render


def _canvas(pv, scene):
    """The scene's canvas: in memory after a bake, else canvas.vdb."""
    from pencilvox import bake
    from pencilvox.core import bake_job
    path = os.path.join(bake.cache_dir(scene), "canvas.vdb")
    return bake_job.cached_canvas(path) or pv.read_vdb(path)


def _same(a, b):
    assert a.size == b.size
    for name in ("pigment", "pigment_k", "pigment_s"):
        assert np.array_equal(getattr(a, name)(), getattr(b, name)()), name
    assert np.array_equal(a.pulp, b.pulp) and np.array_equal(a.talc, b.talc)


def _strokes(scene, n, y0, material, tool="pencil"):
    for i in range(n):
        y = y0 + 4 * i
        add_stroke(scene, tool, [(6, y), (48, y + 2), (90, y + 1)], [0.9, 0.6, 0.3], line_width=6,
                   material=material if tool == "pencil" else None)


def test_first_bake_makes_two_volumes(sheet, pv):
    s = sheet.pencilvox
    _strokes(sheet, 3, 8, red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert "Baked all 3 strokes" in s.bake.status
    paper, pig = s.paper_object, s.pigment_object
    assert paper.type == 'VOLUME' and pig.type == 'VOLUME'
    assert "paper" in {g.name for g in paper.data.grids}      # canvas.vdb: format 2
    assert {"pigment_k", "pigment_s"} <= {g.name for g in pig.data.grids}
    assert not {"paper", "pulp"} & {g.name for g in pig.data.grids}
    assert paper.data.filepath.startswith("//") and pig.data.filepath.endswith("pigment.vdb")
    # beside the .blend
    cache = bpy.path.abspath(s.bake.cache_dir)
    assert os.path.dirname(os.path.dirname(os.path.normpath(cache))) == os.path.dirname(bpy.data.filepath)
    # materials: paper only / pigment only
    attrs = lambda ob: {n.attribute_name for n in ob.data.materials[0].node_tree.nodes
                        if n.bl_idname == "ShaderNodeAttribute"}
    # (pulp + talc: format 1 files, in the same material)
    assert attrs(paper) == {"paper", "pulp", "talc"} and attrs(pig) == {"pigment_k", "pigment_s"}
    assert s.bake.baked_operations == 3
    # The sheet in the 3D view: a plane with the preview, not rendered.
    plane = bpy.data.objects["Pencilvox Sheet"]
    assert plane.hide_render and plane.data.materials[0].node_tree.nodes["pv_preview"].image == \
        bpy.data.images["Pencilvox Preview"]
    assert tuple(bpy.data.images["Pencilvox Preview"].size) == (96, 64)
    assert plane.dimensions[0] == pytest.approx(96 * 2e-5)
    assert json.loads(s.bake.baked_document)["operations"] == \
        json.loads(json.dumps(__import__("pencilvox").drawing.build_document(sheet)[0]))["operations"]


def test_incremental_bake_equals_full_bake(sheet, pv):
    from pencilvox import drawing
    s = sheet.pencilvox
    _strokes(sheet, 3, 8, red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    canvas_file = os.path.join(bpy.path.abspath(s.bake.cache_dir), "canvas.vdb")
    paper_mtime = os.path.getmtime(canvas_file)
    _strokes(sheet, 2, 30, blue_material())
    add_stroke(sheet, "eraser", [(10, 10), (60, 12)], [0.8, 0.8], line_width=10)
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert "3 new strokes" in s.bake.status, s.bake.status
    assert os.path.getmtime(canvas_file) == paper_mtime    # only pigment.vdb was rewritten
    inc = _canvas(pv, sheet)
    doc, _ = drawing.build_document(sheet)
    assert len(doc["operations"]) == 6
    full = pv.draw(json.dumps(doc))
    _same(inc, full)
    assert inc.total_pigment() > 0
    # Saving the .blend writes canvas.vdb; it holds the same canvas.
    bpy.ops.wm.save_mainfile()
    _same(pv.read_vdb(canvas_file), full)
    # Nothing new: nothing to do.
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert s.bake.status.startswith("Up to date")


def test_changed_paper_bakes_everything_again(sheet, pv):
    s = sheet.pencilvox
    _strokes(sheet, 2, 8, red_material())
    bpy.ops.pencilvox.bake()
    s.sheet.seed = 99
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert "all 2 strokes" in s.bake.status and "seed" in s.bake.status


def test_water_strokes(sheet, pv):
    """Water strokes go into the document and the solver moves soluble pigment
    with them; the incremental bake (water after pencil) equals a full bake."""
    from pencilvox import drawing
    s = sheet.pencilvox
    s.pencils["Red"].water_soluble = 1.0
    s.pencils["Red"].binder = 0.1
    _strokes(sheet, 4, 8, red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    before = pv.read_vdb(os.path.join(bpy.path.abspath(s.bake.cache_dir), "canvas.vdb"))
    s.water_tool.water = 1.0
    s.water_tool.kernel_length = 30
    add_stroke(sheet, "water", [(6, 14), (90, 16)], [0.9, 0.9], line_width=20)
    doc, _ = drawing.build_document(sheet)
    assert doc["operations"][-1]["tool"] == "water" and doc["operations"][-1]["water"] == 1.0
    pv.validate_document(json.dumps(doc))          # the solver has the water tool
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert "1 new stroke" in s.bake.status
    after = _canvas(pv, sheet)
    _same(after, pv.draw(json.dumps(doc)))
    assert not np.array_equal(after.pigment(), before.pigment())   # the water moved pigment
    assert after.total_pigment() <= before.total_pigment() + 1e-6


def test_cancel_keeps_previous_result(sheet, pv):
    """The job the modal operator runs, cancelled from another thread."""
    import time
    from pencilvox import bake
    s = sheet.pencilvox
    _strokes(sheet, 2, 8, red_material())
    bpy.ops.pencilvox.bake()
    before = pv.read_vdb(os.path.join(bake.cache_dir(sheet), "canvas.vdb"))   # a copy: the job
    _strokes(sheet, 12, 20, blue_material())                                  # works in place
    job, ledger = bake.prepare(bpy.context)
    job.plan.document["operations"] = job.plan.document["operations"] * 300
    job.plan.new_operations = len(job.plan.document["operations"])
    job.start()
    while job.progress.fraction <= 0.0 and job.is_alive():
        time.sleep(0.002)
    job.cancel()
    assert job.wait(60) and job.cancelled
    level, msg = bake.finish(bpy.context, job, ledger)
    assert level == 'WARNING' and "previous result is kept" in msg
    _same(_canvas(pv, sheet), before)
    assert s.bake.baked_operations == 2
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}       # and the next bake goes on from there
    assert "12 new strokes" in s.bake.status


def test_errors_are_reports_and_blender_goes_on(sheet, pv):
    s = sheet.pencilvox
    s.sheet.size_x = 32768
    s.sheet.size_y = 32768
    s.sheet.depth = 255
    with pytest.raises(RuntimeError, match="needs"):
        bpy.ops.pencilvox.bake()
    assert "needs" in s.bake.status and not s.bake.is_baking
    s.sheet.size_x = s.sheet.size_y = 64
    s.sheet.depth = 5
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}


def test_reopen_restores_and_rebuilds(sheet, pv, tmp_path):
    from pencilvox import bake
    s = sheet.pencilvox
    _strokes(sheet, 3, 8, red_material())
    add_stroke(sheet, "eraser", [(10, 10), (60, 12)], [0.8, 0.8], line_width=10)
    bpy.ops.pencilvox.bake()
    original = _canvas(pv, sheet)
    bpy.ops.wm.save_mainfile()
    blend = bpy.data.filepath
    # Reopen with the cache beside the .blend: the volumes load it.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=blend)
    s = bpy.context.scene.pencilvox
    assert not bake.canvas_missing(bpy.context.scene)
    assert s.pigment_object.data.grids.load() and s.paper_object.data.grids.load()
    assert os.path.isfile(bpy.path.abspath(s.pigment_object.data.filepath))
    # The cache gone: Rebuild makes the same voxels from the saved document.
    cache = bpy.path.abspath(s.bake.cache_dir)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    shutil.rmtree(cache)
    bpy.ops.wm.open_mainfile(filepath=blend)
    scene = bpy.context.scene
    s = scene.pencilvox
    assert bake.canvas_missing(scene) and "missing" in s.bake.status
    assert bpy.ops.pencilvox.restore_canvas() == {'FINISHED'}
    assert not bake.canvas_missing(scene)
    _same(_canvas(pv, scene), original)
    assert s.pigment_object.data.grids.is_loaded
    # and baking goes on incrementally from the rebuilt canvas
    _strokes(scene, 1, 40, blue_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'} and "1 new stroke" in s.bake.status


def test_preview_image(sheet, pv):
    from pencilvox import preview
    with pytest.raises(RuntimeError, match="Bake first"):
        bpy.ops.pencilvox.preview()
    _strokes(sheet, 4, 8, red_material())
    bpy.ops.pencilvox.bake()
    assert bpy.ops.pencilvox.preview() == {'FINISHED'}
    img = bpy.data.images[preview.PREVIEW_IMAGE]
    assert tuple(img.size) == (96, 64)
    px = np.empty(96 * 64 * 4, np.float32)
    img.pixels.foreach_get(px)
    px = px.reshape(64, 96, 4)
    # Blender row r is sheet row y = r; strokes at y 8..24 are red, y 40..60 bare.
    drawn, bare = px[10:22, 20:80, :3], px[44:60, 20:80, :3]
    assert drawn[..., 1].mean() < bare[..., 1].mean() - 0.05
    assert drawn[..., 0].mean() > drawn[..., 1].mean()


def test_render_sets_up_the_scan(sheet, pv):
    _strokes(sheet, 1, 8, red_material())
    bpy.ops.pencilvox.bake()
    assert bpy.ops.pencilvox.render() == {'FINISHED'}
    scene = bpy.context.scene
    assert scene.camera is not None and scene.camera.data.type == 'ORTHO'
    assert scene.render.engine == 'CYCLES'
    scene.pencilvox.preset = "desk"
    assert bpy.ops.pencilvox.render() == {'FINISHED'}
    assert scene.camera.data.type == 'PERSP'
    assert bpy.data.objects["Pencilvox Sheet"].hide_render      # the viewport sheet stays out of renders


def test_cycles_renders_the_two_volumes(sheet, pv, tmp_path):
    """Paper and pigment as two volume objects render together: red where the
    red pencil went, light paper elsewhere."""
    _strokes(sheet, 5, 20, red_material())
    bpy.ops.pencilvox.bake()
    px = small_render(sheet, tmp_path)
    drawn = px[22:36, 15:80, :3].mean(axis=(0, 1))      # Blender row r = sheet y r
    bare = px[45:60, 15:80, :3].mean(axis=(0, 1))
    assert bare.min() > 0.5, bare
    assert drawn[0] > drawn[1] + 0.2 and drawn[1] < bare[1] - 0.3, (drawn, bare)


def test_rebake_shows_the_new_pigment_in_blender(sheet, pv):
    """The pigment volume Blender shows follows each bake (Blender 4.2+ caches
    a .vdb by path: the same path reloaded gives the old grids)."""
    from mathutils import Vector
    s = sheet.pencilvox
    add_stroke(sheet, "pencil", [(6, 8), (40, 9)], [0.9, 0.9], material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
    bpy.context.view_layer.update()

    def top_y():
        ob = s.pigment_object.evaluated_get(bpy.context.evaluated_depsgraph_get())
        return max((ob.matrix_world @ Vector(c)).y for c in ob.bound_box)

    before = top_y()
    add_stroke(sheet, "pencil", [(6, 50), (40, 52)], [0.9, 0.9], material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
    bpy.context.view_layer.update()
    vs = s.sheet.voxel_size_mm / 1000.0
    assert before < 20 * vs < 48 * vs < top_y(), (before / vs, top_y() / vs)


def test_a_sheet_too_big_for_a_3d_texture_shows_its_preview(sheet, pv):
    """Past the viewport's 3D texture (core/viewport.py) the volumes show their
    bounds, not "Could not allocate 3D texture", and the sheet plane shows the
    preview, at most 4096 pixels on its longer side; a sheet that fits again
    gets its volumes back."""
    from pencilvox.core import viewport
    s = sheet.pencilvox
    s.sheet.size_x, s.sheet.size_y = 4200, 40        # wider than a 3D texture and than the preview cap
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    add_stroke(sheet, "pencil", [(100, 20), (4100, 20)], line_width=8)
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
    for ob in (s.paper_object, s.pigment_object):
        assert ob.display_type == 'BOUNDS', ob.name
    assert tuple(bpy.data.images["Pencilvox Preview"].size) == viewport.preview_size(4200, 40) == (4096, 39)
    assert bpy.ops.pencilvox.preview() == {'FINISHED'}
    assert tuple(bpy.data.images["Pencilvox Preview"].size) == (4096, 39)

    s.sheet.size_x, s.sheet.size_y = 96, 64
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
    for ob in (s.paper_object, s.pigment_object):
        assert ob.display_type == 'TEXTURED', ob.name
    assert tuple(bpy.data.images["Pencilvox Preview"].size) == (96, 64)
