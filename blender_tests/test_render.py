# SPDX-License-Identifier: GPL-3.0-or-later
"""(d) Render a small scan with Cycles: the pixels show paper texture.

Renders are kept small (160 x 120, 8 samples): the machine has 2 cores.

Why the thresholds hold:
* Texture, not noise.  Monte Carlo noise is large per pixel (pixel std ~0.1
  in sRGB on a uniform slab at 8 samples), so a plain standard deviation
  cannot tell texture from noise.  We render the same scan twice with
  different seeds: the two noises are independent, the texture is common, so
  cov(A, B) estimates the variance of the texture alone and sqrt(cov) its
  standard deviation ("texture std"); Cycles is deterministic for a given
  seed, so the numbers are reproducible.  Sampling error of cov over
  N = 160 x 120 pixels is ~noise_var / sqrt(N): 0.0093 / 139 = 6.7e-5 at 8
  samples, ~3.4e-5 at 16; three of those give a spurious texture std of
  0.014 (8 samples) / 0.010 (16 samples).
  - scan (45 deg sun, 16 samples): texture std > 0.02.  Measured: solver
    paper (small, seed 3) 0.042, stand-in 0.10, uniform slab 0.000.  (With
    the old linear paper density, before the transfer function of
    core/transfer.py: 0.017-0.020.)
  - raking (10 deg sun, 8 samples): texture std > 0.06 and more than the
    scan's: grazing light shows the relief.  Measured: solver paper 0.098,
    stand-in 0.22 (old linear density: 0.036, the "near-white and flat" look).
* "Near white": the mean sRGB value of paper lies in 0.55-0.95 (measured
  0.91 scan, 0.82 raking at 16 volume bounces; a black or culled volume
  gives the dim world, ~0.15, a blown-out one 1.0).
"""

import bpy
import numpy as np
import pytest

import standin_canvas
from helpers import load_image_rgb, luminance, render_to

RES = (160, 120)
SAMPLES = 8


def texture_stats(a, b):
    """(texture std, correlation) of two renders differing only in the seed."""
    a = a.ravel().astype(np.float64)
    b = b.ravel().astype(np.float64)
    cov = float(np.mean((a - a.mean()) * (b - b.mean())))
    corr = cov / float(a.std() * b.std() + 1e-12)
    return float(np.sqrt(max(cov, 0.0))), corr


def _render_pair(tmp_path, stem, samples=None):
    scene = bpy.context.scene
    if samples:
        scene.cycles.samples = samples
    scene.cycles.seed = 0
    a = luminance(load_image_rgb(render_to(str(tmp_path / (stem + "_a.png")))))
    scene.cycles.seed = 1
    b = luminance(load_image_rgb(render_to(str(tmp_path / (stem + "_b.png")))))
    return a, b


def _scan(path, vdb, preset="scan", res=RES, samples=SAMPLES, render=True, denoise=False):
    """Import and set up a scan; raw by default (the thresholds above are for raw noise)."""
    from pencilvox import scene_setup, volumes
    from pencilvox.core import framing
    ob, info = volumes.import_canvas(vdb)
    resolution = framing.render_resolution(info.size_x, info.size_y, res[0])
    scene_setup.apply_preset(bpy.context.scene, ob, preset=preset, samples=samples,
                             resolution=resolution, denoise=denoise)
    if not render:
        return ob, info, None
    render_to(path)
    return ob, info, load_image_rgb(path)


def _uniform_slab(path, size, depth, occupancy=0.55):
    """A slab of constant occupancy with the canvas's size (control for the noise)."""
    pyopenvdb = standin_canvas.openvdb_module()
    arrays, meta = standin_canvas.make_canvas(size=size, depth=depth, seed=1, pigment=False)
    vs = meta["pencilvox_voxel_size_mm"] / 1000.0
    xform = pyopenvdb.createLinearTransform(voxelSize=vs)
    grids = []
    for name in ("paper", "pigment"):      # format 2's grids (the metadata says /2)
        g = pyopenvdb.FloatGrid()
        g.name = name
        if name == "paper":
            g.fill((0, 0, 0), (size[0] - 1, size[1] - 1, depth - 1), occupancy)
        g.transform = xform
        grids.append(g)
    for name in ("pigment_k", "pigment_s"):
        g = pyopenvdb.Vec3SGrid()
        g.name = name
        g.transform = xform
        grids.append(g)
    pyopenvdb.write(path, grids=grids, metadata=meta)
    return path


