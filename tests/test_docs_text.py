"""The project's text files as a reader gets them: no merge leftovers."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MARKER = re.compile(r"^(<{7} |={7}$|>{7} )", re.MULTILINE)


def text_files():
    for pattern in ("*.md", "docs/*.md", "studies/**/*.yaml", "vehicles/*.yaml", "soils/*.yaml",
                    "fluids/*.yaml", "awdcli/**/*.py", "tests/*.py", "benchmarks/*.py", ".ci/*"):
        yield from ROOT.glob(pattern)


def test_no_merge_conflict_markers_are_left_in_the_project_text():
    found = [f"{p.relative_to(ROOT)}:{s.count(chr(10), 0, m.start()) + 1}"
             for p in text_files() if p.is_file()
             for s in [p.read_text(encoding="utf-8", errors="replace")] for m in MARKER.finditer(s)]
    assert found == []
