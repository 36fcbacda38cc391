# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper looks come from data/paper_looks.json, the file the native preview
compiles in (native/core/paper_looks.h; native/tests/test_preview.cpp checks
the C++ side against the same file and against the numbers below)."""
import json
import os

import pytest

from pencilvox.core import optics, transfer

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def test_looks_file_is_the_one_definition():
    with open(transfer.LOOKS_FILE) as f:
        data = json.load(f)
    assert data["format"] == "pencilvox.paper_looks/1"
    names = [entry["name"] for entry in data["looks"]]
    assert names == ["white", "brown", "washi"]
    assert list(transfer.PAPER_LOOKS) == names
    for entry in data["looks"]:
        look = transfer.PAPER_LOOKS[entry["name"]]
        assert look.color == tuple(entry["color"])
        assert transfer.PAPER_PRESETS[entry["name"]] == tuple(entry["color"])
        for key in ("ramp_start", "ramp_width", "solid_density", "loose_density"):
            assert getattr(look, key) == entry[key]
    assert transfer.DEFAULT_SOLID_THRESHOLD == data["default_solid_threshold"]
    # The pigment mapping of optics.py is the file's.
    assert optics.PIGMENT_K_SCALE == data["pigment_k_scale"] == transfer.PIGMENT_K_SCALE
    assert optics.PIGMENT_S_SCALE == pytest.approx(data["pigment_s_scale"], abs=1e-12)
    # The node group defaults are the white look.
    white = transfer.PAPER_LOOKS["white"]
    assert (transfer.RAMP_START, transfer.RAMP_WIDTH, transfer.SOLID_DENSITY,
            transfer.LOOSE_DENSITY) == (white.ramp_start, white.ramp_width,
                                        white.solid_density, white.loose_density)


def test_native_side_compiles_the_same_file():
    """The C++ reads every data file through a generated header of native/core."""
    cmake = open(os.path.join(ROOT, "native", "core", "CMakeLists.txt")).read()
    assert "foreach(name paper_looks paper_presets pigments render_options)" in cmake
    assert transfer.LOOKS_FILE == os.path.join(ROOT, "data", "paper_looks.json")


# Reference values, also asserted in native/tests/test_preview.cpp
# (PaperLooks.OpticalDepthMatchesTheAddon): keep the two lists equal.
REFERENCE_DEPTHS = [("white", 0.55, 0.5, 5.165), ("white", 0.8, 0.5, 32.24),
                    ("brown", 0.6, 0.5, 16.18), ("washi", 0.5, 0.5, 2.9),
                    ("washi", 0.3, 0.4, 0.24)]


@pytest.mark.parametrize("name, occupancy, threshold, depth", REFERENCE_DEPTHS)
def test_look_optical_depth_reference(name, occupancy, threshold, depth):
    assert transfer.look_optical_depth(name, occupancy, threshold) == pytest.approx(depth, abs=1e-3)


def test_looks_differ_in_their_transfer_functions():
    w, b, s = (transfer.PAPER_LOOKS[n] for n in ("white", "brown", "washi"))
    # Brown: white's transfer function in another color (figure 12a).
    assert (b.ramp_start, b.ramp_width, b.solid_density) == (w.ramp_start, w.ramp_width, w.solid_density)
    assert b.color != w.color
    # Washi: softer and more translucent (figure 13).
    assert s.solid_density < w.solid_density and s.ramp_width > w.ramp_width


def test_unknown_look():
    with pytest.raises(ValueError, match="papyrus"):
        transfer.paper_look("papyrus")
