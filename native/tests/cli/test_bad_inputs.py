# SPDX-License-Identifier: GPL-3.0-or-later
"""A catalogue of bad inputs, each run through the real CLI (ARCHITECTURE 9).

Every case must end with exit code 2, exactly one line on stderr that starts
with "pencilvox: " and names the problem (the `expect` text), and nothing new
in the output folder: no output file, no `*.tmp-<pid>` left behind.
"""
import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from conftest import listing, run_cli, write_canvas

DOC = {"format": "pencilvox.drawing/1", "seed": 3, "paper": {"preset": "small", "size": [32, 24]},
       "pencils": {"red": {"color": "#c0282d", "hardness": 0.4}}}


def doc(**changes):
    """The valid DOC with top-level fields changed (None removes one)."""
    d = json.loads(json.dumps(DOC))
    for k, v in changes.items():
        if v is None:
            d.pop(k, None)
        else:
            d[k] = v
    return json.dumps(d)


def paper(**fields):
    return doc(paper={"preset": "small", "size": [32, 24], **fields})


def stroke(**fields):
    op = {"tool": "pencil", "pencil": "red", "points": [[6, 6], [26, 18]]}
    op.update(fields)
    return doc(operations=[op])


# Documents: `draw <in>/doc.json -o <out>/x.vdb`. (name, document text, expected message part)
DOCUMENTS = [
    ("empty file", "", "invalid JSON"),
    ("truncated JSON", '{"format": "pencilvox.drawing/1", "paper": {"preset": "sm', "invalid JSON"),
    ("truncated after a key", '{"format": "pencilvox.drawing/1", "seed":', "invalid JSON"),
    ("trailing comma", '{"format": "pencilvox.drawing/1",}', "invalid JSON"),
    ("garbage after the object", '{"format": "pencilvox.drawing/1"} extra', "invalid JSON"),
    ("binary bytes", "\x00\x01\x02\xff", "invalid JSON"),
    ("single quotes", "{'format': 'pencilvox.drawing/1'}", "invalid JSON"),
    ("not an object", "[1, 2, 3]", "document: must be an object"),
    ("a bare string", '"pencilvox.drawing/1"', "document: must be an object"),
    ("duplicate key", '{"format": "pencilvox.drawing/1", "seed": 1, "seed": 2}', "duplicate key 'seed'"),
    ("no format", doc(format=None), "format: required"),
    ("newer format version", doc(format="pencilvox.drawing/2"), "newer Pencilvox"),
    ("much newer format version", doc(format="pencilvox.drawing/99999999"), "newer Pencilvox"),
    ("unknown format", doc(format="svg"), "format: must be 'pencilvox.drawing/1'"),
    ("format of the wrong type", doc(format=1), "format: must be a string"),
    ("unknown top-level field", doc(colour="red"), "unknown field 'colour'"),
    # Wrong types.
    ("seed as a string", doc(seed="7"), "seed: must be an integer, got a string"),
    ("seed as a fraction", doc(seed=1.5), "seed: must be an integer, got 1.5"),
    ("seed negative", doc(seed=-1), "seed: must be in"),
    ("seed too big", doc(seed=2 ** 63), "seed: must be in"),
    ("paper as a list", doc(paper=[1]), "paper: must be an object"),
    ("size as a string", paper(size="big"), "paper.size: must be an array of 2 numbers"),
    ("size with one number", paper(size=[32]), "paper.size: must be an array of 2 numbers, got 1 items"),
    ("size with booleans", paper(size=[True, 3]), "paper.size[0]: must be a number, got a boolean"),
    ("depth as null", paper(depth=None), "paper.depth: must be an integer, got null"),
    ("unknown preset", paper(preset="cardboard"), "paper.preset"),
    ("pulp as a number", paper(pulp=3), "paper.pulp: must be an object"),
    ("pencils as a list", doc(pencils=["red"]), "pencils: must be an object"),
    ("pencil colour as a number", doc(pencils={"red": {"color": 12}}), "pencils.red.color: must be a string"),
    ("pencil colour malformed", doc(pencils={"red": {"color": "#12345"}}), "must be \"#rrggbb\""),
    ("pencil with two colours", doc(pencils={"red": {"color": "#c0282d", "pigment": "quinacridone_rose"}}),
     "give exactly one of"),
    ("unknown pigment", doc(pencils={"red": {"pigment": "unobtainium"}}), "unknown pigment 'unobtainium'"),
    ("hardness as a string", doc(pencils={"red": {"color": "#c0282d", "hardness": "soft"}}),
     "pencils.red.hardness: must be a number, got a string"),
    ("operations as an object", doc(operations={"tool": "pencil"}), "operations: must be an array"),
    ("operation as a string", doc(operations=["pencil"]), "operations[0]: must be an object"),
    ("width as a boolean", stroke(width=True), "operations[0].width: must be a number, got a boolean"),
    ("points as a string", stroke(points="none"), "operations[0].points: must be an array"),
    ("a point as a number", stroke(points=[[1, 2], 3]), "operations[0].points[1]: must be [x, y]"),
    ("a point with four numbers", stroke(points=[[1, 2, 0.5, 1], [3, 4]]), "operations[0].points[0]"),
    ("a coordinate as a string", stroke(points=[[1, "2"], [3, 4]]), "operations[0].points[0][1]: must be a number"),
    # Negative and huge sizes.
    ("negative size", paper(size=[-5, 24]), "paper.size[0]: must be in [1, 32768], got -5"),
    ("zero size", paper(size=[32, 0]), "paper.size[1]: must be in [1, 32768], got 0"),
    ("huge size", paper(size=[40000, 24]), "paper.size[0]: must be in [1, 32768], got 40000"),
    ("size beyond int64", paper(size=[2 ** 70, 24]), "paper.size[0]"),
    ("depth zero", paper(depth=0), "paper.depth: must be in [1, 255], got 0"),
    ("depth huge", paper(depth=100000), "paper.depth: must be in [1, 255]"),
    ("negative fibre count", paper(pulp={"count": -5}), "paper.pulp.count: must be in [0, 100000000], got -5"),
    ("huge fibre count", paper(pulp={"count": 10 ** 12}), "paper.pulp.count"),
    ("negative width", stroke(width=-8), "operations[0].width: must be in (0, 512], got -8"),
    ("zero width", stroke(width=0), "operations[0].width: must be in (0, 512], got 0"),
    ("pressure above one", stroke(pressure=2), "operations[0].pressure: must be in [0, 1], got 2"),
    ("point pressure negative", stroke(points=[[1, 2, -0.5], [3, 4]]), "operations[0].points[0][2]"),
    # NaN and infinity: not JSON, and too large numbers are refused too.
    ("NaN token", '{"format": "pencilvox.drawing/1", "seed": NaN}', "invalid JSON"),
    ("Infinity token", '{"format": "pencilvox.drawing/1", "paper": {"voxel_size_mm": Infinity}}', "invalid JSON"),
    ("-Infinity token", '{"format": "pencilvox.drawing/1", "paper": {"voxel_size_mm": -Infinity}}',
     "invalid JSON"),
    ("number overflowing to infinity", '{"format": "pencilvox.drawing/1", "paper": {"voxel_size_mm": 1e999}}',
     "document:"),
    ("NaN in a point", stroke().replace("[[6, 6], [26, 18]]", "[[NaN, 6], [26, 18]]"), "invalid JSON"),
    # Strokes.
    ("empty stroke", stroke(points=[]), "operations[0].points: a stroke needs at least 1 point, got 0"),
    # (a one-point pencil stroke is a tap, a dot: test_pencil.cpp)
    ("one-point water stroke", doc(operations=[{"tool": "water", "points": [[5, 5]]}]),
     "operations[0].points: a stroke needs at least 2 points, got 1"),
    ("stroke with no points field", stroke(points=None).replace(', "points": null', ""), "missing field 'points'"),
    ("stroke far outside the sheet", stroke(points=[[1e7, 5], [1e7 + 10, 5]]),
     "operations[0].points[0][0]: must be in [-1000000, 1000000], got 10000000"),
    ("stroke with a huge negative coordinate", stroke(points=[[5, -1e300], [6, 5]]), "operations[0].points[0][1]"),
    ("unknown pencil", stroke(pencil="blue"), "operations[0].pencil: unknown pencil 'blue' (defined: red)"),
    ("pencil missing", stroke(pencil=None).replace('"pencil": null, ', ""), "missing field 'pencil'"),
    ("no pencils defined", doc(pencils=None, operations=[{"tool": "pencil", "pencil": "red",
                                                          "points": [[1, 1], [5, 5]]}]), "defined: none"),
    ("misspelt field", stroke(presure=0.5), "operations[0]: unknown field 'presure'"),
    ("unknown tool", doc(operations=[{"tool": "brush"}]), "operations[0].tool: unknown tool 'brush'"),
    ("water stroke without points", doc(operations=[{"tool": "water", "width": 30}]),
     "operations[0]: missing field 'points'"),
    ("water out of range", doc(operations=[{"tool": "water", "water": 2, "points": [[0, 0], [5, 5]]}]),
     "operations[0].water: must be in [0, 1], got 2"),
    ("tool missing", doc(operations=[{"pencil": "red"}]), "operations[0]: missing field 'tool'"),
    ("tool as a number", doc(operations=[{"tool": 3}]), "operations[0].tool: must be a string"),
    # The eraser.
    ("eraser without axes", doc(operations=[{"tool": "eraser", "center": [5, 5]}]),
     "operations[0]: missing field 'axes'"),
    ("eraser with centre and points", doc(operations=[{"tool": "eraser", "center": [5, 5], "points": [[1, 1], [2, 2]],
                                                       "axes": [4, 3]}]), "operations[0]: give either 'center'"),
    ("eraser with negative axes", doc(operations=[{"tool": "eraser", "center": [5, 5], "axes": [-4, 3]}]),
     "operations[0].axes[0]: must be in (0, 4096], got -4"),
    ("eraser pats too dense", doc(operations=[{"tool": "eraser", "points": [[0, 0], [1e6, 0]], "axes": [4, 3],
                                               "spacing": 0.001}]), "more than 100000 pats"),
    ("eraser centre far off", doc(operations=[{"tool": "eraser", "center": [5e6, 5], "axes": [4, 3]}]),
     "operations[0].center[0]: must be in [-1000000, 1000000]"),
    ("second operation bad", doc(operations=[{"tool": "pencil", "pencil": "red", "points": [[1, 1], [5, 5]]},
                                             {"tool": "pencil", "pencil": "red", "points": [[1]]}]),
     "operations[1].points"),
]


