# SPDX-License-Identifier: GPL-3.0-or-later
"""Bake jobs against the real solver module (PENCILVOX_MODULE_DIR, else
build/native/python); skipped only when the module is not built."""
import json
import os
import sys
import time

import pytest

from conftest import REPO
from pencilvox.core import bake_job as bj
from pencilvox.core import drawing_doc as dd

sys.path.insert(0, os.environ.get("PENCILVOX_MODULE_DIR", os.path.join(REPO, "build", "native", "python")))
pv = pytest.importorskip("_pencilvox")
np = pytest.importorskip("numpy")

PAPER = dd.paper_dict("small", (96, 64), 5, 0.02)
PENCILS = {"Red": dd.pencil_dict(color=(0.75, 0.15, 0.17), hardness=0.3),
           "Blue": dd.pencil_dict(pigment="french_ultramarine")}


def _ops(n, pencil="Red", y0=6):
    return [{"tool": "pencil", "pencil": pencil, "width": 6, "pressure": 0.7,
             "points": [[4, y0 + 3 * i, 0.9], [90, y0 + 2 + 3 * i, 0.4]]} for i in range(n)]


def _run(plan, cache):
    job = bj.BakeJob(pv, plan, str(cache))
    job.start()
    assert job.wait(120)
    assert job.error is None and not job.cancelled, job.error
    return job


def _same(a, b):
    assert a.size == b.size
    assert np.array_equal(a.pulp, b.pulp) and np.array_equal(a.talc, b.talc)
    assert np.array_equal(a.pigment(), b.pigment())
    assert np.array_equal(a.pigment_k(), b.pigment_k()) and np.array_equal(a.pigment_s(), b.pigment_s())


@pytest.fixture(autouse=True)
def _no_cached_canvases():
    bj.forget_canvas()
    yield
    bj.forget_canvas()


def test_incremental_bakes_equal_a_full_bake(tmp_path):
    first = dd.build_document(PAPER, 9, PENCILS, _ops(4))
    job = _run(dd.plan_bake(None, first), tmp_path)
    assert job.paper_rewritten and os.path.isfile(job.canvas_path) and os.path.isfile(job.pigment_path)
    assert not bj.is_dirty(job.canvas_path)
    canvas_mtime = os.path.getmtime(job.canvas_path)
    second = dd.build_document(PAPER, 9, PENCILS, _ops(4) + _ops(3, "Blue", 30))
    plan = dd.plan_bake(bj.baked_document(pv, str(tmp_path)), second)
    assert plan.kind == "continue" and plan.new_operations == 3
    job = _run(plan, tmp_path)
    assert not job.paper_rewritten
    # Incremental bakes rewrite only pigment.vdb; canvas.vdb waits for a flush (.blend save).
    assert os.path.getmtime(job.canvas_path) == canvas_mtime and bj.is_dirty(job.canvas_path)
    full2 = pv.draw(dd.dumps(second))
    _same(bj.cached_canvas(job.canvas_path), full2)
    assert bj.flush_canvases(pv) == [os.path.abspath(job.canvas_path)]
    assert not bj.is_dirty(job.canvas_path)
    _same(pv.read_vdb(job.canvas_path), full2)
    # A third bake after a restart: the canvas comes from canvas.vdb.
    bj.forget_canvas()
    third = dd.build_document(PAPER, 9, PENCILS, _ops(4) + _ops(3, "Blue", 30) + _ops(2, "Red", 50))
    plan = dd.plan_bake(bj.baked_document(pv, str(tmp_path)), third)
    assert plan.kind == "continue" and plan.new_operations == 2
    bj.forget_canvas()
    _run(plan, tmp_path)
    inc = bj.cached_canvas(job.canvas_path)
    full = pv.draw(dd.dumps(third))
    _same(inc, full)
    assert full.total_pigment() > 0
    assert json.loads(inc.document)["operations"] == dd.normalized(third)["operations"]
    assert dd.plan_bake(json.loads(inc.document), third).kind == "none"
    # A restart without a flush: canvas.vdb is behind, the bake continues from it.
    bj.forget_canvas()
    plan = dd.plan_bake(bj.baked_document(pv, str(tmp_path)), third)
    assert plan.kind == "continue" and plan.new_operations == 2
    bj.forget_canvas()
    _run(plan, tmp_path)
    _same(bj.cached_canvas(job.canvas_path), full)