@pytest.fixture(scope="module")
def texture(canvas, tmp_path_factory):
    """Texture statistics of the canvas under the scan and raking presets."""
    tmp = tmp_path_factory.mktemp("texture")
    out = {}
    for preset, samples in (("scan", 16), ("raking", 8)):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        ob, info, _ = _scan(None, canvas.path, preset=preset, render=False)
        a, b = _render_pair(tmp, preset, samples=samples)
        tex, corr = texture_stats(a, b)
        out[preset] = {"a": a, "info": info, "mean": float((a.mean() + b.mean()) / 2),
                       "tex": tex, "corr": corr,
                       "camera_type": bpy.context.scene.camera.data.type,
                       "ortho_scale": bpy.context.scene.camera.data.ortho_scale,
                       "camera_location": tuple(bpy.context.scene.camera.location)}
        print("%s of %s canvas: mean %.3f, pixel std %.4f, texture std %.4f, corr %.3f"
              % (preset, canvas.source, out[preset]["mean"], a.std(), tex, corr))
    return out


def test_scan_shows_paper_texture(texture, canvas):
    t = texture["scan"]
    info = t["info"]
    h, w = t["a"].shape
    # Aspect: the image has the sheet's aspect ratio (256 x 192 -> 160 x 120).
    assert abs((w / h) / (info.size_x / info.size_y) - 1.0) < 0.01, (w, h, info.size_x, info.size_y)
    assert t["camera_type"] == 'ORTHO'
    assert t["ortho_scale"] == pytest.approx(info.size_x * info.voxel_size_m)
    assert t["camera_location"][:2] == pytest.approx(
        (info.size_x * info.voxel_size_m / 2, info.size_y * info.voxel_size_m / 2))
    assert 0.55 < t["mean"] < 0.95, t["mean"]
    assert t["tex"] > 0.02, t


def test_raking_light_shows_more_relief(texture):
    assert 0.55 < texture["raking"]["mean"] < 0.95
    assert texture["raking"]["tex"] > 0.06, texture["raking"]["tex"]
    assert texture["raking"]["tex"] > texture["scan"]["tex"]


def test_uniform_slab_has_no_texture(tmp_path):
    """The control of the statistic above: constant occupancy, same settings."""
    slab = _uniform_slab(str(tmp_path / "slab.vdb"), (128, 96), 6)
    _scan(None, slab, res=(80, 60), render=False)
    a, b = _render_pair(tmp_path, "slab")
    # Skip a 4-pixel border: light leaks out of the sheet's sides there.
    tex, corr = texture_stats(a[4:-4, 4:-4], b[4:-4, 4:-4])
    print("uniform slab: mean %.3f, pixel std %.4f, texture std %.4f, corr %.3f"
          % (a.mean(), a.std(), tex, corr))
    assert 0.55 < a.mean() < 0.95
    assert tex < 0.015 and corr < 0.1, (tex, corr)


def test_pigment_is_colored(standin, tmp_path):
    """The stand-in's quinacridone-rose band renders pink: more red than green."""
    _, info, rgb = _scan(str(tmp_path / "pig.png"), standin.path, res=(80, 60), samples=8)
    h, w, _ = rgb.shape
    # Band: x in [1/8, 7/8) of the sheet, y in [1/3, 1/2); image row 0 here is
    # the bottom (y = 0) because Blender's pixels start bottom-left.
    band = rgb[int(h * 0.36):int(h * 0.47), int(w * 0.2):int(w * 0.8)]
    paper = rgb[int(h * 0.65):int(h * 0.9), int(w * 0.2):int(w * 0.8)]
    br, bg = band[..., 0].mean(), band[..., 1].mean()
    pr, pg = paper[..., 0].mean(), paper[..., 1].mean()
    print("band r %.3f g %.3f, paper r %.3f g %.3f" % (br, bg, pr, pg))
    assert br - bg > 0.15 and abs(pr - pg) < 0.05


