# SPDX-License-Identifier: GPL-3.0-or-later
"""ODA against scipy.ndimage.grey_closing, the oracle ARCHITECTURE 4.2 names."""
import numpy as np
import pytest
from scipy import ndimage

import _pencilvox as pv


def cap(radius):
    """Footprint and structure of a spherical probe, as ARCHITECTURE 4.2 writes them."""
    r = int(np.floor(radius))
    dy, dx = np.mgrid[-r:r + 1, -r:r + 1]
    d2 = dx * dx + dy * dy
    footprint = d2 <= radius * radius
    structure = np.where(footprint, np.sqrt(np.maximum(radius * radius - d2, 0.0)), 0.0)
    return footprint, structure


@pytest.mark.parametrize("radius", [2.0, 4.0, 8.0])
def test_matches_scipy_grey_closing_away_from_the_edges(radius):
    canvas = pv.paper("small", seed=8)
    heights = canvas.height.astype(np.float64)
    footprint, structure = cap(radius)
    closed = ndimage.grey_closing(heights, footprint=footprint, structure=structure)
    expected = closed - heights
    got = pv.oda(canvas, radius)
    # scipy pads the edges; Pencilvox leaves outside positions out (ARCHITECTURE 4.2).
    m = 2 * int(radius)
    assert np.allclose(got[m:-m, m:-m], expected[m:-m, m:-m], atol=1e-4)
    assert got.min() >= 0.0
    assert 0.02 < (got >= 0.5).mean() < 0.8


def test_any_height_field_and_its_edges():
    heights = np.full((9, 7), 4, dtype=np.uint16)
    heights[4, 3] = 1  # a one-column pit, deeper than a radius-3 probe reaches
    oda = pv.oda_of_heights(heights, 3.0)
    assert oda.shape == (9, 7)
    # The probe rests on the pit's neighbours at distance 1: it stays
    # sqrt(R^2 - 1) - (R - 3) = sqrt(8) above the pit's floor.
    assert oda[4, 3] == pytest.approx(np.sqrt(8.0), abs=1e-6)
    assert oda[0, 0] == 0.0  # the edge is no wall
    with pytest.raises(ValueError, match="radius"):
        pv.oda_of_heights(heights, 0.0)
