# SPDX-License-Identifier: GPL-3.0-or-later
"""An artist's first hour (issue 12), from Blender's startup file: the
default Cube, Camera and Light are there when Draw on the Sheet is pressed."""
import os
import shutil

import bpy
import numpy as np
import pytest

from conftest import add_stroke, red_material


@pytest.fixture
def startup(request, tmp_path):
    """The startup file's scene (Cube, Camera, point Light), the add-on
    registered, a small sheet; not saved yet."""
    bpy.ops.wm.read_factory_settings()          # the cube scene (use_empty=False)
    assert {"Cube", "Camera", "Light"} <= set(bpy.data.objects.keys())
    request.getfixturevalue("addon")
    scene = bpy.context.scene
    s = scene.pencilvox
    s.sheet.preset = "small"
    s.sheet.size_x, s.sheet.size_y, s.sheet.depth = 96, 64, 5
    s.sheet.seed = 11
    return scene


def _unsaved_cache(scene):
    from pencilvox import bake
    path = bake.default_cache_dir(scene, blend="")
    shutil.rmtree(path, ignore_errors=True)     # an earlier test's unsaved bake in this process
    return path


def _rendered_lights(scene, view_layer):
    return sorted(ob.name for ob in scene.objects
                  if ob.type == 'LIGHT' and ob.visible_get(view_layer=view_layer) and not ob.hide_render)


def test_new_drawing_gets_its_own_layout(startup, tmp_path):
    scene, view_layer = startup, bpy.context.view_layer
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "first.blend"))
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    from pencilvox import drawing, scene_setup
    ob = drawing.find_drawing(scene)
    coll = scene_setup.find_drawing_collection(scene)
    assert coll is not None and ob.name in coll.objects
    # Nothing of the user's is deleted; it is out of the view layer (viewport and renders).
    for name in ("Cube", "Camera", "Light"):
        assert name in scene.objects, name
        assert not bpy.data.objects[name].visible_get(view_layer=view_layer), name
    # The drawing is seen, not rendered; the sheet has a camera and a sun of its own.
    assert ob.visible_get(view_layer=view_layer) and ob.hide_render
    assert scene.camera.name == scene_setup.CAMERA_NAME and scene.camera.name in coll.objects
    assert scene.camera.data.type == 'ORTHO'
    assert _rendered_lights(scene, view_layer) == [scene_setup.SUN_NAME]
    assert scene.render.engine == 'CYCLES'
    # The outliner's checkbox brings the user's collection back.
    lc = next(lc for lc in view_layer.layer_collection.children if lc.collection.name == "Collection")
    lc.exclude = False
    assert bpy.data.objects["Cube"].visible_get(view_layer=view_layer)


def test_render_shows_the_pencil_without_guides(startup, pv, tmp_path):
    """The first render of a drawing made in the startup file: lit paper, red
    where the pencil went, and no guide strokes (the eraser's pink guide over
    bare paper, the sheet's outline) composited over it."""
    scene = startup
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "render.blend"))
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    for i in range(5):
        y = 20 + 3 * i
        add_stroke(scene, "pencil", [(6, y), (48, y + 1), (90, y)], [0.9, 0.9, 0.9], line_width=6,
                   material=red_material())
    # An eraser stroke over bare paper: nothing to erase, its guide is pink.
    add_stroke(scene, "eraser", [(10, 50), (86, 50)], [1.0, 1.0], line_width=12)
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert bpy.ops.pencilvox.render() == {'FINISHED'}
    from pencilvox import scene_setup
    assert _rendered_lights(scene, bpy.context.view_layer) == [scene_setup.SUN_NAME]
    scene.cycles.samples = 4
    scene.cycles.volume_bounces = 4
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = 96, 64
    scene.render.image_settings.file_format = 'PNG'
    scene.render.filepath = str(tmp_path / "render.png")
    bpy.ops.render.render(write_still=True)
    px = np.array(bpy.data.images.load(scene.render.filepath).pixels[:], np.float32).reshape(64, 96, 4)
    drawn = px[21:33, 15:80, :3].mean(axis=(0, 1))      # Blender row r = sheet y r
    bare = px[36:44, 15:80, :3].mean(axis=(0, 1))
    erased = px[47:54, 15:80, :3].mean(axis=(0, 1))
    assert bare.min() > 0.5, bare                        # lit, not a black sheet
    assert drawn[0] > drawn[1] + 0.2, (drawn, bare)
    assert np.abs(erased - bare).max() < 0.05, (erased, bare)    # no pink guide
    edge = px[1:-1, 0, :3].mean(axis=0)                  # no grey outline at the sheet's edge
    assert np.abs(edge - bare).max() < 0.1, (edge, bare)