@pytest.fixture
def dirs(tmp_path):
    inputs, out = tmp_path / "in", tmp_path / "out"
    inputs.mkdir()
    out.mkdir()
    (out / "keep.txt").write_text("an existing file")
    return inputs, out


def check_refused(r, out, before, expect):
    assert r.returncode == 2, r
    lines = r.stderr_lines
    assert len(lines) == 1, "expected one line on stderr: %r" % r
    assert lines[0].startswith("pencilvox: "), r
    assert expect in lines[0], "expected %r in %r" % (expect, lines[0])
    assert len(lines[0]) < 1000, "an error line this long is not readable: %r" % lines[0][:300]
    assert listing(out) == before, "the output folder changed: %r -> %r" % (before, listing(out))


def run_batch(jobs, workers=3):
    """Runs CLI command lines side by side (each launch costs ~0.3 s of
    dynamic loading, most of this file's time): {key: Run}."""
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {key: pool.submit(run_cli, *args) for key, args in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


class Case:
    """One prepared case: its output folder, its listing before, its run."""
    def __init__(self, out, args):
        self.out, self.args = out, args
        self.before = listing(out)
        self.run = None


def prepare(tmp, name):
    folder = tmp / name.replace(" ", "_").replace("/", "_")
    inputs, out = folder / "in", folder / "out"
    inputs.mkdir(parents=True)
    out.mkdir()
    (out / "keep.txt").write_text("an existing file")
    return inputs, out


@pytest.fixture(scope="module")
def document_runs(cli, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("documents")
    cases = {}
    for name, text, _ in DOCUMENTS:
        inputs, out = prepare(tmp, name)
        (inputs / "doc.json").write_bytes(text.encode("latin-1") if "\xff" in text else text.encode())
        cases[name] = Case(out, ["-q", "draw", inputs / "doc.json", "-o", out / "x.vdb", "--report", out / "r.json"])
    for name, r in run_batch({n: c.args for n, c in cases.items()}).items():
        cases[name].run = r
    return cases


@pytest.mark.parametrize("name,text,expect", DOCUMENTS, ids=[c[0] for c in DOCUMENTS])
def test_bad_document_is_refused(document_runs, name, text, expect):
    c = document_runs[name]
    check_refused(c.run, c.out, c.before, expect)


def test_the_catalogue_documents_differ_from_a_valid_one(cli, dirs):
    """The base document is valid: the cases fail for their change alone."""
    inputs, out = dirs
    (inputs / "doc.json").write_text(stroke())
    r = run_cli("-q", "draw", inputs / "doc.json", "-o", out / "x.vdb")
    assert r.returncode == 0 and r.stderr == "", r
    assert (out / "x.vdb").exists()


def test_a_sheet_too_big_for_memory_is_refused_before_allocating(cli, dirs):
    inputs, out = dirs
    (inputs / "doc.json").write_text(paper(size=[30000, 30000], depth=200))
    before = listing(out)
    r = run_cli("-q", "draw", inputs / "doc.json", "-o", out / "x.vdb")
    # 30000 x 30000 columns x (3 bytes x 200 layers + 2 bytes): paper 504.6 GiB, and the
    # generator's scratch (the export streams its leaves: less).
    check_refused(r, out, before, "this drawing needs about ")
    assert "(paper 504.6, scratch " in r.stderr and "--max-memory 16 GiB" in r.stderr, r
    assert r.max_rss_kb < 200 * 1024, "refused, yet it used %d KB" % r.max_rss_kb
    r = run_cli("-q", "paper", "--size", "30000x30000", "--depth", "200", "-o", out / "x.vdb")
    check_refused(r, out, before, "(paper 504.6, scratch ")
    assert r.max_rss_kb < 200 * 1024


# Files and folders as inputs and outputs.
def test_document_that_is_a_folder(cli, dirs):
    inputs, out = dirs
    before = listing(out)
    check_refused(run_cli("-q", "draw", inputs, "-o", out / "x.vdb"), out, before, "is a folder")


def test_document_that_does_not_exist(cli, dirs):
    inputs, out = dirs
    before = listing(out)
    check_refused(run_cli("-q", "draw", inputs / "none.json", "-o", out / "x.vdb"), out, before, "cannot open")


@pytest.mark.parametrize("flag", ["-o", "--report", "--pigment-output"])
def test_output_in_a_missing_folder(cli, dirs, flag):
    inputs, out = dirs
    (inputs / "doc.json").write_text(stroke())
    before = listing(out)
    args = {"-o": out / "x.vdb"}
    args[flag] = out / "missing" / "sub" / "x.out"
    r = run_cli("-q", "draw", inputs / "doc.json", *[a for kv in args.items() for a in kv])
    check_refused(r, out, before, "does not exist")


def test_output_that_is_a_folder(cli, dirs):
    inputs, out = dirs
    (inputs / "doc.json").write_text(stroke())
    (out / "x.vdb").mkdir()
    before = listing(out)
    check_refused(run_cli("-q", "draw", inputs / "doc.json", "-o", out / "x.vdb"), out, before, "is a folder")
    check_refused(run_cli("-q", "paper", "--preset", "small", "-o", out / "x.vdb"), out, before, "is a folder")


# Command lines.
USAGE = [
    ("unknown subcommand", ["frobnicate"], "subcommand"),
    ("no subcommand", [], "subcommand"),
    ("size without x", ["paper", "--size", "16", "-o", "{out}/x.vdb"], "--size: expected WxH"),
    ("size negative", ["paper", "--size", "-16x12", "-o", "{out}/x.vdb"], ""),
    ("size zero", ["paper", "--size", "0x12", "-o", "{out}/x.vdb"], "--size"),
    ("size huge", ["paper", "--size", "99999999x12", "-o", "{out}/x.vdb"], "--size"),
    ("depth too big", ["paper", "--preset", "small", "--depth", "999", "-o", "{out}/x.vdb"], "paper.depth"),
    ("unknown preset", ["paper", "--preset", "cardboard", "-o", "{out}/x.vdb"], "cardboard"),
    ("negative seed", ["paper", "--preset", "small", "--seed", "-3", "-o", "{out}/x.vdb"], "--seed"),
    ("negative threads", ["--threads", "-1", "paper", "--preset", "small", "-o", "{out}/x.vdb"], "--threads"),
    ("zero max memory", ["--max-memory", "0", "paper", "--preset", "small", "-o", "{out}/x.vdb"], "--max-memory"),
    ("no output", ["paper", "--preset", "small"], "--output"),
]


@pytest.fixture(scope="module")
def usage_runs(cli, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("usage")
    cases = {}
    for name, args, _ in USAGE:
        _, out = prepare(tmp, name)
        cases[name] = Case(out, [a.replace("{out}", str(out)) for a in args])
    for name, r in run_batch({n: c.args for n, c in cases.items()}).items():
        cases[name].run = r
    return cases


@pytest.mark.parametrize("name,args,expect", USAGE, ids=[c[0] for c in USAGE])
def test_bad_command_line_is_refused(usage_runs, name, args, expect):
    c = usage_runs[name]
    check_refused(c.run, c.out, c.before, expect)


# --- .vdb inputs: `info <file>` and `draw <doc> --from <file> -o <out>` ----------

def cut(fraction):
    def make(src, dst):
        data = Path(src).read_bytes()
        dst.write_bytes(data[:int(len(data) * fraction)])
    return make


def cut_to(n):
    def make(src, dst):
        dst.write_bytes(Path(src).read_bytes()[:n])
    return make


def text(content):
    def make(src, dst):
        dst.write_bytes(content)
    return make


def with_pyopenvdb(change):
    """A copy of the canvas re-written with pyopenvdb after change(grids, metadata)."""
    def make(src, dst):
        import pyopenvdb as vdb
        grids, meta = vdb.readAll(str(src))
        grids, meta = change(list(grids), dict(meta))
        write_canvas(dst, grids, meta)
    return make


def drop(name):
    return with_pyopenvdb(lambda g, m: ([x for x in g if x.name != name], m))


def retype(name, grid_class):
    def change(grids, meta):
        import pyopenvdb as vdb
        new = getattr(vdb, grid_class)()
        new.name = name
        new.transform = grids[0].transform
        return [x for x in grids if x.name != name] + [new], meta
    return with_pyopenvdb(change)


def set_meta(**values):
    def change(grids, meta):
        meta.update(values)
        return grids, meta
    return with_pyopenvdb(change)


def set_paper(value):
    def change(grids, meta):
        paper = next(x for x in grids if x.name == "paper")
        paper.getAccessor().setValueOn((3, 2, 1), value)
        return grids, meta
    return with_pyopenvdb(change)


def _grid_with(grids, name, ijk, value):
    """A copy of grid `name` with one more voxel."""
    g = next(x for x in grids if x.name == name).deepCopy()
    g.getAccessor().setValueOn(ijk, value)
    return g


def plain_pyopenvdb(src, dst):
    import pyopenvdb as vdb
    grids, _ = vdb.readAll(str(src))
    vdb.write(str(dst), grids=grids)


def pigment_only(src, dst):
    doc_path = dst.parent / "pigment-doc.json"
    doc_path.write_text(json.dumps({"format": "pencilvox.drawing/1", "paper": {"preset": "small", "size": [16, 12]}}))
    r = run_cli("-q", "draw", doc_path, "-o", dst.parent / "full.vdb", "--pigment-output", dst)
    assert r.returncode == 0, r


VDBS = [
    ("empty file", text(b""), "not a readable OpenVDB file"),
    ("text file", text(b"hello, this is not a canvas\n"), "not a readable OpenVDB file"),
    ("JSON document", text(json.dumps(DOC).encode()), "not a readable OpenVDB file"),
    ("only the magic number", cut_to(8), "not a readable OpenVDB file"),
    ("cut in the header", cut_to(40), "not a readable OpenVDB file"),
    ("cut in the metadata", cut_to(300), ""),
    ("cut at 10 percent", cut(0.10), ""),
    ("cut at half", cut(0.5), "truncated"),
    ("cut at 98 percent", cut(0.98), "truncated"),
    ("one byte short", lambda s, d: d.write_bytes(Path(s).read_bytes()[:-1]), "truncated"),
    ("missing grid paper", drop("paper"), "missing grid 'paper'"),
    ("missing grid pigment_s", drop("pigment_s"), "missing grid 'pigment_s'"),
    ("pigment only file", pigment_only, "missing grid 'paper'"),
    ("paper as a bool grid", retype("paper", "BoolGrid"), "grid 'paper' must be of type float, is bool"),
    ("pigment_k as a float grid", retype("pigment_k", "FloatGrid"), "grid 'pigment_k' must be of type vec3s, is float"),
    ("pigment as a vector grid", retype("pigment", "Vec3SGrid"), "grid 'pigment' must be of type float, is vec3s"),
    ("no Pencilvox metadata", plain_pyopenvdb, "not a Pencilvox canvas"),
    ("newer file format", set_meta(pencilvox_format="pencilvox.vdb/99"), "newer Pencilvox"),
    ("unknown file format", set_meta(pencilvox_format="something/1"), "unknown format 'something/1'"),
    ("document not JSON", set_meta(pencilvox_document="{not json"), "metadata 'pencilvox_document'"),
    ("size claiming 32768 x 32768", set_meta(pencilvox_size_x=32768, pencilvox_size_y=32768),
     "a 32768 x 32768 x 6 canvas needs"),
    ("size zero", set_meta(pencilvox_size_x=0), "metadata 'pencilvox_size_x' must be in [1, 32768], got 0"),
    ("depth above height", set_meta(pencilvox_paper_depth=20), "pencilvox_size_z"),
    ("paper above one", set_paper(2.0), "grid 'paper' has values outside [0, 1]"),
    ("paper NaN", set_paper(float("nan")), "grid 'paper' has values outside [0, 1] or not finite"),
    ("paper infinite", set_paper(float("inf")), "grid 'paper' has values outside [0, 1] or not finite"),
    ("paper outside the canvas", with_pyopenvdb(lambda g, m: ([x for x in g if x.name != "paper"] + [
        _grid_with(g, "paper", (100, 2, 1), 0.5)], m)), "grid 'paper' has voxels in"),
]


# `draw --from` reads canvases with the same function as `info`: a few
# representative cases check its side of the contract (nothing written).
FROM = ["text file", "cut at half", "missing grid paper", "pigment only file", "pigment_k as a float grid",
        "newer file format", "size claiming 32768 x 32768", "paper NaN"]


@pytest.fixture(scope="module")
def canvas_runs(cli, small_canvas, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("canvases")
    cases = {}
    for name, make, _ in VDBS:
        inputs, out = prepare(tmp, name)
        bad = inputs / "bad.vdb"
        make(small_canvas, bad)
        (inputs / "doc.json").write_text(json.dumps({"format": "pencilvox.drawing/1"}))
        cases[("info", name)] = Case(out, ["info", bad])
        if name in FROM:
            cases[("draw --from", name)] = Case(out, ["-q", "draw", inputs / "doc.json", "--from", bad,
                                                      "-o", out / "y.vdb"])
    for key, r in run_batch({k: c.args for k, c in cases.items()}).items():
        cases[key].run = r
    return cases


@pytest.mark.parametrize("name,make,expect", VDBS, ids=[c[0] for c in VDBS])
def test_bad_canvas_is_refused_by_info(canvas_runs, name, make, expect):
    c = canvas_runs[("info", name)]
    check_refused(c.run, c.out, c.before, expect)


@pytest.mark.parametrize("name,make,expect", [c for c in VDBS if c[0] in FROM],
                         ids=[c[0] for c in VDBS if c[0] in FROM])
def test_bad_canvas_is_refused_by_draw_from(canvas_runs, name, make, expect):
    c = canvas_runs[("draw --from", name)]
    check_refused(c.run, c.out, c.before, expect)


def test_canvas_that_is_a_folder(cli, dirs):
    inputs, out = dirs
    before = listing(out)
    check_refused(run_cli("info", inputs), out, before, "is a folder")
    (inputs / "doc.json").write_text(json.dumps({"format": "pencilvox.drawing/1"}))
    check_refused(run_cli("-q", "draw", inputs / "doc.json", "--from", inputs, "-o", out / "y.vdb"), out, before,
                  "is a folder")


def test_canvas_that_does_not_exist(cli, dirs):
    inputs, out = dirs
    before = listing(out)
    check_refused(run_cli("info", inputs / "none.vdb"), out, before, "no such file")


def test_the_pyopenvdb_rewrite_alone_keeps_a_canvas_valid(cli, dirs, small_canvas):
    """with_pyopenvdb cases fail for their change, not for the rewrite."""
    inputs, out = dirs
    same = inputs / "same.vdb"
    with_pyopenvdb(lambda g, m: (g, m))(small_canvas, same)
    a, b = run_cli("info", "--json", small_canvas), run_cli("info", "--json", same)
    assert a.returncode == 0 and b.returncode == 0, (a, b)
    ja, jb = json.loads(a.stdout), json.loads(b.stdout)
    for j in (ja, jb):
        j.pop("file")
        j["grids"].sort(key=lambda g: g["name"])  # pyopenvdb writes them sorted
    assert ja == jb


# --- strokes partly off the sheet: clipped, with a warning -------------------

def test_stroke_partly_off_the_sheet_is_clipped_with_a_warning(cli, dirs):
    inputs, out = dirs
    ops = [{"tool": "pencil", "pencil": "red", "points": [[4, 4], [28, 4]]},
           {"tool": "pencil", "pencil": "red", "width": 6, "points": [[-100, 12], [16, 12]]},
           {"tool": "pencil", "pencil": "red", "points": [[-1e6, -1e6], [1e6, 1e6]]}]
    (inputs / "doc.json").write_text(doc(operations=ops))
    r = run_cli("-q", "draw", inputs / "doc.json", "-o", out / "x.vdb", "--report", out / "r.json", timeout=60)
    assert r.returncode == 0, r
    report = json.loads((out / "r.json").read_text())["operations"]
    assert report[0]["clipped_columns"] == 0
    assert report[1]["clipped_columns"] >= 100 * 6 - 12
    assert report[2]["clipped_columns"] > 10 ** 7
    assert r.stderr_lines == [
        "pencilvox: warning: operations[1]: %d footprint columns lie outside the sheet and were clipped"
        % report[1]["clipped_columns"],
        "pencilvox: warning: operations[2]: %d footprint columns lie outside the sheet and were clipped"
        % report[2]["clipped_columns"],
    ], r
    assert (out / "x.vdb").exists()
    assert not [p for p in listing(out) if ".tmp-" in p]
    info = json.loads(run_cli("info", "--json", out / "x.vdb").stdout)
    assert info["applied_operations"] == 3 and info["pigment"]["total"] > 0


def test_stroke_wholly_off_the_sheet_is_clipped_with_a_warning(cli, dirs):
    inputs, out = dirs
    (inputs / "doc.json").write_text(stroke(points=[[500, 500], [600, 520]]))
    r = run_cli("-q", "draw", inputs / "doc.json", "-o", out / "x.vdb")
    assert r.returncode == 0, r
    assert len(r.stderr_lines) == 1 and r.stderr_lines[0].startswith("pencilvox: warning: operations[0]: "), r
    assert (out / "x.vdb").exists()
