# SPDX-License-Identifier: GPL-3.0-or-later
"""(c) Import a .vdb as a volume object at the sheet's real size."""
import os

import bpy
import pytest

import helpers  # noqa: F401  (makes pyopenvdb importable in bpy 4.5 / 5.0)
import standin_canvas

ALL_GRIDS = {"paper", "pigment", "pigment_k", "pigment_s"}       # format 2 (docs/FILE_FORMAT.md)
FORMAT1_GRIDS = {"pulp", "talc", "pigment", "density", "pigment_k", "pigment_s"}


def _read_meta(path):
    pyopenvdb = standin_canvas.openvdb_module()
    return pyopenvdb.readMetadata(path)


def _import(path):
    result = bpy.ops.pencilvox.import_vdb(filepath=path, setup_render=False)
    assert result == {'FINISHED'}, result
    ob = bpy.context.view_layer.objects.active
    assert ob is not None and ob.type == 'VOLUME'
    return ob


def test_import_operator_grids_and_real_size(addon, canvas):
    print("canvas:", canvas)
    meta = _read_meta(canvas.path)
    nx, ny = meta["pencilvox_size_x"], meta["pencilvox_size_y"]
    vs = meta["pencilvox_voxel_size_mm"] / 1000.0
    ob = _import(canvas.path)
    vol = ob.data
    assert vol.grids.is_loaded
    names = {g.name for g in vol.grids}
    assert ALL_GRIDS <= names, names
    assert vol.filepath == os.path.abspath(canvas.path)
    assert tuple(ob.location) == (0.0, 0.0, 0.0) and tuple(ob.scale) == (1.0, 1.0, 1.0)

    bpy.context.view_layer.update()
    dx, dy, dz = ob.dimensions
    # Blender's bounds run from the first to the last voxel *centre* (OpenVDB's
    # convention), so they are one voxel short of the sheet, which Cycles
    # renders over [0, N * vs) (voxel i spans [i, i + 1) * vs).  Hence the
    # tolerance of one voxel; anything else (mm vs m, a factor 1000) fails.
    assert dx == pytest.approx(nx * vs, abs=1.01 * vs), (dx, nx * vs)
    assert dy == pytest.approx(ny * vs, abs=1.01 * vs), (dy, ny * vs)
    assert 0 < dz <= meta["pencilvox_size_z"] * vs + 1e-9
    bb = [tuple(v) for v in ob.bound_box]
    # 5.0's bounds reach the voxels' edges: half a voxel before the first centre (measured).
    lo = -0.5 * vs if bpy.app.version >= (5, 0, 0) else 0.0
    assert min(v[0] for v in bb) == pytest.approx(lo, abs=1e-9)
    assert min(v[1] for v in bb) == pytest.approx(lo, abs=1e-9)

    assert vol["pencilvox_size_x"] == nx and vol["pencilvox_size_y"] == ny
    assert vol["pencilvox_voxel_size_mm"] == pytest.approx(vs * 1000.0)


