# SPDX-License-Identifier: GPL-3.0-or-later
"""The solver's errors as the add-on reports them: the setting to change named
as the sidebar or the add-on's preferences call it (against the real module)."""
import os
import re
import sys

import pytest

from conftest import REPO
from pencilvox.core import bake_job as bj
from pencilvox.core import drawing_doc as dd

sys.path.insert(0, os.environ.get("PENCILVOX_MODULE_DIR", os.path.join(REPO, "build", "native", "python")))
pv = pytest.importorskip("_pencilvox")

PAPER = dd.paper_dict("small", (96, 64), 5, 0.02)
PENCILS = {"Red": dd.pencil_dict(color=(0.75, 0.15, 0.17), hardness=0.3)}


def _ops(n):
    return [{"tool": "pencil", "pencil": "Red", "width": 6, "pressure": 0.7,
             "points": [[4, 6 + 3 * i, 0.9], [90, 8 + 3 * i, 0.4]]} for i in range(n)]


def test_errors_name_the_setting_as_the_sidebar_calls_it(tmp_path):
    """The solver says --max-memory and paper.voxel_size_mm (the CLI's and the
    document's words); the add-on says its preference and its panel's field."""
    doc = dd.build_document(PAPER, 3, PENCILS, _ops(1))
    job = bj.BakeJob(pv, dd.plan_bake(None, doc), str(tmp_path), max_memory_gib=1e-6)
    job.run()
    assert job.stage == "failed"
    # The memory guard refuses before any work, in one line that names the preference.
    assert job.error.startswith("This drawing needs about "), job.error
    assert "more than the Memory limit of 1.0 KiB; " in job.error, job.error
    assert job.error.endswith(dd.ADDON_MEMORY_ADVICE) and "\n" not in job.error, job.error
    assert "--max-memory" not in job.error
    assert not os.path.exists(os.path.join(str(tmp_path), "canvas.vdb"))
    # The solver's own words, which the add-on rewrites: a change there shows here.
    with pytest.raises(ValueError, match=re.escape(dd.CLI_MEMORY_HINT)):
        pv.draw(dd.dumps(dd.paper_only(doc)), None, 1e-6)
    bad = dd.build_document(PAPER, 3, PENCILS, [])
    bad["paper"]["voxel_size_mm"] = 0.01
    job = bj.BakeJob(pv, dd.plan_bake(None, bad), str(tmp_path))
    job.run()
    assert job.error == "Voxel size (Paper panel, mm): must be in [0.015, 10], got 0.01", job.error
    assert dd.in_panel_words("paper.voxel_size_mm_x: paper.depth.") == "paper.voxel_size_mm_x: Depth (Paper panel)."


def test_reading_the_cached_canvas_keeps_the_memory_limit(tmp_path):
    doc = dd.build_document(PAPER, 3, PENCILS, _ops(1))
    job = bj.BakeJob(pv, dd.plan_bake(None, doc), str(tmp_path))
    job.run()
    assert job.error is None, job.error
    bj.forget_canvas()                       # the next bake reads canvas.vdb back
    more = dd.build_document(PAPER, 3, PENCILS, _ops(2))
    job = bj.BakeJob(pv, dd.plan_bake(dd.normalized(doc), more), str(tmp_path), max_memory_gib=1e-6)
    assert job.plan.kind == "continue"
    job.run()
    assert job.stage == "failed" and "(raise Memory limit in Preferences > Add-ons > Pencilvox" in job.error, \
        job.error


def test_the_memory_the_machine_has_free_is_the_default_limit(tmp_path):
    """With no limit of the user's (the default, 0) a bake that would add more
    than the machine has free is refused before it starts, in panel words."""
    free = pv.available_memory_gib()
    if not free > 0:
        pytest.skip("this system does not say how much memory is free")
    assert pv.estimate_memory(dd.dumps(dd.build_document(PAPER, 3, PENCILS, _ops(1))))["peak"] < 64 << 20
    huge = dd.build_document(dd.paper_dict("small", (32768, 32768), 255, 0.02), 3, PENCILS, _ops(1))
    assert pv.estimate_memory(dd.dumps(huge))["paper"] > free * (1 << 30)
    job = bj.BakeJob(pv, dd.plan_bake(None, huge), str(tmp_path))
    job.run()
    assert job.stage == "failed" and job.error.startswith("This drawing needs about "), job.error
    assert "this machine has free" in job.error and "Memory limit of" not in job.error, job.error
    assert os.listdir(str(tmp_path)) == []
    ok = bj.BakeJob(pv, dd.plan_bake(None, dd.build_document(PAPER, 3, PENCILS, _ops(1))), str(tmp_path))
    ok.run()
    assert ok.error is None and ok.stage == "done", ok.error
