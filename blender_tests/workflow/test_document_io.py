# SPDX-License-Identifier: GPL-3.0-or-later
"""Drawing documents in and out of the UI (File > Import / Export > Pencilvox drawing)."""
import json
import os
import subprocess

import bpy
import pytest

from conftest import add_stroke, layer_stroke_count


def red_material():
    return bpy.data.materials["PV rose"]

DOC = {
    "format": "pencilvox.drawing/1", "seed": 23,
    "paper": {"preset": "small", "size": [80, 60], "depth": 5, "headroom": 3,
              "pulp": {"radius": 3.5}},
    "pencils": {"rose": {"color": "#c0282d", "hardness": 0.3},
                "umber": {"pigment": "burnt_umber", "binder": 0.7},
                "ks": {"k": [0.5, 1.0, 1.5], "s": [0.2, 0.2, 0.2]}},
    "operations": [
        {"tool": "pencil", "pencil": "rose", "width": 6.5, "points": [[5, 5], [70, 20, 0.8]]},
        {"tool": "eraser", "center": [30, 30], "axes": [8, 5], "angle_deg": 20},
        {"tool": "pencil", "pencil": "umber", "points": [[5, 40, 0.3], [70, 44, 0.9]], "attach": 0.2},
        {"tool": "pencil", "pencil": "ks", "width": 4, "points": [[10, 50], [60, 55]]},
    ]}


def _write(tmp_path, doc, name="in.json"):
    path = str(tmp_path / name)
    with open(path, "w") as f:
        json.dump(doc, f)
    return path


def _export(tmp_path, name="out.json"):
    path = str(tmp_path / name)
    assert bpy.ops.pencilvox.export_document(filepath=path) == {'FINISHED'}
    with open(path) as f:
        return json.load(f), path


def test_import_then_export_is_the_same_document(addon, tmp_path):
    assert bpy.ops.pencilvox.import_document(filepath=_write(tmp_path, DOC)) == {'FINISHED'}
    s = bpy.context.scene.pencilvox
    assert (s.sheet.preset, s.sheet.size_x, s.sheet.size_y, s.sheet.seed) == ("small", 80, 60, 23)
    assert s.sheet.custom_fibers and s.sheet.fibers.radius == pytest.approx(3.5)
    assert {"rose", "umber", "ks"} <= {p.name for p in s.pencils}
    assert s.pencils["umber"].color_mode == 'PIGMENT'
    # The imported strokes show on a locked layer of the drawing.
    from pencilvox import drawing
    layer = drawing.find_drawing(bpy.context.scene).data.layers["Imported"]
    assert layer.lock and layer_stroke_count(layer) == 4
    out, _ = _export(tmp_path)
    assert out == DOC
    # Clearing the import leaves the paper and palette, not the operations.
    assert bpy.ops.pencilvox.clear_imported() == {'FINISHED'}
    assert "Imported" not in drawing.find_drawing(bpy.context.scene).data.layers
    out, _ = _export(tmp_path, "cleared.json")
    assert out["operations"] == [] and out["seed"] == 23 and out["paper"]["size"] == [80, 60]


def test_export_import_export_with_new_strokes(addon, tmp_path, pv):
    bpy.ops.pencilvox.import_document(filepath=_write(tmp_path, DOC))
    scene = bpy.context.scene
    add_stroke(scene, "pencil", [(10, 10), (50, 30)], [0.4, 0.9], material=red_material())
    first, path = _export(tmp_path, "first.json")
    assert first["operations"][:4] == DOC["operations"]
    assert first["operations"][4]["pencil"] == "rose" and first["pencils"] == DOC["pencils"]
    pv.validate_document(json.dumps(first))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert bpy.ops.pencilvox.import_document(filepath=path) == {'FINISHED'}
    second, _ = _export(tmp_path, "second.json")
    assert second == first


def test_bad_documents_are_reported(addon, tmp_path):
    bad = dict(DOC, operations=[{"tool": "pencil", "pencil": "rose", "width": -3, "points": [[0, 0], [1, 1]]}])
    with pytest.raises(RuntimeError, match=r"operations\[0\]\.width"):
        bpy.ops.pencilvox.import_document(filepath=_write(tmp_path, bad))
    with pytest.raises(RuntimeError, match="in.json"):
        bpy.ops.pencilvox.import_document(filepath=_write(tmp_path, {"format": "pencilvox.drawing/9"}))
    assert not bpy.context.scene.pencilvox.bake.base_document


def test_cli_draws_the_exported_document_like_the_addon_bakes_it(addon, tmp_path, pv, cli):
    """UI -> CLI: the CLI draws the exported document voxel for voxel like the bake."""
    if not cli:
        pytest.skip("no --cli given")
    import numpy as np
    from pencilvox import bake
    bpy.ops.pencilvox.import_document(filepath=_write(tmp_path, DOC))
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "d.blend"))
    add_stroke(bpy.context.scene, "pencil", [(10, 10), (50, 30)], [0.4, 0.9], material=red_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    _doc, path = _export(tmp_path)
    out = str(tmp_path / "cli.vdb")
    proc = subprocess.run([cli, "-q", "draw", path, "-o", out], stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
    assert proc.returncode == 0, proc.stdout
    a = pv.read_vdb(out)
    b = pv.read_vdb(os.path.join(bake.cache_dir(bpy.context.scene), "canvas.vdb"))
    assert np.array_equal(a.pigment_k(), b.pigment_k()) and np.array_equal(a.pulp, b.pulp)
    assert a.total_pigment() > 0
