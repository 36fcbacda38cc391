# SPDX-License-Identifier: GPL-3.0-or-later
"""The _pencilvox module as Python and the add-on use it."""
import json
import threading
import time

import numpy as np
import pyopenvdb as vdb
import pytest

import _pencilvox as pv

SMALL = {"format": "pencilvox.drawing/1", "seed": 3, "paper": {"preset": "small"}}


@pytest.fixture(scope="module")
def small():
    return pv.draw(json.dumps(SMALL))


def test_the_height_is_a_view_and_the_packed_paper_comes_as_float_copies(small):
    # The canvas packs pulp and talc in 3 bytes a voxel (core/packed_paper.h):
    # Python gets read-only float copies of them, the height field as a view.
    pulp, talc = small.pulp, small.talc
    assert pulp.shape == talc.shape == (256, 192, 6) and pulp.dtype == talc.dtype == np.float32
    assert not pulp.flags.writeable and not np.shares_memory(small.pulp, pulp)
    assert np.array_equal(small.pulp, pulp)
    # The densities lie on the paper's grid of 1/4096, with pulp + talc <= 1.
    assert np.array_equal(np.round(pulp * 4096) / 4096, pulp) and (pulp + talc <= 1).all()
    assert small.height.shape == (256, 192)
    assert small.height.base is small


def test_view_keeps_the_canvas_alive():
    canvas = pv.paper("small", seed=5)
    pulp = canvas.pulp
    expected = float(pulp.sum())
    del canvas
    assert float(pulp.sum()) == expected


def test_height_is_one_plus_highest_solid_voxel(small):
    occupancy = small.pulp.astype(np.float64) + small.talc
    solid = (small.pulp + small.talc) >= small.solid_threshold
    top = np.where(solid.any(axis=2), small.paper_depth - np.argmax(solid[:, :, ::-1], axis=2), 0)
    assert np.array_equal(top, small.height)
    assert occupancy.max() <= 1.0 + 1e-6


def test_composition_matches_the_arrays(small):
    comp = small.composition()
    assert comp["pulp"] == pytest.approx(float(small.pulp.astype(np.float64).mean()), rel=1e-9)
    assert comp["talc"] == pytest.approx(float(small.talc.astype(np.float64).mean()), rel=1e-9)
    assert comp["pulp"] + comp["talc"] + comp["air"] == pytest.approx(1.0)


def test_bad_documents_raise_value_error_naming_the_path():
    with pytest.raises(ValueError, match=r"^paper\.pulp\.count: must be in \[0, 100000000\], got -5$"):
        pv.draw(json.dumps({"format": "pencilvox.drawing/1", "paper": {"pulp": {"count": -5}}}))
    with pytest.raises(ValueError, match=r"operations\[0\]: unknown field|operations\[0\]\.tool"):
        pv.validate_document(json.dumps({"format": "pencilvox.drawing/1", "operations": [{"tool": "smudge"}]}))


def test_long_calls_release_the_gil():
    progress = pv.Progress()
    doc = json.dumps({"format": "pencilvox.drawing/1", "paper": {"preset": "demo"}})
    worker = threading.Thread(target=pv.draw, args=(doc, progress))
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0.002)
    worker.join()
    assert ticks > 5, "the main thread did not run while the solver worked"
    assert progress.fraction == 1.0


def test_cancel_raises_cancelled():
    progress = pv.Progress()
    progress.cancel()
    with pytest.raises(pv.Cancelled):
        pv.draw(json.dumps(SMALL), progress)


def test_vdb_round_trip_is_exact(small, tmp_path):
    path = str(tmp_path / "small.vdb")
    pv.write_vdb(small, path)
    back = pv.read_vdb(path)
    assert back.size == small.size
    assert np.array_equal(back.pulp, small.pulp)
    assert np.array_equal(back.talc, small.talc)
    assert np.array_equal(back.height, small.height)
    assert json.loads(back.document) == json.loads(small.document)


def test_pyopenvdb_reads_the_file_as_documented(small, tmp_path):
    path = str(tmp_path / "small.vdb")
    pv.write_vdb(small, path)
    grids, meta = vdb.readAll(path)
    by_name = {g.name: g for g in grids}
    assert set(by_name) == {"paper", "pigment", "pigment_k", "pigment_s"}
    assert isinstance(by_name["paper"], vdb.FloatGrid)
    assert isinstance(by_name["pigment_k"], vdb.Vec3SGrid)
    assert meta["pencilvox_format"] == "pencilvox.vdb/3"
    assert meta["pencilvox_size_x"] == 256 and meta["pencilvox_size_y"] == 192
    assert meta["pencilvox_paper_depth"] == 6
    assert json.loads(meta["pencilvox_document"])["paper"]["preset"] == "small"
    # Voxel size in metres, so Blender shows the sheet at its real size.
    assert by_name["paper"].transform.voxelSize()[0] == pytest.approx(0.02e-3)
    # Index (i, j, k) is voxel (x, y, z); the paper is pulp + talc in steps of 1/256.
    dense = np.zeros((256, 192, 6), dtype=np.float32)
    by_name["paper"].copyToArray(dense, ijk=(0, 0, 0))
    exact = small.pulp + small.talc
    assert np.abs(dense - exact).max() <= 1 / 256
    assert np.array_equal(dense * 256, np.round(dense * 256))


