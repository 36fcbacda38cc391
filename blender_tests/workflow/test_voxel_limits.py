# SPDX-License-Identifier: GPL-3.0-or-later
"""The voxel sizes the Paper panel allows bake and render: its limits come
from data/paper_presets.json (the document's range), and a size outside
them is refused naming "Voxel size" as the panel calls it."""
import os

import bpy
import pytest

from conftest import add_stroke, red_material, small_render

# More sizes to try, e.g. PENCILVOX_TEST_VOXEL_SIZES=0.0145,0.1 (how the limit was found).
EXTRA = [float(v) for v in os.environ.get("PENCILVOX_TEST_VOXEL_SIZES", "").split(",") if v]


def _limits():
    from pencilvox.core import drawing_doc as dd
    f = dd.SHEET_FIELDS["voxel_size_mm"]
    return f["min"], f["max"]


@pytest.mark.parametrize("which", ["min", "max"] + ["extra%d" % i for i in range(len(EXTRA))])
def test_the_panel_limits_bake_and_render(addon, tmp_path, which):
    lo, hi = _limits()
    size = lo if which == "min" else hi if which == "max" else EXTRA[int(which[5:])]
    scene = bpy.context.scene
    s = scene.pencilvox
    prop = s.sheet.bl_rna.properties["voxel_size_mm"]
    assert (prop.hard_min, prop.hard_max) == pytest.approx((lo, hi))
    s.sheet.preset = "small"
    s.sheet.size_x, s.sheet.size_y, s.sheet.depth = 96, 64, 5
    s.sheet.voxel_size_mm = size
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "drawing.blend"))
    assert bpy.ops.pencilvox.new_drawing() == {'FINISHED'}
    for k in range(5):
        add_stroke(scene, "pencil", [(10, 22 + 2 * k), (85, 24 + 2 * k)], material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}, s.bake.status
    px = small_render(scene, tmp_path)
    drawn = px[22:34, 15:80, :3].mean(axis=(0, 1))
    bare = px[45:60, 15:80, :3].mean(axis=(0, 1))
    assert bare.min() > 0.5, (size, bare)
    assert drawn[0] > drawn[1] + 0.2 and drawn[1] < bare[1] - 0.3, (size, drawn, bare)


def test_smaller_voxels_are_refused_by_the_panel_and_named(addon):
    lo, _hi = _limits()
    sh = bpy.context.scene.pencilvox.sheet
    sh.voxel_size_mm = 0.001
    assert sh.voxel_size_mm == pytest.approx(lo)     # clamped to what bakes
    from pencilvox.core import drawing_doc as dd
    with pytest.raises(ValueError, match=r"voxel_size_mm must be in \[0.015, 10\]"):
        dd.paper_dict(voxel_size_mm=0.01)
