# SPDX-License-Identifier: GPL-3.0-or-later
"""The native preview agrees with Cycles' scan preset (ARCHITECTURE 6).

Both read the same paper looks (data/paper_looks.json) and
light the sheet the same way (sun 45 degrees high from the upper left, a
calibrated exposure: a lit white stack shows its R_inf).  The red patch sheet
(conftest.red_patch: 128 x 96, #c0282d) is rendered both ways at one pixel
per column; the mean sRGB of the paper-only regions and of the pigment patch
must agree within TOLERANCE per channel.

Why a tolerance and this one: this test runs in every Blender, 3.4's raw
8-sample renders included, so it keeps a loose bound that catches a broken
material or preview (a wrong look, orientation or a missing pigment); the
colour agreement itself, CIEDE2000 per swatch against 64-sample denoised
renders, is measured on the swatch chart (scripts/colour-chart.py, the ctest
colour_chart, ARCHITECTURE 8b).
"""
import os
import subprocess

import bpy
import numpy as np
import pytest

from helpers import load_image_rgb, render_to

TOLERANCE = {"paper": 0.08, "pigment": 0.16}   # per sRGB channel, region means
SAMPLES = 8


def _region(rgb, box):
    x0, x1, y0, y1 = box
    return rgb[y0:y1, x0:x1].reshape(-1, 3).mean(axis=0)


@pytest.fixture(scope="module")
def pair(red_patch, request, tmp_path_factory):
    cli = request.config.getoption("--pencilvox-cli")
    if not cli:
        pytest.skip("needs the solver CLI (--cli) for `pencilvox preview`")
    from pencilvox import scene_setup, volumes
    tmp = tmp_path_factory.mktemp("preview_vs_cycles")
    out = {}
    for paper in ("white", "brown"):
        prev = str(tmp / ("preview_%s.png" % paper))
        cmd = [cli, "-q", "preview", red_patch.path, "-o", prev, "--paper", paper]
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        assert proc.returncode == 0, proc.stdout
        bpy.ops.wm.read_factory_settings(use_empty=True)
        ob, info = volumes.import_canvas(red_patch.path, paper=paper)
        scene_setup.apply_preset(bpy.context.scene, ob, preset="scan", samples=SAMPLES,
                                 resolution=(info.size_x, info.size_y))
        cyc = render_to(str(tmp / ("cycles_%s.png" % paper)))
        out[paper] = (load_image_rgb(prev), load_image_rgb(cyc))
    return out


@pytest.mark.parametrize("paper", ["white", "brown"])
def test_preview_matches_cycles_scan(pair, paper):
    from conftest import PAPER, PATCH
    prev, cyc = pair[paper]
    assert prev.shape == cyc.shape == (96, 128, 3)
    for name, boxes in (("paper", PAPER), ("pigment", (PATCH,))):
        p = np.mean([_region(prev, b) for b in boxes], axis=0)
        c = np.mean([_region(cyc, b) for b in boxes], axis=0)
        print("%s paper, %s region: preview %s, Cycles %s, difference %s"
              % (paper, name, np.round(p, 3), np.round(c, 3), np.round(p - c, 3)))
        assert np.all(np.abs(p - c) < TOLERANCE[name]), (paper, name, p, c)


def test_preview_and_cycles_agree_where_the_pigment_is(pair):
    """Orientation and placement: the red-minus-green map correlates strongly."""
    prev, cyc = pair["white"]
    a = (prev[..., 0] - prev[..., 1]).ravel()
    b = (cyc[..., 0] - cyc[..., 1]).ravel()
    corr = float(np.corrcoef(a, b)[0, 1])
    print("red - green correlation preview / Cycles: %.3f" % corr)
    assert corr > 0.8, corr


def test_brown_paper_differs_from_white_only_in_paper_regions(pair):
    """The same volume under the white and the brown look (Cycles scan): bare
    paper changes a lot, the red patch (pigment over the paper) hardly.
    Measured: paper 0.89 (sum over channels of |white - brown|), patch 0.04."""
    from conftest import PAPER, PATCH
    white, brown = pair["white"][1], pair["brown"][1]
    diff = lambda boxes: float(np.abs(np.mean([_region(white, b) for b in boxes], axis=0)
                                      - np.mean([_region(brown, b) for b in boxes], axis=0)).sum())
    paper, patch = diff(PAPER), diff((PATCH,))
    print("white vs brown: paper %.3f, red patch %.3f" % (paper, patch))
    assert paper > 0.5 and patch < 0.3 * paper, (paper, patch)
