# SPDX-License-Identifier: GPL-3.0-or-later
"""A run that dies or is refused leaves the previous output intact (ARCHITECTURE 9).

Writers write `<name>.tmp-<pid>` and rename it over the target. A process
killed with SIGKILL cannot clean up: its temporary file stays behind (named
by its pid), but the target is either the old file or the new one, whole.
"""
import re
import json
import os
import signal
import subprocess
import time

import numpy as np
import pytest

from conftest import CLI, listing, run_cli


def grids_of(path):
    """The voxels of a canvas, through the _pencilvox module."""
    import _pencilvox
    d = _pencilvox.read_vdb(str(path))
    return {"pulp": np.array(d.pulp), "talc": np.array(d.talc), "height": np.array(d.height),
            "pigment": d.pigment(), "pigment_k": d.pigment_k()}


def info_of(path):
    r = run_cli("info", "--json", path)
    assert r.returncode == 0, r
    j = json.loads(r.stdout)
    j.pop("file")
    return j


@pytest.fixture
def previous(cli, tmp_path):
    """An existing, valid out.vdb (small preset, seed 5) and what it holds."""
    out = tmp_path / "out.vdb"
    r = run_cli("-q", "paper", "--preset", "small", "--seed", "5", "-o", out)
    assert r.returncode == 0, r
    return out, info_of(out), grids_of(out)


def expect_intact(out, info, grids):
    assert info_of(out) == info
    now = grids_of(out)
    for name, array in grids.items():
        assert np.array_equal(now[name], array), name


def kill_when(proc, ready, timeout=60):
    deadline = time.monotonic() + timeout
    while not ready():
        assert proc.poll() is None, "pencilvox ended (exit %s) before it could be killed" % proc.returncode
        assert time.monotonic() < deadline, "timed out waiting to kill pencilvox"
        time.sleep(0.01)
    proc.send_signal(signal.SIGKILL)
    assert proc.wait(timeout=30) == -signal.SIGKILL


def start_table1_1(out):
    # table1-1 takes ~1.5 s to generate and ~2 s to write (2048 x 1536 x 6).
    return subprocess.Popen([str(CLI), "-q", "paper", "--preset", "table1-1", "-o", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def test_killed_while_generating_leaves_the_previous_file_and_nothing_else(previous):
    out, info, grids = previous
    before = listing(out.parent)
    proc = start_table1_1(out)
    started = time.monotonic()
    kill_when(proc, lambda: time.monotonic() - started > 0.5)
    expect_intact(out, info, grids)
    assert listing(out.parent) == before  # nothing was being written yet


def test_killed_while_writing_leaves_the_previous_file_whole(previous):
    out, info, grids = previous
    before = listing(out.parent)
    proc = start_table1_1(out)
    temporary = out.parent / ("%s.tmp-%d" % (out.name, proc.pid))
    def writing():  # the temporary file has some bytes: the write is under way
        try:
            return temporary.stat().st_size > 0
        except FileNotFoundError:
            return False
    kill_when(proc, writing)
    expect_intact(out, info, grids)
    # SIGKILL gives no chance to clean up: the only thing left is the killed
    # process's own temporary file (nothing else, and never the target).
    left = sorted(set(listing(out.parent)) - set(before))
    assert left in ([], [temporary.name]), left


def test_a_later_run_replaces_the_file_whole_despite_a_stale_temporary(previous):
    out, info, grids = previous
    stale = out.parent / (out.name + ".tmp-999999")
    stale.write_bytes(b"half a file from a run that was killed")
    r = run_cli("-q", "paper", "--preset", "small", "--seed", "6", "-o", out)
    assert r.returncode == 0, r
    assert info_of(out)["seed"] == 6
    assert stale.exists()  # another run's leftover is not this run's to remove (see the report)


def test_refused_run_leaves_the_previous_file_intact(previous):
    out, info, grids = previous
    doc = out.parent / "bad.json"
    doc.write_text('{"format": "pencilvox.drawing/1", "operations": [{"tool": "brush"}]}')
    before = listing(out.parent)
    r = run_cli("-q", "draw", doc, "-o", out)
    assert r.returncode == 2 and len(r.stderr_lines) == 1, r
    expect_intact(out, info, grids)
    assert listing(out.parent) == before


def test_max_memory_refuses_a_canvas_with_the_size_it_needs(cli, tmp_path):
    # The small preset (256 x 192 x 6): a paper of 0.9 MiB (3 bytes a voxel),
    # its export, and the process itself (its libraries, ~130 MB) make a peak
    # of some 130 MB.
    r = run_cli("--max-memory", "0.1", "paper", "--preset", "small", "-o", tmp_path / "x.vdb")
    assert r.returncode == 2 and len(r.stderr_lines) == 1, r
    assert re.fullmatch(r"pencilvox: this drawing needs about 1\d\d\.\d MiB at its peak \(paper 0\.9 MiB, "
                        r"export \d+\.\d MiB, process 1\d\d\.\d MiB\), more than --max-memory 102\.4 MiB; use a "
                        r"larger voxel size, a smaller sheet, or raise --max-memory", r.stderr_lines[0]), r
    assert listing(tmp_path) == []
    r = run_cli("--max-memory", "0.5", "paper", "--preset", "small", "-o", tmp_path / "x.vdb")
    assert r.returncode == 0, r
    assert listing(tmp_path) == ["x.vdb"]


def test_max_memory_applies_to_canvases_read_back(cli, tmp_path, small_canvas):
    doc = tmp_path / "doc.json"
    doc.write_text('{"format": "pencilvox.drawing/1"}')
    r = run_cli("-q", "--max-memory", "0.000003", "draw", doc, "--from", small_canvas, "-o", tmp_path / "y.vdb")
    assert r.returncode == 2, r
    # The canvas is its document drawn again (format 3): that drawing is refused, by the guard's one line.
    assert len(r.stderr_lines) == 1 and "more than --max-memory 3.1 KiB" in r.stderr, r
    assert not (tmp_path / "y.vdb").exists()
    # `info` reads the canvas exactly too, under the same guard.
    r = run_cli("-q", "--max-memory", "0.000003", "info", small_canvas)
    assert r.returncode == 2 and len(r.stderr_lines) == 1 and "more than --max-memory 3.1 KiB" in r.stderr, r
