# SPDX-License-Identifier: GPL-3.0-or-later
"""The batch entry point addon/pencilvox/batch_render.py, run in a child Blender."""
import os
import subprocess
import sys

import bpy
import pytest

from conftest import ADDON_PARENT, python_in_blender_command

SCRIPT = os.path.join(ADDON_PARENT, "pencilvox", "batch_render.py")


def _run(_blender, *args, timeout=300):
    """The batch script in a Blender like this one: ``blender -b ... --python SCRIPT -- ARGS``,
    or with the bpy module ``PYTHON SCRIPT -- ARGS`` (both forms are accepted)."""
    proc = subprocess.run([*python_in_blender_command(), SCRIPT, "--", *args],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=timeout)
    return proc


def _oidn():
    from pencilvox import scene_setup
    return scene_setup.oidn_available()


def test_batch_render_from_source_tree(blender_binary, canvas, tmp_path):
    out = str(tmp_path / "paper.png")
    p = _run(blender_binary, "--vdb", canvas.path, "-o", out, "--samples", "4",
             "--resolution", "64", "--preset", "raking", "--volume-bounces", "4")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert os.path.isfile(out)
    assert "pencilvox-render: render time" in p.stdout
    assert "rendering 64x48" in p.stdout
    assert not [f for f in os.listdir(tmp_path) if ".tmp-" in f]
    import bpy
    img = bpy.data.images.load(out)
    assert tuple(img.size) == (64, 48)
    bpy.data.images.remove(img)


def _pixels(path):
    import bpy
    import numpy as np
    img = bpy.data.images.load(path, check_existing=False)
    try:
        px = np.empty(img.size[0] * img.size[1] * 4, np.float32)
        img.pixels.foreach_get(px)
        return px.reshape(img.size[1], img.size[0], 4)[..., :3], tuple(img.size)
    finally:
        bpy.data.images.remove(img)


def test_batch_render_reconstruction_filter(blender_binary, canvas, tmp_path):
    """--smooth S blurs the linear image by S voxels (core/postfilter.py); 0 is off."""
    logs, images = {}, {}
    for smooth in ("0", "4"):
        out = str(tmp_path / ("smooth%s.png" % smooth))
        p = _run(blender_binary, "--vdb", canvas.path, "-o", out, "--samples", "2",
                 "--resolution", "64", "--volume-bounces", "2", "--smooth", smooth,
                 "--no-denoise")
        assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
        logs[smooth] = p.stdout
        images[smooth], size = _pixels(out)
        assert size == (64, 48)
    # 64 px for 256 voxels: 4 voxels = 1 px.
    assert "reconstruction filter: Gaussian of 4.00 voxel = 1.00 px" in logs["4"]
    assert "reconstruction filter" not in logs["0"]
    assert not [f for f in os.listdir(tmp_path) if ".tmp-" in f]
    a, b = images["0"], images["4"]
    assert abs(a.mean() - b.mean()) < 0.03          # same exposure and view transform
    assert b.std() < 0.8 * a.std()                   # less noise


@pytest.mark.parametrize("args, message", [
    (["--vdb", "/nonexistent/paper.vdb", "-o", "{tmp}/x.png"], "no such file"),
    (["--vdb", "{vdb}"], "required: -o/--output"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.png", "--resolution", "wide"], "resolution"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.png", "--preset", "studio"], "--preset: must be one of scan, raking, desk, got 'studio'"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.png", "--step-rate", "0"], "--step-rate: must be in [0.01, 100], got 0"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.bmp"], "--output must end"),
    (["--vdb", "{junk}", "-o", "{tmp}/x.png"], "cannot read"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.png", "--smooth", "-1"], "--smooth: must be in [0, 100], got -1"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.png", "--denoise-prefilter", "SOFT"], "--denoise-prefilter: must be one of ACCURATE, FAST, NONE"),
    (["--vdb", "{vdb}", "-o", "{tmp}/x.png", "--seed", "one"], "--seed"),
])
def test_batch_render_errors(blender_binary, canvas, tmp_path, args, message):
    junk = tmp_path / "junk.vdb"
    junk.write_bytes(b"\0" * 100)
    args = [a.format(tmp=tmp_path, vdb=canvas.path, junk=junk) for a in args]
    p = _run(blender_binary, *args)
    assert p.returncode == 2, (p.returncode, p.stderr)
    errors = [line for line in p.stderr.splitlines() if line.startswith("pencilvox-render: error")]
    assert len(errors) == 1 and message in errors[0], p.stderr
    assert not os.path.exists(tmp_path / "x.png")


def test_batch_script_accepts_both_ways_of_being_called(canvas, tmp_path):
    """``blender -b --python batch_render.py -- ARGS`` and ``PYTHON batch_render.py ARGS``."""
    args = ["--vdb", str(tmp_path / "missing.vdb"), "-o", str(tmp_path / "x.png")]
    if bpy.app.binary_path:
        cmds = [[bpy.app.binary_path, "-b", "--factory-startup", "--python", SCRIPT, "--", *args]]
    else:   # the bpy module: with and without "--"
        cmds = [[sys.executable, SCRIPT, *args], [sys.executable, SCRIPT, "--", *args]]
    for cmd in cmds:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=120)
        assert p.returncode == 2 and "no such file" in p.stderr, (cmd, p.stderr[-2000:])


def test_batch_render_denoises_where_blender_has_oidn(canvas, tmp_path):
    out = str(tmp_path / "dn.png")
    p = _run(None, "--vdb", canvas.path, "-o", out, "--samples", "2", "--resolution", "48",
             "--volume-bounces", "2", "--seed", "3")
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert os.path.isfile(out)
    assert "seed 3" in p.stdout
    if _oidn():
        assert "denoised (OpenImageDenoise, albedo + normal, prefilter ACCURATE)" in p.stdout
        assert "reconstruction filter" not in p.stdout     # the post-filter is for raw renders
    else:
        assert "not denoised" in p.stdout, p.stdout[-2000:]
    p = _run(None, "--vdb", canvas.path, "-o", out, "--samples", "1", "--resolution", "48",
             "--volume-bounces", "2", "--no-denoise")
    assert p.returncode == 0 and "not denoised" in p.stdout, p.stdout[-3000:] + p.stderr[-3000:]


def test_cli_render_with_this_blender(request, canvas, tmp_path):
    """``pencilvox render --blender X``: X is Blender's binary, or this interpreter with bpy."""
    cli = request.config.getoption("--pencilvox-cli")
    if not cli:
        pytest.skip("needs the solver CLI (--cli)")
    blender = bpy.app.binary_path or sys.executable
    out = tmp_path / "cli.png"
    p = subprocess.run([cli, "render", canvas.path, "-o", str(out), "--blender", blender,
                        "--samples", "1", "--resolution", "32x24", "--seed", "2"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=300)
    assert p.returncode == 0, p.stdout[-3000:] + p.stderr[-3000:]
    assert out.is_file() and "rendered in" in p.stdout
    assert ("denoised (OpenImageDenoise" in p.stdout) == _oidn(), p.stdout[-2000:]
