"""Words of Markdown per notebook, and the README's length: ``python tests/markdown_words.py``.

The course aims at 2,500 words of Markdown at most per notebook (a short motivation, the equation, the code, what
the output shows) and a README of about 150 lines; this prints where each stands, marking what is over.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
MAX_WORDS, MAX_README_LINES = 2500, 150


def markdown_words(path: Path) -> int:
    """Words in the Markdown cells of a notebook, counted as a reader meets them: every run of letters or digits,
    equations and links included (a symbol in an equation is read too; a stricter count than a word processor's)."""
    text = " ".join(cell.source for cell in nbformat.read(path, as_version=4).cells if cell.cell_type == "markdown")
    return len(re.findall(r"\w+", text))


def main() -> int:
    for path in sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb")):
        words = markdown_words(path)
        print(f"{path.name:32s} {words:5d} words{'  (over ' + str(MAX_WORDS) + ')' if words > MAX_WORDS else ''}")
    lines = len((ROOT / "README.md").read_text().splitlines())
    print(f"{'README.md':32s} {lines:5d} lines{'  (over ' + str(MAX_README_LINES) + ')' if lines > MAX_README_LINES else ''}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
