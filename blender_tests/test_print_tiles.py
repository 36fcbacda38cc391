# SPDX-License-Identifier: GPL-3.0-or-later
"""A print render in region tiles merges into the single render, bit for bit
(addon/pencilvox/render_tiles.py, core/print_tiles.py).

The canvas: a 97 x 61 sheet with three strokes in two pencils, drawn by the
solver CLI (--cli), else the pyopenvdb stand-in of that size; rendered at
97 x 61 (one pixel per voxel; two primes, so no grid divides them), 4
samples, 4 volume bounces, seed 3.  Whole frame once (an ordinary render, no
border), then in tiles: 3 x 2 (edges at x 32, 64, y 30), 5 x 3 (x 19, 38,
58, 77, y 20, 40) and 7 strips (x 13, 27, 41, 55, 69, 83), each tile a
Blender render border cropped to it.  The comparisons are exact (max
|difference| == 0 on every channel), and shown to fail on a tile moved by
one pixel; the naive border fraction 32 / 97 is shown to start a tile a
pixel early in this Blender, as core/print_tiles.blender_edge predicts.
"""
import json
import os
import subprocess

import bpy
import numpy as np
import pytest

import standin_canvas
from conftest import ADDON_PARENT, python_in_blender_command

from pencilvox import batch_render, render_tiles, scene_setup, volumes
from pencilvox.core import print_tiles as pt

volumes.ensure_oiio_module()      # core/print_tiles reads EXR with it (Blender's own copy in 4.5, 5.0)

SCRIPT = os.path.join(ADDON_PARENT, "pencilvox", "render_tiles.py")
W, H = 97, 61
RENDER = ["--resolution", "%dx%d" % (W, H), "--samples", "4", "--volume-bounces", "4", "--seed", "3"]
DOCUMENT = {
    "format": "pencilvox.drawing/1", "seed": 11,
    "paper": {"preset": "small", "size": [W, H]},
    "pencils": {"red": {"color": "#c0282d", "hardness": 0.3}, "blue": {"color": "#2a4fb3"}},
    "operations": [
        {"tool": "pencil", "pencil": "red", "width": 6, "pressure": 0.8, "points": [[8, 10], [60, 30], [88, 12]]},
        {"tool": "pencil", "pencil": "blue", "width": 5, "pressure": 0.6, "points": [[10, 52], [50, 35], [90, 56]]},
        {"tool": "pencil", "pencil": "red", "width": 4, "pressure": 0.5, "points": [[47, 5], [49, 60]]}]}


