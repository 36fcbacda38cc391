# SPDX-License-Identifier: GPL-3.0-or-later
"""`pencilvox render` picks its Blender (--blender, else $BLENDER, else blender
on PATH), calls a Blender binary as `BLENDER -b ... --python batch_render.py --
ARGS` and a Python interpreter with bpy as `PYTHON batch_render.py ARGS`, and
passes every render option on in a form the batch script accepts.

No Blender runs here: stand-in programs record their arguments.  The real
renders through both kinds of Blender are in blender_tests/test_batch.py.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from conftest import CLI, ROOT

# The batch script as the CLI finds it: where an installed Pencilvox keeps
# the add-on, which the build tree stages beside native/cli/.
BATCH = CLI.resolve().parent.parent / "share" / "pencilvox" / "addon" / "pencilvox" / "batch_render.py"
TABLE = json.loads((ROOT / "data" / "render_options.json").read_text())["options"]
# A value of each kind of option that differs from its default.
SAMPLE_VALUES = {"preset": "raking", "samples": "3", "resolution": "64x48", "paper": "brown",
                 "sun-elevation": "8", "sun-azimuth": "30", "step-rate": "1.5", "volume-bounces": "32",
                 "paper-density": "20", "pigment-strength": "1.5", "smooth": "2",
                 "denoise-prefilter": "FAST", "seed": "7", "save-blend": "scene.blend"}


def _standin(folder, name):
    """An executable `name` in `folder` that writes its arguments, one a line, to $ARGS_LOG."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text('#!/bin/sh\nfor a in "$@"; do printf "%s\\n" "$a"; done > "$ARGS_LOG"\n')
    path.chmod(0o755)
    return path


def _render(tmp_path, *args, env=None, path_dirs=()):
    log = tmp_path / "args.log"
    e = {k: v for k, v in os.environ.items() if k != "BLENDER"}
    e["ARGS_LOG"] = str(log)
    if path_dirs:
        e["PATH"] = os.pathsep.join([*map(str, path_dirs), e.get("PATH", "")])
    e.update(env or {})
    r = subprocess.run([str(CLI), "render", *map(str, args)], env=e, capture_output=True, text=True,
                       timeout=60)
    return r, (log.read_text().splitlines() if log.exists() else None)


def _batch_args(argv):
    """The arguments batch_render.py sees, parsed by its own parser (no bpy needed)."""
    sys.path.insert(0, str(BATCH.parent))
    try:
        import batch_render
    finally:
        sys.path.pop(0)
    return batch_render.parse_args(batch_render.script_args(argv))


def test_blender_binary_gets_background_python_and_double_dash(small_canvas, tmp_path):
    blender = _standin(tmp_path / "bin", "blender-4.5")
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--blender", blender)
    assert r.returncode == 0, r
    assert argv[:7] == ["-b", "--factory-startup", "--python-exit-code", "1", "--python",
                        str(BATCH), "--"], argv
    a = _batch_args([str(blender)] + argv)
    assert a.vdb == str(small_canvas) and a.denoise is True and a.seed == 0


def test_python_interpreter_runs_the_script_directly(small_canvas, tmp_path):
    for name in ("python", "python3", "python3.11"):
        py = _standin(tmp_path / name / "bin", name)
        r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--blender", py)
        assert r.returncode == 0, r
        assert argv[0] == str(BATCH) and "-b" not in argv and "--" not in argv, argv
        # sys.argv of `PYTHON batch_render.py ARGS` is [batch_render.py, ARGS...]
        a = _batch_args(argv)
        assert a.vdb == str(small_canvas) and a.output == str(tmp_path / "x.png")


def test_blender_from_environment_then_path(small_canvas, tmp_path):
    env_blender = _standin(tmp_path / "env", "blender")
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png",
                      env={"BLENDER": str(env_blender), "ARGS_LOG": str(tmp_path / "env.log")})
    assert r.returncode == 0, r
    assert (tmp_path / "env.log").read_text().splitlines()[0] == "-b"
    # $BLENDER may name an interpreter with bpy too.
    env_py = _standin(tmp_path / "envpy", "python3")
    r, _ = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png",
                   env={"BLENDER": str(env_py), "ARGS_LOG": str(tmp_path / "envpy.log")})
    assert r.returncode == 0, r
    assert (tmp_path / "envpy.log").read_text().splitlines()[0] == str(BATCH)
    # Neither --blender nor $BLENDER: `blender` on PATH.
    path_dir = tmp_path / "onpath"
    _standin(path_dir, "blender")
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", path_dirs=[path_dir])
    assert r.returncode == 0, r
    assert argv is not None and argv[0] == "-b", argv
    # --blender wins over $BLENDER.
    flag = _standin(tmp_path / "flag", "blender")
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--blender", flag,
                      env={"BLENDER": str(tmp_path / "no-such-blender")})
    assert r.returncode == 0 and argv[0] == "-b", r


