# SPDX-License-Identifier: GPL-3.0-or-later
"""An artist's first hour with the add-on, in Blender's real UI (started by
first_hour.py under xvfb-run with --enable-event-simulate, a temporary HOME
and Blender's own startup file: the default Cube, Camera and Light).

Timers drive the steps (they fire only with a UI), as in ui_test.py:

 1. install the add-on from the zip through the preferences operators
    (Preferences > Add-ons > Install..., then the checkbox), Preferences
    window shown;
 2. open the sidebar's Pencilvox tab with Ctrl+Wheel, Draw on the Sheet;
 3. draw with the mouse (simulated events in the 3D view): two Red strokes,
    a tap, a stroke with the Blue pencil, then renamed in the palette, an
    Eraser stroke through the first one;
 4. import an SVG drawing (File > Import > SVG as Grease Pencil), put it on
    the sheet and join it into the drawing (Ctrl+J);
 5. Bake (the modal operator), 6. Preview, 7. save, 8. reopen, 9. Render.

Each check compares counts or pixels with what was drawn.  A failing check
does not stop the run: every check runs (a step that raises is one failing
check, and the next steps go on), and the run fails at the end with the list
of failed checks (results.json in --out has all of them).
"""
import argparse
import json
import math
import os
import sys
import time
import traceback

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import first_hour_plan as plan  # noqa: E402
import ui_steps  # noqa: E402
from first_hour_plan import STROKES, SVG, SVG_COLORS  # noqa: E402

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser()
ap.add_argument("--zip", required=True)
ap.add_argument("--out", required=True)
ap.add_argument("--tmp", required=True, help="the TMPDIR Blender runs with")
ap.add_argument("--user-scripts", required=True)
ap.add_argument("--timeout", type=float, default=390.0)
ap.add_argument("--delete-cube", action="store_true",
                help="the artist deletes the startup Cube first (to look at the later checks "
                     "while the Cube still covers the sheet; not what CI runs)")
ARGS = ap.parse_args(argv)
OUT = os.path.abspath(ARGS.out)
os.makedirs(OUT, exist_ok=True)
for _name in os.listdir(OUT):     # a clean start: nothing of an earlier run is checked
    _p = os.path.join(OUT, _name)
    if os.path.isdir(_p):
        import shutil
        shutil.rmtree(_p)
    else:
        os.remove(_p)
BLEND = os.path.join(OUT, "first_hour.blend")

RESULTS = {"checks": [], "screenshots": [], "steps": []}
T0 = time.monotonic()
STATE = {}


def log(*a):
    print("first_hour %6.1fs:" % (time.monotonic() - T0), *a, flush=True)


def check(name, ok, detail=""):
    RESULTS["checks"].append({"name": name, "ok": bool(ok), "detail": str(detail)})
    log("%s %s -- %s" % ("PASS" if ok else "FAIL", name, detail))
    return bool(ok)


def finish():
    failed = [c for c in RESULTS["checks"] if not c["ok"]]
    code = 1 if failed or not RESULTS["checks"] else 0
    RESULTS["exit_code"] = code
    RESULTS["seconds"] = round(time.monotonic() - T0, 1)
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(RESULTS, f, indent=1)
    print("\nfirst_hour: %d checks, %d passed, %d failed, %.0f s"
          % (len(RESULTS["checks"]), len(RESULTS["checks"]) - len(failed), len(failed),
             time.monotonic() - T0))
    for c in failed:
        print("  FAILED: %s -- %s" % (c["name"], c["detail"].splitlines()[-1] if c["detail"] else ""))
    sys.stdout.flush()
    os._exit(code)


# -- the window, its areas, events and screenshots ------------------------------------

window, region, simulate, redraw = ui_steps.window, ui_steps.region, ui_steps.simulate, ui_steps.redraw


def areas(kind, win=None):
    return [a for a in (win or window()).screen.areas if a.type == kind]


def view3d():
    found = areas('VIEW_3D')
    if not found:
        raise RuntimeError("no 3D view")
    return max(found, key=lambda a: a.width * a.height)


