# SPDX-License-Identifier: GPL-3.0-or-later
"""The same document and seed give the same voxels whatever the thread count.

Compared voxel for voxel: every grid of the .vdb files read with pyopenvdb,
and the canvas read back through the _pencilvox module; `info --json` alone
would only compare sums.
"""
import json
import random

import numpy as np
import pytest

from conftest import run_cli

THREADS = [1, 2, 8]


def document(seed):
    """~20 pencil strokes over the small preset, a few reaching off the sheet,
    two waterings and an eraser stroke through them."""
    rng = random.Random(seed)
    ops = []
    for n in range(20):
        x0, y0 = rng.uniform(-20, 270), rng.uniform(-20, 210)
        points = [[round(x0 + rng.uniform(-60, 60) * t, 2), round(y0 + rng.uniform(-60, 60) * t, 2),
                   round(rng.uniform(0.2, 1.0), 3)] for t in (0, 0.5, 1)]
        ops.append({"tool": "pencil", "pencil": ["red", "blue", "rose"][n % 3], "width": rng.choice([3, 8, 14]),
                    "attach": round(rng.uniform(0, 1), 2), "points": points})
    ops.append({"tool": "water", "width": 30, "kernel_length": 50, "points": [[-10, 60], [120, 90], [266, 80]]})
    ops.append({"tool": "water", "width": 12, "water": 0.9, "points": [[200, 10], [60, 180]]})
    ops.append({"tool": "eraser", "points": [[30, 40, 0.3], [200, 150, 0.9]], "axes": [10, 6], "softness": 0.7})
    return {"format": "pencilvox.drawing/1", "seed": seed, "paper": {"preset": "small"},
            "pencils": {"red": {"color": "#c0282d", "hardness": 0.3, "water_soluble": 0.9},
                        "blue": {"color": "#2850c0", "hardness": 0.8, "binder": 0.7, "water_soluble": 0.6},
                        "rose": {"pigment": "quinacridone_rose", "hardness": 0.5}},
            "operations": ops}


def vdb_arrays(path):
    import pyopenvdb as vdb
    grids, meta = vdb.readAll(str(path))
    shape = (meta["pencilvox_size_x"], meta["pencilvox_size_y"], meta["pencilvox_size_z"])
    out = {}
    for g in grids:
        a = np.zeros(shape + ((3,) if g.valueTypeName == "vec3s" else ()), dtype=np.float32)
        g.copyToArray(a, ijk=(0, 0, 0))
        out[g.name] = (a, g.activeVoxelCount())
    return out, meta


def module_arrays(path):
    import _pencilvox
    d = _pencilvox.read_vdb(str(path))
    return {"pulp": np.array(d.pulp), "talc": np.array(d.talc), "height": np.array(d.height),
            "pigment": d.pigment(), "pigment_k": d.pigment_k(), "pigment_s": d.pigment_s(),
            "pigment_soluble": d.pigment_soluble(), "pigment_binder": d.pigment_binder()}


@pytest.fixture(scope="module")
def drawn(cli, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("determinism")
    doc = tmp / "doc.json"
    doc.write_text(json.dumps(document(seed=11)))
    files = {}
    for t in THREADS:
        files[t] = tmp / ("threads%d.vdb" % t)
        r = run_cli("-q", "--threads", t, "draw", doc, "-o", files[t], "--report", tmp / ("threads%d.json" % t))
        assert r.returncode == 0, r
    return tmp, files


def test_every_grid_is_identical_for_1_2_and_8_threads(drawn):
    _, files = drawn
    reference, meta = vdb_arrays(files[1])
    assert set(reference) == {"paper", "pigment", "pigment_k", "pigment_s"}   # format 3: the medium is drawn again
    assert reference["pigment"][1] > 1000, "the strokes should leave pigment"
    for t in THREADS[1:]:
        arrays, other_meta = vdb_arrays(files[t])
        assert set(arrays) == set(reference)
        for name, (a, active) in reference.items():
            b, other_active = arrays[name]
            assert other_active == active, (t, name)
            assert np.array_equal(a, b), "grid %s differs with %d threads" % (name, t)
        assert other_meta == meta


def test_the_canvas_read_back_is_identical(drawn):
    _, files = drawn
    reference = module_arrays(files[1])
    for t in THREADS[1:]:
        arrays = module_arrays(files[t])
        for name, a in reference.items():
            assert np.array_equal(a, arrays[name]), "%s differs with %d threads" % (name, t)


def test_the_reports_agree(drawn):
    tmp, _ = drawn
    reports = [json.loads((tmp / ("threads%d.json" % t)).read_text()) for t in THREADS]
    for r in reports:
        r.pop("seconds")
        r.pop("process_bytes")  # resident size at the start: a measurement, like the time
    assert reports[1] == reports[0] and reports[2] == reports[0]


def test_another_seed_gives_other_voxels(cli, drawn):
    tmp, files = drawn
    doc = tmp / "doc12.json"
    doc.write_text(json.dumps(document(seed=11) | {"seed": 12}))
    r = run_cli("-q", "draw", doc, "-o", tmp / "seed12.vdb")
    assert r.returncode == 0, r
    a, b = module_arrays(files[1]), module_arrays(tmp / "seed12.vdb")
    assert not np.array_equal(a["pulp"], b["pulp"]) and not np.array_equal(a["pigment"], b["pigment"])