def test_cycles_mesh_offset_bug_is_why_we_rename(standin, tmp_path):
    """Documents the Cycles behaviour core/cycles_workaround.py works around.

    With a Volume name whose hash gives Cycles' largest bounding-mesh offset,
    the 0.02 mm sheet disappears (only the dim world is left).  If this test
    starts failing, Cycles fixed the offset and the renaming can go.
    """
    from pencilvox import scene_setup, volumes
    from pencilvox.core import cycles_workaround as cw
    ob, info = volumes.import_canvas(standin.path)
    bad = next("bad%d" % i for i in range(100000) if cw.face_overlap_avoidance("bad%d" % i) > 0.09)
    ob.data.name = bad
    assert ob.data.name == bad
    scene_setup.apply_preset(bpy.context.scene, ob, samples=2, resolution=(40, 30),
                             volume_bounces=2, denoise=False)
    lum = luminance(load_image_rgb(render_to(str(tmp_path / "bad.png"))))
    assert lum.mean() < 0.2 and lum.std() < 0.01, (lum.mean(), lum.std())


def _srgb(c):
    return [12.92 * v if v <= 0.0031308 else 1.055 * v ** (1 / 2.4) - 0.055 for v in c]


def _region(rgb, box):
    """Mean sRGB of voxel box (x0, x1, y0, y1) in a 1 px per voxel scan (row 0 = y 0)."""
    x0, x1, y0, y1 = box
    return rgb[y0:y1, x0:x1].reshape(-1, 3).mean(axis=0)


def _hsv(c):
    import colorsys
    return colorsys.rgb_to_hsv(*[float(v) for v in c])


@pytest.fixture(scope="module")
def red_scan(red_patch, tmp_path_factory):
    """The red patch sheet (128 x 96) scanned at 1 px per voxel, 8 samples, white paper."""
    path = str(tmp_path_factory.mktemp("redscan") / "red.png")
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _, info, rgb = _scan(path, red_patch.path, res=(128, 96), samples=8)
    assert (info.size_x, info.size_y) == (128, 96)
    return rgb


def test_red_pencil_renders_red(red_scan, red_patch):
    """Mean hue of the patch is red and its saturation well above the paper's.

    Measured (solver, S = 1 pencils): patch ~ (0.99, 0.5, 0.55) sRGB, hue ~355
    degrees, saturation ~0.45; paper saturation < 0.03.
    """
    from conftest import PAPER, PATCH
    patch = _region(red_scan, PATCH)
    paper = np.mean([_region(red_scan, b) for b in PAPER], axis=0)
    h, s, v = _hsv(patch)
    ph, ps, pv = _hsv(paper)
    print("%s red patch: sRGB %s hue %.0f sat %.2f; paper %s sat %.2f"
          % (red_patch.source, np.round(patch, 3), h * 360, s, np.round(paper, 3), ps))
    assert h * 360 >= 330 or h * 360 <= 20, h * 360
    assert s > ps + 0.2, (s, ps)
    assert patch[0] > patch[1] + 0.2 and patch[0] > patch[2] + 0.2
    assert v > 0.5          # a colour, not a dark smudge


