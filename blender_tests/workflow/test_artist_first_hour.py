# SPDX-License-Identifier: GPL-3.0-or-later
"""The artist's first hour (blender_tests/ui/first_hour_test.py) in background
mode: every Blender of the workflow suite (3.4 with Grease Pencil v2, the bpy
modules 4.5 and 5.0 with v3).

The same steps on Blender's startup file (the default Cube, Camera and
Light): Draw on the Sheet, the strokes of first_hour_plan.STROKES (written
through this Blender's own Grease Pencil API: there is no window to draw in
with the mouse), an SVG imported as Grease Pencil and joined into the
drawing, Bake, Preview, save, reopen, render.  Every check runs; the test
fails at the end with the list of those that failed.  The steps that need a
window skip with the reason (the tests below the main one).
"""
import json
import math
import os
import shutil
import sys
import tempfile

import bpy
import pytest

from conftest import GPV3, REPO, add_stroke

sys.path.insert(0, os.path.join(REPO, "blender_tests", "ui"))
import first_hour_plan as plan  # noqa: E402
import ui_steps  # noqa: E402

# 3.4: wm.gpencil_import_svg (Grease Pencil v2); 4.3 and later: wm.grease_pencil_import_svg.
SVG_IMPORT = "grease_pencil_import_svg" if "grease_pencil_import_svg" in dir(bpy.ops.wm) \
    else "gpencil_import_svg"


class Checks:
    def __init__(self):
        self.results = []

    def __call__(self, name, ok, detail=""):
        self.results.append((name, bool(ok), str(detail)))
        print("%s %s -- %s" % ("PASS" if ok else "FAIL", name, detail))
        return bool(ok)

    def failed(self):
        return [r for r in self.results if not r[1]]


@pytest.fixture
def startup_file():
    """Blender's startup file as an artist meets it (not the empty scene of the other tests)."""
    bpy.ops.wm.read_factory_settings(use_empty=False)
    yield


# -- Grease Pencil v2 / v3, the test's own reading ----------------------------------

def _layers(ob):
    return list(ob.data.layers)


def _lname(layer):
    return layer.name if GPV3 else layer.info


def _strokes(layer):
    if GPV3:
        frame = layer.current_frame() or (layer.frames[0] if len(layer.frames) else None)
        return list(frame.drawing.strokes) if frame is not None else []
    frame = layer.active_frame or (layer.frames[0] if len(layer.frames) else None)
    return list(frame.strokes) if frame is not None else []


def _matrix(ob, layer):
    return ob.matrix_world @ (layer.matrix_local if GPV3 else layer.matrix_layer)


def _co(pt):
    return pt.position if GPV3 else pt.co


def _set_co(pt, v):
    if GPV3:
        pt.position = v
    else:
        pt.co = v


def _fill_srgb(st):
    return plan.linear_to_srgb((st.fill_color if GPV3 else st.vertex_color_fill)[:3])


def _voxels(scene, world):
    from mathutils import Matrix
    from pencilvox import drawing
    vs = scene.pencilvox.sheet.voxel_size_mm / 1000.0
    v = Matrix(drawing.sheet_matrix(scene)).inverted() @ world
    return (v.x / vs, v.y / vs)


def _world(scene, x, y):
    from mathutils import Matrix, Vector
    from pencilvox import drawing
    vs = scene.pencilvox.sheet.voxel_size_mm / 1000.0
    ob = drawing.find_drawing(scene)
    w = Matrix(drawing.sheet_matrix(scene)) @ Vector((x * vs, y * vs, 0.0))
    w.z = ob.matrix_world.translation.z
    return w


def _stroke_voxels(scene, ob, layer):
    m = _matrix(ob, layer)
    return [[_voxels(scene, m @ _co(p)) for p in st.points] for st in _strokes(layer)]


_pixels, _image_pixels = ui_steps.load_pixels, ui_steps.image_pixels


# -- the steps -----------------------------------------------------------------------

