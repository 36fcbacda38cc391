# SPDX-License-Identifier: GPL-3.0-or-later
"""Every command that README.md, docs/*.md and addon/README.md show runs
(ctest `docs_commands`). A failure names the file, the line and the command.

What counts as a command:
- each line of a fenced code block labelled sh, bash or console, or
  unlabelled, and of an indented code block, whose first word is a known
  command (below); `\\` continuations are joined, `# comments` dropped, a
  console's `$ ` prompt taken off. `NAME=value` lines of a block (such as
  README's `P=build/native/cli/pencilvox`) are kept and come before each
  later command of that block;
- each inline code span that starts with a known command and has an
  argument; a `pencilvox SUBCOMMAND` span counts only if it names a file
  (a word with `.` or `/`) or `-o`: one that gives just options
  (`pencilvox render --preset scan`) names them in prose.
Known commands: `pencilvox`, `$P`, `build/native/cli/pencilvox`, `bash
scripts/...`, `bash examples/...`, `scripts/...` (in code blocks),
`python3`, `/usr/bin/python3`, `blender`, `xvfb-run`, `.venvs/.../python`,
`ctest`, `cmake`, `ninja`, each optionally after `NAME=value` assignments.

Where it runs: each command in a fresh temporary folder laid out like the
repository: `addon`, `blender_tests`, `native`, `scripts`, `.venvs` and the
top-level files are links to the real ones (read only); `examples/` and
`docs/` are copies (the scripts write there); `build` and `build-bench` are
links to the build ctest runs from (PENCILVOX_BUILD_DIR: a build command in
the docs is then an incremental check of that build); PYTHONDONTWRITEBYTECODE
is set. The source tree must be unchanged afterwards (git status).

How commands are rewritten before they run:
1. synopses: `[...]` is opened (of `[a | b]` the first), of `(a | b)` and
   of `a|b|c` the first is taken, and placeholders get small values: WxH
   64x48, N 2, E 10, A 30, DEG 10, R 1, S 1, PATH blender, EXPR preview,
   ARGS `--cli ... --module-dir ... -k preview`, `--paper ...` white,
   `.venvs/bpy-X` bpy-4.5;
2. inputs: a command that reads `pumpkin.vdb`, `canvas.vdb`, `file.vdb`,
   `paper.vdb`, `doc.json`, `examples/pumpkin/pumpkin.json` or `print.blend`
   (a name not after `-o`, `--output` or `--save-blend`) gets a small one of
   that name: the pumpkin's document scaled to a 124 x 77 sheet, drawn with
   the real CLI (paper.vdb: a 64 x 48 small sheet; print.blend: the small
   pumpkin's scene at 64 x 40, 2 samples, saved by `render_tiles.py
   --save-blend` in Debian's Blender, with the pumpkin.vdb it reads beside
   it);
3. renders: `pencilvox` (on PATH, as $P, $PENCILVOX for the example
   scripts, or build/native/cli/pencilvox) is tests/docs/pencilvox_small.py
   in front of the real CLI: `render` at 2 samples and 64 pixels wide (a
   resolution asked for is then restored by scaling the image); Blender's
   `batch_render.py` commands get `--samples 2 --resolution 64x48`, and
   `render_tiles.py` commands have theirs lowered to those (a .blend or a
   merge takes none);
4. test suites run under their own ctest tests: a `pytest` command or a
   `blender_tests/.../run.py` one only collects (`--collect-only`), which
   checks its paths, options and imports.

Commands that cannot run here are in SKIP with the reason; each entry must
still appear in the docs (test_skip_list_is_current), so the list cannot
rot.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("PENCILVOX_BUILD_DIR", ROOT / "build")).resolve()
CLI = Path(os.environ.get("PENCILVOX_CLI", BUILD / "native" / "cli" / "pencilvox"))
WRAPPER = Path(__file__).resolve().with_name("pencilvox_small.py")
DOCS = ["README.md", *sorted("docs/" + p.name for p in (ROOT / "docs").glob("*.md")), "addon/README.md"]

SKIP = {
    "bash scripts/bootstrap.sh":
        "installs system packages (apt-get) and the Blenders, then builds and renders: CI's .ci/run does that",
    "bash scripts/run-tests.sh": "the test command itself: its ctest runs this test",
    "PENCILVOX_QUICK=1 bash scripts/run-tests.sh": "the test command itself: its ctest runs this test",
    "cmake --build --preset asan":
        "builds the ASan tree (minutes); scripts/sanitize.sh, stage 2 of scripts/run-tests.sh, runs the same build",
    "scripts/sanitize.sh": "stage 2 of scripts/run-tests.sh, which runs it after ctest (an ASan build of its own)",
    'FUZZ_FLAGS="-fork=2" scripts/fuzz.sh 3600': "an hour of fuzzing; stage 3 of scripts/run-tests.sh runs fuzz.sh 60",
    "scripts/bench-table.py --build-dir build-bench --repetitions 5":
        "a measurement: minutes of both cores (docs/PERFORMANCE.md)",
    "scripts/bench-table.py --build-dir build-bench --cycles --only Cycles":
        "a measurement: the pumpkin's 800 x 600 Cycles render, minutes of both cores (docs/PERFORMANCE.md)",
    "scripts/bench-scaling.py --build-dir build-bench": "a measurement: minutes of both cores and up to 5 GiB",
    "scripts/bench-scaling.py --build-dir build-bench --series a4-scan":
        "a measurement: the A4 drawing and its 300-dpi Cycles scan, about an hour of both cores and 14 GiB",
    "/usr/bin/python3 scripts/make-figures.py --width 400 --samples 16":
        "a measurement: the figure gallery, 12 Cycles renders (about 55 minutes); its --quick run, which "
        "docs/FIGURES.md shows too, runs here and as the ctest make_figures_quick",
    "/usr/bin/python3 scripts/colour-chart.py":
        "a measurement: 15 minutes of Cycles at 64 samples; the ctest colour_chart runs it on a smaller chart",
    'xvfb-run -a -s "-screen 0 1600x900x24" blender --factory-startup -noaudio --enable-event-simulate '
    "--python blender_tests/ui/ui_test.py -- --module-dir build/native/python --out /tmp/pencilvox-ui":
        "the real UI: the ctest blender_ui runs exactly this (2 minutes)",
    'xvfb-run -a -s "-screen 0 1280x800x24" blender --factory-startup -noaudio --python '
    "blender_tests/ui/a4_responsiveness.py -- --module-dir build/native/python --out /tmp/pencilvox-a4-ui":
        "a measurement: a minute of the real UI baking an A4 sheet (about 1 GiB); docs/PERFORMANCE.md has its figures",
    "python3 blender_tests/ui/first_hour.py --zip build/pencilvox-addon.zip --out build/first_hour":
        "the real UI: the ctest blender_first_hour runs exactly this (about a minute)",
    "blender --command extension install-file -r user_default -e build/pencilvox-extension.zip":
        "needs a Blender 4.2+ binary (Debian's is 3.4; the bpy modules have none) and installs into the user's own "
        "profile; blender_tests/test_install_extension.py installs the zip the same way into a temporary one",
    "blender -b --factory-startup --python addon/pencilvox/render_tiles.py -- --merge print.png --output tiles":
        "merges the tiles of the farm jobs before it, which a fresh workspace has not; the one-machine command "
        "(--tile all ... --merge) and blender_tests/test_print_tiles.py run the merge",
}

PROGRAM = re.compile(r"^(?:[A-Z_][A-Z0-9_]*=\S+\s+)*(pencilvox|\$P|build/native/cli/pencilvox|bash\s+(?:scripts|examples)/\S+"
                     r"|python3|/usr/bin/python3|blender|xvfb-run|\.venvs/\S+/python|ctest|cmake|ninja)(?=\s|$)")
BLOCK_ONLY = re.compile(r"^(?:[A-Z_][A-Z0-9_]*=\S+\s+)*scripts/\S+")
ASSIGNMENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=\S*$")
PLACEHOLDERS = {"WxH": "64x48", "N": "2", "E": "10", "A": "30", "DEG": "10", "R": "1", "S": "1", "PATH": "blender",
                "EXPR": "preview", "ARGS": "--cli build/native/cli/pencilvox --module-dir build/native/python -k preview"}
SMALL_INPUTS = ("pumpkin.vdb", "canvas.vdb", "file.vdb", "paper.vdb", "doc.json", "examples/pumpkin/pumpkin.json",
                "print.blend")
OUTPUT_FLAGS = ("-o", "--output", "--save-blend")
# Files a small input reads, copied beside it (print.blend keeps its canvas as //pumpkin.vdb).
COMPANIONS = {"print.blend": ("pumpkin.vdb",)}


class Command:
    def __init__(self, path, line, text, setup=()):
        self.path, self.line, self.text, self.setup = path, line, text, list(setup)

    @property
    def where(self):
        return "%s:%d" % (self.path, self.line)


def _strip_comment(line):
    out, quote = [], None
    for i, c in enumerate(line):
        if quote:
            quote = None if c == quote else quote
        elif c in "'\"":
            quote = c
        elif c == "#" and (i == 0 or line[i - 1].isspace()):
            break
        out.append(c)
    return "".join(out).rstrip()


def _block_commands(path, numbered_lines):
    commands, setup, pending = [], [], None
    for n, raw in numbered_lines:
        line = _strip_comment(raw)
        if line.startswith("$ "):
            line = line[2:]
        if pending:
            pending = (pending[0], pending[1] + " " + line.strip())
        else:
            pending = (n, line.strip())
        if pending[1].endswith("\\"):
            pending = (pending[0], pending[1][:-1].rstrip())
            continue
        start, text = pending
        pending = None
        text = " ".join(text.split()) if '"' not in text else text
        if not text:
            continue
        if ASSIGNMENT.match(text):
            setup.append(text)
        elif PROGRAM.match(text) or BLOCK_ONLY.match(text):
            commands.append(Command(path, start, text, setup))
    return commands


def _inline_is_command(span):
    m = PROGRAM.match(span)
    if not m or len(span.split()) < 2:
        return False
    if m.group(1) == "pencilvox":
        words = span.split()[2:]
        return "-o" in words or any(("." in w or "/" in w) and not w.startswith("-") for w in words)
    return True


def extract():
    """Every command of the docs, in order: [Command]."""
    found = []
    for rel in DOCS:
        lines = (ROOT / rel).read_text().split("\n")
        code = set()  # indices of lines in code blocks, blanked for the inline spans
        i = 0
        while i < len(lines):
            fence = re.match(r"^```(\w*)\s*$", lines[i])
            if fence:
                j = i + 1
                while j < len(lines) and not lines[j].startswith("```"):
                    j += 1
                if fence.group(1) in ("sh", "bash", "console", ""):
                    found += _block_commands(rel, [(k + 1, lines[k]) for k in range(i + 1, j)])
                code.update(range(i, j + 1))
                i = j + 1
                continue
            # An indented block: after a blank line, not inside a list item.
            if (lines[i].startswith("    ") and i > 0 and not lines[i - 1].strip()
                    and not _in_list(lines, i)):
                j = i
                while j < len(lines) and (lines[j].startswith("    ") or not lines[j].strip()):
                    j += 1
                found += _block_commands(rel, [(k + 1, lines[k][4:]) for k in range(i, j) if lines[k].strip()])
                code.update(range(i, j))
                i = j
                continue
            i += 1
        body = "\n".join("" if k in code else l for k, l in enumerate(lines))
        for m in re.finditer(r"(?<!`)`([^`\n]+(?:\n[^`\n]+)?)`(?!`)", body):
            span = " ".join(m.group(1).split())
            if _inline_is_command(span):
                found.append(Command(rel, body.count("\n", 0, m.start()) + 1, span))
    return found


def _in_list(lines, i):
    """Whether line i continues a list item (its indentation is the item's)."""
    k = i - 1
    while k >= 0 and (not lines[k].strip() or lines[k].startswith("    ")):
        k -= 1
    return k >= 0 and re.match(r"^\s*([-*]|\d+\.)\s", lines[k]) is not None


# --- rewriting -------------------------------------------------------------

def open_synopsis(text):
    prev = None
    while prev != text:
        prev = text
        text = re.sub(r"\[([^\[\]]*)\]", lambda m: m.group(1).split(" | ")[0], text)
    text = re.sub(r"\(([^()]*?) \| [^()]*\)", r"\1", text)
    text = re.sub(r"(?<![\w/.-])([\w.-]+)(?:\|[\w.-]+)+", r"\1", text)
    text = re.sub(r"--paper \.\.\.", "--paper white", text)
    text = text.replace(".venvs/bpy-X/", ".venvs/bpy-4.5/")
    words = text.split(" ")
    return " ".join(PLACEHOLDERS.get(w, w) for w in words)


def rewrite(cmd, wrapper):
    text = open_synopsis(cmd.text)
    text = re.sub(r"^build/native/cli/pencilvox(?=\s)", str(wrapper), text)
    if "batch_render.py" in text or "render_tiles.py" in text:
        text = re.sub(r"--samples \S+", "--samples 2", text)
        text = re.sub(r"--resolution \S+", "--resolution 64x48", text)
    if "batch_render.py" in text:
        text += "" if "--samples" in text else " --samples 2"
        text += "" if "--resolution" in text else " --resolution 64x48"
    if re.search(r"-m pytest\b", text):
        text += " --collect-only" + ("" if "no:cacheprovider" in text else " -p no:cacheprovider")
    elif re.search(r"blender_tests/(workflow/)?run\.py", text):
        text += " --collect-only"
    setup = [re.sub(r"^P=build/native/cli/pencilvox$", "P=" + str(wrapper), s) for s in cmd.setup]
    return setup, text


def inputs_named(text):
    try:
        words = shlex.split(text)
    except ValueError:
        words = text.split()
    return sorted({w for i, w in enumerate(words) if w in SMALL_INPUTS and (i == 0 or words[i - 1] not in OUTPUT_FLAGS)})


# --- fixtures ----------------------------------------------------------------

@pytest.fixture(scope="session")
def small_inputs(tmp_path_factory):
    """Small stand-ins for the inputs the docs name, drawn with the real CLI."""
    import json
    if not CLI.exists():
        pytest.fail("pencilvox binary not found at %s (build it, or set PENCILVOX_CLI)" % CLI)
    d = tmp_path_factory.mktemp("inputs")
    doc = json.loads((ROOT / "examples/pumpkin/pumpkin.json").read_text())
    f = 124 / doc["paper"]["size"][0]
    doc["paper"] = {"preset": "small", "size": [124, 77], "depth": 6}
    for op in doc["operations"]:
        op["points"] = [[p[0] * f, p[1] * f, *p[2:]] for p in op["points"]]
        op["width"] = max(2.0, op.get("width", 8) * f * 4)
    (d / "pumpkin.json").write_text(json.dumps(doc))
    subprocess.run([str(CLI), "-q", "draw", str(d / "pumpkin.json"), "-o", str(d / "pumpkin.vdb")], check=True)
    subprocess.run([str(CLI), "-q", "paper", "--preset", "small", "--size", "64x48", "-o", str(d / "paper.vdb")],
                   check=True)
    subprocess.run(["blender", "-b", "--factory-startup", "-noaudio", "--python-exit-code", "1", "--python",
                    str(ROOT / "addon/pencilvox/render_tiles.py"), "--", "--vdb", str(d / "pumpkin.vdb"),
                    "--resolution", "64x40", "--samples", "2", "--save-blend", str(d / "print.blend")],
                   check=True, capture_output=True)
    return {"pumpkin.vdb": d / "pumpkin.vdb", "canvas.vdb": d / "pumpkin.vdb", "file.vdb": d / "pumpkin.vdb",
            "paper.vdb": d / "paper.vdb", "doc.json": d / "pumpkin.json",
            "examples/pumpkin/pumpkin.json": d / "pumpkin.json", "print.blend": d / "print.blend"}


def workspace(tmp):
    ws = tmp / "ws"
    ws.mkdir()
    for name in ("addon", "blender_tests", "data", "native", "scripts", ".venvs", "CMakeLists.txt", "CMakePresets.json",
                 "pyproject.toml",
                 "LICENSE", "tests"):
        if (ROOT / name).exists():
            (ws / name).symlink_to(ROOT / name)
    for name in ("build", "build-bench"):
        (ws / name).symlink_to(BUILD)
    ignore = shutil.ignore_patterns("*.png", "*.vdb", "__pycache__")
    shutil.copytree(ROOT / "examples", ws / "examples", ignore=ignore)
    shutil.copytree(ROOT / "docs", ws / "docs")
    (ws / "bin").mkdir()
    (ws / "bin" / "pencilvox").symlink_to(WRAPPER)
    return ws


def git_status():
    r = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=all"],
                       capture_output=True, text=True)
    return r.stdout if r.returncode == 0 else None


