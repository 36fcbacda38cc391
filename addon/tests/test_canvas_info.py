# SPDX-License-Identifier: GPL-3.0-or-later
import pytest

from pencilvox.core import canvas_info as ci
from pencilvox.core.canvas_info import CanvasFileError

META = {
    "pencilvox_format": "pencilvox.vdb/1",
    "pencilvox_size_x": 256, "pencilvox_size_y": 192, "pencilvox_size_z": 6,
    "pencilvox_paper_depth": 6, "pencilvox_voxel_size_mm": 0.02,
    "pencilvox_solid_threshold": 0.5, "pencilvox_document": "{}",
    "pencilvox_applied_operations": 0,
}
GRIDS = [{"name": n, "voxel_size": 2e-5, "bbox_min": (0, 0, 0), "bbox_max": (255, 191, 5)}
         for n in ("pulp", "talc", "density")] + \
        [{"name": n, "voxel_size": 2e-5, "bbox_min": (2147483647,) * 3,
          "bbox_max": (-2147483648,) * 3} for n in ("pigment", "pigment_k", "pigment_s")]


def test_from_metadata():
    info = ci.canvas_info_from_metadata("p.vdb", META, GRIDS)
    assert (info.size_x, info.size_y, info.size_z) == (256, 192, 6)
    assert info.voxel_size_m == pytest.approx(2e-5)
    assert info.sheet_size_m == pytest.approx((256 * 2e-5, 192 * 2e-5))
    assert info.paper_depth == 6 and info.solid_threshold == 0.5
    assert info.source == "metadata"
    assert info.grids == ["pulp", "talc", "density", "pigment", "pigment_k", "pigment_s"]
    assert ci.missing_grids(info) == []
    # Empty grids (inverted bboxes) do not count towards the active box.
    assert info.active_bbox == ((0, 0, 0), (255, 191, 5))
    assert info.active_dims == (256, 192, 6)
    assert "5.12 x 3.84 mm" in info.describe()


def test_fallback_to_transform():
    info = ci.canvas_info_from_metadata("p.vdb", {}, GRIDS)
    assert info.source == "transform"
    assert (info.size_x, info.size_y, info.size_z) == (256, 192, 6)
    assert info.voxel_size_mm == pytest.approx(0.02)


def test_newer_format_refused_foreign_refused():
    newer = "%s/%d" % (ci.FORMAT_NAME, ci.FORMAT_VERSION + 1)
    with pytest.raises(CanvasFileError, match=newer):
        ci.canvas_info_from_metadata("p.vdb", dict(META, pencilvox_format=newer), GRIDS)
    with pytest.raises(CanvasFileError, match="not a Pencilvox canvas"):
        ci.canvas_info_from_metadata("p.vdb", dict(META, pencilvox_format="houdini"), GRIDS)


@pytest.mark.parametrize("key, value", [
    ("pencilvox_size_x", "256"), ("pencilvox_size_x", 2.5), ("pencilvox_size_x", 0),
    ("pencilvox_voxel_size_mm", -1.0), ("pencilvox_voxel_size_mm", float("nan")),
    ("pencilvox_voxel_size_mm", "0.02"),
])
def test_bad_values(key, value):
    with pytest.raises(CanvasFileError):
        ci.canvas_info_from_metadata("p.vdb", dict(META, **{key: value}), GRIDS)


def test_no_metadata_no_grids():
    with pytest.raises(CanvasFileError, match="no pencilvox"):
        ci.canvas_info_from_metadata("p.vdb", {}, [])


def test_missing_grids_listed():
    # Neither format 2's paper grid nor format 1's pulp and talc: the paper is missing.
    info = ci.canvas_info_from_metadata("p.vdb", META, GRIDS[2:])
    assert ci.missing_grids(info) == ["paper"]
    assert ci.missing_paper_grids(["pulp", "pigment"]) == ["paper"]


def test_format_2_paper_grid_is_enough():
    meta = dict(META, pencilvox_format="pencilvox.vdb/2")
    grids = [dict(GRIDS[0], name="paper")] + GRIDS[3:]
    info = ci.canvas_info_from_metadata("p.vdb", meta, grids)
    assert ci.missing_grids(info) == []
    with pytest.raises(CanvasFileError, match="update Pencilvox"):
        ci.canvas_info_from_metadata("p.vdb", dict(META, pencilvox_format="%s/%d" % (ci.FORMAT_NAME, ci.FORMAT_VERSION + 1)),
                                     grids)


def test_read_file(tmp_path):
    vdb = pytest.importorskip("pyopenvdb")
    np = pytest.importorskip("numpy")
    g = vdb.FloatGrid()
    g.name = "pulp"
    g.copyFromArray(np.full((8, 4, 2), 0.5, np.float32))
    g.transform = vdb.createLinearTransform(voxelSize=2e-5)
    t = vdb.FloatGrid()
    t.name = "talc"
    t.transform = g.transform
    path = str(tmp_path / "c.vdb")
    meta = dict(META, pencilvox_size_x=8, pencilvox_size_y=4, pencilvox_size_z=2)
    vdb.write(path, grids=[g, t], metadata=meta)
    info = ci.read_canvas_info(path)
    assert (info.size_x, info.size_y, info.size_z) == (8, 4, 2)
    assert info.voxel_size_mm == pytest.approx(0.02)
    assert sorted(info.grids) == ["pulp", "talc"]
    assert info.active_dims == (8, 4, 2)
    # Without the metadata: the grid transform and bounds.
    vdb.write(path, grids=[g, t])
    info = ci.read_canvas_info(path)
    assert info.source == "transform" and (info.size_x, info.size_y) == (8, 4)
    assert info.voxel_size_mm == pytest.approx(0.02)


def test_read_errors(tmp_path):
    with pytest.raises(CanvasFileError, match="no such file"):
        ci.read_canvas_info(str(tmp_path / "none.vdb"))
    pytest.importorskip("pyopenvdb")
    bad = tmp_path / "bad.vdb"
    bad.write_bytes(b"\x00" * 64)
    with pytest.raises(CanvasFileError, match="cannot read"):
        ci.read_canvas_info(str(bad))


def test_the_format_is_the_one_the_solver_writes(tmp_path):
    """The version lives in native/io/canvas_file.h (kVdbFormat) and, for the
    add-on without the module, in canvas_info.FORMAT: they must agree."""
    pv = pytest.importorskip("_pencilvox")
    vdb = pytest.importorskip("pyopenvdb")
    path = str(tmp_path / "s.vdb")
    pv.write_vdb(pv.paper("small", size=(16, 12), depth=2), path)
    assert vdb.readMetadata(path)["pencilvox_format"] == ci.FORMAT