def _draw(scene, check, state):
    from pencilvox import drawing
    from pencilvox.core import gp_strokes as gs
    s = scene.pencilvox
    ob = drawing.find_drawing(scene)
    state["drawn"] = {}
    for name, (tool, points) in plan.STROKES.items():
        if name == "blue line":
            s.active_pencil = 1          # the palette's second pencil
        layer = ob.data.layers[gs.LAYER_NAMES[tool]]
        n = len(_strokes(layer))
        add_stroke(scene, tool, points, [0.9] * len(points), line_width=14)
        got = _stroke_voxels(scene, ob, layer)
        check("the %s lands on the %s layer where it was drawn" % (name, gs.LAYER_NAMES[tool]),
              len(got) == n + 1 and plan.lands_where_drawn(got[-1], points),
              "%d -> %d strokes" % (n, len(got)))
        state["drawn"][name] = (tool, got[-1] if len(got) == n + 1 else points)
    s.active_pencil = 0
    s.pencils[1].name = plan.RENAMED


def _import_svg(scene, check, state):
    from mathutils import Euler, Vector
    from pencilvox import drawing
    from pencilvox.core import gp_strokes as gs
    if bpy.context.object is not None and bpy.context.object.mode != 'OBJECT':
        bpy.ops.object.mode_set(mode='OBJECT')
    before = set(bpy.data.objects)
    r = getattr(bpy.ops.wm, SVG_IMPORT)(filepath=plan.SVG, directory=os.path.dirname(plan.SVG),
                                        files=[{"name": os.path.basename(plan.SVG)}])
    new = [o for o in bpy.data.objects if o not in before]
    check("%s imports the drawing" % SVG_IMPORT, r == {'FINISHED'} and len(new) == 1, (r, new))
    svg = new[0]
    strokes = [st for l in _layers(svg) for st in _strokes(l)]
    state["svg_strokes"] = len(strokes)
    state["svg_colors"] = [_fill_srgb(st) for st in strokes]
    svg.rotation_euler = Euler((-math.pi / 2, 0.0, 0.0))
    bpy.context.view_layer.update()
    pts = [_matrix(svg, l) @ _co(p) for l in _layers(svg) for st in _strokes(l) for p in st.points]
    lo = Vector((min(p.x for p in pts), min(p.y for p in pts), 0.0))
    hi_x = max(p.x for p in pts)
    vs = scene.pencilvox.sheet.voxel_size_mm / 1000.0
    k = plan.SVG_WIDTH * vs / (hi_x - lo.x)
    svg.scale = (k, k, k)
    target = _world(scene, *plan.SVG_ORIGIN)
    svg.location = svg.location + (target - lo * k)
    svg.location.z = target.z
    bpy.context.view_layer.update()
    for o in bpy.context.view_layer.objects:
        o.select_set(o == svg)
    bpy.context.view_layer.objects.active = svg
    bpy.ops.object.transform_apply(location=True, rotation=True, scale=True)
    placed = [[(_matrix(svg, l) @ _co(p)).copy() for p in st.points] for l in _layers(svg) for st in _strokes(l)]
    ob = drawing.find_drawing(scene)
    known = {_lname(l) for l in _layers(ob)}
    n_before = sum(len(_strokes(l)) for l in _layers(ob))
    for o in bpy.context.view_layer.objects:
        o.select_set(o in (svg, ob))
    bpy.context.view_layer.objects.active = ob
    r = bpy.ops.object.join()
    n_after = sum(len(_strokes(l)) for l in _layers(ob))
    check("join puts the SVG's strokes into the sheet's drawing", r == {'FINISHED'}
          and n_after == n_before + len(strokes), "%s: %d -> %d" % (r, n_before, n_after))
    new_layers = [l for l in _layers(ob) if _lname(l) not in known]
    joined = [st for l in new_layers for st in _strokes(l)]
    if len(joined) == len(placed):
        # Blender 3.4's join keeps the points' coordinates in the drawing's
        # scaled space; the artist moves them back where they were placed.
        i = 0
        for l in new_layers:
            inv = _matrix(ob, l).inverted()
            for st in _strokes(l):
                if len(st.points) == len(placed[i]) and (_matrix(ob, l) @ _co(st.points[0]) - placed[i][0]).length > 1e-7:
                    for pt, w in zip(st.points, placed[i]):
                        _set_co(pt, inv @ w)
                i += 1
        ob.data.update_tag()
    for l in new_layers:    # Adjustments > Stroke Thickness (v2: pixels, one voxel each; v3: a radius)
        if GPV3:
            l.radius_offset = plan.SVG_THICKEN / 2.0 * vs / ob.matrix_world.to_scale()[0]
        else:
            l.line_change = plan.SVG_THICKEN
    svg_strokes = [st for l in new_layers for st in _stroke_voxels(scene, ob, l)]
    state["svg_shapes"] = plan.svg_shapes(svg_strokes, state["svg_colors"])
    xs = [p[0] for st in svg_strokes for p in st]
    check("the joined SVG lies on the sheet where it was placed",
          xs and plan.SVG_ORIGIN[0] - 5 <= min(xs) and max(xs) <= plan.SVG_ORIGIN[0] + plan.SVG_WIDTH + 5,
          "layers %s, x %s..%s" % ([_lname(l) for l in new_layers], min(xs) if xs else None,
                                   max(xs) if xs else None))
    del gs


