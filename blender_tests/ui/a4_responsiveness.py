# SPDX-License-Identifier: GPL-3.0-or-later
"""Issue 13's A4 sheet in the real interface: bake, preview, bake again, and
how long the interface stops answering meanwhile (a measurement, about two
minutes; docs/PERFORMANCE.md).

    xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup -noaudio \\
        --python blender_tests/ui/a4_responsiveness.py -- --module-dir build/native/python --out /tmp/pencilvox-a4-ui

From the startup file: the `a4` sheet preset, Draw on the Sheet, 20 strokes
drawn through this Blender's Grease Pencil API, then Bake, Preview and a
second Bake (one new stroke) as the panel's buttons run them (their invoke:
modal, on a thread). A timer asks for a tick every 0.1 s throughout; the
longest gaps between ticks are the interface's longest stalls. Prints each
step's time, the eight longest gaps and where they fell, and the volumes'
viewport display (an A4 volume is past the viewport's 3D texture: bounds).
Exits 1 if a step fails.
"""
import argparse
import os
import sys
import time

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--module-dir", required=True)
    ap.add_argument("--out", default="/tmp/pencilvox-a4-ui")
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    for p in (os.path.join(REPO, "addon"), os.path.abspath(a.module_dir), os.path.join(REPO, "blender_tests", "workflow")):
        sys.path.insert(0, p)
    import pencilvox
    from pencilvox import operators
    from conftest import add_stroke
    pencilvox.register()
    scene = bpy.context.scene
    s = scene.pencilvox
    s.sheet.preset = "a4"
    bpy.ops.wm.save_as_mainfile(filepath=os.path.join(a.out, "a4.blend"))
    bpy.ops.pencilvox.new_drawing()
    for n in range(20):
        add_stroke(scene, "pencil", [(500 + 200 * n, 1000), (700 + 200 * n, 5000)], line_width=8)

    t0 = time.monotonic()
    ticks, marks = [], []
    steps = iter([
        ("bake", lambda: bpy.ops.pencilvox.bake('INVOKE_DEFAULT'), lambda: s.bake.is_baking),
        ("preview", lambda: bpy.ops.pencilvox.preview('INVOKE_DEFAULT'), operators.preview_running),
        ("bake again", lambda: (add_stroke(scene, "pencil", [(300, 300), (4000, 300)], line_width=8),
                                bpy.ops.pencilvox.bake('INVOKE_DEFAULT')), lambda: s.bake.is_baking),
    ])
    state = {"step": None, "since": 0.0, "failed": False}

    def report():
        for at, what in marks:
            print("a4-ui: %6.1f s  %s" % (at, what), flush=True)
        gaps = sorted((b - a, a - t0) for a, b in zip(ticks, ticks[1:]))[-8:]
        for gap, at in reversed(gaps):
            print("a4-ui: stall %.2f s at %.1f s" % (gap, at), flush=True)
        print("a4-ui: viewport display %s" % [ob.display_type for ob in (s.paper_object, s.pigment_object)
                                              if ob is not None], flush=True)

    def tick():
        now = time.monotonic()
        ticks.append(now)
        step = state["step"]
        if step is not None:
            name, _start, busy = step
            if now - state["since"] < 0.5 or busy():   # the modal operator takes a moment to start
                return 0.1
            marks.append((now - t0, "%s done in %.1f s: %s" % (name, now - state["since"], s.bake.status)))
        try:
            step = next(steps)
        except StopIteration:
            report()
            bpy.ops.wm.quit_blender()
            return None
        marks.append((now - t0, step[0]))
        state["step"], state["since"] = step, now
        result = step[1]()
        if isinstance(result, tuple):
            result = result[-1]
        if not result & {'RUNNING_MODAL', 'FINISHED'}:
            print("a4-ui: %s failed: %s %s" % (step[0], result, s.bake.status), flush=True)
            os._exit(1)
        return 0.1

    bpy.app.timers.register(tick, first_interval=1.0)


main()