def test_material_references_grids_and_scales_density(addon, canvas):
    ob = _import(canvas.path)
    mat = ob.data.materials[0]
    nodes = mat.node_tree.nodes
    attrs = {n.attribute_name for n in nodes if n.bl_idname == "ShaderNodeAttribute"}
    # paper (format 2) and pulp + talc (format 1): one material for both.
    assert {"paper", "pulp", "talc", "pigment_k", "pigment_s"} <= attrs
    vs = ob.data["pencilvox_voxel_size_mm"] / 1000.0
    assert nodes["pv_inv_voxel_size"].outputs[0].default_value == pytest.approx(1.0 / vs, rel=1e-6)
    out = next(n for n in nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    assert out.inputs["Volume"].is_linked and not out.inputs["Surface"].is_linked


def test_format1_file_still_imports(addon, tmp_path):
    """A format 1 file (pulp, talc, density) imports, and Blender loads the
    grids its material reads in place of format 2's paper."""
    path = str(tmp_path / "format1.vdb")
    standin_canvas.write_canvas(path, size=(32, 24), seed=1, file_format=1)
    assert _read_meta(path)["pencilvox_format"] == "pencilvox.vdb/1"
    ob = _import(path)
    names = {g.name for g in ob.data.grids}
    assert FORMAT1_GRIDS <= names and "paper" not in names, names


def test_volume_name_avoids_cycles_mesh_offset(addon, canvas):
    from pencilvox.core import cycles_workaround as cw
    ob = _import(canvas.path)
    vs = ob.data["pencilvox_voxel_size_mm"] / 1000.0
    from pencilvox.volumes import canvas_info_of
    dims = (ob.data["pencilvox_size_x"], ob.data["pencilvox_size_y"], ob.data["pencilvox_size_z"])
    assert cw.max_offset_voxels(ob.data.name, vs, dims) <= cw.DEFAULT_TOLERANCE_VOXELS * 1.5
    assert ob.name == os.path.splitext(os.path.basename(canvas.path))[0]
    assert canvas_info_of(ob).size_x == dims[0]


def _bounds_voxels(n):
    """Width in voxels Blender gives a volume of n voxels: centre to centre up to 4.5
    (n - 1, OpenVDB's index bounds), voxel edge to edge from 5.0 (n); measured."""
    return n if bpy.app.version >= (5, 0, 0) else n - 1


def test_reload_rewritten_file(addon, tmp_path):
    path = str(tmp_path / "sheet.vdb")
    standin_canvas.write_canvas(path, size=(64, 48), seed=1)
    ob = _import(path)
    bpy.context.view_layer.update()
    assert ob.dimensions[0] == pytest.approx(_bounds_voxels(64) * 2e-5, rel=1e-3)
    standin_canvas.write_canvas(path, size=(96, 40), seed=2)     # the solver rewrote it
    assert bpy.ops.pencilvox.reload_vdb() == {'FINISHED'}
    assert ob.data.grids.is_loaded
    assert ob.data["pencilvox_size_x"] == 96 and ob.data["pencilvox_size_y"] == 40
    bpy.context.view_layer.update()
    assert ob.dimensions[0] == pytest.approx(_bounds_voxels(96) * 2e-5, rel=1e-3)
    from pencilvox import volumes
    assert volumes.source_path(ob.data) == os.path.abspath(path)
    # 4.2+ caches files by path for the session: the reload reads a fresh alias.
    assert (ob.data.filepath != path) == volumes.FILE_CACHE_KEEPS_PATHS
    standin_canvas.write_canvas(path, size=(80, 40), seed=2)     # and again
    assert bpy.ops.pencilvox.reload_vdb() == {'FINISHED'}
    bpy.context.view_layer.update()
    assert ob.dimensions[0] == pytest.approx(_bounds_voxels(80) * 2e-5, rel=1e-3)
    aliases = os.listdir(os.path.join(str(tmp_path), volumes.RELOAD_DIR)) \
        if volumes.FILE_CACHE_KEEPS_PATHS else []
    assert len(aliases) <= 1, aliases                   # the previous alias is cleaned up


def _no_volumes_left():
    return len(bpy.data.volumes) == 0 and not any(o.type == 'VOLUME' for o in bpy.data.objects)


def test_import_errors_are_reported(addon, tmp_path):
    from pencilvox import volumes
    from pencilvox.core import canvas_info as ci
    from pencilvox.core.canvas_info import CanvasFileError

    junk = tmp_path / "junk.vdb"
    junk.write_bytes(b"definitely not openvdb" * 10)
    with pytest.raises(RuntimeError, match="cannot read"):   # operator report -> RuntimeError in -b
        bpy.ops.pencilvox.import_vdb(filepath=str(junk))
    assert _no_volumes_left()

    with pytest.raises(CanvasFileError, match="no such file"):
        volumes.import_canvas(str(tmp_path / "missing.vdb"))

    # A valid OpenVDB file that is not a canvas (no paper, nor pulp / talc).
    pyopenvdb = standin_canvas.openvdb_module()
    g = pyopenvdb.FloatGrid()
    g.name = "smoke"
    g.fill((0, 0, 0), (3, 3, 3), 1.0)
    foreign = str(tmp_path / "smoke.vdb")
    pyopenvdb.write(foreign, grids=[g])
    with pytest.raises(CanvasFileError, match="paper"):
        volumes.import_canvas(foreign)

    # A newer format is refused, not misread.
    path = str(tmp_path / "future.vdb")
    arrays, meta = standin_canvas.make_canvas(size=(16, 16), depth=2, seed=1, pigment=False)
    g = pyopenvdb.FloatGrid()
    g.name = "paper"
    g.copyFromArray(arrays["paper"])
    newer = "%s/%d" % (ci.FORMAT_NAME, ci.FORMAT_VERSION + 1)
    meta["pencilvox_format"] = newer
    pyopenvdb.write(path, grids=[g], metadata=meta)
    with pytest.raises(CanvasFileError, match=newer):
        volumes.import_canvas(path)
    assert _no_volumes_left()


def test_grids_load_failure_uses_error_message(addon, tmp_path):
    from pencilvox import volumes
    vol = bpy.data.volumes.new("broken")
    vol.filepath = str(tmp_path / "gone.vdb")
    with pytest.raises(volumes.VolumeLoadError) as exc:
        volumes._load_grids(vol, vol.filepath)
    msg = str(exc.value)
    assert "gone.vdb" in msg
    assert vol.grids.error_message and vol.grids.error_message in msg
