# SPDX-License-Identifier: GPL-3.0-or-later
"""An artist's drawing, saved, rendered as a print in tiles by other Blenders
(the farm's way: no add-on, the .blend and its canvas cache) and merged,
against the Render button's render of the whole frame here
(addon/pencilvox/render_tiles.py).

The noisy merge is always that render's image, bit for bit.  Denoised (4.5,
5.0), it is too when the view layer renders no Grease Pencil; with it on
(the default), Blender runs its Grease Pencil render step over the Combined
pass and writes it back in half floats, because the scene's
``pencilvox.drawing`` pointer pulls the hidden drawing into the render: a
single render does that after Cycles' denoising, each tile before it, so the
denoised print differs from the single render by up to two half-float
steps (measured: 3.7e-4 at most, 1.5 steps, mean 8e-5 in 4.5.17; 4.2e-4,
1.7 steps in 5.0.1; at values up to 0.7).  3.4 has neither the step
nor a denoiser: exact."""
import os
import subprocess
import sys

import bpy
import numpy as np
import pytest

from conftest import ADDON_PARENT, add_stroke, blue_material

SCRIPT = os.path.join(ADDON_PARENT, "pencilvox", "render_tiles.py")


def _farm_job(blend, *args):
    """render_tiles.py in a fresh Blender like this one, on the saved file."""
    if bpy.app.binary_path:
        cmd = [bpy.app.binary_path, "-b", blend, "-noaudio", "--python-exit-code", "1", "--python", SCRIPT, "--"]
    else:       # the bpy module: --blend
        cmd = [sys.executable, SCRIPT, "--blend", blend]
    return subprocess.run([*cmd, *args], capture_output=True, text=True, timeout=300)


def _render(scene, path, denoise):
    from pencilvox import batch_render
    from pencilvox.core import print_tiles as pt
    r = scene.render
    batch_render.set_format(r.image_settings, "OPEN_EXR_MULTILAYER", depth="32")
    r.use_file_extension = False
    r.filepath = str(path)
    scene.cycles.use_denoising = denoise
    assert "FINISHED" in bpy.ops.render.render(write_still=True)
    channels = pt.read_exr(r.filepath)[2]
    names = pt.combined_channels(channels, scene.view_layers[0].name)
    return np.stack([channels[n] for n in names], axis=-1)


@pytest.mark.parametrize("grease_pencil", [True, False], ids=["with_grease_pencil", "without"])
def test_a_saved_drawing_renders_in_tiles_like_the_render_button(sheet, tmp_path, grease_pencil):
    from pencilvox import volumes
    from pencilvox.core import print_tiles as pt
    volumes.ensure_oiio_module()
    scene = sheet
    if not grease_pencil and not hasattr(scene.view_layers[0], "use_grease_pencil"):
        pytest.skip("Blender %s has no View Layer > Filter > Grease Pencil (4.0+): the drawing renders as in "
                    "with_grease_pencil" % bpy.app.version_string)
    add_stroke(scene, "pencil", [(8, 12), (60, 40), (88, 20)], line_width=6)
    add_stroke(scene, "pencil", [(12, 52), (84, 50)], line_width=5, material=blue_material())
    assert bpy.ops.pencilvox.bake() == {'FINISHED'}
    assert bpy.ops.pencilvox.render() == {'FINISHED'}      # its set-up (no render in background)
    scene.cycles.samples = 4
    scene.cycles.volume_bounces = 4
    scene.render.resolution_x, scene.render.resolution_y = 96, 64
    if hasattr(scene.view_layers[0], "use_grease_pencil"):     # 4.0+: View Layer > Filter
        scene.view_layers[0].use_grease_pencil = grease_pencil
    bpy.ops.wm.save_mainfile()
    blend = bpy.data.filepath
    denoised = scene.cycles.use_denoising
    whole = _render(scene, tmp_path / "whole.exr", denoised)
    noisy = _render(scene, tmp_path / "whole_noisy.exr", False) if denoised else whole
    gp_step = pt.half_floats(noisy[..., :3])
    assert gp_step == (grease_pencil and bpy.app.version >= (4, 0, 0)), "the Grease Pencil step: %s" % gp_step

    out = str(tmp_path / "tiles")
    for tiles in ("0-3", "4 5"):
        p = _farm_job(blend, "--tiles", "3x2", "--tile", *tiles.split(), "--output", out)
        assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    p = _farm_job(blend, "--merge", str(tmp_path / "print.exr"), "--output", out)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert ("denoised the merged image" in p.stdout) == denoised, p.stdout
    assert ("warning: the tiles' Combined pass is in half floats" in p.stdout) == (gp_step and denoised), p.stdout
    merged = pt.read_exr(os.path.join(out, "merged-3x2.exr"))[2]
    names = pt.combined_channels(merged, scene.view_layers[0].name)
    assert float(np.abs(np.stack([merged[n] for n in names], -1) - noisy).max()) == 0.0
    _w, _h, final = pt.read_exr(str(tmp_path / "print.exr"))
    final = np.stack([final[c] for c in "RGBA"], axis=-1)
    diff = np.abs(final - whole)
    step = np.spacing(np.abs(whole).astype(np.float16)).astype(np.float32)    # a half float's step there
    print("print vs the Render button's render: max |difference| %.3g, mean %.3g, %.2f half-float steps at most "
          "(%s, Grease Pencil %s)" % (diff.max(), diff.mean(), (diff / step).max(),
                                      "denoised" if denoised else "not denoised", "on" if grease_pencil else "off"))
    if gp_step and denoised:
        assert 0 < diff.max() < 1e-3 and (diff <= 2 * step).all()
    else:
        assert diff.max() == 0.0
    assert whole[..., :3].std() > 0.05 and (whole[..., 2] - whole[..., 0]).max() > 0.2   # paper, blue stroke