@pytest.fixture(scope="session", autouse=True)
def source_tree_unchanged():
    before = git_status()
    yield
    after = git_status()
    assert before == after, "a docs command wrote into the source tree:\n%s" % "\n".join(
        sorted(set(after.splitlines()) ^ set(before.splitlines())))


COMMANDS = extract()
UNIQUE = {}
for _c in COMMANDS:
    UNIQUE.setdefault((_c.text, tuple(_c.setup)), []).append(_c)
TO_RUN = [cs for (text, _), cs in UNIQUE.items() if text not in SKIP]


def test_found_the_commands():
    texts = {c.text for c in COMMANDS}
    # One of each kind the docstring names, so that the extraction keeps working.
    for expected in ("bash scripts/bootstrap.sh", "$P info paper.vdb", "bash examples/washi_plant/render.sh",
                     "/usr/bin/python3 -m pytest -q native/tests/cli"):
        assert expected in texts, "%r not extracted; found:\n%s" % (expected, "\n".join(sorted(texts)))


def test_skip_list_is_current():
    texts = {c.text for c in COMMANDS}
    gone = [s for s in SKIP if s not in texts]
    assert not gone, "skip-list entries no longer in the docs (drop them): %s" % gone


@pytest.mark.parametrize("found", TO_RUN, ids=lambda cs: "%s %s" % (cs[0].where, cs[0].text[:60]))
def test_command_runs(found, small_inputs, tmp_path):
    cmd = found[0]
    ws = workspace(tmp_path)
    setup, text = rewrite(cmd, ws / "bin" / "pencilvox")
    for name in inputs_named(text):
        for n in (name, *COMPANIONS.get(name, ())):
            (ws / n).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(small_inputs[n], ws / n)
    env = dict(os.environ, PATH="%s:%s" % (ws / "bin", os.environ.get("PATH", "")), PENCILVOX=str(ws / "bin/pencilvox"),
               PENCILVOX_REAL_CLI=str(CLI), PYTHONDONTWRITEBYTECODE="1")
    env.pop("BUILD_DIR", None)
    script = "set -e\n" + "".join(s + "\n" for s in setup) + text + "\n"
    try:
        r = subprocess.run(["bash", "-c", script], cwd=ws, env=env, capture_output=True, text=True, timeout=600,
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        pytest.fail("%s: `%s` timed out (ran as `%s`)" % (", ".join(c.where for c in found), cmd.text, text))
    assert r.returncode == 0, "%s: `%s` exited with %d (ran as `%s` in %s)\nstdout: %s\nstderr: %s" % (
        ", ".join(c.where for c in found), cmd.text, r.returncode, text, ws, r.stdout[-2000:], r.stderr[-3000:])


if __name__ == "__main__":
    for cs in UNIQUE.values():
        c = cs[0]
        print("%-28s %s%s" % (c.where, "SKIP " if c.text in SKIP else "", c.text))
        if c.text not in SKIP:
            print("%-28s -> %s" % ("", rewrite(c, "WRAPPER")[1]))
    sys.exit(0)
