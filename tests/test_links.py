"""Every link a learner can click in a notebook opens what it names in JupyterLab as ``make lab`` starts it (its
root is ``notebooks/``: a link that climbs out of it is dead there), and each notebook links to the next."""
import re
from pathlib import Path

import nbformat
import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
LINK = re.compile(r"\]\(([^)\s]+)\)")
FILES = sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


def anchors(path: Path) -> set[str]:
    """The heading anchors of a Markdown file as MyST and JupyterLab spell them."""
    headings = re.findall(r"^#{1,6}\s+(.+?)\s*$", path.read_text(), re.M)
    return {re.sub(r"[^\w\- ]", "", h.lower()).strip().replace(" ", "-") for h in headings}


def links(path: Path):
    for cell in nbformat.read(path, as_version=4).cells:
        if cell.cell_type == "markdown":
            yield from LINK.findall(cell.source)


@pytest.mark.parametrize("path", FILES + sorted(NOTEBOOKS.glob("*.md")), ids=lambda p: p.name)
def test_every_relative_link_stays_inside_the_lab_root_and_exists(path):
    found = links(path) if path.suffix == ".ipynb" else LINK.findall(path.read_text())
    for target in found:
        if target.startswith(("http://", "https://", "mailto:")) or target.startswith("#"):
            continue
        file, _, anchor = target.partition("#")
        resolved = (path.parent / file).resolve()
        assert resolved.is_relative_to(NOTEBOOKS), f"{path.name}: {target} leaves notebooks/, dead in JupyterLab"
        assert resolved.exists(), f"{path.name}: {target} does not exist"
        if anchor and resolved.suffix == ".md":
            assert anchor in anchors(resolved), f"{path.name}: {target}: no heading #{anchor} in {resolved.name}"


@pytest.mark.parametrize("path, following", list(zip(FILES, FILES[1:])), ids=lambda p: getattr(p, "stem", ""))
def test_each_notebook_links_to_the_next(path, following):
    assert following.name in list(links(path)), f"{path.name} has no link to {following.name}"


def test_no_notebook_is_a_wall_of_text():
    """The course's reading budget: at most 2,500 words of Markdown a notebook (``tests/markdown_words.py`` counts
    every word, equations and links included) and a README of at most 150 lines."""
    from markdown_words import MAX_README_LINES, MAX_WORDS, ROOT, markdown_words

    over = {path.name: markdown_words(path) for path in FILES if markdown_words(path) > MAX_WORDS}
    assert not over, f"over {MAX_WORDS} words of Markdown: {over}"
    assert len((ROOT / "README.md").read_text().splitlines()) <= MAX_README_LINES
