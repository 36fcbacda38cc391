# SPDX-License-Identifier: GPL-3.0-or-later
"""`pencilvox preview` options and `pencilvox render` failing clearly when
Blender fails (no Blender run here: --blender points at stand-ins)."""
import pytest

from conftest import listing, run_cli


def test_preview_paper_looks_and_light(small_canvas, tmp_path):
    for args in (["--paper", "brown"], ["--paper", "washi", "--sun-elevation", "10",
                                        "--sun-azimuth", "30"], ["--light-elevation", "20"], ["--size", "64x48"]):
        out = tmp_path / "p.png"
        r = run_cli("preview", small_canvas, "-o", out, *args)
        assert r.returncode == 0, r
        assert out.is_file()
    r = run_cli("preview", small_canvas, "-o", tmp_path / "q.png", "--paper", "papyrus")
    assert r.returncode == 2 and "papyrus" in r.stderr and "white, brown, washi" in r.stderr, r
    assert len(r.stderr_lines) == 1


def test_render_reports_a_failing_blender(small_canvas, tmp_path):
    before = listing(tmp_path)
    r = run_cli("render", small_canvas, "-o", tmp_path / "x.png", "--blender", "/bin/false")
    assert r.returncode == 1, r
    assert r.stderr_lines[-1].startswith("pencilvox: ") and "Blender failed (exit status 1)" in r.stderr
    assert listing(tmp_path) == before


def test_render_without_blender_is_a_clear_error(small_canvas, tmp_path):
    r = run_cli("render", small_canvas, "-o", tmp_path / "x.png", "--blender",
                str(tmp_path / "no-such-blender"))
    assert r.returncode == 2 and "cannot start" in r.stderr, r


@pytest.mark.parametrize("args, message", [
    (["--preset", "studio"], "--preset"),
    (["--paper", "papyrus"], "--paper"),
    (["--samples", "0"], "--samples"),
    (["--sun-elevation", "95"], "--sun-elevation"),
])
def test_render_refuses_bad_options(small_canvas, tmp_path, args, message):
    r = run_cli("render", small_canvas, "-o", tmp_path / "x.png", *args)
    assert r.returncode == 2 and message in r.stderr, r
