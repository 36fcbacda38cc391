# SPDX-License-Identifier: GPL-3.0-or-later
import pytest

from pencilvox.core import optics


def test_density_per_voxel():
    # Optical depth c across one voxel of 2e-5 m -> c / 2e-5 per metre.
    assert optics.per_voxel_to_density(2.0, 2e-5) == pytest.approx(1e5)
    with pytest.raises(ValueError):
        optics.per_voxel_to_density(1.0, 0.0)


@pytest.mark.parametrize("v", [(0.22, 1.47, 0.57), (1.0, 1.0, 1.0), (0.0, 0.3, 0.0)])
def test_split_reconstructs_cycles_coefficients(v):
    d, c = optics.split_coefficients(v, absorption=True)
    # Cycles Volume Absorption: sigma_a = Density * (1 - Color).
    assert [d * (1 - ci) for ci in c] == pytest.approx(list(v))
    assert all(0.0 <= ci <= 1.0 for ci in c)
    d, c = optics.split_coefficients(v, absorption=False)
    # Cycles Volume Scatter: sigma_s = Density * Color.
    assert [d * ci for ci in c] == pytest.approx(list(v))


def test_split_zero():
    assert optics.split_coefficients((0, 0, 0), True) == (0.0, (1.0, 1.0, 1.0))
    assert optics.split_coefficients((0, 0, 0), False) == (0.0, (0.0, 0.0, 0.0))


def test_km_ratio_inverts_r_inf():
    for r in (0.1, 0.5, 0.9):
        ks = optics.km_ratio(r)
        r_inf = 1 + ks - (ks * ks + 2 * ks) ** 0.5   # KM: R_inf = 1 + K/S - sqrt((K/S)^2 + 2 K/S)
        assert r_inf == pytest.approx(r)
    assert optics.km_ratio(1.0) == 0.0


def test_paper_absorption_ratio():
    from pencilvox.core import transfer
    white = optics.paper_absorption_ratio(transfer.paper_preset("white"))
    brown = optics.paper_absorption_ratio(transfer.paper_preset("brown"))
    assert max(white) < 0.01            # white paper barely absorbs
    assert brown[2] > brown[0] > 0      # brown absorbs blue most
    assert optics.paper_absorption_ratio((1.0, 1.0, 1.0)) == (0.0, 0.0, 0.0)
