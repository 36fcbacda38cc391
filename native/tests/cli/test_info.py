# SPDX-License-Identifier: GPL-3.0-or-later
"""`pencilvox info` in Table 1's terms (ARCHITECTURE 4.1): the shares of the
generated primitives beside the preset's column of Table 1, for a preset's
sheet and for a .vdb, and No. 3 said to be an extrapolation."""
import json
import re

from conftest import run_cli


def info(*args):
    r = run_cli("info", *args)
    assert r.returncode == 0, r
    return r.stdout


def table1_line(text):
    return next(line for line in text.splitlines() if line.strip().startswith("Table 1"))


def test_preset_text_puts_the_measure_beside_the_table(cli):
    text = info("--preset", "table1-1", "--size", "512x384")
    data = json.loads(info("--preset", "table1-1", "--size", "512x384", "--json"))
    t = data["table1"]
    assert data["file"] is None and data["grids"] == []
    assert (t["no"], t["pulp_volume_percent"], t["talc_volume_percent"]) == (1, 81.106, 18.221)
    assert not t["extrapolated"] and not t["primitives_overridden"]
    # The text says what the JSON says, to its printed digits.
    assert table1_line(text).split() == (
        "Table 1 No. 1: pulp 81.106 %%, talc 18.221 %%; measured pulp %.3f %%, talc %.3f %%"
        % (t["measured_pulp_percent"], t["measured_talc_percent"])).split()
    prim = data["primitives"]
    assert abs(prim["pulp_volume_share"] * 100 - t["measured_pulp_percent"]) < 1e-9
    assert abs(prim["pulp_volume_share"] + prim["talc_volume_share"] - 1) < 1e-12
    # Constriction and defacing take pulp from the nominal cylinders.
    assert prim["pulp_volume_share"] < prim["nominal_pulp_share"]
    assert "extrapolation" not in text


def test_table_two_comes_within_half_a_point(cli):
    # A quarter of the reference sheet: the calibration's tolerance holds there.
    t = json.loads(info("--preset", "table1-2", "--size", "1024x768", "--seed", "3", "--json"))["table1"]
    assert t["no"] == 2
    assert abs(t["measured_pulp_percent"] - 70.5) <= 0.5
    assert abs(t["measured_talc_percent"] - 29.343) <= 0.5


def test_table_three_is_an_extrapolation(cli):
    text = info("--preset", "table1-3", "--size", "256x192")
    t = json.loads(info("--preset", "table1-3", "--size", "256x192", "--json"))["table1"]
    assert t["extrapolated"] and t["talc_volume_percent"] is None and t["pulp_volume_percent"] == 67.994
    assert "talc illegible" in table1_line(text)
    assert re.search(r"No\. 3's column is illegible but for 67\.994: this preset is an extrapolation", text)


def test_a_file_reports_the_shares_of_its_own_primitives(cli, tmp_path):
    # The .vdb stores its document: info regenerates the same primitives,
    # so the file and its preset at the same size and seed agree exactly.
    path = tmp_path / "p.vdb"
    r = run_cli("-q", "paper", "--preset", "table1-2", "--size", "320x240", "--seed", "7", "-o", path)
    assert r.returncode == 0, r
    from_file = json.loads(info(path, "--json"))
    from_preset = json.loads(info("--preset", "table1-2", "--size", "320x240", "--seed", "7", "--json"))
    assert from_file["table1"] == from_preset["table1"]
    assert from_file["primitives"] == from_preset["primitives"]
    assert from_file["composition"] == from_preset["composition"]
    assert "Table 1     No. 2" in info(path)
    other = json.loads(info("--preset", "table1-2", "--size", "320x240", "--seed", "8", "--json"))
    assert other["primitives"]["pulp_volume"] != from_file["primitives"]["pulp_volume"]


def test_a_paper_of_its_own_says_the_column_is_not_its_target(cli, tmp_path):
    doc = tmp_path / "d.json"
    doc.write_text(json.dumps({"format": "pencilvox.drawing/1",
                               "paper": {"preset": "small", "size": [64, 48], "pulp": {"constriction": 0.8}}}))
    path = tmp_path / "d.vdb"
    r = run_cli("-q", "draw", doc, "-o", path)
    assert r.returncode == 0, r
    t = json.loads(info(path, "--json"))["table1"]
    assert t["primitives_overridden"] and t["no"] == 1
    assert "overrides the preset's primitives" in info(path)


def test_file_or_preset_but_one_of_them(cli, small_canvas):
    for args, message in ((["info"], "give a .vdb file or --preset NAME"),
                          (["info", small_canvas, "--preset", "small"], "excludes"),
                          (["info", "--preset", "linen"], "linen"),
                          (["info", small_canvas, "--seed", "3"], "--seed requires --preset")):
        r = run_cli(*args)
        assert r.returncode == 2 and message in r.stderr, (args, r)
