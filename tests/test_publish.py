"""``book/publish.py``: Colab badges, a setup cell that does nothing where the course is installed, launch buttons."""
import importlib.util
import shutil
import sys
from pathlib import Path

import nbformat
import pytest
from IPython.core.inputtransformer2 import TransformerManager

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("publish", ROOT / "book" / "publish.py")
publish = importlib.util.module_from_spec(spec)
spec.loader.exec_module(publish)
URL = "https://github.com/someone/poar_lite"


@pytest.fixture
def repo(tmp_path):
    (tmp_path / "book").mkdir()
    shutil.copy(ROOT / "book" / "_config.yml", tmp_path / "book")
    shutil.copytree(ROOT / "notebooks", tmp_path / "notebooks", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    return tmp_path


def run_setup_cell(source: str, installed: bool, monkeypatch) -> list:
    """Execute the cell as IPython would (``%pip`` becomes a magic call); returns the magics it called."""
    calls = []

    class Shell:
        def run_line_magic(self, name, line, *args):
            calls.append((name, line))

    if not installed:
        real = importlib.util.find_spec
        monkeypatch.setattr(importlib.util, "find_spec", lambda n, *a: None if n == "poar_lite" else real(n, *a))
    exec(TransformerManager().transform_cell(source), {"get_ipython": lambda: Shell()})
    return calls


def test_publish_adds_badges_setup_cells_and_launch_buttons_and_is_idempotent(repo, monkeypatch, capsys):
    assert publish.main([URL, "--root", str(repo)]) == 0
    once = {p.name: p.read_text() for p in (repo / "notebooks").glob("*.ipynb")} | {
        "config": (repo / "book" / "_config.yml").read_text()}
    for path in sorted((repo / "notebooks").glob("[0-9][0-9]_*.ipynb")):
        nb = nbformat.read(path, as_version=4)
        original = nbformat.read(ROOT / "notebooks" / path.name, as_version=4)
        link = f"https://colab.research.google.com/github/someone/poar_lite/blob/main/notebooks/{path.name}"
        assert f"{publish.BADGE}({link})" in nb.cells[0].source
        setup = [cell for cell in nb.cells if cell.get("id") == publish.SETUP_ID]
        assert len(setup) == 1 and "remove-cell" in setup[0].metadata["tags"] and not setup[0].outputs
        first_code = next(cell for cell in nb.cells if cell.cell_type == "code")
        assert first_code is setup[0]
        others = [cell for cell in nb.cells if cell.get("id") != publish.SETUP_ID]
        assert [c.source for c in others[1:]] == [c.source for c in original.cells[1:]]  # nothing else changed
        assert run_setup_cell(setup[0].source, installed=True, monkeypatch=monkeypatch) == []
    [(name, line)] = run_setup_cell(setup[0].source, installed=False, monkeypatch=monkeypatch)
    assert name == "pip" and "git+https://github.com/someone/poar_lite@main" in line
    config = (repo / "book" / "_config.yml").read_text()
    assert "url: https://github.com/someone/poar_lite" in config and "colab_url:" in config
    assert "use_repository_button: true" in config and "binderhub_url: https://mybinder.org" in config

    assert publish.main([URL, "--root", str(repo)]) == 0  # again: the same files
    again = {p.name: p.read_text() for p in (repo / "notebooks").glob("*.ipynb")} | {
        "config": (repo / "book" / "_config.yml").read_text()}
    assert again == once


@pytest.mark.parametrize("url", ["github.com/someone/poar_lite", "https://gitlab.com/a/b", "https://github.com/a"])
def test_a_url_that_is_not_a_github_repository_is_refused_naming_the_argument(url, repo, capsys):
    assert publish.main([url, "--root", str(repo)]) == 2
    assert "repository: expected https://github.com/OWNER/NAME" in capsys.readouterr().err
    assert (repo / "book" / "_config.yml").read_text() == (ROOT / "book" / "_config.yml").read_text()
