# SPDX-License-Identifier: GPL-3.0-or-later
"""The repository explains itself: nothing points outside it for the design
(the README and 64 source comments once cited ../shared/DESIGN.md, which a
clone does not have), and every citation "ARCHITECTURE N" or "ARCHITECTURE
section N" names a section that docs/ARCHITECTURE.md has."""
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
THIS = Path(__file__).resolve().relative_to(ROOT).as_posix()
CITATION = re.compile(r"ARCHITECTURE(?:\.md)?(?: section)? (\d+(?:\.\d+)?b?)")
OUTSIDE = re.compile(r"\.\./shared|DESIGN\.md|DESIGN (?:section )?\d")


def _tracked_text_files():
    names = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for name in names:
        path = ROOT / name
        if name == THIS or not path.is_file() or path.suffix in (".png", ".exr", ".vdb", ".blend", ".zip"):
            continue
        try:
            yield name, path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue


def _sections():
    text = (ROOT / "docs" / "ARCHITECTURE.md").read_text(encoding="utf-8")
    return set(re.findall(r"^#{2,3} (\d+(?:\.\d+)?b?)\.? ", text, re.M))


def test_architecture_has_the_numbered_sections():
    assert {"1", "2", "3", "4.1", "4.2", "4.3", "4.4", "4.5", "5", "6", "7", "8", "8b", "9"} <= _sections()


def test_nothing_points_outside_the_repository_for_the_design():
    found = [f"{name}:{n}: {line.strip()}" for name, text in _tracked_text_files()
             for n, line in enumerate(text.splitlines(), 1) if OUTSIDE.search(line)]
    assert not found, "\n".join(found)


def test_every_architecture_citation_names_a_section():
    sections = _sections()
    bad, cited = [], 0
    for name, text in _tracked_text_files():
        for n, line in enumerate(text.splitlines(), 1):
            for m in CITATION.finditer(line):
                cited += 1
                if m.group(1) not in sections and m.group(1).split(".")[0] not in sections:
                    bad.append(f"{name}:{n}: {m.group(0)}")
    assert cited > 40 and not bad, "\n".join(bad)
