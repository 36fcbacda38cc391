# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper color transfer function and the node-group interfaces (core/transfer.py)."""
import pytest

from pencilvox.core import optics, transfer


def test_smoothstep_matches_map_range():
    assert transfer.smoothstep(0.5, 0.5, 0.7) == 0.0
    assert transfer.smoothstep(0.7, 0.5, 0.7) == 1.0
    assert transfer.smoothstep(0.6, 0.5, 0.7) == pytest.approx(0.5)
    assert transfer.smoothstep(0.55, 0.5, 0.7) == pytest.approx(0.25 ** 2 * (3 - 0.5))
    assert transfer.smoothstep(-3.0, 0.5, 0.7) == 0.0 and transfer.smoothstep(3.0, 0.5, 0.7) == 1.0
    assert transfer.smoothstep(0.6, 0.6, 0.6) == 1.0     # zero width: a step


def test_ramp_starts_at_the_solid_threshold():
    assert transfer.ramp_range() == pytest.approx((0.5, 0.7))
    assert transfer.ramp_range(0.4) == pytest.approx((0.4, 0.6))
    assert transfer.ramp_range(0.5, start=-0.2, width=0.4) == pytest.approx((0.3, 0.7))


def test_paper_optical_depth():
    d = transfer.paper_optical_depth
    # Air and sub-threshold fringe scatter little, solid paper is a surface.
    assert d(0.0) == 0.0
    assert d(0.45) == pytest.approx(transfer.LOOSE_DENSITY * 0.45)
    assert d(0.45) < 0.2
    assert d(0.7) == pytest.approx(transfer.SOLID_DENSITY + transfer.LOOSE_DENSITY * 0.7)
    assert d(0.9) > 30.0
    # Monotonic in occupancy.
    xs = [i / 100 for i in range(101)]
    ys = [d(x) for x in xs]
    assert all(b >= a for a, b in zip(ys, ys[1:]))
    # The file's threshold moves the ramp.
    assert d(0.45, threshold=0.3) > 20.0


def test_paper_sigma_s_is_per_metre():
    vs = 2e-5
    assert transfer.paper_sigma_s(1.0, vs) == pytest.approx(transfer.paper_optical_depth(1.0) / vs)


def test_pigment_coefficients_convention():
    sa, ss = transfer.pigment_coefficients((0.2, 22.6, 18.6), (1.0, 1.0, 1.0), 2e-5)
    assert sa == pytest.approx((0.5 * 0.2 / 2e-5, 0.5 * 22.6 / 2e-5, 0.5 * 18.6 / 2e-5))
    assert ss == pytest.approx((4 / 3 / 2e-5,) * 3)
    sa2, _ = transfer.pigment_coefficients((1, 1, 1), (0, 0, 0), 2e-5, strength=2.0)
    assert sa2[0] == pytest.approx(2 * 0.5 / 2e-5)
    assert optics.PIGMENT_K_SCALE == 0.5 and optics.PIGMENT_S_SCALE == pytest.approx(4 / 3)


def test_paper_presets():
    assert set(transfer.PAPER_PRESETS) == {"white", "brown", "washi"}
    assert transfer.DEFAULT_PAPER == "white"
    white = transfer.paper_preset("white")
    assert min(white) > 0.85                      # near white
    r, g, b = transfer.paper_preset("brown")
    assert r > g > b and r < 0.6                  # brown: warm and dark
    r, g, b = transfer.paper_preset("washi")
    assert r > g > b and b > 0.6                  # washi: light, warm
    assert set(transfer.PAPER_LABELS) == set(transfer.PAPER_PRESETS)
    with pytest.raises(ValueError, match="papyrus"):
        transfer.paper_preset("papyrus")


def test_node_group_interfaces():
    paper = transfer.input_names(transfer.PAPER_INPUTS)
    assert paper == ["Occupancy", "Paper Color", "Solid Threshold", "Ramp Start", "Ramp Width",
                     "Solid Density", "Loose Density", "Anisotropy", "Inverse Voxel Size"]
    assert transfer.input_names(transfer.PIGMENT_INPUTS) == [
        "K", "S", "K Scale", "S Scale", "Strength", "Inverse Voxel Size"]
    assert transfer.input_names(transfer.PAPER_OUTPUTS)[0] == "Volume"
    assert transfer.input_names(transfer.PIGMENT_OUTPUTS) == ["Volume"]
    by_name = {s.name: s for s in transfer.PAPER_INPUTS}
    assert by_name["Solid Density"].default == transfer.SOLID_DENSITY
    assert by_name["Ramp Width"].default == transfer.RAMP_WIDTH
    assert by_name["Solid Threshold"].default == transfer.DEFAULT_SOLID_THRESHOLD
    assert tuple(by_name["Paper Color"].default[:3]) == transfer.paper_preset("white")
    pig = {s.name: s for s in transfer.PIGMENT_INPUTS}
    assert pig["K Scale"].default == optics.PIGMENT_K_SCALE
    assert pig["S Scale"].default == optics.PIGMENT_S_SCALE
    for s in transfer.PAPER_INPUTS + transfer.PIGMENT_INPUTS:
        assert s.description, s.name
        assert len(s.description) <= transfer.MAX_DESCRIPTION, s.name
        assert s.kind in ("float", "color", "vector")


def test_tint_calibration_inverts_the_measured_response():
    """Each look's curve maps a paper color to the tint that Cycles renders
    as that color: it inverts data/paper_looks.json's cycles_response."""
    for name, look in transfer.PAPER_LOOKS.items():
        assert look.cycles_response, name
        pts = transfer.tint_response_curve(look)
        assert pts[0] == (0.0, 0.0) and pts[-1][0] == pytest.approx(1.0)
        xs, ys = [p[0] for p in pts], [p[1] for p in pts]
        assert xs == sorted(xs) and ys == sorted(ys), name       # monotone
        for tint, rendered in look.cycles_response:
            if rendered < 1.0:
                got = transfer.cycles_tint_color(look, (rendered,) * 3)[0]
                assert got == pytest.approx(tint, abs=0.02), (name, tint, rendered, got)
    # White paper needs a darker tint than its color (Cycles shows volumetric
    # paper brighter from above than its R_inf); an uncalibrated look is the identity.
    white = transfer.paper_look("white")
    assert all(t < c - 0.1 for t, c in zip(transfer.cycles_tint_color(white, white.color), white.color))
    bare = transfer.PaperLook("x", "x", "x", (0.5, 0.5, 0.5), 0.0, 0.2, 32.0, 0.3)
    assert transfer.cycles_tint_color(bare, (0.3, 0.6, 0.9)) == pytest.approx((0.3, 0.6, 0.9))
