# SPDX-License-Identifier: GPL-3.0-or-later
"""The memory guard (core/memory_estimate.h, cli/memory_guard.cpp): a job is
refused before any work when its estimated peak passes --max-memory, and the
estimate is within 25 % of the peak measured (ru_maxrss) on real runs."""
import json
import sys
import time

import pytest

from conftest import ROOT, listing, run_cli

sys.path.insert(0, str(ROOT / "scripts"))
from hatch_document import hatch_document  # noqa: E402


def estimated_peak_mib(report):
    return (report["process_bytes"] + report["memory_estimate"]["job_bytes"]) / 2.0 ** 20


# Sheets and hatchings of the scaling runs' kind, small enough for a test:
# blank, light and heavy hatching (the canvas grows from 10 to 18-22 layers).
RUNS = [(512, 384, 0, 1), (512, 384, 800, 4), (1024, 768, 250, 8), (1024, 768, 2000, 8)]


@pytest.mark.parametrize("size_x,size_y,strokes,patches", RUNS)
def test_the_estimate_is_within_25_percent_of_the_measured_peak(cli, tmp_path, size_x, size_y, strokes, patches):
    doc = tmp_path / "doc.json"
    doc.write_text(json.dumps(hatch_document(size_x, size_y, strokes, patches, 0.4)))
    r = run_cli("-q", "draw", doc, "-o", tmp_path / "x.vdb", "--report", tmp_path / "r.json", timeout=120)
    assert r.returncode == 0, r
    report = json.loads((tmp_path / "r.json").read_text())
    measured = r.max_rss_kb / 1024.0
    estimated = estimated_peak_mib(report)
    assert 0.75 <= estimated / measured <= 1.25, \
        "estimated %.0f MiB, measured %.0f MiB (ratio %.2f): %s" % (estimated, measured, estimated / measured,
                                                                     report["memory_estimate"])
    # The canvas' height is part of the prediction: it must be the one drawn.
    assert report["memory_estimate"]["size_z"] == report["after"]["size"][2], report


def test_a_drawing_over_max_memory_is_refused_before_work_starts(cli, tmp_path):
    doc = tmp_path / "doc.json"
    doc.write_text(json.dumps(hatch_document(1024, 768, 2000, 8, 0.4)))
    before = listing(tmp_path)
    start = time.monotonic()
    r = run_cli("--max-memory", "0.2", "draw", doc, "-o", tmp_path / "x.vdb", "--report", tmp_path / "r.json")
    seconds = time.monotonic() - start
    assert r.returncode == 2 and len(r.stderr_lines) == 1, r
    line = r.stderr_lines[0]
    assert line.startswith("pencilvox: this drawing needs about ") and " at its peak (paper " in line, r
    assert "pigment " in line and "export " in line, r
    assert "more than --max-memory 204.8 MiB; use a larger voxel size, a smaller sheet, or raise --max-memory" \
        in line, r
    assert listing(tmp_path) == before  # no canvas, no report, no temporary
    # Before any work: no paper was made (drawing this takes some 3 s and 310 MiB).
    assert r.max_rss_kb < 200 * 1024 and seconds < 2.5, (r.max_rss_kb, seconds)
    # The same drawing under a limit above its estimate is drawn.
    r = run_cli("-q", "--max-memory", "2", "draw", doc, "-o", tmp_path / "x.vdb")
    assert r.returncode == 0, r


def test_the_a4_drawing_is_refused_under_a_lower_limit_not_killed(cli, tmp_path):
    """Issue 13's A4 sheet at 0.04 mm with 20,000 strokes (once OOM-killed at
    22.8 GiB) is estimated within its 8 GiB budget (scripts/bench-scaling.py
    --series a4 measures the real peak), and refused at once under a lower
    --max-memory."""
    doc = tmp_path / "a4.json"
    doc.write_text(json.dumps(hatch_document(5250, 7425, 20000, 80, 0.4, voxel_size_mm=0.04)))
    start = time.monotonic()
    r = run_cli("--max-memory", "3", "draw", doc, "-o", tmp_path / "a4.vdb", timeout=30)
    assert r.returncode == 2 and len(r.stderr_lines) == 1, r
    assert "GiB at its peak" in r.stderr and "more than --max-memory 3 GiB" in r.stderr, r
    estimate = float(r.stderr.split("needs about ")[1].split(" GiB")[0])
    assert 3 < estimate <= 8, r
    assert time.monotonic() - start < 10 and r.max_rss_kb < 400 * 1024, r
    assert not (tmp_path / "a4.vdb").exists()
