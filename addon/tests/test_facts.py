# SPDX-License-Identifier: GPL-3.0-or-later
"""The facts shared with the C++ core come from data/*.json and nowhere else:
every Python table that restates one is the file's (the C++ side is checked
against the same files by native/tests/test_shared_facts.cpp). A few values
are pinned, so that changing a fact is a visible, deliberate diff here."""
import json
import os
import sys

import pytest

from conftest import REPO
from pencilvox.core import drawing_doc as dd
from pencilvox.core import facts, framing, optics, transfer

DATA = os.path.join(REPO, "data")


def _file(name):
    with open(os.path.join(DATA, name + ".json"), encoding="utf-8") as fh:
        return json.load(fh)


def test_every_data_file_is_read_from_the_data_folder():
    assert facts.data_dir() == DATA
    assert sorted(f[:-5] for f in os.listdir(DATA) if f.endswith(".json")) == sorted(facts.NAMES)
    for name in facts.NAMES:
        assert facts.load(name) == _file(name)
        assert facts.load(name)["format"] == "pencilvox.%s/1" % name


def test_no_copy_of_a_data_file_in_the_addon():
    """The add-on's source carries no data file of its own: the zips add
    data/ (scripts/make_addon_zip.py)."""
    for root, _, files in os.walk(os.path.join(REPO, "addon", "pencilvox")):
        for f in files:
            assert f[:-5] not in facts.NAMES or not f.endswith(".json"), os.path.join(root, f)


def test_paper_tables_are_the_files():
    data = _file("paper_presets")
    assert [p[0] for p in dd.PAPER_PRESETS] == [p["name"] for p in data["presets"]]
    assert dd.DEFAULT_PRESET == data["default_preset"] == dd.PRESET_NAMES[0]
    for fields, key in ((dd.FIBER_FIELDS, "pulp_fields"), (dd.TALC_FIELDS, "talc_fields")):
        assert [(f[0], f[2], f[4]) for f in fields] == [(f["key"], f["default"], f["max"]) for f in data[key]]
    # Pinned: Table 1 of the model paper, and the document's sheet.
    presets = {p["name"]: p for p in data["presets"]}
    assert presets["table1-1"]["pulp"] == {"radius": 4.0, "length": 400.0, "count": 40000}
    assert presets["table1-1"]["talc"] == {"radius": 20.0, "thickness": 6.0, "count": 20054}
    assert presets["table1-2"]["pulp"]["count"] == 25000 and presets["table1-2"]["talc"]["count"] == 14582
    # ... and its volume(%), which the presets are calibrated to (ARCHITECTURE 4.1).
    assert presets["table1-1"]["table1"] == {"no": 1, "pulp_volume_percent": 81.106, "talc_volume_percent": 18.221}
    assert presets["table1-2"]["table1"] == {"no": 2, "pulp_volume_percent": 70.5, "talc_volume_percent": 29.343}
    assert presets["table1-3"]["table1"] == {"no": 3, "pulp_volume_percent": 67.994, "extrapolated": True}
    assert dd.SHEET_FIELDS["voxel_size_mm"]["default"] == 0.02 and dd.SHEET_FIELDS["depth"]["default"] == 6


def test_sheet_ranges_are_the_files():
    with pytest.raises(ValueError, match=r"depth must be in \[1, 255\]"):
        dd.paper_dict(depth=256)
    with pytest.raises(ValueError, match=r"voxel_size_mm must be in \[0.015, 10\]"):
        dd.paper_dict(voxel_size_mm=0.0)
    # Pinned: the smallest voxel OpenVDB's transform takes (its volume at least
    # 3e-15 m^3: 0.01443 mm; blender_tests/workflow/test_voxel_limits.py bakes
    # and renders both ends).
    f = dd.SHEET_FIELDS["voxel_size_mm"]
    assert (f["min"], f["max"], f.get("min_exclusive", False)) == (0.015, 10, False)


def test_pigments_are_the_file():
    data = _file("pigments")
    assert dd.PIGMENTS == {p["name"]: (tuple(p["k"]), tuple(p["s"])) for p in data["pigments"]}
    # Pinned: Curtis et al. 1997, figure 5.
    assert dd.PIGMENTS["cadmium_red"] == ((0.14, 1.08, 1.68), (0.77, 0.015, 0.018))
    assert len(dd.PIGMENTS) == 12


def test_render_presets_and_defaults_are_the_file():
    data = _file("render_options")
    assert framing.PRESETS == tuple(p["name"] for p in data["presets"]) == ("scan", "raking", "desk")
    for p in data["presets"]:
        assert framing.preset_sun_elevation(p["name"]) == p["sun_elevation_deg"]
        assert framing.preset_irradiance(p["name"]) == p["irradiance"]
    assert framing.DEFAULT_SUN_AZIMUTH_DEG == data["sun_azimuth_deg"]
    # Pinned: the scan preset's sun (the preview's too), 8 samples, 64 bounces.
    assert (framing.SCAN_SUN_ELEVATION_DEG, framing.DEFAULT_SUN_AZIMUTH_DEG) == (45.0, 135.0)
    assert (framing.DEFAULT_SAMPLES, framing.VOLUME_BOUNCES) == (8, 64)
    choice_lists = [o for o in data["options"] if o.get("choices_from") == "paper_looks"]
    assert choice_lists and list(transfer.PAPER_LOOKS) == [l["name"] for l in _file("paper_looks")["looks"]]


