# SPDX-License-Identifier: GPL-3.0-or-later
"""Fixtures of the Blender tests (run through blender_tests/run.py, the default suite)."""
import os
import subprocess
import sys

import bpy
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
ADDON_PARENT = os.path.join(REPO, "addon")
for _p in (HERE, ADDON_PARENT):
    if _p not in sys.path:
        sys.path.insert(0, _p)

import standin_canvas  # noqa: E402

# workflow/ runs in a Blender of its own (test_workflow.py); ui/ under xvfb-run (ctest blender_ui).
collect_ignore = ["workflow", "ui"]


def pytest_addoption(parser):
    parser.addoption("--pencilvox-cli", default=None, help="solver CLI making the test canvas")
    parser.addoption("--pencilvox-module-dir", default=None, help="folder with _pencilvox*.so")


def pytest_report_header(config):
    cli = config.getoption("--pencilvox-cli")
    mod = config.getoption("--pencilvox-module-dir")
    return ["pencilvox canvas: %s" % ("solver CLI %s (paper --preset small --seed 3)" % cli
                                       if cli else "pyopenvdb stand-in (no --cli given)"),
            "pencilvox native module dir: %s" % (mod or "none"),
            "blender %s, python %s" % (bpy.app.version_string, sys.version.split()[0])]


_USED = []


def pytest_terminal_summary(terminalreporter):
    for c in _USED:
        terminalreporter.write_line("pencilvox test canvas: %s (%s)" % (c.source, c.detail))


class Canvas:
    """A test .vdb and where it came from ("cli" or "stand-in")."""

    def __init__(self, path, source, detail):
        self.path = path
        self.source = source
        self.detail = detail

    def __repr__(self):
        return "Canvas(%s, %s: %s)" % (self.path, self.source, self.detail)


@pytest.fixture(scope="session")
def canvas(request, tmp_path_factory):
    """The paper canvas: from the solver CLI when --cli is given, else the stand-in."""
    cli = request.config.getoption("--pencilvox-cli")
    out = str(tmp_path_factory.mktemp("canvas") / "paper.vdb")
    if cli:
        if not os.access(cli, os.X_OK):
            pytest.fail("--cli %s is not an executable" % cli)
        cmd = [cli, "paper", "--preset", "small", "--seed", "3", "-o", out]
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if proc.returncode != 0 or not os.path.isfile(out):
            pytest.fail("%s failed (%d):\n%s" % (" ".join(cmd), proc.returncode, proc.stdout))
        c = Canvas(out, "cli", " ".join(cmd))
    else:
        standin_canvas.write_canvas(out, seed=3)
        c = Canvas(out, "stand-in", "blender_tests/standin_canvas.py seed 3")
    _USED.append(c)
    return c


@pytest.fixture(scope="session")
def standin(tmp_path_factory):
    """The pyopenvdb stand-in, always (it has pigment on it; the CLI paper has none)."""
    out = str(tmp_path_factory.mktemp("standin") / "standin.vdb")
    standin_canvas.write_canvas(out, seed=3)
    return Canvas(out, "stand-in", "blender_tests/standin_canvas.py seed 3")


RED = "#c0282d"
# The red patch: strokes cover x 24..104, y 34..62 of a 128 x 96 sheet; the
# tests read the inner part (PATCH) and paper well away from it (PAPER).
PATCH = (36, 92, 40, 56)          # x0, x1, y0, y1 (voxels)
PAPER = ((8, 120, 72, 90), (8, 120, 6, 24))


def red_patch_document():
    ops = [{"tool": "pencil", "pencil": "red", "width": 8, "pressure": 0.9,
            "points": [[24, y], [104, y]]} for y in range(36, 62, 3)]
    return {"format": "pencilvox.drawing/1", "seed": 5,
            "paper": {"preset": "small", "size": [128, 96]},
            "pencils": {"red": {"color": RED, "hardness": 0.2}},
            "operations": ops}


@pytest.fixture(scope="session")
def red_patch(request, tmp_path_factory):
    """A 128 x 96 sheet with a patch of red pencil (#c0282d): drawn by the solver
    with --cli, else the stand-in with the same K / S over the patch."""
    import json
    cli = request.config.getoption("--pencilvox-cli")
    tmp = tmp_path_factory.mktemp("red")
    out = str(tmp / "red.vdb")
    if cli:
        doc = str(tmp / "red.json")
        with open(doc, "w") as f:
            json.dump(red_patch_document(), f)
        cmd = [cli, "-q", "draw", doc, "-o", out]
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if proc.returncode != 0 or not os.path.isfile(out):
            pytest.fail("%s failed (%d):\n%s" % (" ".join(cmd), proc.returncode, proc.stdout))
        return Canvas(out, "cli", " ".join(cmd))
    k, s = standin_canvas.km_from_srgb(RED)
    standin_canvas.write_canvas(out, size=(128, 96), seed=5, pigment_k=k, pigment_s=s,
                                band=(24, 104, 34, 62))
    return Canvas(out, "stand-in", "stand-in with a %s patch" % RED)


@pytest.fixture(autouse=True)
def fresh_blender():
    """Every test starts from an empty factory scene."""
    bpy.ops.wm.read_factory_settings(use_empty=True)
    yield


@pytest.fixture
def addon():
    """The add-on from the source tree, registered for the test and unregistered after."""
    import pencilvox
    assert pencilvox.__file__.startswith(ADDON_PARENT), pencilvox.__file__
    pencilvox.register()
    try:
        yield pencilvox
    finally:
        pencilvox.unregister()


@pytest.fixture(scope="session")
def blender_binary():
    return bpy.app.binary_path


def python_in_blender_command():
    """The command that runs a Python script in a Blender like this one, in the
    background with factory settings: ``command + [script, "--", args...]``.
    Blender's binary: ``blender -b --factory-startup ... --python``; the bpy
    module (PyPI's bpy has no binary, bpy.app.binary_path is ""): this
    interpreter, which imports the same bpy."""
    if bpy.app.binary_path:
        return [bpy.app.binary_path, "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1",
                "--python"]
    return [sys.executable]


@pytest.fixture(scope="session")
def python_in_blender():
    return python_in_blender_command()


@pytest.fixture(scope="session")
def module_dir(request):
    return request.config.getoption("--pencilvox-module-dir")