def test_denoise_seed_and_prefilter_reach_the_batch_script(small_canvas, tmp_path):
    py = _standin(tmp_path / "bin", "python3")
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--blender", py,
                      "--no-denoise", "--seed", "7", "--denoise-prefilter", "FAST",
                      "--samples", "3", "--layers", "--preset", "raking", "--sun-elevation", "8")
    assert r.returncode == 0, r
    a = _batch_args(argv)
    assert (a.denoise, a.seed, a.denoise_prefilter, a.samples, a.layers, a.preset,
            a.sun_elevation) == (False, 7, "FAST", 3, True, "raking", 8.0), argv
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--blender", py)
    a = _batch_args(argv)
    assert a.denoise is True and a.denoise_prefilter == "ACCURATE"   # the defaults


@pytest.mark.parametrize("option", ["--" + o["name"] for o in TABLE] + ["--blender"])
def test_help_lists_the_render_options(option):
    r = subprocess.run([str(CLI), "render", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and option in r.stdout, r.stdout
    # The batch script lists it too (--blender is the CLI's own).
    b = subprocess.run([sys.executable, str(BATCH), "--help"], capture_output=True, text=True)
    assert b.returncode == 0, b
    if option != "--blender":
        assert option in b.stdout, b.stdout


def test_every_table_option_reaches_the_batch_script(small_canvas, tmp_path):
    """Each option of data/render_options.json that the CLI accepts arrives
    as given, and the batch script's parser accepts it (the README's
    `--smooth 2` once stopped at the CLI)."""
    assert set(SAMPLE_VALUES) | {o["name"] for o in TABLE if o["type"] == "flag"} == {o["name"] for o in TABLE}
    py = _standin(tmp_path / "bin", "python3")
    args = []
    for o in TABLE:
        args += ["--" + o["name"]] if o["type"] == "flag" else ["--" + o["name"], SAMPLE_VALUES[o["name"]]]
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--blender", py, *args)
    assert r.returncode == 0, r
    assert argv[1:5] == ["--vdb", str(small_canvas), "-o", str(tmp_path / "x.png")] and argv[5:] == args, argv
    a = _batch_args(argv)
    assert (a.smooth, a.volume_bounces, a.paper_density, a.pigment_strength, a.save_blend, a.denoise) == \
        (2.0, 32, 20.0, 1.5, "scene.blend", False)


def test_installed_cli_finds_the_installed_batch_script(small_canvas, tmp_path):
    """`cmake --install` puts the CLI in bin/ and the add-on in
    share/pencilvox/addon/: the CLI renders from there with no source tree
    and no PENCILVOX_BATCH_SCRIPT."""
    build = CLI.resolve().parents[2]
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", str(build), "--prefix", str(prefix), "--component", "cli"],
                   check=True, capture_output=True)
    installed = prefix / "share" / "pencilvox" / "addon" / "pencilvox" / "batch_render.py"
    assert installed.is_file() and (installed.parent / "data" / "render_options.json").is_file()
    py = _standin(tmp_path / "bin", "python3")
    e = {k: v for k, v in os.environ.items() if k not in ("BLENDER", "PENCILVOX_BATCH_SCRIPT")}
    e["ARGS_LOG"] = str(tmp_path / "args.log")
    r = subprocess.run([str(prefix / "bin" / "pencilvox"), "render", str(small_canvas), "-o", str(tmp_path / "x.png"),
                        "--blender", str(py), "--smooth", "2"], env=e, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r
    argv = (tmp_path / "args.log").read_text().splitlines()
    assert argv[0] == str(installed), argv
    # The installed batch script parses with its installed data alone.
    b = subprocess.run([sys.executable, str(installed), "--help"], capture_output=True, text=True)
    assert b.returncode == 0 and "--smooth" in b.stdout, b


def test_a_missing_batch_script_is_one_clear_error(small_canvas, tmp_path):
    lone = tmp_path / "lone" / "bin"
    lone.mkdir(parents=True)
    shutil.copy(CLI, lone / "pencilvox")
    r = subprocess.run([str(lone / "pencilvox"), "render", str(small_canvas), "-o", str(tmp_path / "x.png")],
                       env={k: v for k, v in os.environ.items() if k != "PENCILVOX_BATCH_SCRIPT"},
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "batch_render.py" in r.stderr and "PENCILVOX_BATCH_SCRIPT" in r.stderr, r
    assert not (tmp_path / "x.png").exists()


def test_bad_prefilter_is_refused(small_canvas, tmp_path):
    r, argv = _render(tmp_path, small_canvas, "-o", tmp_path / "x.png", "--denoise-prefilter", "SOFT",
                      "--blender", _standin(tmp_path / "bin", "blender"))
    assert r.returncode == 2 and "--denoise-prefilter" in r.stderr and argv is None, r