def test_cancel_keeps_the_previous_result(tmp_path):
    first = dd.build_document(PAPER, 3, PENCILS, _ops(2))
    _run(dd.plan_bake(None, first), tmp_path)
    canvas = os.path.join(str(tmp_path), bj.CANVAS_FILE)
    before = (os.path.getmtime(canvas), os.path.getsize(canvas))
    long_doc = dd.build_document(PAPER, 3, PENCILS, _ops(2) + _ops(20, "Blue", 4) * 200)
    plan = dd.plan_bake(bj.baked_document(pv, str(tmp_path)), long_doc)
    assert plan.kind == "continue" and plan.new_operations == 4000
    job = bj.BakeJob(pv, plan, str(tmp_path))
    job.start()
    deadline = time.monotonic() + 60
    while job.progress.fraction <= 0.0 and job.is_alive() and time.monotonic() < deadline:
        time.sleep(0.005)
    job.cancel()
    assert job.wait(60)
    assert job.cancelled and job.stage == "cancelled" and job.error is None
    assert (os.path.getmtime(canvas), os.path.getsize(canvas)) == before
    assert not [f for f in os.listdir(str(tmp_path)) if f not in (bj.CANVAS_FILE, bj.PIGMENT_FILE)]
    assert bj.cached_canvas(canvas) is None          # the half-continued canvas is gone
    assert json.loads(pv.read_vdb(canvas).document)["operations"] == dd.normalized(first)["operations"]


def test_after_a_restart_the_canvas_is_drawn_again_on_the_bakes_thread_and_esc_stops_it(tmp_path):
    """canvas.vdb (format 3) holds the render grids and the document: planning
    reads only its metadata, and the bake draws the document again on its
    thread, followed by the progress and stopped by cancel()."""
    strokes = _ops(20, "Blue", 4) * 600   # 12,000 strokes: about 2 s to draw again
    _run(dd.plan_bake(None, dd.build_document(PAPER, 3, PENCILS, strokes)), tmp_path)
    canvas = os.path.join(str(tmp_path), bj.CANVAS_FILE)
    before = (os.path.getmtime(canvas), os.path.getsize(canvas))
    bj.forget_canvas()
    more = dd.build_document(PAPER, 3, PENCILS, strokes + _ops(1, "Red", 50))
    plan = dd.plan_bake(bj.baked_document(pv, str(tmp_path)), more)
    assert bj.cached_canvas(os.path.join(str(tmp_path), bj.CANVAS_FILE)) is None   # no canvas read to plan
    assert plan.kind == "continue" and plan.new_operations == 1
    job = bj.BakeJob(pv, plan, str(tmp_path))
    job.start()
    deadline = time.monotonic() + 60
    while not (job.stage == "reading" and job.progress.fraction > 0.0) and job.is_alive() \
            and time.monotonic() < deadline:
        time.sleep(0.005)
    assert job.stage == "reading", job.stage
    job.cancel()
    assert job.wait(60)
    assert job.cancelled and job.error is None
    assert (os.path.getmtime(canvas), os.path.getsize(canvas)) == before
    # Not cancelled, it continues to the voxels of drawing it in one go.
    job = _run(dd.plan_bake(bj.baked_document(pv, str(tmp_path)), more), tmp_path)
    _same(bj.cached_canvas(job.canvas_path), pv.draw(dd.dumps(more)))


def test_errors_are_messages_not_crashes(tmp_path):
    bad = dd.build_document(PAPER, 3, PENCILS, _ops(1))
    bad["operations"][0]["width"] = -3
    job = bj.BakeJob(pv, dd.plan_bake(None, bad), str(tmp_path))
    job.run()
    assert job.stage == "failed" and "operations[0].width" in job.error
    assert not os.path.exists(os.path.join(str(tmp_path), bj.CANVAS_FILE))


def test_status_lines(tmp_path):
    doc = dd.build_document(PAPER, 3, PENCILS, _ops(3))
    job = bj.BakeJob(pv, dd.plan_bake(None, doc), str(tmp_path))
    job.stage = "strokes"
    stage, fraction, line = job.status()
    assert stage == "strokes" and line == "stroke 0 / 3" and 0.0 <= fraction <= 1.0


def test_preview_binding(tmp_path):
    doc = dd.build_document(PAPER, 3, PENCILS, _ops(6))
    d = pv.draw(dd.dumps(doc))
    img = pv.preview(d)
    assert img.shape == (64, 96, 3) and img.dtype == np.float32
    # Red pencil darkens green and blue in the drawn band; bare paper is light.
    drawn = img[64 - 1 - np.arange(8, 20)][:, 20:80]
    bare = img[64 - 1 - np.arange(40, 60)][:, 20:80]
    assert drawn[..., 1].mean() < bare[..., 1].mean() - 0.05
    assert bare.mean() > 0.5
    big = pv.preview(d, width=192, height=128)
    assert big.shape == (128, 192, 3)
    with pytest.raises(ValueError):
        pv.preview(d, paper="plaid")