def _preview_pixels():
    from pencilvox import preview
    img = bpy.data.images[preview.PREVIEW_IMAGE]
    px = np.empty(len(img.pixels), np.float32)
    img.pixels.foreach_get(px)
    return px


def test_reopened_file_shows_the_baked_drawing(startup, pv, tmp_path):
    scene = startup
    blend = str(tmp_path / "reopen.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    add_stroke(scene, "pencil", [(6, 20), (90, 22)], [0.9, 0.9], line_width=8, material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    before = _preview_pixels()
    assert before.reshape(-1, 4)[:, :3].mean() > 0.3
    bpy.ops.wm.save_mainfile()
    # A second bake changes the preview: the next save packs it again.
    add_stroke(scene, "pencil", [(6, 40), (90, 42)], [0.9, 0.9], line_width=8, material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    after = _preview_pixels()
    assert not np.array_equal(after, before)
    bpy.ops.wm.save_mainfile()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=blend)
    from pencilvox import preview
    img = bpy.data.images[preview.PREVIEW_IMAGE]
    assert img.packed_file is not None
    np.testing.assert_allclose(_preview_pixels(), after, atol=1e-3)
    plane = bpy.data.objects[preview.SHEET_OBJECT]
    assert plane.data.materials[0].node_tree.nodes["pv_preview"].image == img


def test_first_save_moves_the_cache_beside_the_blend(startup, pv, tmp_path):
    from pencilvox import bake
    scene = startup
    s = scene.pencilvox
    unsaved = _unsaved_cache(scene)
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    add_stroke(scene, "pencil", [(6, 20), (90, 22)], [0.9, 0.9], line_width=8, material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert os.path.normpath(bpy.path.abspath(s.bake.cache_dir)) == os.path.normpath(unsaved)
    add_stroke(scene, "pencil", [(6, 40), (90, 42)], [0.9, 0.9], line_width=8, material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'} and "1 new stroke" in s.bake.status
    blend = str(tmp_path / "art" / "first.blend")
    os.makedirs(os.path.dirname(blend))
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    beside = os.path.join(str(tmp_path / "art"), "first_pencilvox", scene.name)
    assert not os.path.exists(unsaved)
    for name in ("canvas.vdb", "pigment.vdb"):
        assert os.path.isfile(os.path.join(beside, name)), name

    def stored_paths():
        s = bpy.context.scene.pencilvox
        paths = [s.bake.cache_dir]
        for ob in (s.paper_object, s.pigment_object):
            paths.append(ob.data.filepath)
            if ob.data.get("pencilvox_source_path"):
                paths.append(ob.data["pencilvox_source_path"])
        return paths

    for path in stored_paths():
        assert path.startswith("//first_pencilvox/"), stored_paths()
    # As written in the file: reopened, every path is still relative to it.
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.open_mainfile(filepath=blend)
    scene = bpy.context.scene
    for path in stored_paths():
        assert path.startswith("//first_pencilvox/"), stored_paths()
    assert not bake.canvas_missing(scene)
    assert scene.pencilvox.paper_object.data.grids.load()
    # The canvas saved there holds both bakes (the second was incremental, in memory).
    add_stroke(scene, "pencil", [(6, 55), (90, 56)], [0.9, 0.9], line_width=8, material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert "1 new stroke" in scene.pencilvox.bake.status, scene.pencilvox.bake.status


def test_rebuild_canvas_after_the_data_tab(startup, pv, tmp_path):
    """The Properties editor's volume Data tab calls grids.load() as it draws;
    with the cache missing that fails ("canvas.vdb not found"), and the failure
    used to stick: Rebuild Canvas then failed although it had written the file."""
    from pencilvox import bake
    scene = startup
    blend = str(tmp_path / "tab.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend)
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    add_stroke(scene, "pencil", [(6, 20), (90, 22)], [0.9, 0.9], line_width=8, material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    bpy.ops.wm.save_mainfile()
    cache = bpy.path.abspath(scene.pencilvox.bake.cache_dir)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    shutil.rmtree(cache)
    bpy.ops.wm.open_mainfile(filepath=blend)
    scene = bpy.context.scene
    s = scene.pencilvox
    assert bake.canvas_missing(scene)
    for ob in (s.paper_object, s.pigment_object):        # what the Data tab does
        assert not ob.data.grids.load() and "not found" in ob.data.grids.error_message
    assert bpy.ops.pencilvox.restore_canvas() == {'FINISHED'}, s.bake.status
    assert not bake.canvas_missing(scene)
    assert s.paper_object.data.grids.is_loaded and s.pigment_object.data.grids.is_loaded
    assert "pigment_k" in {g.name for g in s.pigment_object.data.grids}
