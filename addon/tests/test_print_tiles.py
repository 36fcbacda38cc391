# SPDX-License-Identifier: GPL-3.0-or-later
"""core/print_tiles.py: the grid, Blender's border fractions, the manifests, the merge, EXR files."""
import os

import numpy as np
import pytest

from pencilvox.core import print_tiles as pt


def test_split_covers_every_pixel_once_in_reading_order():
    tiles = pt.split(97, 61, 5, 3)
    assert [t.index for t in tiles] == list(range(15))
    assert [(t.col, t.row) for t in tiles[:6]] == [(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (0, 1)]
    cover = np.zeros((61, 97), int)
    for t in tiles:
        cover[t.y0:t.y1, t.x0:t.x1] += 1
    assert (cover == 1).all()
    assert {t.width for t in tiles} == {19, 20} and {t.height for t in tiles} == {20, 21}
    assert pt.edges(97, 5) == [0, 19, 38, 58, 77, 97]
    assert tiles[0].describe() == "tile 0 (column 0, row 0): x 0-19, y 0-20 (19 x 20 px)"


@pytest.mark.parametrize("n, size, grid", [
    (1, (96, 64), (1, 1)), (4, (96, 64), (2, 2)), (6, (96, 64), (3, 2)), (6, (64, 96), (2, 3)),
    (5, (96, 64), (5, 1)), (5, (64, 96), (1, 5)), (16, (2400, 1488), (4, 4)), (2, (100, 100), (2, 1)),
])
def test_a_number_of_tiles_makes_the_squarest_grid(n, size, grid):
    assert pt.near_square_grid(n, *size) == grid
    assert pt.parse_grid(str(n), *size) == grid


def test_parse_grid():
    assert pt.parse_grid("3x2", 96, 64) == (3, 2)
    assert pt.parse_grid(" 3 X 2 ", 96, 64) == (3, 2)
    for bad, words in (("3x", "N or CxR"), ("0", ">= 1"), ("0x2", "at least one column"),
                       ("97x1", "under a pixel"), ("a", "N or CxR"), ("7", "do not fit")):
        with pytest.raises(pt.TileError, match=words):
            pt.parse_grid(bad, *((6, 6) if bad == "7" else (96, 64)))


def test_tile_indices():
    assert pt.parse_tile_indices(["2"], 6) == [2]
    assert pt.parse_tile_indices(["0", "3-5", "4"], 6) == [0, 3, 4, 5]
    assert pt.parse_tile_indices(["1,2"], 6) == [1, 2]
    assert pt.parse_tile_indices(["all"], 3) == [0, 1, 2]
    for bad in (["6"], ["x"], ["4-2"], ["-1"]):
        with pytest.raises(pt.TileError):
            pt.parse_tile_indices(bad, 6)


def test_edge_over_size_loses_a_pixel_where_blender_measured_it():
    """97 px in 3 columns: 32 / 97 is stored as a float32 just under the edge
    and Blender (3.4.1, 4.5.17, 5.0.1) rendered the first tile 31 px wide."""
    assert pt.blender_edge(32 / 97, 97) == 31
    assert pt.blender_edge(64 / 97, 97) == 63
    assert pt.blender_edge(pt.fraction(32, 97), 97) == 32
    assert pt.fraction(0, 97) == 0.0 and pt.fraction(97, 97) == 1.0


def test_blender_edge_is_float32_arithmetic():
    rng = np.random.default_rng(1)
    f = rng.random(20000)
    size = rng.integers(1, 65537, 20000)
    want = (f.astype(np.float32) * size.astype(np.float32)).astype(np.int64)
    got = [pt.blender_edge(float(a), int(b)) for a, b in zip(f, size)]
    assert got == want.tolist()


def _all_edges_survive(sizes):
    """For each size, every edge through (edge + 0.5) / size and Blender's
    float32 truncation (numpy's float32 multiply is IEEE single, as in C)."""
    bad = []
    for size in sizes:
        e = np.arange(1, size, dtype=np.int64)
        f = ((e + 0.5) / size).astype(np.float32)
        back = (f * np.float32(size)).astype(np.int64)
        if not (back == e).all():
            bad.append(size)
    return bad


def test_centre_fractions_give_every_edge_of_every_size():
    assert _all_edges_survive(range(1, 2049)) == []
    assert _all_edges_survive(range(65536 - 256, 65537)) == []
    # ... while edge / size fails for most sizes (the check above can fail)
    e = np.arange(1, 97)
    assert ((e / 97).astype(np.float32) * np.float32(97)).astype(np.int64).tolist() != e.tolist()


def test_border_of_a_tile_in_blender_coordinates():
    tiles = pt.split(97, 61, 3, 2)
    b = pt.border(tiles[0], 97, 61)            # top left: y from the bottom
    assert b["min_x"] == 0.0 and b["max_x"] == pytest.approx(32.5 / 97)
    assert b["min_y"] == pytest.approx(31.5 / 61) and b["max_y"] == 1.0
    for t in tiles:
        b = pt.border(t, 97, 61)
        assert pt.blender_edge(b["min_x"], 97) == t.x0 and pt.blender_edge(b["max_x"], 97) == t.x1
        assert 61 - pt.blender_edge(b["max_y"], 61) == t.y0 and 61 - pt.blender_edge(b["min_y"], 61) == t.y1


def test_tile_names_sort_in_tile_order():
    assert pt.tile_stem(3, 2, 4) == "tile-3x2-4"
    assert pt.tile_stem(4, 4, 3) == "tile-4x4-03"
    names = [pt.tile_stem(4, 4, k) for k in range(16)]
    assert sorted(names) == names
    assert pt.merged_name(3, 2) == "merged-3x2.exr"


def _image(h, w, seed=0):
    rng = np.random.default_rng(seed)
    return {"ViewLayer.Combined.%s" % c: rng.normal(size=(h, w)).astype(np.float32) for c in "RGBA"}


def _cut(full, tiles):
    return [{n: a[t.y0:t.y1, t.x0:t.x1] for n, a in full.items()} for t in tiles]


def test_merge_puts_every_pixel_back():
    full = _image(61, 97)
    tiles = pt.split(97, 61, 5, 3)
    merged = pt.merge(97, 61, tiles, _cut(full, tiles))
    assert list(merged) == list(full)
    for n in full:
        assert np.array_equal(merged[n], full[n])


def test_merge_refuses_what_does_not_fit():
    full = _image(61, 97)
    tiles = pt.split(97, 61, 3, 2)
    images = _cut(full, tiles)
    shifted = list(tiles)
    shifted[1] = shifted[1]._replace(x0=shifted[1].x0 + 1, x1=shifted[1].x1 + 1)
    with pytest.raises(pt.TileError, match="cover pixel"):
        pt.merge(97, 61, shifted, images)
    wrong = list(images)
    wrong[2] = {n: a[:, 1:] for n, a in images[2].items()}
    with pytest.raises(pt.TileError, match="rectangle"):
        pt.merge(97, 61, tiles, wrong)
    wrong = list(images)
    wrong[3] = dict(images[3], extra=images[3]["ViewLayer.Combined.R"])
    with pytest.raises(pt.TileError, match="channels"):
        pt.merge(97, 61, tiles, wrong)


def _manifests(settings=None, machine=None):
    tiles = pt.split(97, 61, 3, 2)
    return {t.index: pt.tile_manifest(t, 3, 2, 97, 61, settings or {"samples": 4, "blender": "4.5.17"},
                                      machine or {"cpu": "x"}) for t in tiles}


def test_check_tiles():
    m = _manifests()
    assert pt.check_tiles(m, 3, 2) == []
    m4 = dict(m)
    del m4[4], m4[1]
    with pytest.raises(pt.TileError, match="2 of 6 tiles of the 3x2 grid missing: 1, 4"):
        pt.check_tiles(m4, 3, 2)
    other = _manifests(settings={"samples": 8, "blender": "4.5.17"})
    m[5] = other[5]
    with pytest.raises(pt.TileError, match=r"tile 5 was rendered with other settings than tile 0 \(samples\)"):
        pt.check_tiles(m, 3, 2)
    m = _manifests()
    m[2] = _manifests(machine={"cpu": "y"})[2]
    assert "tile 2 rendered on another CPU" in pt.check_tiles(m, 3, 2)[0]
    m = _manifests()
    m[3]["tile"]["x0"] += 1
    with pytest.raises(pt.TileError, match="rectangle"):
        pt.check_tiles(m, 3, 2)


def test_manifests_on_disk(tmp_path):
    for k, m in _manifests().items():
        if k != 2:
            pt.write_json(str(tmp_path / (pt.tile_stem(3, 2, k) + ".json")), m)
    (tmp_path / "tile-4x4-00.json").write_text("{}")
    assert pt.grids_in(str(tmp_path)) == [(3, 2), (4, 4)]
    found = pt.read_manifests(str(tmp_path), 3, 2)
    assert sorted(found) == [0, 1, 3, 4, 5]
    assert found[4]["image"] == "tile-3x2-4.exr"
    with pytest.raises(pt.TileError, match="format"):
        pt.read_manifests(str(tmp_path), 4, 4)
    assert not [f for f in os.listdir(tmp_path) if ".tmp-" in f]


def test_exr_round_trip_is_exact(tmp_path):
    pytest.importorskip("OpenImageIO")
    full = _image(61, 97, seed=3)
    full["ViewLayer.Denoising Normal.X"] = -full["ViewLayer.Combined.R"]
    path = str(tmp_path / "x.exr")
    pt.write_exr(path, full)
    w, h, back = pt.read_exr(path)
    assert (w, h) == (97, 61)
    assert sorted(back) == sorted(full)
    for n in full:
        assert np.array_equal(back[n], full[n]), n
    assert pt.layers_of(back) == ["ViewLayer"]
    assert pt.combined_channels(back, "ViewLayer") == ["ViewLayer.Combined.%s" % c for c in "RGBA"]
    assert pt.combined_channels(back, "ViewLayer", "Denoising Normal") == []
    assert os.listdir(tmp_path) == ["x.exr"]


def test_read_exr_reads_every_part(tmp_path):
    """Blender 5.0 writes a multilayer EXR as one part per pass."""
    oiio = pytest.importorskip("OpenImageIO")
    path = str(tmp_path / "parts.exr")
    a = np.arange(12, dtype=np.float32).reshape(3, 4, 1)
    specs = []
    for name in ("L.Combined", "L.Depth"):
        s = oiio.ImageSpec(4, 3, 1, oiio.FLOAT)
        s.channelnames = (name + ".Z",)
        s.attribute("name", name)
        specs.append(s)
    out = oiio.ImageOutput.create(path)
    assert out.supports("multiimage")
    assert out.open(path, tuple(specs))
    out.write_image(a)
    out.open(path, specs[1], "AppendSubimage")
    out.write_image(a * 2)
    out.close()
    w, h, ch = pt.read_exr(path)
    assert (w, h) == (4, 3) and sorted(ch) == ["L.Combined.Z", "L.Depth.Z"]
    assert np.array_equal(ch["L.Depth.Z"], 2 * a[..., 0])


def test_half_floats_marks_a_pass_written_back_in_half():
    rng = np.random.default_rng(2)
    a = rng.random((20, 30)).astype(np.float32)
    assert not pt.half_floats(a)
    assert pt.half_floats(a.astype(np.float16).astype(np.float32))
    assert not pt.half_floats(np.ones((4, 4), np.float32))      # all 0 / 1 says nothing
    assert not pt.half_floats(np.zeros((0,), np.float32))
