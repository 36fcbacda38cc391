# SPDX-License-Identifier: GPL-3.0-or-later
"""Makes a drawing in Blender 3.4 (Grease Pencil v2) for test_legacy_drawing.py:

    blender -b --factory-startup -noaudio --python-exit-code 1 \\
        --python legacy_child.py -- OUT_DIR MODULE_DIR

Saves OUT_DIR/drawing.blend with five strokes, of which the first three are
baked (the cache beside the .blend), and writes OUT_DIR/operations.json:
the document's operations as this Blender reads them.
"""
import json
import os
import sys

import bpy

HERE = os.path.dirname(os.path.abspath(__file__))
out_dir, module_dir = sys.argv[sys.argv.index("--") + 1:][:2]
for p in (HERE, os.path.join(os.path.dirname(os.path.dirname(HERE)), "addon"), module_dir):
    sys.path.insert(0, p)
import _pencilvox  # noqa: E402
import pencilvox  # noqa: E402
from conftest import add_stroke, blue_material, red_material  # noqa: E402

pencilvox.register()
pencilvox.set_native(_pencilvox)
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
s = scene.pencilvox
s.sheet.preset = "small"
s.sheet.size_x, s.sheet.size_y, s.sheet.depth = 96, 64, 5
s.sheet.seed = 11
bpy.ops.wm.save_as_mainfile(filepath=os.path.join(out_dir, "drawing.blend"))
assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
# baked: a tablet stroke, a water stroke, an eraser stroke with close points
add_stroke(scene, "pencil", [(10.0, 12.0), (40.5, 20.25), (80.0, 50.0)], [0.25, 0.5, 1.0],
           line_width=7, material=red_material())
add_stroke(scene, "water", [(8, 14), (60, 16)], [0.6, 0.9], line_width=20)
add_stroke(scene, "eraser", [(30, 30), (30.1, 30.05), (40, 34)], [0.5, 0.5, 0.7], line_width=10)
assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
# not baked: a mouse stroke (pressure 1) and a tablet stroke
add_stroke(scene, "pencil", [(12, 40), (70, 44)], [1.0, 1.0], line_width=6, material=blue_material())
add_stroke(scene, "pencil", [(12, 50), (70, 54)], [0.4, 0.8], line_width=5, material=blue_material())
from pencilvox import drawing  # noqa: E402
doc, _ledger = drawing.build_document(scene)
with open(os.path.join(out_dir, "operations.json"), "w") as f:
    json.dump(doc["operations"], f)
bpy.ops.wm.save_mainfile()
print("legacy_child: saved %d operations" % len(doc["operations"]))
