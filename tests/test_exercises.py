"""Every graded check fails on the released stub and on each kept wrong answer, and passes on the solution.

One kernel per notebook runs its cells in order up to the last check. At each exercise it first runs the release's
stub and the check, then each wrong answer of ``tests/wrong_answers/NN.py`` and the check, then the solution and the
check; the notebook then goes on from the solution as it would for a student who solved it. nbval (``make
notebooks``) checks the outputs; ``test_nbgrader.py`` checks nbgrader's own release and autograding.

Set ``POAR_LITE_EXERCISE_REPORT=<file.jsonl>`` to get one line per exercise: its points, whether it has hidden
tests, and which wrong answers the visible asserts catch and which only the hidden ones do.
"""
from __future__ import annotations

import json
import os

import nbformat
import pytest
from exercises import exercises, notebook_files, wrong_answers
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

NOTEBOOKS = notebook_files()


def run(client: NotebookClient, source: str) -> str | None:
    """Run ``source`` in the notebook's kernel; the exception's name if it raised, else None."""
    try:
        client.execute_cell(nbformat.v4.new_code_cell(source), 0)
    except CellExecutionError as error:
        return error.ename
    return None


def report(row: dict) -> None:
    path = os.environ.get("POAR_LITE_EXERCISE_REPORT")
    if path:
        with open(path, "a") as file:
            file.write(json.dumps(row) + "\n")


def test_every_notebook_has_graded_exercises():
    for path in NOTEBOOKS:
        found = exercises(path)
        assert len(found) >= 2, f"{path.name} has {len(found)} graded exercise(s); the course wants at least two"
        kept = wrong_answers(path.name)
        unknown = set(kept) - {e.grade_id for e in found}
        assert not unknown, f"tests/wrong_answers/{path.name[:2]}.py names no exercise of {path.name}: {unknown}"
        for exercise in found:
            assert kept.get(exercise.grade_id), f"{path.name}: exercise {exercise.grade_id!r} keeps no wrong answer"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_checks_tell_wrong_from_right(path):
    found = exercises(path)
    by_index = {e.solution_index: e for e in found}
    kept = wrong_answers(path.name)
    nb = nbformat.read(path, as_version=4)
    last = found[-1].solution_index + 1
    client = NotebookClient(nb, timeout=1800, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    with client.setup_kernel():
        for index, cell in enumerate(nb.cells[: last + 1]):
            if cell.cell_type != "code":
                continue
            exercise = by_index.get(index)
            if exercise is None:
                assert run(client, cell.source) is None, f"{path.name} cell {index} raised"
                continue
            where = f"{path.name} {exercise.grade_id}"
            run(client, exercise.stub)
            assert run(client, exercise.visible_check) is not None, f"{where}: the visible check passes on the stub"
            assert run(client, exercise.check) is not None, f"{where}: the check passes on the stub"
            caught_visible, caught_hidden_only = [], []
            for k, wrong in enumerate(kept.get(exercise.grade_id, [])):
                error = run(client, wrong)
                assert error is None, f"{where}: wrong answer {k} itself raises {error}; keep answers that run"
                full = run(client, exercise.check)
                assert full is not None, f"{where}: the check passes on wrong answer {k}:\n{wrong}"
                assert full != "NameError", f"{where}: wrong answer {k} does not define what the check uses"
                (caught_visible if run(client, exercise.visible_check) else caught_hidden_only).append(k)
            assert run(client, cell.source) is None, f"{where}: the solution raises"
            assert run(client, exercise.check) is None, f"{where}: the check fails on the solution"
            report(dict(notebook=path.name, exercise=exercise.grade_id, points=exercise.points,
                        hidden_tests=exercise.has_hidden_tests, wrong_answers=len(kept.get(exercise.grade_id, [])),
                        caught_by_visible=caught_visible, caught_by_hidden_only=caught_hidden_only))


def test_the_book_collapses_solutions_and_the_instructor_page_lists_every_exercise():
    page = (NOTEBOOKS[0].parents[1] / "book" / "instructors.md").read_text()
    for path in NOTEBOOKS:
        cells = nbformat.read(path, as_version=4).cells
        for exercise in exercises(path):
            tags = cells[exercise.solution_index].metadata.get("tags", [])
            assert "hide-input" in tags, f"{path.name}: solution {exercise.grade_id} is not collapsed in the book"
            assert f"`{exercise.grade_id}`" in page, f"book/instructors.md does not list {exercise.grade_id}"
