# SPDX-License-Identifier: GPL-3.0-or-later
"""What the real-UI tests (ui_test.py, first_hour_test.py) and the
background first-hour test share: the window, its regions and simulated
events, opening the Pencilvox sidebar tab, running a test's steps from a
timer, and reading images into numpy arrays (row 0 at the bottom, as
Blender keeps them)."""
import time
import traceback

import bpy
import numpy as np


def window():
    return bpy.context.window_manager.windows[0]


def region(area, kind):
    return next(r for r in area.regions if r.type == kind)


def simulate(kind, value='NOTHING', x=0, y=0, **mods):
    return window().event_simulate(type=kind, value=value, x=int(x), y=int(y), **mods)


def redraw():
    for win in bpy.context.window_manager.windows:
        for area in win.screen.areas:
            area.tag_redraw()


def open_pencilvox_tab(area, ui, tries):
    """Steps (a generator: ``opened = yield from open_pencilvox_tab(...)``)
    that open the sidebar's Pencilvox tab as a user does: Ctrl+Wheel over the
    tab strip (the sidebar's right edge; over a field it would change the
    value) until the panel draws (ui.DRAWN; 3.4 has no API for the active tab)."""
    sidebar = region(area, 'UI')
    ui_scale = bpy.context.preferences.system.ui_scale
    mx = sidebar.x + sidebar.width - int(9 * ui_scale)
    my = sidebar.y + sidebar.height - int(100 * ui_scale)
    simulate('MOUSEMOVE', x=mx, y=my)
    for _ in range(tries):
        before = ui.DRAWN["main"]
        redraw()
        yield 0.4
        if ui.DRAWN["main"] > before:
            return True
        simulate('WHEELDOWNMOUSE', 'PRESS', mx, my, ctrl=True)
        yield 0.3
    return False


def image_pixels(img):
    """(h, w, 4) float array of a Blender image."""
    w, h = img.size
    px = np.empty(w * h * 4, np.float32)
    img.pixels.foreach_get(px)
    return px.reshape(h, w, 4)


def load_pixels(path):
    """(h, w, 4) float array of an image file, read through Blender."""
    img = bpy.data.images.load(path, check_existing=False)
    try:
        return image_pixels(img)
    finally:
        bpy.data.images.remove(img)


def run_steps(steps, check, finish, timeout, start):
    """Runs the generator ``steps`` from a timer (each value it yields is the
    delay before the next step) so that Blender's window keeps drawing and
    handling the simulated events in between; a step that raises, or running
    past ``timeout`` seconds from ``start``, is a failed check, then ``finish``."""
    def tick():
        if time.monotonic() - start > timeout:
            check("finished in time", False, "%.0f s" % timeout)
            finish()
        try:
            delay = next(steps)
        except StopIteration:
            finish()
            return None
        except Exception:
            check("no exception", False, traceback.format_exc())
            finish()
            return None
        return delay

    bpy.app.timers.register(tick, first_interval=2.0, persistent=True)   # across a reopen