@pytest.mark.parametrize("paper", ["white", "brown"])
def test_paper_renders_near_its_preset_color(red_patch, tmp_path, paper):
    """Bare paper (scan) within 0.07 per sRGB channel of its preset color.

    The material's tint is calibrated (core/transfer.py,
    tint_response_curve): uncalibrated, Cycles' volumetric paper renders
    brighter from above than its R_inf (white 1.19 linear for 0.92 at 64
    bounces).  The calibration is measured on table1-1 paper, where a blank
    sheet renders white (0.92, 0.91, 0.88) linear in 3.4, 4.5 and 5.0 for
    (0.92, 0.91, 0.88), and brown (0.45, 0.30, 0.17) for (0.45, 0.30, 0.17).
    This sheet is the `small` preset's paper, whose relief differs: in 3.4
    at 8 samples its white renders (0.906, 0.904, 0.897) sRGB for
    (0.964, 0.959, 0.945).
    """
    from conftest import PAPER
    from pencilvox import scene_setup, volumes
    from pencilvox.core import transfer
    ob, info = volumes.import_canvas(red_patch.path, paper=paper)
    scene_setup.apply_preset(bpy.context.scene, ob, preset="scan", samples=8,
                             resolution=(128, 96), denoise=False)
    rgb = load_image_rgb(render_to(str(tmp_path / ("%s.png" % paper))))
    got = np.mean([_region(rgb, b) for b in PAPER], axis=0)
    want = np.array(_srgb(transfer.paper_preset(paper)))
    print("%s paper: rendered %s, preset %s" % (paper, np.round(got, 3), np.round(want, 3)))
    assert np.all(np.abs(got - want) < 0.07), (got, want)
    if paper == "brown":
        assert got[0] > got[1] > got[2]


def test_denoising_settings_follow_the_blender(standin):
    """Denoising is on by default exactly where Cycles has OpenImageDenoise."""
    import _cycles
    from pencilvox import scene_setup, volumes
    ob, _ = volumes.import_canvas(standin.path)
    scene = bpy.context.scene
    has_oidn = bool(getattr(_cycles, "with_openimagedenoise", False))
    assert scene_setup.oidn_available() == has_oidn
    # Measured: PyPI's bpy 4.5 and 5.0 have it, Debian's 3.4 has not.
    assert has_oidn == (bpy.app.version >= (4, 0, 0)), bpy.app.version_string
    scene_setup.apply_preset(scene, ob, samples=1, resolution=(16, 12))
    cy = scene.cycles
    assert cy.use_denoising == has_oidn and scene["pencilvox_denoise"] == has_oidn
    if has_oidn:
        assert (cy.denoiser, cy.denoising_input_passes, cy.denoising_prefilter) == \
            ('OPENIMAGEDENOISE', 'RGB_ALBEDO_NORMAL', 'ACCURATE')
        assert not cy.denoising_use_gpu
    else:
        with pytest.raises(ValueError, match="no OpenImageDenoise"):
            scene_setup.apply_preset(scene, ob, samples=1, resolution=(16, 12), denoise=True)
    scene_setup.apply_preset(scene, ob, samples=1, resolution=(16, 12), denoise=False)
    assert not cy.use_denoising


def test_denoised_scan_keeps_the_texture_and_loses_the_noise(canvas, tmp_path):
    """8 samples denoised (OIDN, albedo + normal): less noise than raw, texture kept.

    noise = std of (seed 0 - seed 1) / sqrt(2); texture std = sqrt(cov) of the
    pair, as above (the denoiser's output of two seeds shares the texture).
    """
    from pencilvox import scene_setup
    if not scene_setup.oidn_available():
        pytest.skip("Blender %s has no OpenImageDenoise (Debian's 3.4 build)"
                    % bpy.app.version_string)
    stats = {}
    for denoise in (False, True):
        bpy.ops.wm.read_factory_settings(use_empty=True)
        _scan(None, canvas.path, samples=8, render=False, denoise=denoise)
        a, b = _render_pair(tmp_path, "dn%d" % denoise)
        tex, corr = texture_stats(a, b)
        stats[denoise] = (float(np.std(a - b) / np.sqrt(2)), tex, float(a.mean()))
        print("denoise %s: noise %.4f, texture std %.4f, mean %.3f" % ((denoise,) + stats[denoise]))
    (n_raw, t_raw, m_raw), (n_dn, t_dn, m_dn) = stats[False], stats[True]
    assert n_dn < 0.5 * n_raw, stats
    assert t_dn > 0.02 and t_dn > 0.5 * t_raw, stats
    # The exposure is kept: the sRGB mean of a noisy render is lower (a concave
    # transfer function, and fireflies clip at 1), so the denoised one reads a
    # little brighter here (measured 0.970 vs 0.926); in linear light the
    # paper means agree (pumpkin, scripts/measure-denoise.py: 1.011 vs 1.009).
    assert -0.01 < m_dn - m_raw < 0.07, stats
