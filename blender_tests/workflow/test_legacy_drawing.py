# SPDX-License-Identifier: GPL-3.0-or-later
"""A drawing made and baked in Blender 3.4 (Grease Pencil v2), opened in this
Blender (v3): the strokes come back with their widths and pressures, and the
baked ones are not baked again (gpencil/legacy.py)."""
import json
import os
import shutil
import subprocess

import bpy
import pytest

from conftest import GPV3, HERE

pytestmark = pytest.mark.skipif(
    not GPV3, reason="Blender %s opens its own files: no Grease Pencil conversion" % bpy.app.version_string)


@pytest.fixture
def legacy_file(tmp_path, pv):
    blender34 = shutil.which("blender")
    if blender34 is None:
        pytest.skip("Debian's Blender 3.4 (apt-get install blender) is missing: no v2 drawing "
                    "to open in Blender %s" % bpy.app.version_string)
    cmd = [blender34, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
           os.path.join(HERE, "legacy_child.py"), "--", str(tmp_path), os.path.dirname(pv.__file__)]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=600)
    assert proc.returncode == 0 and "legacy_child: saved 5 operations" in proc.stdout, proc.stdout[-4000:]
    with open(tmp_path / "operations.json") as f:
        return str(tmp_path / "drawing.blend"), json.load(f)


def test_v2_drawing_opens_with_its_widths_and_pressures(addon, legacy_file):
    from pencilvox import drawing
    from pencilvox.gpencil import legacy
    path, ops34 = legacy_file
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    ob = drawing.find_drawing(scene)
    assert ob is not None and ob.type == 'GREASEPENCIL' and ob.get(legacy.MARK)
    doc, _ledger = drawing.build_document(scene)
    ops = doc["operations"]
    assert len(ops) == 5
    # the baked three and the mouse stroke: as 3.4 read them
    for i in (0, 1, 2, 3):
        assert ops[i] == ops34[i], (i, ops[i], ops34[i])
    # the tablet stroke nobody baked: its shape, at the widest point's pressure 1
    tablet, tablet34 = ops[4], ops34[4]
    assert tablet34["width"] == 5.0 and [p[2] for p in tablet34["points"]] == [0.4, 0.8]
    assert tablet["width"] == pytest.approx(4.0, abs=1e-3)
    assert [p[2] for p in tablet["points"]] == pytest.approx([0.5, 1.0], abs=1e-4)
    assert [p[:2] for p in tablet["points"]] == [p[:2] for p in tablet34["points"]]
    # the Sheet outline is one voxel wide again (Blender's conversion drops the pixel factor)
    outline = ob.data.layers["Sheet"].frames[0].drawing.strokes[0]
    assert outline.points[0].radius * ob.matrix_world.to_scale()[0] == pytest.approx(1e-5, rel=1e-4)


def test_v2_drawing_bakes_only_its_new_strokes(addon, legacy_file):
    path, _ops34 = legacy_file
    bpy.ops.wm.open_mainfile(filepath=path)
    s = bpy.context.scene.pencilvox
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
    assert "2 new strokes" in s.bake.status, s.bake.status
    # reopened again: converted once only
    bpy.ops.wm.save_mainfile()
    bpy.ops.wm.open_mainfile(filepath=path)
    from pencilvox import drawing
    doc, _ = drawing.build_document(bpy.context.scene)
    assert doc["operations"][0]["width"] == 7.0
    assert [p[2] for p in doc["operations"][0]["points"]] == [0.25, 0.5, 1.0]
