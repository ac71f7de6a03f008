"""``python -m poar_lite.bench.notebooks``: the course's table of run times, on a made-up notebook."""
import nbformat

from poar_lite.bench import notebooks


def test_a_notebook_is_timed_and_its_slowest_cell_named(tmp_path, capsys):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_markdown_cell("# t"), nbformat.v4.new_code_cell("x = 1"),
                nbformat.v4.new_code_cell("import time; time.sleep(0.5)")]
    path = tmp_path / "00_tiny.ipynb"
    nbformat.write(nb, path)
    out = tmp_path / "times.md"
    assert notebooks.main([str(path), "--out", str(out)]) == 0
    table = out.read_text()
    assert "| 00_tiny.ipynb |" in table and "cell 2," in table and "--threads 1" in table
    assert nbformat.read(path, as_version=4).cells[2].outputs == []  # nothing written back


def test_the_table_says_how_busy_the_machine_was():
    rows = [{"notebook": "00_tiny.ipynb", "seconds": 2.0, "slowest_cell": (1, 1.5)}]
    assert "load average 2.3 when it began (other jobs were running)" in notebooks.markdown(rows, 1, load=2.3)
    assert "other jobs" not in notebooks.markdown(rows, 1, load=0.1)
