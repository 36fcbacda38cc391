# SPDX-License-Identifier: GPL-3.0-or-later
"""The add-on in Blender's real UI (under xvfb-run), as an artist uses it:

    xvfb-run -a -s "-screen 0 1600x900x24" blender --factory-startup -noaudio \\
        --enable-event-simulate --python blender_tests/ui/ui_test.py -- \\
        --module-dir DIR --out DIR

Timers drive the steps (they fire only with a UI): open the sidebar's
Pencilvox tab (Ctrl+Wheel over the sidebar, as a user would), create the
drawing, draw a stroke with the mouse, bake through the modal operator
(progress in the status bar), start a long bake and cancel it with Esc
(the previous result stays), show the preview, and save screenshots of the
window.  Exits 0 when every check passed, 1 otherwise (results.json in
--out says which).
"""
import argparse
import json
import os
import sys
import time

import bpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ui_steps  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
ap = argparse.ArgumentParser()
ap.add_argument("--module-dir", required=True)
ap.add_argument("--out", required=True)
ap.add_argument("--timeout", type=float, default=600.0)
ARGS = ap.parse_args(argv)
ARGS.out = os.path.abspath(ARGS.out)
os.makedirs(ARGS.out, exist_ok=True)
# A clean start: a canvas cache left by an earlier run would make the first bake "up to date".
import shutil  # noqa: E402
for _name in os.listdir(ARGS.out):
    _p = os.path.join(ARGS.out, _name)
    if _name.startswith("ui_drawing"):
        shutil.rmtree(_p) if os.path.isdir(_p) else os.remove(_p)

sys.path.insert(0, os.path.join(REPO, "addon"))
sys.path.insert(0, os.path.abspath(ARGS.module_dir))
import _pencilvox  # noqa: E402
import pencilvox  # noqa: E402

RESULTS = {"checks": [], "screenshots": []}
LONG_BAKE = 20000   # strokes of the long bake that Esc cancels (section 4)
T0 = time.monotonic()


def log(*a):
    print("ui_test %6.1fs:" % (time.monotonic() - T0), *a, flush=True)


def check(name, ok, detail=""):
    RESULTS["checks"].append({"name": name, "ok": bool(ok), "detail": str(detail)})
    log("%s %s %s" % ("PASS" if ok else "FAIL", name, detail))
    return ok


def finish(code=None):
    failed = [c for c in RESULTS["checks"] if not c["ok"]]
    if code is None:
        code = 1 if failed or not RESULTS["checks"] else 0
    RESULTS["exit_code"] = code
    with open(os.path.join(ARGS.out, "results.json"), "w") as f:
        json.dump(RESULTS, f, indent=1)
    log("done: %d checks, %d failed, exit %d" % (len(RESULTS["checks"]), len(failed), code))
    sys.stdout.flush()
    os._exit(code)


window, region, simulate, redraw = ui_steps.window, ui_steps.region, ui_steps.simulate, ui_steps.redraw


def view3d():
    for area in window().screen.areas:
        if area.type == 'VIEW_3D':
            return area
    raise RuntimeError("no 3D view")


def override():
    area = view3d()
    return bpy.context.temp_override(window=window(), area=area, region=region(area, 'WINDOW'))


def screenshot(name):
    path = os.path.join(ARGS.out, name)
    with bpy.context.temp_override(window=window()):
        bpy.ops.screen.screenshot(filepath=path, check_existing=False)
    RESULTS["screenshots"].append(path)
    log("screenshot", path)
    return path


def text_width(text, ui_scale):
    """Pixels of ``text`` in the interface's font (11 points at the UI scale)."""
    import blf
    if bpy.app.version >= (4, 0, 0):
        blf.size(0, 11 * ui_scale)
    else:
        blf.size(0, 11, int(72 * ui_scale))
    return blf.dimensions(0, text)[0]


def texts_fit(sidebar, ui_scale, old=("Set the paper and pencils below, then draw.",)):
    """The sidebar's fixed texts (ui.TEXT) fit its default width: a label's
    room is the region less the (sub)panel margins and an icon; a dropdown's
    (the paper color, full width) less its arrow.  The old hint that Blender
    cut to "Set the pap...w, then draw." must not fit (the measure is right)."""
    from pencilvox import properties, ui
    room = sidebar.width - 56 * ui_scale
    lines = [line for v in ui.TEXT.values() for line in ((v,) if isinstance(v, str) else v)]
    lines += [label for _key, label, _desc in properties.PAPER_ITEMS]
    wide = {line: round(text_width(line, ui_scale)) for line in lines
            if text_width(line, ui_scale) > room}
    cut = [line for line in old if text_width(line, ui_scale) <= room]
    check("the sidebar's texts fit its default width", not wide and not cut,
          "sidebar %d px, room %d px; too wide: %s; old text not detected: %s"
          % (sidebar.width, room, wide, cut))