def test_first_hour(startup_file, addon, pv, tmp_path, request):
    from bpy_extras.object_utils import world_to_camera_view
    from pencilvox import bake, drawing, drawing_ops, preview
    check, state = Checks(), {}
    scene = bpy.context.scene
    s = scene.pencilvox
    check("the startup file's objects", sorted(o.name for o in bpy.data.objects) == ["Camera", "Cube", "Light"],
          sorted(o.name for o in bpy.data.objects))

    # Draw on the Sheet (background mode runs execute(); enter_draw_mode is its invoke's part).
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    drawing_ops.enter_draw_mode(bpy.context)
    from pencilvox.gpencil import api as gp
    check("Draw on the Sheet: the drawing, in Draw mode", bpy.context.object is drawing.find_drawing(scene)
          and bpy.context.object.mode == gp.PAINT_MODE, bpy.context.object.mode)
    # Nothing between the top view and the sheet: a ray from high above meets nothing before it.
    from mathutils import Vector
    centre = _world(scene, s.sheet.size_x / 2, s.sheet.size_y / 2)
    eye = centre + Vector((0.0, 0.0, 10.0))
    hit, loc, _n, _i, hit_ob, _m = scene.ray_cast(bpy.context.evaluated_depsgraph_get(), eye,
                                                  Vector((0.0, 0.0, -1.0)), distance=9.999)
    check("nothing of the startup scene covers the sheet from above", not hit,
          "hits %s at z %.3f" % (hit_ob.name, loc.z) if hit else "")

    _draw(scene, check, state)
    _import_svg(scene, check, state)

    ob = drawing.find_drawing(scene)
    panel_total = drawing.stroke_summary(scene)[0]   # the panel's "N strokes"
    r = bpy.ops.pencilvox.bake()
    check("the bake finishes", r == {'FINISHED'} and s.bake.status.startswith("Baked"), s.bake.status)
    doc = json.loads(s.bake.baked_document) if s.bake.baked_document else {"operations": []}
    plan.document_checks(check, doc, s.bake.baked_strokes, [p.name for p in s.pencils], state["drawn"],
                         state["svg_strokes"], panel_total, [plan.hex_of(c) for c in state["svg_colors"]])

    r = bpy.ops.pencilvox.preview()
    img = bpy.data.images.get(preview.PREVIEW_IMAGE)
    check("Preview makes the preview image", r == {'FINISHED'} and img is not None, r)
    if img is not None:
        px = _image_pixels(img)
        size = (s.sheet.size_x, s.sheet.size_y)
        plan.image_checks(check, "the preview", px,
                          lambda x, y: (x * px.shape[1] / size[0], y * px.shape[0] / size[1]),
                          state["drawn"], state.get("svg_shapes", {}))
        state["preview_mean"] = float(px[..., :3].mean())

    unsaved = os.path.join(tempfile.gettempdir(), "pencilvox-unsaved-%d" % os.getpid())
    blend = str(tmp_path / "first_hour.blend")
    assert bpy.ops.wm.save_as_mainfile(filepath=blend) == {'FINISHED'}
    canvas = os.path.join(bake.cache_dir(scene), "canvas.vdb")
    check("after the first save the canvas cache is beside the .blend",
          os.path.isfile(canvas) and os.path.realpath(canvas).startswith(os.path.realpath(str(tmp_path))), canvas)
    check("no bake cache is left in the temporary folder", not os.path.exists(unsaved), unsaved)
    request.addfinalizer(lambda: shutil.rmtree(unsaved, ignore_errors=True))   # not in the machine's /tmp

    assert bpy.ops.wm.open_mainfile(filepath=blend) == {'FINISHED'}
    scene = bpy.context.scene
    s = scene.pencilvox
    img = bpy.data.images.get(preview.PREVIEW_IMAGE)
    # A packed image loads when it is first read (4.5 and 5.0 load lazily:
    # has_data is False until then), as the viewport reads it to draw the sheet.
    mean = float(_image_pixels(img)[..., :3].mean()) \
        if img is not None and (img.has_data or img.packed_file is not None) else None
    check("the reopened file has the baked preview at once (saved with it)",
          mean is not None and abs(mean - state.get("preview_mean", -1)) < 0.01,
          "mean %s, before %s" % (mean, state.get("preview_mean")))
    paper = s.paper_object
    loaded = paper is not None and paper.data.grids.load() and paper.data.grids.is_loaded
    path = bpy.path.abspath(paper.data.filepath) if paper is not None else ""
    check("the canvas volumes load from the cache beside the .blend",
          loaded and not bake.canvas_missing(scene)
          and os.path.realpath(path).startswith(os.path.realpath(str(tmp_path))), path)

    # Render: a quick one (Canvas > Width, Samples), then the same without the drawing.
    s.resolution_x, s.samples = 160, 4
    r = bpy.ops.pencilvox.render()     # background: sets up camera, light and Cycles only
    check("Render sets up the scene", r == {'FINISHED'} and scene.camera is not None, r)
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_depth = '16'
    paths = []
    ob = drawing.find_drawing(scene)
    for name, hide in (("render.png", ob.hide_render), ("render_without_drawing.png", True)):
        ob.hide_render = hide
        scene.render.filepath = str(tmp_path / name)
        bpy.ops.render.render(write_still=True)
        paths.append(str(tmp_path / name))
    px, px2 = _pixels(paths[0]), _pixels(paths[1])
    cam, (h, w) = scene.camera, px.shape[:2]

    def to_px(x, y):
        v = world_to_camera_view(scene, cam, _world(scene, x, y))
        return v.x * w, v.y * h

    plan.render_checks(check, px, px2, to_px, (s.sheet.size_x, s.sheet.size_y), state["drawn"],
                       state.get("svg_shapes", {}))
    failed = check.failed()
    assert not failed, "%d of %d checks failed:\n" % (len(failed), len(check.results)) + "\n".join(
        "  %s -- %s" % (n, d) for n, _ok, d in failed)


def test_first_hour_install_from_zip():
    pytest.skip("background mode registers the source tree's add-on: installing the zip through "
                "Preferences is the blender_first_hour UI test's (3.4; test_install_zip, test_install_extension)")


def test_first_hour_mouse_strokes():
    pytest.skip("no window in background mode: the strokes are written through Grease Pencil %s's API "
                "(test_first_hour), the mouse draws them in the blender_first_hour UI test"
                % ("v3" if GPV3 else "v2"))


def test_first_hour_reopened_view():
    pytest.skip("no window in background mode: what the reopened 3D view shows is screenshotted in the "
                "blender_first_hour UI test; here the reopened preview image is checked")