@pytest.fixture(scope="module")
def sheet(request, tmp_path_factory):
    """The 97 x 61 canvas with strokes (.vdb path)."""
    cli = request.config.getoption("--pencilvox-cli")
    d = tmp_path_factory.mktemp("tiles_sheet")
    out = str(d / "sheet.vdb")
    if cli:
        doc = d / "sheet.json"
        doc.write_text(json.dumps(DOCUMENT))
        proc = subprocess.run([cli, "-q", "draw", str(doc), "-o", out], capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
    else:
        k, s = standin_canvas.km_from_srgb("#c0282d")
        standin_canvas.write_canvas(out, size=(W, H), seed=5, pigment_k=k, pigment_s=s, band=(8, 88, 20, 40))
    return out


def _scene(vdb, folder, *extra):
    a = render_tiles.parse_args(["--vdb", vdb, *RENDER, *extra, "--tiles", "1", "--tile", "0",
                                 "--output", str(folder)])
    scene, source, sigma = render_tiles.open_scene(a)
    return scene, source, sigma


def _render_whole(scene, path):
    """An ordinary render of the whole frame (no border) to a float multilayer EXR."""
    r = scene.render
    r.use_border = False
    batch_render.set_format(r.image_settings, "OPEN_EXR_MULTILAYER", depth="32")
    r.image_settings.exr_codec = 'ZIP'
    r.use_file_extension = False
    r.filepath = str(path)
    assert "FINISHED" in bpy.ops.render.render(write_still=True)
    w, h, channels = pt.read_exr(str(path))
    assert (w, h) == (W, H)
    return channels


def _max_diff(a, b, names=None):
    names = names or sorted(a)
    assert set(names) <= set(b), (sorted(a), sorted(b))
    return max(float(np.abs(a[n].astype(np.float64) - b[n]).max()) for n in names)


@pytest.fixture(scope="module")
def whole(sheet, tmp_path_factory):
    """The single render of the whole frame, not denoised: {channel: array}."""
    d = tmp_path_factory.mktemp("whole")
    scene, _source, _sigma = _scene(sheet, d, "--no-denoise")
    return _render_whole(scene, d / "whole.exr")


def _tiles(sheet, folder, grid, *extra, image=None):
    scene, source, sigma = _scene(sheet, folder, *extra)
    width, height = render_tiles.effective_size(scene)
    cols, rows = pt.parse_grid(grid, width, height)
    settings = render_tiles.prepare_tiles(scene, sigma)
    render_tiles.render_tiles(scene, settings, source, cols, rows, list(range(cols * rows)), str(folder))
    merged = render_tiles.merge_tiles(str(folder), grid, image=image)
    return pt.read_exr(merged)[2], settings


@pytest.mark.parametrize("grid", ["3x2", "5x3", "7"])
def test_tiles_merge_into_the_single_render_exactly(sheet, whole, tmp_path, grid):
    merged, settings = _tiles(sheet, tmp_path, grid, "--no-denoise", image=str(tmp_path / "print.exr"))
    assert sorted(merged) == sorted(whole)
    assert _max_diff(whole, merged) == 0.0
    assert float(np.abs(whole["ViewLayer.Combined.R"]).max()) > 0.1      # a real image, not zeros
    cols, rows = pt.parse_grid(grid, W, H)
    tiles = pt.split(W, H, cols, rows)
    for t in tiles:         # every tile file is its rectangle of the single render
        _w, _h, ch = pt.read_exr(str(tmp_path / (pt.tile_stem(cols, rows, t.index) + ".exr")))
        assert (_w, _h) == (t.width, t.height)
    # The final image: the post-filter of the batch options (0.5 voxel at one
    # pixel per voxel) applied to the merged image, as batch_render applies it
    # to the single render.
    from pencilvox.core import postfilter
    assert settings["postfilter_sigma_px"] == pytest.approx(0.5)
    _w, _h, final = pt.read_exr(str(tmp_path / "print.exr"))
    rgba = np.stack([whole["ViewLayer.Combined.%s" % c] for c in "RGBA"], axis=-1)
    want = postfilter.blur(rgba, settings["postfilter_sigma_px"])
    assert max(float(np.abs(final[c] - want[..., i]).max()) for i, c in enumerate("RGBA")) == 0.0


def test_an_8_bit_print_is_the_single_renders_image_without_dither(sheet, tmp_path):
    """The final PNG goes through the tiles' view transform: the single
    render's PNG exactly when Blender's dither is off (with it on, Blender
    draws its noise differently when it saves an image than when it writes a
    render: a level or two apart here and there)."""
    from helpers import load_image_rgb
    scene, _s, _sig = _scene(sheet, tmp_path, "--no-denoise", "--smooth", "0")
    scene.render.dither_intensity = 0.0
    r = scene.render
    batch_render.set_format(r.image_settings, "PNG")
    r.use_file_extension = False
    r.filepath = str(tmp_path / "whole.png")
    assert "FINISHED" in bpy.ops.render.render(write_still=True)
    whole_png = load_image_rgb(r.filepath)
    settings = render_tiles.prepare_tiles(scene, 0.0)
    assert settings["view"]["dither"] == 0.0 and settings["view"]["view_transform"] == "Standard"
    render_tiles.render_tiles(scene, settings, {"kind": "test"}, 3, 2, list(range(6)), str(tmp_path / "t"))
    render_tiles.merge_tiles(str(tmp_path / "t"), "3x2", image=str(tmp_path / "print.png"))
    print_png = load_image_rgb(str(tmp_path / "print.png"))
    assert print_png.shape == whole_png.shape == (H, W, 3)
    assert float(np.abs(print_png - whole_png).max()) == 0.0
    assert 0.3 < float(whole_png.mean()) < 0.99


def test_the_comparison_fails_on_a_tile_moved_by_a_pixel(sheet, whole, tmp_path):
    merged, _ = _tiles(sheet, tmp_path, "3x2", "--no-denoise")
    t = pt.split(W, H, 3, 2)[4]
    moved = {n: a.copy() for n, a in merged.items()}
    for a in moved.values():
        a[t.y0:t.y1, t.x0:t.x1] = np.roll(a[t.y0:t.y1, t.x0:t.x1], 1, axis=1)
    assert _max_diff(whole, moved) > 0.01


def test_blender_turns_edge_over_size_into_the_pixel_before(sheet, whole, tmp_path):
    """What core/print_tiles.blender_edge predicts, in this Blender: a border
    fraction edge / size (the obvious one) that float32 rounds below the edge
    gives a tile a pixel narrower and shifted; the centre fraction does not."""
    edge = 32               # float32(32 / 97) * 97 = 31.999998
    assert pt.blender_edge(edge / W, W) == edge - 1
    scene, _s, _sig = _scene(sheet, tmp_path, "--no-denoise")
    r = scene.render
    batch_render.set_format(r.image_settings, "OPEN_EXR_MULTILAYER", depth="32")
    r.use_file_extension = False
    r.use_border = r.use_crop_to_border = True
    r.border_min_y, r.border_max_y = 0.0, 1.0
    got = {}
    for name, lo in (("naive", edge / W), ("centre", pt.fraction(edge, W))):
        r.border_min_x, r.border_max_x = lo, 1.0
        r.filepath = str(tmp_path / (name + ".exr"))
        assert "FINISHED" in bpy.ops.render.render(write_still=True)
        got[name] = pt.read_exr(r.filepath)
    assert got["centre"][:2] == (W - edge, H)
    assert _max_diff({n: a[:, edge:] for n, a in whole.items()}, got["centre"][2]) == 0.0
    assert got["naive"][:2] == (W - edge + 1, H)      # starts a pixel early


# Blender 4.5's compositor Denoise node is not bit for bit Cycles' own
# OpenImageDenoise call, even on a Render Layers node's passes in one render:
# measured on this sheet (97 x 61, 96 x 64, 128 x 61) up to 2.3e-6, some 60
# float32 steps, on nearly every pixel, though 0 on other images (96 x 61;
# the saved drawing of workflow/test_print_tiles.py).  5.0.1: 0 on all of them.
DENOISE_TOLERANCE = {(4, 5): 1e-5}


def test_denoised_tiles_merge_into_the_denoised_single_render(sheet, tmp_path):
    """Tiles render noisy with the albedo and normal passes; the merge denoises
    the merged image with the compositor's OpenImageDenoise, set as Cycles
    sets its own: the same floats as Cycles' denoised single render in 5.0,
    within DENOISE_TOLERANCE in 4.5."""
    if not scene_setup.oidn_available():
        pytest.skip("this Blender %s has no OpenImageDenoise (Debian's 3.4)" % bpy.app.version_string)
    scene, _s, _sig = _scene(sheet, tmp_path)
    assert scene.cycles.use_denoising
    dn = _render_whole(scene, tmp_path / "whole_denoised.exr")
    noisy_scene, _s, _sig = _scene(sheet, tmp_path, "--no-denoise")
    noisy = _render_whole(noisy_scene, tmp_path / "whole_noisy.exr")
    rgba = ["ViewLayer.Combined.%s" % c for c in "RGBA"]
    assert _max_diff(dn, noisy, rgba) > 0.05          # denoising changed the image
    merged, settings = _tiles(sheet, tmp_path / "tiles", "5x3", image=str(tmp_path / "print.exr"))
    assert settings["denoise"]["input_passes"] == "RGB_ALBEDO_NORMAL"
    assert settings["postfilter_sigma_px"] == 0.0    # denoised: no post-filter (batch_render's rule)
    assert _max_diff(noisy, merged, rgba) == 0.0      # the merged noisy image is the noisy render
    _w, _h, final = pt.read_exr(str(tmp_path / "print.exr"))
    diff = max(float(np.abs(final[c] - dn[n]).max()) for c, n in zip("RGBA", rgba))
    tolerance = DENOISE_TOLERANCE.get(tuple(bpy.app.version[:2]), 0.0)
    print("denoised print vs the denoised single render in %s: max |difference| %.3g (allowed %g)"
          % (bpy.app.version_string, diff, tolerance))
    assert diff <= tolerance, "Blender %s: %g" % (bpy.app.version_string, diff)


def _blender(*args, blend=None, timeout=300):
    cmd = python_in_blender_command()
    if blend and cmd[-1] == "--python":      # Blender's binary: the file before --python
        cmd = cmd[:-1] + [blend, "--python"]
        blend = None
    extra = ["--blend", blend] if blend else []
    return subprocess.run([*cmd, SCRIPT, "--", *extra, *args], capture_output=True, text=True,
                          timeout=timeout)


def test_farm_jobs_from_a_saved_scene_merge_exactly(sheet, whole, tmp_path):
    """The farm's way: prepare a .blend, render the tiles in separate
    processes from it, merge in another; a merge before every tile is there
    names the missing ones."""
    blend = str(tmp_path / "print.blend")
    out = str(tmp_path / "tiles")
    p = _blender("--vdb", sheet, *RENDER, "--no-denoise", "--save-blend", blend)
    assert p.returncode == 0 and os.path.isfile(blend), p.stdout[-2000:] + p.stderr[-2000:]
    assert not os.path.exists(out)                 # prepared, nothing rendered
    p = _blender("--tiles", "3x2", "--tile", "0-2", "--output", out, blend=blend)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    p = _blender("--merge", "--output", out)
    assert p.returncode == 2
    assert "pencilvox-tiles: error: 3 of 6 tiles of the 3x2 grid missing: 3, 4, 5" in p.stderr, p.stderr
    p = _blender("--tiles", "3x2", "--tile", "3", "4", "5", "--output", out, blend=blend)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    png = str(tmp_path / "print.png")
    p = _blender("--merge", png, "--output", out)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    merged = pt.read_exr(os.path.join(out, "merged-3x2.exr"))[2]
    assert _max_diff(whole, merged) == 0.0
    img = bpy.data.images.load(png)
    assert tuple(img.size) == (W, H)
    bpy.data.images.remove(img)
    manifest = json.load(open(os.path.join(out, "tile-3x2-4.json")))
    assert manifest["settings"]["source"]["kind"] == "blend"
    assert manifest["tile"]["border"]["min_x"] == pytest.approx(32.5 / 97)
    assert not [f for f in os.listdir(out) if ".tmp-" in f]


def test_a_farm_job_without_the_canvas_refuses(sheet, tmp_path):
    """A .blend keeps its canvas by path (relative to it): copied to a machine
    without the .vdb, Cycles would render the volume as empty space without a
    word, so the tile job refuses, naming the file."""
    import shutil
    blend = str(tmp_path / "print.blend")
    p = _blender("--vdb", sheet, *RENDER, "--no-denoise", "--save-blend", blend)
    assert p.returncode == 0, p.stdout[-2000:] + p.stderr[-2000:]
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    shutil.copyfile(blend, str(elsewhere / "print.blend"))
    p = _blender("--tiles", "3x2", "--tile", "4", "--output", str(tmp_path / "tiles"),
                 blend=str(elsewhere / "print.blend"))
    assert p.returncode == 2, p.stdout[-2000:] + p.stderr[-2000:]
    assert "pencilvox-tiles: error: the scene's canvas is missing here: volume" in p.stderr, p.stderr
    assert "sheet.vdb" in p.stderr, p.stderr
    assert not os.path.exists(str(tmp_path / "tiles"))


def test_merge_refuses_tiles_of_another_render(sheet, tmp_path):
    _tiles(sheet, tmp_path, "3x2", "--no-denoise")
    path = tmp_path / "tile-3x2-1.json"
    m = json.loads(path.read_text())
    m["settings"]["samples"] = 8
    path.write_text(json.dumps(m))
    with pytest.raises(pt.TileError, match=r"tile 1 was rendered with other settings than tile 0 \(samples\)"):
        render_tiles.merge_tiles(str(tmp_path), "3x2")


def test_tiles_turn_off_what_looks_beyond_a_pixel(sheet, tmp_path):
    scene, _s, sigma = _scene(sheet, tmp_path, "--no-denoise")
    scene.cycles.use_adaptive_sampling = True
    if hasattr(scene.cycles, "use_guiding"):
        scene.cycles.use_guiding = True
    scene.render.use_stamp = True
    settings = render_tiles.prepare_tiles(scene, sigma)
    assert not scene.cycles.use_adaptive_sampling
    assert not getattr(scene.cycles, "use_guiding", False)
    assert not scene.render.use_stamp and not scene.render.use_compositing
    assert scene.render.image_settings.exr_codec == 'ZIP'
    assert any("adaptive sampling off" in c for c in settings["changed"])


@pytest.mark.parametrize("args, message", [
    (["--tiles", "3x2", "--output", "{tmp}"], "nothing to do"),
    (["--tile", "0", "--output", "{tmp}"], "--tile needs --tiles"),
    (["--vdb", "{vdb}", "--tiles", "3x2", "--tile", "6", "--output", "{tmp}"], "tile 6 does not exist"),
    (["--vdb", "{vdb}", "--tiles", "98x1", "--tile", "0", "--output", "{tmp}"], "under a pixel"),
    (["--tiles", "3x2", "--tile", "0", "--output", "{tmp}", "--samples", "8"], "--samples set up a canvas"),
    (["--vdb", "{vdb}", "--layers", "--tiles", "2", "--tile", "0", "--output", "{tmp}"], "--layers"),
    (["--merge", "x.bmp", "--output", "{tmp}"], "--merge IMAGE must end"),
    (["--merge", "--output", "{tmp}"], "no tiles"),
    (["--tiles", "2", "--tile", "0", "--output", "{tmp}"], "no scene"),
])
def test_errors(sheet, tmp_path, args, message):
    args = [x.format(tmp=tmp_path, vdb=sheet) for x in args]
    p = _blender(*args, "--resolution", "%dx%d" % (W, H)) if "--vdb" in args else _blender(*args)
    assert p.returncode == 2, (p.returncode, p.stdout[-1500:], p.stderr[-1500:])
    errors = [line for line in p.stderr.splitlines() if line.startswith("pencilvox-tiles: error")]
    assert len(errors) == 1 and message in errors[0], p.stderr
