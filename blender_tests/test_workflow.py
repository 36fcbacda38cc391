# SPDX-License-Identifier: GPL-3.0-or-later
"""(g) The artist's workflow with the real solver: blender_tests/workflow in a
Blender of its own (run.py --suite workflow: _pencilvox loads once per
process, and test_install_zip.py loads the zip's copy in this one)."""
import os
import subprocess

import pytest

from conftest import HERE


def test_workflow_suite(request, module_dir, python_in_blender):
    if not module_dir:
        pytest.skip("no --module-dir: the workflow tests need the solver module")
    cmd = python_in_blender + [os.path.join(HERE, "run.py"), "--", "--suite", "workflow",
                               "--module-dir", module_dir]
    cli = request.config.getoption("--pencilvox-cli")
    if cli:
        cmd += ["--cli", cli]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=900)
    print(proc.stdout[-6000:])
    assert proc.returncode == 0, "workflow tests failed:\n" + proc.stdout[-6000:]
    assert " passed" in proc.stdout
