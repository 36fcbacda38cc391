# SPDX-License-Identifier: GPL-3.0-or-later
"""The reconstruction filter batch renders go through (numpy, no bpy).

Why.  At the sample counts two cores afford (16-32 per pixel), a Cycles image
of paper under raking light is dominated by Monte Carlo noise: measured on a
table1-1 sheet at 2 px per voxel, 16 samples, the per-pixel noise has a
standard deviation of 0.078 (sRGB) against 0.113 for the relief itself.
Cycles' own pixel filter cannot help: it is importance sampled, so a wider
filter moves samples around but keeps their number per pixel (measured: the
same noise at filter width 1.5 and 3).  Debian's Blender has no denoiser.

What.  A Gaussian of standard deviation SMOOTH_VOXELS = 0.5 *voxel*, applied
to the linear image before the view transform.  The canvas has no detail
finer than a voxel (Cycles interpolates the grids trilinearly), so this
removes mostly noise: on the sheet above it cut the noise from 0.078 to
0.021 and the relief's std from 0.113 to 0.101.  At one pixel per voxel or
less (the default resolution) sigma is <= 0.5 px and the filter hardly
changes anything; ``--smooth 0`` turns it off.

With a denoiser.  Where Blender has OpenImageDenoise (4.5, 5.0) batch renders
are denoised and skip this filter unless ``--smooth`` is given: OIDN already
removes the noise (measured on the pumpkin at 800 x 600, 8 samples: paper
noise 0.29 raw, 0.012 denoised, in linear luminance), so a blur on top only
takes more of the relief; and at one pixel per voxel or less it is a no-op
anyway (sigma < MIN_SIGMA_PX; 0.16 px for the pumpkin at 800 x 600).
"""
SMOOTH_VOXELS = 0.5
MIN_SIGMA_PX = 0.3      # below this the kernel is a delta: skip the filter


def pixels_per_voxel(size_x: int, size_y: int, res_x: int, res_y: int) -> float:
    """Image pixels per canvas voxel (the scan camera frames the whole sheet's width)."""
    return min(res_x / float(size_x), res_y / float(size_y))


def sigma_pixels(smooth_voxels: float, size_x: int, size_y: int, res_x: int, res_y: int) -> float:
    """Standard deviation in pixels of a filter ``smooth_voxels`` voxels wide; 0 = no filter."""
    if smooth_voxels < 0:
        raise ValueError("smoothing must be >= 0 voxels, got %r" % (smooth_voxels,))
    s = smooth_voxels * pixels_per_voxel(size_x, size_y, res_x, res_y)
    return s if s >= MIN_SIGMA_PX else 0.0


def gaussian_kernel(sigma: float):
    """Normalised 1-D Gaussian taps (numpy array), radius ceil(3 sigma)."""
    import numpy as np
    if sigma <= 0:
        return np.ones(1)
    r = max(1, int(np.ceil(3.0 * sigma)))
    x = np.arange(-r, r + 1, dtype=np.float64)
    k = np.exp(-0.5 * (x / sigma) ** 2)
    return k / k.sum()


def blur(image, sigma: float):
    """Separable Gaussian blur of an (H, W, C) float array, edges clamped."""
    import numpy as np
    a = np.asarray(image, dtype=np.float32)
    if sigma <= 0:
        return a.copy()
    k = gaussian_kernel(sigma).astype(np.float32)
    r = len(k) // 2
    for axis in (0, 1):
        pad = [(0, 0)] * a.ndim
        pad[axis] = (r, r)
        p = np.pad(a, pad, mode="edge")
        acc = np.zeros_like(a)
        n = a.shape[axis]
        for i, w in enumerate(k):
            sl = [slice(None)] * a.ndim
            sl[axis] = slice(i, i + n)
            acc += w * p[tuple(sl)]
        a = acc
    return a
