"""The notebooks' graded exercises, read from their nbgrader markup, and the wrong answers kept for each.

An exercise is a solution cell (``nbgrader.solution``, grade id ``X``) followed at once by its graded check cell
(``nbgrader.grade``, grade id ``X-test``). The check has visible asserts (what a self-learner runs) and, between
``### BEGIN HIDDEN TESTS`` and ``### END HIDDEN TESTS``, hidden ones that only autograding runs.

``tests/wrong_answers/NN.py`` keeps, per notebook, ``WRONG = {"X": ["<code>", ...]}``: complete replacements of
solution cell X that a student might plausibly write. ``test_exercises.py`` proves that each check fails on the
released stub and on each of them, and passes on the solution.
"""
from __future__ import annotations

import importlib.util
import re
from dataclasses import dataclass
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
WRONG_DIR = Path(__file__).with_name("wrong_answers")
HIDDEN = re.compile(r"^[ \t]*### BEGIN HIDDEN TESTS.*?### END HIDDEN TESTS[ \t]*\n?", re.S | re.M)
SOLUTION = re.compile(r"^([ \t]*)### BEGIN SOLUTION.*?### END SOLUTION[ \t]*$", re.S | re.M)


@dataclass
class Exercise:
    notebook: str  # file name
    grade_id: str
    solution_index: int  # the solution cell's index; the check is the next cell
    solution: str
    check: str  # the full check, hidden tests included
    points: float

    @property
    def stub(self) -> str:
        """The solution cell as nbgrader releases it: the solution region replaced by a NotImplementedError."""
        return SOLUTION.sub(lambda m: f"{m[1]}# YOUR CODE HERE\n{m[1]}raise NotImplementedError()", self.solution)

    @property
    def visible_check(self) -> str:
        """The check as a student sees it (hidden tests removed)."""
        return HIDDEN.sub("", self.check)

    @property
    def has_hidden_tests(self) -> bool:
        return "### BEGIN HIDDEN TESTS" in self.check


def notebook_files() -> list[Path]:
    return sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb"))


def exercises(path: Path) -> list[Exercise]:
    """The exercises of one notebook, in order; raises if the markup breaks the convention above."""
    cells = nbformat.read(path, as_version=4).cells
    found = []
    for i, cell in enumerate(cells):
        meta = cell.metadata.get("nbgrader", {})
        if not meta.get("solution") or cell.cell_type != "code":
            continue
        grade_id = meta["grade_id"]
        check = cells[i + 1] if i + 1 < len(cells) else None
        check_meta = check.metadata.get("nbgrader", {}) if check is not None else {}
        if check_meta.get("grade_id") != f"{grade_id}-test" or not check_meta.get("grade"):
            raise ValueError(f"{path.name}: solution cell {grade_id!r} must be followed by its check {grade_id}-test")
        if "### BEGIN SOLUTION" not in cell.source:
            raise ValueError(f"{path.name}: solution cell {grade_id!r} has no ### BEGIN SOLUTION region")
        found.append(Exercise(path.name, grade_id, i, cell.source, check.source, check_meta.get("points", 0)))
    return found


def wrong_answers(notebook: str) -> dict[str, list[str]]:
    """``WRONG`` of ``tests/wrong_answers/NN.py`` for a notebook ``NN_name.ipynb`` (``{}`` if there is none)."""
    path = WRONG_DIR / f"{notebook[:2]}.py"
    if not path.exists():
        return {}
    spec = importlib.util.spec_from_file_location(f"wrong_answers_{notebook[:2]}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.WRONG