def test_unreadable_files_raise_value_error(tmp_path):
    bad = tmp_path / "bad.vdb"
    bad.write_text("not a vdb")
    with pytest.raises(ValueError, match="not a readable OpenVDB file"):
        pv.read_vdb(str(bad))
    with pytest.raises(ValueError, match="no such file"):
        pv.read_vdb(str(tmp_path / "none.vdb"))


def test_watering_moves_soluble_pigment_and_its_medium(tmp_path):
    strokes = [{"tool": "pencil", "pencil": "wet", "pressure": 0.7, "points": [[40, y], [200, y + 1]]}
               for y in range(80, 112, 3)]
    doc = dict(SMALL, pencils={"wet": {"color": "#3050c0", "water_soluble": 0.75, "binder": 0.4}},
               operations=strokes)
    dry = pv.draw(json.dumps(doc))
    amount = dry.pigment()
    # Solubility and binder ride along extensively: amount x the pencil's value.
    np.testing.assert_allclose(dry.pigment_soluble(), 0.75 * amount, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(dry.pigment_binder(), 0.4 * amount, rtol=1e-5, atol=1e-6)
    water = {"tool": "water", "width": 30, "points": [[30, 95], [250, 95]]}
    wet = pv.draw(json.dumps(dict(doc, operations=strokes + [water])))
    moved = wet.pigment()
    assert not np.array_equal(moved, amount)
    # Downstream of the patch (x > 205) the paper was white and holds pigment now.
    assert amount[205:, 80:112].sum() < 0.5 < moved[205:, 80:112].sum()
    np.testing.assert_allclose(wet.pigment_soluble(), 0.75 * moved, rtol=1e-4, atol=1e-5)
    path = str(tmp_path / "wet.vdb")
    pv.write_vdb(wet, path)
    back = pv.read_vdb(path)
    assert np.array_equal(back.pigment_soluble(), wet.pigment_soluble())
    assert np.array_equal(back.pigment_binder(), wet.pigment_binder())
    # The pigment-only file, rewritten per stroke, is a render layer: no solver channels.
    pigment_only = str(tmp_path / "pigment.vdb")
    pv.write_pigment_vdb(wet, pigment_only)
    assert {g["name"] for g in pv.list_grids(pigment_only)} == \
        {"pigment", "pigment_k", "pigment_s"}


def test_a_sessions_pigment_writer_gives_the_whole_files_grids(tmp_path):
    """PigmentFileWriter (the add-on's bakes) remakes only the tiles a stroke
    changed; read back by pyopenvdb, each of its files is the one written whole."""
    doc = dict(SMALL, pencils={"red": {"color": "#c0282d"}},
               operations=[{"tool": "pencil", "pencil": "red", "points": [[20, 40], [200, 60]]}])
    d = pv.draw(json.dumps(doc))
    writer = pv.PigmentFileWriter()
    session, whole = str(tmp_path / "session.vdb"), str(tmp_path / "whole.vdb")
    for y in (None, 100, 130):
        if y is not None:
            pv.continue_drawing(d, json.dumps({"format": "pencilvox.drawing/1", "pencils": {"red": {"color": "#c0282d"}},
                                               "operations": [{"tool": "pencil", "pencil": "red",
                                                               "points": [[30, y], [220, y + 10]]}]}))
        writer.write(d, session)
        pv.write_pigment_vdb(d, whole)
        for name in ("pigment", "pigment_k", "pigment_s"):
            a, b = vdb.read(session, name), vdb.read(whole, name)
            assert a.activeVoxelCount() == b.activeVoxelCount() > 0
            lo, hi = b.evalActiveVoxelBoundingBox()
            shape = tuple(h - l + 1 for l, h in zip(lo, hi)) + ((3,) if name != "pigment" else ())
            x, y_ = np.zeros(shape, np.float32), np.zeros(shape, np.float32)
            a.copyToArray(x, ijk=lo)
            b.copyToArray(y_, ijk=lo)
            assert np.array_equal(x, y_), name
