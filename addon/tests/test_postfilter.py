# SPDX-License-Identifier: GPL-3.0-or-later
import numpy as np
import pytest

from pencilvox.core import postfilter


def test_sigma_follows_the_zoom():
    # 320 x 240 sheet at 640 x 480: 2 px per voxel, 0.5 voxel = 1 px.
    assert postfilter.sigma_pixels(0.5, 320, 240, 640, 480) == pytest.approx(1.0)
    # One pixel per voxel or less: below MIN_SIGMA_PX there is no filter.
    assert postfilter.sigma_pixels(0.5, 256, 192, 128, 96) == 0.0
    assert postfilter.sigma_pixels(0.5, 320, 240, 320, 240) == pytest.approx(0.5)
    assert postfilter.sigma_pixels(0.0, 320, 240, 640, 480) == 0.0
    with pytest.raises(ValueError):
        postfilter.sigma_pixels(-1.0, 320, 240, 640, 480)


def test_kernel_is_normalised_and_symmetric():
    k = postfilter.gaussian_kernel(1.0)
    assert len(k) == 7 and k.sum() == pytest.approx(1.0)
    assert np.allclose(k, k[::-1]) and k.argmax() == 3
    assert list(postfilter.gaussian_kernel(0.0)) == [1.0]


def test_blur_keeps_the_mean_and_cuts_noise():
    rng = np.random.default_rng(1)
    texture = np.repeat(np.repeat(rng.random((30, 40)), 4, 0), 4, 1)    # 4 px blocks
    noise = rng.normal(0.0, 0.2, texture.shape)
    img = np.dstack([texture + noise] * 3 + [np.ones_like(texture)])
    out = postfilter.blur(img, 1.0)
    assert out.shape == img.shape and out.dtype == np.float32
    assert out[..., :3].mean() == pytest.approx(img[..., :3].mean(), abs=1e-3)
    assert np.allclose(out[..., 3], 1.0)
    # Noise: white noise through a 2-D Gaussian of 1 px keeps 1 / (2 sqrt(pi)) = 0.28 of its std.
    smooth_texture = postfilter.blur(texture[..., None], 1.0)[..., 0]
    assert np.std(out[..., 0] - smooth_texture) == pytest.approx(0.28 * 0.2, rel=0.1)
    # Texture in 4 px blocks is mostly kept.
    assert np.corrcoef(smooth_texture.ravel(), texture.ravel())[0, 1] > 0.9
    assert np.array_equal(postfilter.blur(img, 0.0), img.astype(np.float32))