def test_pigment_scales_are_the_looks_file():
    data = _file("paper_looks")
    assert optics.PIGMENT_K_SCALE == data["pigment_k_scale"] == transfer.PIGMENT_K_SCALE
    assert optics.PIGMENT_S_SCALE == data["pigment_s_scale"] == transfer.PIGMENT_S_SCALE


def _batch_module():
    import importlib.util
    path = os.path.join(REPO, "addon", "pencilvox", "batch_render.py")
    spec = importlib.util.spec_from_file_location("batch_render_for_test", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_batch_parser_is_the_table():
    """Every option of the table, with its default, and nothing else but
    --vdb and -o: what `pencilvox render` passes on (the drift behind
    `--smooth 2`, which the CLI refused)."""
    mod = _batch_module()
    a = mod.parse_args(["--vdb", "x.vdb", "-o", "x.png"])
    for o in _file("render_options")["options"]:
        dest = o["name"].replace("-", "_")
        assert hasattr(a, dest), o["name"]
        assert getattr(a, dest) == (False if o["type"] == "flag" else o.get("default")), o["name"]
    flags = {act.dest for act in mod.make_parser()._actions} - {"help", "vdb", "output"}
    assert flags == {o["name"].replace("-", "_") for o in _file("render_options")["options"]}
    a = mod.parse_args(["--vdb", "x.vdb", "-o", "x.png", "--smooth", "2", "--volume-bounces", "32",
                        "--pigment-strength", "1.5", "--paper-density", "20", "--preset", "desk",
                        "--resolution", "320", "--no-denoise"])
    assert (a.smooth, a.volume_bounces, a.pigment_strength, a.paper_density, a.preset, a.resolution,
            a.denoise) == (2.0, 32, 1.5, 20.0, "desk", "320", False)


@pytest.mark.parametrize("args, message", [
    (["--samples", "0"], r"--samples: must be in \[1, 65536\], got 0"),
    (["--sun-elevation", "0"], r"--sun-elevation: must be in \(0, 90\], got 0"),
    (["--paper", "plaid"], r"--paper: must be one of white, brown, washi, got 'plaid'"),
    (["--resolution", "12x"], r"--resolution: must be WxH or W"),
    (["--volume-bounces", "1"], r"--volume-bounces: must be in \[2, 1024\], got 1"),
])
def test_batch_refuses_what_the_cli_refuses(args, message):
    """The messages of native/core/render_options.cpp, word for word."""
    mod = _batch_module()
    with pytest.raises(mod.UsageError, match=message):
        mod.parse_args(["--vdb", "x.vdb", "-o", "x.png"] + args)


def test_preview_binding_defaults_are_the_scan_presets():
    """The add-on's Preview calls the binding with its defaults: they must be
    the scan preset's sun (they were 35 degrees while everything else said 45)."""
    sys.path.insert(0, os.environ.get("PENCILVOX_MODULE_DIR", os.path.join(REPO, "build", "native", "python")))
    pv = pytest.importorskip("_pencilvox")
    np = pytest.importorskip("numpy")
    doc = dd.build_document(dd.paper_dict("small", (48, 32), 5, 0.02), 3,
                            {"Red": dd.pencil_dict(color=(0.75, 0.15, 0.17))},
                            [{"tool": "pencil", "pencil": "Red", "width": 6, "pressure": 0.8,
                              "points": [[4, 16], [44, 16]]}])
    d = pv.draw(dd.dumps(doc))
    default = pv.preview(d)
    scan = pv.preview(d, paper="white", sun_elevation_deg=framing.SCAN_SUN_ELEVATION_DEG,
                      sun_azimuth_deg=framing.DEFAULT_SUN_AZIMUTH_DEG)
    assert np.array_equal(default, scan)
    assert not np.array_equal(default, pv.preview(d, sun_elevation_deg=35.0))


def test_bl_info_version_is_the_projects():
    """Blender reads bl_info without running the add-on (ast), so the legacy
    add-on's version cannot be computed: it must equal project() in the
    top-level CMakeLists.txt, the one place the version lives (the manifest,
    the wheel, the CLI and the module take it from there)."""
    import ast
    import re
    with open(os.path.join(REPO, "CMakeLists.txt")) as fh:
        version = re.search(r"^project\(pencilvox\s+VERSION\s+([0-9.]+)", fh.read(), re.M).group(1)
    with open(os.path.join(REPO, "addon", "pencilvox", "__init__.py")) as fh:
        tree = ast.parse(fh.read())
    bl_info = next(ast.literal_eval(n.value) for n in tree.body
                   if isinstance(n, ast.Assign) and getattr(n.targets[0], "id", "") == "bl_info")
    assert ".".join(map(str, bl_info["version"])) == version
