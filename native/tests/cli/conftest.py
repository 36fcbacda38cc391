# SPDX-License-Identifier: GPL-3.0-or-later
"""Shared helpers for the tests that drive the real `pencilvox` binary.

PENCILVOX_CLI names the binary (default build/native/cli/pencilvox) and
PENCILVOX_MODULE_DIR the folder of the _pencilvox module (default
build/native/python); ctest sets both (test `cli_contract`).
"""
import os
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
CLI = Path(os.environ.get("PENCILVOX_CLI", ROOT / "build" / "native" / "cli" / "pencilvox"))
MODULE_DIR = Path(os.environ.get("PENCILVOX_MODULE_DIR", ROOT / "build" / "native" / "python"))
sys.path.insert(0, str(MODULE_DIR))


class Run:
    def __init__(self, returncode, stdout, stderr, max_rss_kb):
        self.returncode, self.stdout, self.stderr, self.max_rss_kb = returncode, stdout, stderr, max_rss_kb

    @property
    def stderr_lines(self):
        return self.stderr.splitlines()

    def __repr__(self):
        return "exit %d, stdout %r, stderr %r" % (self.returncode, self.stdout[-500:], self.stderr[-2000:])


# Runs argv[2:] as a child of this small process and writes the child's peak
# RSS (KB) to argv[1]. Linux counts a child's memory before its exec in its
# peak, and a child of pytest starts as a copy of pytest (hundreds of MB once
# earlier tests have loaded canvases), so the CLI is started from here.
_PEAK_WRAPPER = (
    "import os, sys\n"
    "pid = os.fork()\n"
    "if pid == 0:\n"
    "    os.execv(sys.argv[2], sys.argv[2:])\n"
    "_, status, usage = os.wait4(pid, 0)\n"
    "open(sys.argv[1], 'w').write(str(usage.ru_maxrss))\n"
    "code = os.waitstatus_to_exitcode(status)\n"
    "if code < 0:\n"
    "    os.kill(os.getpid(), -code)  # die of the child's signal\n"
    "sys.exit(code)\n")


def run_cli(*args, cwd=None, timeout=60):
    """Runs pencilvox with `args`; returns its exit code, output and peak RSS (KB)."""
    with tempfile.TemporaryFile() as out, tempfile.TemporaryFile() as err, \
            tempfile.NamedTemporaryFile("r", suffix=".rss") as rss:
        proc = subprocess.Popen([sys.executable, "-c", _PEAK_WRAPPER, rss.name, str(CLI), *map(str, args)],
                                stdout=out, stderr=err, cwd=cwd)
        try:
            code = proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            raise
        out.seek(0)
        err.seek(0)
        peak = rss.read().strip()
        return Run(code, out.read().decode(errors="replace"),
                   err.read().decode(errors="replace"), int(peak) if peak else 0)


def listing(folder):
    """Every path under `folder`, relative, for before/after comparisons."""
    folder = Path(folder)
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


@pytest.fixture(scope="session")
def cli():
    if not CLI.exists():
        pytest.fail("pencilvox binary not found at %s (build it, or set PENCILVOX_CLI)" % CLI)
    return CLI


@pytest.fixture(scope="session")
def small_canvas(cli, tmp_path_factory):
    """A valid 16 x 12 canvas of the small preset (the fuzz corpus' recipe)."""
    path = tmp_path_factory.mktemp("canvas") / "small.vdb"
    r = run_cli("-q", "paper", "--preset", "small", "--size", "16x12", "-o", path)
    assert r.returncode == 0, r
    return path


# --- .vdb files with pyopenvdb ----------------------------------------------

INT_KEYS = ("pencilvox_size_x", "pencilvox_size_y", "pencilvox_size_z", "pencilvox_paper_depth",
            "pencilvox_applied_operations")
FLOAT_KEYS = ("pencilvox_voxel_size_mm", "pencilvox_solid_threshold")
_HEADER = 57  # magic, file version, library versions, grid-offsets flag, UUID
_PAD = 64


def _metadata_entries(data, pos):
    def u32():
        nonlocal pos
        v = struct.unpack_from("<I", data, pos)[0]
        pos += 4
        return v

    def string():
        nonlocal pos
        n = u32()
        v = bytes(data[pos:pos + n])
        pos += n
        return v

    entries = []
    for _ in range(u32()):
        name, typ = string(), string()
        n = u32()
        entries.append([name.decode(), typ.decode(), bytes(data[pos:pos + n])])
        pos += n
    return entries, pos


def _metadata_block(entries):
    block = struct.pack("<I", len(entries))
    for name, typ, value in entries:
        for text in (name.encode(), typ.encode()):
            block += struct.pack("<I", len(text)) + text
        block += struct.pack("<I", len(value)) + value
    return block


def write_canvas(path, grids, metadata):
    """Writes grids and file metadata with pyopenvdb, as a Pencilvox canvas.

    pyopenvdb stores Python ints as int32 and floats as double, where
    docs/FILE_FORMAT.md has int64 and float: those entries are rewritten in
    place. Grid offsets in the file are absolute, so the metadata block keeps
    its size: spaces padded onto the document string (JSON ignores them) make
    up the difference."""
    import pyopenvdb as vdb
    metadata = dict(metadata)
    metadata["pencilvox_document"] = metadata["pencilvox_document"] + " " * _PAD
    vdb.write(str(path), grids=grids, metadata=metadata)
    data = bytearray(Path(path).read_bytes())
    entries, end = _metadata_entries(data, _HEADER)
    for e in entries:
        if e[0] in INT_KEYS and e[1] == "int32":
            e[1], e[2] = "int64", struct.pack("<q", struct.unpack("<i", e[2])[0])
        elif e[0] in FLOAT_KEYS and e[1] == "double":
            e[1], e[2] = "float", struct.pack("<f", struct.unpack("<d", e[2])[0])
    grow = len(_metadata_block(entries)) - (end - _HEADER)
    for e in entries:
        if e[0] == "pencilvox_document":
            assert e[2].endswith(b" " * _PAD) and grow <= _PAD
            e[2] = e[2][:len(e[2]) - grow] if grow > 0 else e[2] + b" " * -grow
    block = _metadata_block(entries)
    assert len(block) == end - _HEADER
    data[_HEADER:end] = block
    Path(path).write_bytes(bytes(data))