def override(area=None, win=None):
    win = win or window()
    area = area or view3d()
    return bpy.context.temp_override(window=win, screen=win.screen, area=area,
                                     region=region(area, 'WINDOW'))


def screenshot(name, win=None):
    path = os.path.join(OUT, name)
    win = win or window()
    with bpy.context.temp_override(window=win, screen=win.screen):
        bpy.ops.screen.screenshot(filepath=path, check_existing=False)
    RESULTS["screenshots"].append(path)
    log("screenshot", path)
    return path


load_pixels, image_pixels = ui_steps.load_pixels, ui_steps.image_pixels


# -- the add-on's view of the scene (the installed copy) ----------------------------

def pv_addon():
    return sys.modules["pencilvox"]


def drawing_ob():
    return pv_addon().drawing.find_drawing(bpy.context.scene)


def vs_m():
    return bpy.context.scene.pencilvox.sheet.voxel_size_mm / 1000.0


def sheet_inv():
    from mathutils import Matrix
    return Matrix(pv_addon().drawing.sheet_matrix(bpy.context.scene)).inverted()


def world_of_voxel(x, y):
    from mathutils import Matrix, Vector
    ob = drawing_ob()
    z = ob.matrix_world.translation.z if ob is not None else 0.0
    w = Matrix(pv_addon().drawing.sheet_matrix(bpy.context.scene)) @ Vector((x * vs_m(), y * vs_m(), 0.0))
    w.z = z
    return w


def voxel_of_world(co):
    v = sheet_inv() @ co
    return (v.x / vs_m(), v.y / vs_m())


def gp_strokes_voxels(ob, layer):
    """[(points in sheet voxels)] of a v2 layer's active frame."""
    frame = layer.active_frame or (layer.frames[0] if len(layer.frames) else None)
    if frame is None:
        return []
    m = ob.matrix_world @ layer.matrix_layer
    return [[voxel_of_world(m @ p.co) for p in st.points] for st in frame.strokes]


def all_strokes(ob):
    """{layer name: [strokes in voxels]} of every layer but the sheet outline."""
    sheet_layer = pv_addon().core.gp_strokes.SHEET_LAYER
    return {l.info: gp_strokes_voxels(ob, l) for l in ob.data.layers if l.info != sheet_layer}


# -- the steps ------------------------------------------------------------------------