def steps():
    from pencilvox import bake, preview, ui
    from pencilvox.core import bake_job

    scene = bpy.context.scene
    s = scene.pencilvox
    win = window()
    # Two big areas are enough: drop the timeline at the bottom of Layout.
    # Close the splash screen, as a user would (Esc over it).
    w, h = win.width, win.height
    simulate('MOUSEMOVE', x=w // 2, y=h // 2)
    simulate('ESC', 'PRESS', w // 2, h // 2)
    simulate('ESC', 'RELEASE', w // 2, h // 2)
    yield 0.5
    area = view3d()
    area.spaces.active.show_region_ui = True
    yield 0.5

    # -- 1. open the Pencilvox tab: Ctrl+Wheel over the sidebar's tab strip
    # (its right edge; over a field it would change the value) cycles the tabs.
    opened = yield from ui_steps.open_pencilvox_tab(area, ui, tries=8)
    sidebar = region(area, 'UI')
    ui_scale = bpy.context.preferences.system.ui_scale
    if not check("sidebar shows the Pencilvox tab", opened, "panel drawn %d times" % ui.DRAWN["main"]):
        screenshot("ui_no_tab.png")
        return
    texts_fit(sidebar, ui_scale)

    # -- 2. paper and drawing
    s.sheet.preset = "small"
    s.sheet.size_x, s.sheet.size_y, s.sheet.depth = 256, 192, 6
    s.sheet.seed = 5
    # The startup file's Cube, Camera and Light stay: the drawing gets its own
    # collection, camera and sun, and the view layer leaves the rest out.
    # Not saved yet: the first bake goes to the temporary folder.
    with override():
        r = bpy.ops.pencilvox.new_drawing('INVOKE_DEFAULT')
    check("Draw on the Sheet", r == {'FINISHED'} and bpy.context.mode == 'PAINT_GPENCIL',
          "%s, mode %s" % (r, bpy.context.mode))
    yield 0.5
    from pencilvox import drawing, scene_setup
    ob = drawing.find_drawing(scene)
    vl = bpy.context.view_layer
    startup = [n for n in ("Cube", "Camera", "Light") if n in bpy.data.objects]
    check("the startup file's objects are kept, out of the view and the renders",
          len(startup) == 3 and all(n in scene.objects and not bpy.data.objects[n].visible_get(view_layer=vl)
                                    for n in startup), startup)
    lights = [o.name for o in scene.objects if o.type == 'LIGHT' and o.visible_get(view_layer=vl)
              and not o.hide_render]
    check("the drawing is seen, not rendered; its camera and sun light the sheet",
          ob.visible_get(view_layer=vl) and ob.hide_render and lights == [scene_setup.SUN_NAME]
          and scene.camera is not None and scene.camera.name == scene_setup.CAMERA_NAME,
          "lights %s, camera %s" % (lights, scene.camera))
    brush = scene.tool_settings.gpencil_paint.brush
    if brush is not None:
        brush.size = 8
    # Draw a stroke with the mouse in the 3D view.
    area = view3d()
    win_region = region(area, 'WINDOW')
    layer = ob.data.layers["Pencil"]
    n_before = len(layer.active_frame.strokes) if layer.active_frame else 0
    cx, cy = win_region.x + win_region.width * 0.3, win_region.y + win_region.height * 0.5
    simulate('MOUSEMOVE', x=cx, y=cy)
    yield 0.1
    simulate('LEFTMOUSE', 'PRESS', cx, cy)
    for i in range(1, 25):
        simulate('MOUSEMOVE', x=cx + i * win_region.width * 0.015, y=cy + 30 * (i % 5) / 5)
        yield 0.02
    simulate('LEFTMOUSE', 'RELEASE', cx + 24 * win_region.width * 0.015, cy)
    yield 0.5
    n_after = len(layer.active_frame.strokes) if layer.active_frame else 0
    mouse_stroke = n_after > n_before
    check("a stroke drawn with the mouse lands on the Pencil layer", mouse_stroke,
          "%d -> %d strokes" % (n_before, n_after))
    # A few more strokes from the palette's second pencil, as a script would add them.
    from mathutils import Matrix, Vector
    vs = s.sheet.voxel_size_mm / 1000.0
    inv = (ob.matrix_world @ layer.matrix_layer).inverted()
    sheet_m = Matrix(drawing.sheet_matrix(scene))

    def add(y, n=1, pencil="Blue"):
        mat = bpy.data.materials["PV " + pencil]
        idx = [m for m in ob.data.materials].index(mat)
        frame = layer.active_frame
        for j in range(n):
            st = frame.strokes.new()
            st.points.add(3)
            yy = y + (j % 40) * 4
            for k, x in enumerate((20, 128, 236)):
                st.points[k].co = inv @ (sheet_m @ Vector((x * vs, (yy + k) * vs, 0.0)))
                st.points[k].pressure = 0.9 - 0.2 * k
            st.line_width = 8
            st.material_index = idx
        ob.data.update_tag()

    add(60, 6)
    yield 0.3

    # -- 3. bake through the modal operator
    with override():
        r = bpy.ops.pencilvox.bake('INVOKE_DEFAULT')
    check("bake starts modal", r == {'RUNNING_MODAL'}, r)
    t = time.monotonic()
    while s.bake.is_baking and time.monotonic() - t < 300:
        yield 0.2
    check("bake finished", not s.bake.is_baking and s.bake.status.startswith("Baked"), s.bake.status)
    paper, pig = s.paper_object, s.pigment_object
    check("paper and pigment volumes loaded",
          paper is not None and pig is not None and paper.data.grids.is_loaded
          and "pigment_k" in [g.name for g in pig.data.grids], (paper, pig))
    unsaved = bake.cache_dir(scene)
    # The first save: the cache moves from the temporary folder beside the .blend.
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(ARGS.out, "ui_drawing.blend"))
    yield 0.3
    canvas_path = os.path.join(bake.cache_dir(scene), bake_job.CANVAS_FILE)
    check("canvas cache beside the .blend after the first save",
          os.path.isfile(canvas_path) and canvas_path.startswith(os.path.abspath(ARGS.out))
          and not os.path.exists(unsaved) and s.bake.cache_dir.startswith("//ui_drawing_pencilvox/")
          and paper.data.filepath.startswith("//ui_drawing_pencilvox/"),
          "%s (was %s), stored %s" % (canvas_path, unsaved, s.bake.cache_dir))
    baked_ops = s.bake.baked_operations
    check("all strokes baked", baked_ops == n_after + 6 and baked_ops >= 6, baked_ops)
    redraw()
    yield 1.0
    screenshot("ui_panel_after_bake.png")

    pig_path = os.path.join(bake.cache_dir(scene), bake_job.PIGMENT_FILE)

    # -- 4. a long bake: the artist adds many strokes (hidden in the viewport,
    # which software GL would draw slowly), bakes, watches the progress, and
    # presses Esc: the previous result stays. Under xvfb the Esc takes ~1.5 s
    # to reach the modal operator, and 4000 strokes once baked in 2.0 s, before
    # it: LONG_BAKE strokes take ~10 s here, so a machine several times faster
    # still cancels in time.
    mtime = os.path.getmtime(canvas_path)
    pig_mtime = os.path.getmtime(pig_path)
    baked_before = s.bake.baked_operations
    doc_before = s.bake.baked_document
    ob.hide_viewport = True
    add(10, LONG_BAKE, pencil="Red")
    yield 0.3
    def long_bake():
        with override():
            r = bpy.ops.pencilvox.bake('INVOKE_DEFAULT')
        return r

    def esc():
        mx, my = win_region.x + win_region.width // 2, win_region.y + win_region.height // 2
        simulate('MOUSEMOVE', x=mx, y=my)
        simulate('ESC', 'PRESS', mx, my)
        simulate('ESC', 'RELEASE', mx, my)

    r = long_bake()
    check("long bake starts modal", r == {'RUNNING_MODAL'}, r)
    t = time.monotonic()
    while s.bake.is_baking and s.bake.progress <= 0.0 and time.monotonic() - t < 120:
        yield 0.05
    check("progress shows while baking", s.bake.is_baking and s.bake.progress > 0.0
          and "Esc" in s.bake.status and "stroke" in s.bake.status,
          "%.1f %% %s" % (s.bake.progress, s.bake.status))
    esc()
    t = time.monotonic()
    while s.bake.is_baking and time.monotonic() - t < 180:
        yield 0.1
    check("Esc cancels the bake", not s.bake.is_baking and "cancelled" in s.bake.status, s.bake.status)
    check("the previous result is kept", os.path.getmtime(canvas_path) == mtime
          and os.path.getmtime(pig_path) == pig_mtime and s.bake.baked_operations == baked_before
          and s.bake.baked_document == doc_before and pig.data.grids.is_loaded,
          "baked %d" % s.bake.baked_operations)
    check("Blender keeps running", bpy.context.window_manager.windows[0] is not None)
    # Once more for the screenshot of the panel while it bakes, then Esc.
    long_bake()
    t = time.monotonic()
    while s.bake.is_baking and s.bake.progress <= 0.0 and time.monotonic() - t < 120:
        yield 0.05
    redraw()
    yield 0.2
    screenshot("ui_panel_baking.png")
    esc()
    t = time.monotonic()
    while s.bake.is_baking and time.monotonic() - t < 180:
        yield 0.1
    log("second long bake:", s.bake.status)
    # The artist undoes the long bake's strokes: the drawing is the baked one again.
    frame = layer.active_frame
    while len(frame.strokes) > n_after + 6:
        frame.strokes.remove(frame.strokes[-1])
    ob.data.update_tag()
    ob.hide_viewport = False
    yield 0.3
    with override():
        bpy.ops.pencilvox.bake('INVOKE_DEFAULT')
    yield 0.3
    t = time.monotonic()
    while s.bake.is_baking and time.monotonic() - t < 120:
        yield 0.1
    check("then the canvas holds the 7 strokes again", s.bake.status.startswith(("Up to date", "Baked"))
          and s.bake.baked_operations == baked_before, s.bake.status)

    # -- 5. preview in an Image Editor
    with override():
        r = bpy.ops.pencilvox.preview()
    img = bpy.data.images.get(preview.PREVIEW_IMAGE)
    editors = [a for a in window().screen.areas if a.type == 'IMAGE_EDITOR']
    check("preview shown in an Image Editor", r == {'FINISHED'} and img is not None and editors
          and editors[0].spaces.active.image == img, r)
    if editors:
        ed = editors[0]
        with bpy.context.temp_override(window=window(), area=ed, region=region(ed, 'WINDOW')):
            bpy.ops.image.view_all(fit_view=True)
    redraw()
    yield 1.0
    screenshot("ui_preview.png")

    # -- 6. save, lose the cache, reopen: the sheet shows the baked drawing at
    # once (the preview is packed); a look at the Paper's Data tab (it loads
    # the grids: "canvas.vdb not found"), then Rebuild Canvas.
    import numpy as np
    blend = bpy.data.filepath
    bpy.ops.wm.save_mainfile()
    cache = bake.cache_dir(scene)
    shutil.rmtree(cache)
    bpy.ops.wm.open_mainfile(filepath=blend)
    yield 1.0
    scene = bpy.context.scene
    s = scene.pencilvox
    img = bpy.data.images.get(preview.PREVIEW_IMAGE)
    px = np.empty(len(img.pixels) if img is not None else 0, np.float32)
    if img is not None:
        img.pixels.foreach_get(px)
    check("the reopened file shows the baked sheet", img is not None and img.packed_file is not None
          and px.size and float(px.reshape(-1, 4)[:, :3].mean()) > 0.3,
          "mean %.3f" % (float(px.reshape(-1, 4)[:, :3].mean()) if px.size else -1))
    paper = s.paper_object
    vl = bpy.context.view_layer
    for o in vl.objects:
        o.select_set(False)
    paper.select_set(True)
    vl.objects.active = paper
    props = [a for a in window().screen.areas if a.type == 'PROPERTIES']
    if props:
        props[0].spaces.active.context = 'DATA'
        props[0].tag_redraw()
    yield 1.0
    check("the Data tab tried the missing canvas", props and "not found" in paper.data.grids.error_message,
          paper.data.grids.error_message)
    try:
        with override():
            r = bpy.ops.pencilvox.restore_canvas()
    except RuntimeError as exc:
        r = str(exc)
    check("Rebuild Canvas after the Data tab", r == {'FINISHED'} and not bake.canvas_missing(scene)
          and s.pigment_object.data.grids.is_loaded, "%s: %s" % (r, s.bake.status))
    redraw()
    yield 1.0
    screenshot("ui_reopened.png")


def main():
    pencilvox.register()
    pencilvox.set_native(_pencilvox)
    gen = steps()

    ui_steps.run_steps(gen, check, finish, ARGS.timeout, T0)


main()
