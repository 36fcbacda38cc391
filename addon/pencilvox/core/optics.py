# SPDX-License-Identifier: GPL-3.0-or-later
"""Density scales and colors for the Cycles volume material. No bpy.

Units.  Cycles reads a volume density as an extinction coefficient per
object-space unit; our grids' transform is in metres and the object has scale
1, so a coefficient of ``c / voxel_size_m`` gives an optical depth of ``c``
across one voxel (ARCHITECTURE 6, TOOLCHAIN "density per object-space unit").
Every scale below is therefore "optical depth per voxel":

* paper: sigma_s from the paper color transfer function of core/transfer.py
  (a ramp of occupancy around the solid threshold).  The paper's tint is a
  small absorption sigma_a = ratio_rgb * sigma_s with ratio from the target
  reflectance R_inf of a thick stack (``paper_absorption_ratio``).
* pigment: Kubelka-Munk K, S of ARCHITECTURE 5 are taken per voxel of thickness,
  i.e. a voxel holding amount a of a pigment is a KM layer of thickness a
  voxel units.  With the usual diffusion relations K = 2 sigma_a and
  S = 3/4 sigma_s:  sigma_a = 0.5 * pigment_k / vs, sigma_s = (4/3) * pigment_s / vs
  (PIGMENT_K_SCALE, PIGMENT_S_SCALE), times a user "pigment strength".

Cycles' Volume Absorption gives sigma_a = Density * (1 - Color) and Volume
Scatter gives sigma_s = sigma_t = Density * Color (albedo 1); an RGB
coefficient vector v is fed as Density = max(v), Color = v / max(v) (scatter)
or 1 - v / max(v) (absorption): ``split_coefficients`` does that for constants,
the material does the same per voxel with math nodes.
"""
from typing import Dict, Sequence, Tuple

from . import facts

# data/paper_looks.json, shared with the native preview.
PIGMENT_K_SCALE = float(facts.load("paper_looks")["pigment_k_scale"])   # sigma_a = K / 2
PIGMENT_S_SCALE = float(facts.load("paper_looks")["pigment_s_scale"])   # sigma_s = 4 S / 3


def per_voxel_to_density(optical_depth_per_voxel: float, voxel_size_m: float) -> float:
    """Cycles density (per metre) whose optical depth over one voxel is the given one."""
    if not (voxel_size_m > 0.0):
        raise ValueError("voxel size must be positive, got %r" % (voxel_size_m,))
    return optical_depth_per_voxel / voxel_size_m


def km_ratio(reflectance: float) -> float:
    """Kubelka-Munk K/S of a layer whose R_inf is ``reflectance``: (1 - R)^2 / (2 R)."""
    r = min(max(float(reflectance), 1e-4), 1.0)
    return (1.0 - r) ** 2 / (2.0 * r)


def paper_absorption_ratio(rgb: Sequence[float]) -> Tuple[float, float, float]:
    """sigma_a / sigma_s per channel for a paper of R_inf ``rgb``.

    K/S from Kubelka-Munk, then K = 2 sigma_a, S = 3/4 sigma_s:
    sigma_a / sigma_s = (3/8) K/S.
    """
    return tuple(0.375 * km_ratio(c) for c in rgb)


def split_coefficients(rgb: Sequence[float], absorption: bool) -> Tuple[float, Tuple[float, float, float]]:
    """(Density, Color) for a Cycles volume node that yields the coefficient vector rgb."""
    v = [max(float(c), 0.0) for c in rgb]
    m = max(v)
    if m <= 0.0:
        return 0.0, ((1.0, 1.0, 1.0) if absorption else (0.0, 0.0, 0.0))
    n = tuple(c / m for c in v)
    if absorption:
        return m, tuple(1.0 - c for c in n)
    return m, n