def step_startup():
    names = sorted(o.name for o in bpy.data.objects)
    check("Blender starts with its startup file (Cube, Camera, Light)",
          names == ["Camera", "Cube", "Light"], names)
    check("no add-on of the machine is enabled",
          "pencilvox" not in bpy.context.preferences.addons, list(bpy.context.preferences.addons.keys()))
    win = window()
    w, h = win.width, win.height
    log("window %d x %d" % (w, h))
    yield 1.0
    screenshot("00_startup_splash.png")
    simulate('MOUSEMOVE', x=w // 2, y=h // 2)
    simulate('ESC', 'PRESS', w // 2, h // 2)
    simulate('ESC', 'RELEASE', w // 2, h // 2)
    yield 0.5
    if ARGS.delete_cube:
        bpy.data.objects.remove(bpy.data.objects["Cube"])
        log("--delete-cube: the startup Cube is deleted")
    screenshot("01_startup.png")


def step_install():
    import addon_utils
    wm = bpy.context.window_manager
    before = len(wm.windows)
    with bpy.context.temp_override(window=window()):
        bpy.ops.screen.userpref_show('INVOKE_DEFAULT')
    yield 0.5
    prefs = bpy.context.preferences
    prefs.active_section = 'ADDONS'
    with bpy.context.temp_override(window=window()):
        r = bpy.ops.preferences.addon_install(filepath=ARGS.zip, overwrite=True)
    check("Install... from the zip", r == {'FINISHED'}, r)
    installed = os.path.join(bpy.utils.user_resource('SCRIPTS', path="addons"), "pencilvox")
    check("installed into the user's add-ons folder",
          os.path.isfile(os.path.join(installed, "__init__.py"))
          and os.path.realpath(installed).startswith(os.path.realpath(ARGS.user_scripts)), installed)
    with bpy.context.temp_override(window=window()):
        r = bpy.ops.preferences.addon_enable(module="pencilvox")
    mod = sys.modules.get("pencilvox")
    check("the add-on is enabled from the installed copy",
          r == {'FINISHED'} and mod is not None
          and os.path.realpath(mod.__file__).startswith(os.path.realpath(installed)),
          (r, getattr(mod, "__file__", None)))
    check("the installed add-on loads its solver", mod is not None and mod.native() is not None
          and os.path.dirname(mod.native().__file__) == os.path.dirname(mod.__file__),
          getattr(mod.native(), "__file__", None) if mod else None)
    wm.addon_search = "pencilvox"
    redraw()
    yield 1.0
    if len(wm.windows) > before:
        pw = wm.windows[-1]
        screenshot("02_preferences_addon.png", win=pw)
        with bpy.context.temp_override(window=pw, screen=pw.screen):
            bpy.ops.wm.window_close()
    yield 0.5
    log("add-on", addon_utils.module_bl_info(mod).get("version") if mod else None)


def step_sidebar():
    area = view3d()
    area.spaces.active.show_region_ui = True
    yield 0.5
    ui = pv_addon().ui
    opened = yield from ui_steps.open_pencilvox_tab(area, ui, tries=10)
    check("Ctrl+Wheel over the sidebar opens the Pencilvox tab", opened,
          "panel drawn %d times" % ui.DRAWN["main"])
    screenshot("03_sidebar_tab.png")


def step_draw_on_sheet():
    from mathutils import Vector
    with override():
        r = bpy.ops.pencilvox.new_drawing('INVOKE_DEFAULT')
    check("Draw on the Sheet: the drawing, in Draw mode", r == {'FINISHED'} and drawing_ob() is not None
          and bpy.context.mode == 'PAINT_GPENCIL', "%s, mode %s" % (r, bpy.context.mode))
    yield 0.8
    s = bpy.context.scene.pencilvox
    log("sheet %d x %d x %d, %.3f mm" % (s.sheet.size_x, s.sheet.size_y, s.sheet.depth, s.sheet.voxel_size_mm))
    # Nothing of the startup scene stands between the view and the sheet: a
    # ray from the view towards the sheet's centre meets nothing before it.
    area = view3d()
    rv3d = area.spaces.active.region_3d
    centre = world_of_voxel(s.sheet.size_x / 2, s.sheet.size_y / 2)
    view_inv = rv3d.view_matrix.inverted()
    eye = view_inv.translation
    if not rv3d.is_perspective:
        # An orthographic view draws from clip_end / 2 in front of its centre on.
        back = (view_inv.to_3x3() @ Vector((0.0, 0.0, 1.0))).normalized()
        eye = centre + back * (area.spaces.active.clip_end / 2.0)
    direction = (centre - eye)
    dist = direction.length
    depsgraph = bpy.context.evaluated_depsgraph_get()
    hit, loc, _n, _i, hit_ob, _m = bpy.context.scene.ray_cast(depsgraph, eye, direction.normalized(),
                                                              distance=dist * 0.999)
    check("nothing of the startup scene is between the view and the sheet", not hit,
          "ray from the view hits %s at %s" % (hit_ob.name, tuple(round(c, 4) for c in loc)) if hit else "")
    screenshot("04_draw_on_sheet.png")


def screen_of_voxel(x, y):
    from bpy_extras import view3d_utils
    area = view3d()
    reg = region(area, 'WINDOW')
    p = view3d_utils.location_3d_to_region_2d(reg, area.spaces.active.region_3d, world_of_voxel(x, y))
    return None if p is None else (reg.x + p.x, reg.y + p.y)


def free_rect():
    """Window rectangle of the 3D view where a click draws (not under the
    toolbar, sidebar, header or navigation gizmos)."""
    area = view3d()
    reg = region(area, 'WINDOW')
    x0, y0, x1, y1 = reg.x, reg.y, reg.x + reg.width, reg.y + reg.height
    for r in area.regions:
        if r.type == 'TOOLS' and r.width > 1:
            x0 = max(x0, r.x + r.width)
        elif r.type == 'UI' and r.width > 1:
            x1 = min(x1, r.x)
        elif r.type in ('HEADER', 'TOOL_HEADER') and r.height > 1:
            y1 = min(y1, r.y)
    return x0 + 4, y0 + 4, x1 - 90, y1 - 4      # the navigation gizmo on the right


def mouse_stroke(points):
    """Press, drag through ``points`` (sheet voxels), release; one point: a tap."""
    screen = [screen_of_voxel(*p) for p in points]
    x0, y0, x1, y1 = free_rect()
    inside = all(s is not None and x0 <= s[0] <= x1 and y0 <= s[1] <= y1 for s in screen)
    if not inside:
        raise RuntimeError("the stroke %s..%s is not where the artist can draw (view %s)"
                           % (points[0], points[-1], (x0, y0, x1, y1)))
    sx, sy = screen[0]
    simulate('MOUSEMOVE', x=sx, y=sy)
    yield 0.05
    simulate('LEFTMOUSE', 'PRESS', sx, sy)
    yield 0.05
    for i, (x, y) in enumerate(screen[1:]):
        simulate('MOUSEMOVE', x=x, y=y)
        if i % 4 == 3:      # a few moves per event-loop pass: software GL redraws slowly
            yield 0.02
    ex, ey = screen[-1]
    simulate('LEFTMOUSE', 'RELEASE', ex, ey)
    yield 0.4


def step_mouse_strokes():
    s = bpy.context.scene.pencilvox
    ob = drawing_ob()
    lay = pv_addon().core.gp_strokes.LAYER_NAMES
    STATE["drawn"] = {}
    for name, (tool, points) in STROKES.items():
        if name == "blue line":          # the palette's second pencil (a click in the list)
            s.active_pencil = 1
        if tool == "eraser":
            with override():
                bpy.ops.pencilvox.use_tool(tool="eraser")    # the Eraser button
        layer = ob.data.layers[lay[tool]]
        n_before = len(gp_strokes_voxels(ob, layer))
        yield from mouse_stroke(points)
        strokes = gp_strokes_voxels(ob, layer)
        ok = len(strokes) == n_before + 1
        got = strokes[-1] if ok else []
        near = ok and plan.lands_where_drawn(got, points)
        check("the mouse draws the %s on the %s layer where it was drawn" % (name, lay[tool]),
              ok and near, "%d -> %d strokes; %d points from %s to %s"
              % (n_before, len(strokes), len(got), tuple(round(c) for c in got[0]) if got else None,
                 tuple(round(c) for c in got[-1]) if got else None))
        STATE["drawn"][name] = (tool, got if got else points)
    with override():
        bpy.ops.pencilvox.use_tool(tool="pencil")            # back to the Pencil button
    # The artist renames the Blue pencil in the palette (double click, type).
    s.pencils[1].name = plan.RENAMED
    redraw()
    yield 0.5
    screenshot("05_mouse_strokes.png")


def step_import_svg():
    """File > Import > SVG as Grease Pencil (in Object mode), rotated onto the
    sheet's plane, scaled and moved onto its upper right part, joined into the drawing."""
    from mathutils import Euler, Vector
    with override():
        bpy.ops.object.mode_set(mode='OBJECT')
    before = set(bpy.data.objects)
    with override():
        r = bpy.ops.wm.gpencil_import_svg(filepath=SVG, directory=os.path.dirname(SVG),
                                          files=[{"name": os.path.basename(SVG)}])
    new = [o for o in bpy.data.objects if o not in before]
    check("SVG as Grease Pencil imports the drawing", r == {'FINISHED'} and len(new) == 1
          and new[0].type == 'GPENCIL', (r, [o.name for o in new]))
    svg = new[0]
    n_svg = sum(len(f.strokes) for l in svg.data.layers for f in l.frames)
    STATE["svg_strokes"] = n_svg
    log("SVG: %d strokes on layers %s" % (n_svg, [l.info for l in svg.data.layers]))
    # Lay it on the sheet (R X -90: Top view shows it upright), 140 voxels wide,
    # its lower left corner at voxel (350, 200).
    svg.rotation_euler = Euler((-math.pi / 2, 0.0, 0.0))
    bpy.context.view_layer.update()
    pts = [svg.matrix_world @ l.matrix_layer @ p.co for l in svg.data.layers
           for f in l.frames for st in f.strokes for p in st.points]
    lo = Vector((min(p.x for p in pts), min(p.y for p in pts), 0.0))
    hi = Vector((max(p.x for p in pts), max(p.y for p in pts), 0.0))
    k = 140 * vs_m() / (hi.x - lo.x)
    svg.scale = (k, k, k)
    target = world_of_voxel(350, 200)
    svg.location = svg.location + (target - lo * k)
    svg.location.z = target.z
    bpy.context.view_layer.update()
    # The colours the SVG's shapes were imported with (v2: the strokes' fill vertex colours).
    STATE["svg_stroke_colors"] = [plan.linear_to_srgb(st.vertex_color_fill[:3]) for l in svg.data.layers
                                  for f in l.frames[:1] for st in f.strokes]
    # Ctrl+A > All Transforms (Blender refuses to join a rotated Grease Pencil object).
    for o in bpy.context.view_layer.objects:
        o.select_set(o == svg)
    bpy.context.view_layer.objects.active = svg
    with override():
        bpy.ops.object.transform_apply(location=True, rotation=True, scale=True)
    placed = [[p.co.copy() for p in st.points] for l in svg.data.layers for f in l.frames[:1]
              for st in f.strokes]      # world coordinates now (transforms applied)
    ob = drawing_ob()
    for o in bpy.context.view_layer.objects:
        o.select_set(o in (svg, ob))
    bpy.context.view_layer.objects.active = ob
    n_before = sum(len(f.strokes) for l in ob.data.layers for f in l.frames)
    known = {l.info for l in ob.data.layers}
    svg_name = svg.name
    with override():
        r = bpy.ops.object.join()
    n_after = sum(len(f.strokes) for l in ob.data.layers for f in l.frames)
    check("Ctrl+J joins the SVG drawing into the sheet's drawing",
          r == {'FINISHED'} and svg_name not in bpy.context.scene.objects and n_after == n_before + n_svg,
          "%s; %d -> %d strokes (%d imported)" % (r, n_before, n_after, n_svg))
    STATE["svg_layers"] = [l.info for l in ob.data.layers if l.info not in known
                           and l.info not in pv_addon().core.gp_strokes.LAYER_NAMES.values()
                           and l.info != pv_addon().core.gp_strokes.SHEET_LAYER]
    # Blender 3.4's join keeps the points' coordinates as they were, in the
    # drawing's scaled space: the logo lands a tenth of the way from the
    # sheet's corner.  The artist moves it back where it was placed (Edit
    # mode, G and S): its points get their placed world positions.
    joined = [st for name in STATE["svg_layers"] for f in ob.data.layers[name].frames[:1]
              for st in f.strokes]
    if len(joined) == len(placed):
        moved = 0
        for name in STATE["svg_layers"]:
            lay = ob.data.layers[name]
            inv = (ob.matrix_world @ lay.matrix_layer).inverted()
            for st in (lay.frames[0].strokes if len(lay.frames) else []):
                world = placed[joined.index(st)]
                if len(world) == len(st.points):
                    if (ob.matrix_world @ lay.matrix_layer @ st.points[0].co - world[0]).length > 1e-7:
                        moved += 1
                    for pt, w in zip(st.points, world):
                        pt.co = inv @ w
        ob.data.update_tag()
        log("joined SVG: %d of %d strokes moved back where they were placed" % (moved, len(joined)))
    for name in STATE["svg_layers"]:     # Adjustments > Stroke Thickness (v2: pixels, one voxel each)
        ob.data.layers[name].line_change = plan.SVG_THICKEN
    svg_strokes = [st for name in STATE["svg_layers"] for st in gp_strokes_voxels(ob, ob.data.layers[name])]
    svg_pts = [p for st in svg_strokes for p in st]
    # Which joined strokes are the SVG's blue and orange shapes (its white one
    # draws white on white): by the colours they were imported with, in order.
    STATE["svg_shapes"] = plan.svg_shapes(svg_strokes, STATE["svg_stroke_colors"])
    log("SVG strokes: %s" % {k: len(v) for k, v in STATE["svg_shapes"].items()})
    STATE["svg_points"] = svg_pts
    inside = svg_pts and all(0 <= x <= bpy.context.scene.pencilvox.sheet.size_x
                             and 0 <= y <= bpy.context.scene.pencilvox.sheet.size_y for x, y in svg_pts)
    check("the joined SVG lies on the sheet where it was placed",
          bool(inside) and 345 <= min(p[0] for p in svg_pts) and max(p[0] for p in svg_pts) <= 495,
          "layers %s, %d points, x %s..%s, y %s..%s"
          % (STATE["svg_layers"], len(svg_pts), *(round(f(p[i] for p in svg_pts)) if svg_pts else None
                                                  for i in (0, 1) for f in (min, max))))
    ob.select_set(True)
    redraw()
    yield 0.8
    screenshot("06_svg_joined.png")


def step_bake():
    s = bpy.context.scene.pencilvox
    ob = drawing_ob()
    panel_total = pv_addon().drawing.stroke_summary(bpy.context.scene)[0]   # the panel's "N strokes"
    with override():
        r = bpy.ops.pencilvox.bake('INVOKE_DEFAULT')
    check("Bake starts (modal, in the background)", r == {'RUNNING_MODAL'}, r)
    t = time.monotonic()
    yield 0.3
    while s.bake.is_baking and time.monotonic() - t < 180:
        yield 0.2
    STATE["bake_seconds"] = time.monotonic() - t
    check("the bake finishes", not s.bake.is_baking and s.bake.status.startswith("Baked"),
          "%s (%.1f s)" % (s.bake.status, STATE["bake_seconds"]))
    doc = json.loads(s.bake.baked_document) if s.bake.baked_document else {"operations": []}
    STATE["doc"] = doc
    plan.document_checks(check, doc, s.bake.baked_strokes, [p.name for p in s.pencils], STATE["drawn"],
                         STATE.get("svg_strokes", 0), panel_total,
                         [plan.hex_of(c) for c in STATE.get("svg_stroke_colors", [])])
    redraw()
    yield 1.0
    screenshot("07_baked.png")


def preview_px_of_voxel(px, x, y):
    s = bpy.context.scene.pencilvox.sheet
    h, w = px.shape[:2]
    return x * w / s.size_x, y * h / s.size_y


def step_preview():
    with override():
        r = bpy.ops.pencilvox.preview()
    prv = pv_addon().preview
    img = bpy.data.images.get(prv.PREVIEW_IMAGE)
    editors = areas('IMAGE_EDITOR')
    check("Preview shows the preview image in an Image Editor", r == {'FINISHED'} and img is not None
          and editors and editors[0].spaces.active.image == img, (r, img, len(editors)))
    if img is None:
        return
    px = image_pixels(img)
    STATE["preview_mean"] = float(px[..., :3].mean())
    STATE["preview_size"] = tuple(img.size)
    plan.image_checks(check, "the preview", px, lambda x, y: preview_px_of_voxel(px, x, y), STATE["drawn"],
                      STATE.get("svg_shapes", {}))
    ed = editors[0]
    with bpy.context.temp_override(window=window(), area=ed, region=region(ed, 'WINDOW')):
        bpy.ops.image.view_all(fit_view=True)
    redraw()
    yield 1.0
    screenshot("08_preview.png")


def step_save():
    tmp_before = sorted(n for n in os.listdir(ARGS.tmp) if n.startswith("pencilvox"))
    log("temporary folder before the save:", tmp_before)
    with bpy.context.temp_override(window=window()):
        r = bpy.ops.wm.save_as_mainfile(filepath=BLEND)
    yield 0.5
    scene = bpy.context.scene
    cache = pv_addon().bake.cache_dir(scene)
    canvas = os.path.join(cache, "canvas.vdb")
    check("saved", r == {'FINISHED'} and os.path.isfile(BLEND), r)
    check("after the first save the canvas cache is beside the .blend",
          os.path.isfile(canvas) and os.path.realpath(canvas).startswith(OUT + os.sep),
          "%s (stored %r)" % (canvas, scene.pencilvox.bake.cache_dir))
    left = sorted(n for n in os.listdir(ARGS.tmp) if n.startswith("pencilvox"))
    check("no bake cache is left in the temporary folder", not left,
          "%s holds %s" % (ARGS.tmp, left))


def step_reopen():
    STATE["reopened"] = False
    with bpy.context.temp_override(window=window()):
        r = bpy.ops.wm.open_mainfile(filepath=BLEND)
    yield 1.0
    check("the file reopens", r == {'FINISHED'} and bpy.data.filepath == BLEND, r)
    scene = bpy.context.scene
    s = scene.pencilvox
    prv = pv_addon().preview
    img = bpy.data.images.get(prv.PREVIEW_IMAGE)
    ok = img is not None and img.has_data and tuple(img.size) == STATE.get("preview_size")
    mean = float(image_pixels(img)[..., :3].mean()) if ok else None
    check("the reopened file has the baked preview at once (saved with it)",
          ok and abs(mean - STATE.get("preview_mean", -1)) < 0.01,
          "image %s, has_data %s, size %s, mean %s (before: %s)"
          % (img, getattr(img, "has_data", None), tuple(img.size) if img else None, mean,
             STATE.get("preview_mean")))
    sheet = bpy.data.objects.get(prv.SHEET_OBJECT)
    tex = None
    if sheet is not None and sheet.data.materials:
        node = sheet.data.materials[0].node_tree.nodes.get("pv_preview")
        tex = node.image if node is not None else None
    check("the sheet in the 3D view is textured with the preview", tex is not None and tex == img,
          "sheet %s, texture %s" % (sheet, tex))
    paper = s.paper_object
    loaded = paper is not None and paper.data.grids.load() and paper.data.grids.is_loaded
    path = bpy.path.abspath(paper.data.filepath) if paper is not None else ""
    check("the canvas volumes load from the cache beside the .blend",
          loaded and not pv_addon().bake.canvas_missing(scene)
          and os.path.realpath(path).startswith(OUT + os.sep),
          "paper %s, loaded %s, from %s, status %r" % (paper, loaded, path, s.bake.status))
    ops = json.loads(s.bake.baked_document).get("operations", []) if s.bake.baked_document else []
    check("the reopened file knows what was baked", len(ops) == len(STATE["doc"].get("operations", []))
          and s.bake.baked_operations == len(ops), "%d operations, %d baked" % (len(ops), s.bake.baked_operations))
    # What the 3D view shows of the bake alone: the drawing's guide strokes hidden for a moment.
    # The artist closes the sidebar (N) and zooms out a step (wheel) to see the
    # whole sheet in the 3D view the Preview made narrower.
    ob = drawing_ob()
    area = view3d()
    area.spaces.active.show_region_ui = False
    reg = region(area, 'WINDOW')
    cx, cy = reg.x + reg.width // 2, reg.y + reg.height // 2
    simulate('MOUSEMOVE', x=cx, y=cy)
    simulate('WHEELOUTMOUSE', 'PRESS', cx, cy)
    yield 0.5
    if ob is not None:
        ob.hide_viewport = True
    redraw()
    yield 1.0
    path = screenshot("09_reopened_bake_only.png")
    if ob is not None:
        ob.hide_viewport = False
    redraw()
    yield 0.5
    screenshot("10_reopened.png")
    px = load_pixels(path)

    def to_px(x, y):
        p = screen_of_voxel(x, y)
        return p if p is not None else (-100, -100)

    x0, y0, x1, y1 = free_rect()

    def seen(x, y):     # not under the sidebar or out of the (saved) view
        p = screen_of_voxel(x, y)
        return p is not None and x0 <= p[0] <= x1 and y0 <= p[1] <= y1

    plan.strokes_checks(check, "the reopened 3D view (guide strokes hidden)", px, to_px, STATE["drawn"],
                        STATE.get("svg_shapes", {}), keep=seen, r=1, darker=0.05)
    STATE["reopened"] = True


def wait_render(win_count_before):
    t = time.monotonic()
    while not STATE.get("render_done") and time.monotonic() - t < 150:
        yield 0.25
    STATE["render_seconds"] = time.monotonic() - t


def step_render():
    scene = bpy.context.scene
    s = scene.pencilvox
    # A quick test render (Canvas > Width, Samples): 320 pixels wide, 4 samples.
    s.resolution_x = 320
    s.samples = 4
    STATE["render_done"] = False

    def done(*_a):
        STATE["render_done"] = True

    bpy.app.handlers.render_complete.append(done)
    bpy.app.handlers.render_cancel.append(done)
    wm = bpy.context.window_manager
    n_windows = len(wm.windows)
    with override():
        r = bpy.ops.pencilvox.render()
    check("Render starts", r == {'FINISHED'}, r)
    yield from wait_render(n_windows)
    check("the render finishes", STATE["render_done"], "%.1f s" % STATE["render_seconds"])
    yield 0.5
    rr = bpy.data.images.get("Render Result")
    path = os.path.join(OUT, "render.png")
    scene.render.image_settings.file_format = 'PNG'
    scene.render.image_settings.color_depth = '16'
    rr.save_render(filepath=path)
    if len(wm.windows) > n_windows:
        screenshot("11_render_window.png", win=wm.windows[-1])
    px = load_pixels(path)
    cam = scene.camera
    from bpy_extras.object_utils import world_to_camera_view
    h, w = px.shape[:2]

    def to_px(x, y):
        v = world_to_camera_view(scene, cam, world_of_voxel(x, y))
        return v.x * w, v.y * h

    log("render camera", cam.name if cam else None)
    # The Grease Pencil drawing holds guide strokes only: the render must be
    # the same without it (Cycles renders the same samples the same way), and
    # the pencil must show in that render of the volumes alone.
    ob = drawing_ob()
    hidden_before = ob.hide_render
    ob.hide_render = True
    with override():
        bpy.ops.render.render()
    path2 = os.path.join(OUT, "render_without_drawing.png")
    bpy.data.images["Render Result"].save_render(filepath=path2)
    ob.hide_render = hidden_before
    px2 = load_pixels(path2)
    sh = scene.pencilvox.sheet
    plan.render_checks(check, px, px2, to_px, (sh.size_x, sh.size_y), STATE["drawn"], STATE.get("svg_shapes", {}))
    for h_list, f in ((bpy.app.handlers.render_complete, done), (bpy.app.handlers.render_cancel, done)):
        while f in h_list:
            h_list.remove(f)


STEPS = [("startup", step_startup), ("install", step_install), ("sidebar", step_sidebar),
         ("draw on the sheet", step_draw_on_sheet), ("mouse strokes", step_mouse_strokes),
         ("SVG import", step_import_svg), ("bake", step_bake), ("preview", step_preview),
         ("save", step_save), ("reopen", step_reopen), ("render", step_render)]
NEEDED = {"sidebar": "install", "draw on the sheet": "install", "mouse strokes": "draw on the sheet",
          "SVG import": "draw on the sheet", "bake": "draw on the sheet", "preview": "bake",
          "save": "install", "reopen": "save", "render": "reopen"}


def steps():
    ok = {}
    for name, fn in STEPS:
        need = NEEDED.get(name)
        if need is not None and not ok.get(need):
            check("step %s ran" % name, False, "skipped: step %s failed" % need)
            ok[name] = False
            continue
        t = time.monotonic()
        log("-- step:", name)
        try:
            yield from fn()
            ok[name] = True
        except Exception:
            check("step %s ran without an exception" % name, False, traceback.format_exc())
            ok[name] = False
            try:
                screenshot("error_%s.png" % name.replace(" ", "_"))
            except Exception:
                pass
        RESULTS["steps"].append({"name": name, "ok": ok[name], "seconds": round(time.monotonic() - t, 1)})


def main():
    gen = steps()

    ui_steps.run_steps(gen, check, finish, ARGS.timeout, T0)


main()
