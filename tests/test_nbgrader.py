"""The instructor's kit works end to end: nbgrader writes the student release of every notebook, and autograding
scores the solved notebooks full marks and the release zero.

Each side runs in a copy of the course (``nbgrader_config.py`` and ``notebooks/``) in a temporary folder, the two
autogradings at the same time. ``tests/test_exercises.py`` checks each check against wrong answers.

Every notebook is graded, but each is submitted cut after its last graded cell (students may delete cells that grade
nothing; nbgrader grades the graded cells it finds). What follows the last check is the notebooks' long
training demos, which grade nothing and which nbval already runs in full; cutting them makes the two autogradings of
the whole course a few minutes instead of ~25. Notebook 00 is submitted whole, as a witness that an uncut submission
grades the same. ``POAR_LITE_GRADE_WHOLE=1`` submits every notebook whole; ``POAR_LITE_GRADE_ONLY="0[01]_*"`` grades
only the notebooks that glob names.

The release is autograded on notebooks 00 and 01 only, as a witness that the gradebook scores stubs zero: for every
notebook the test checks instead that each released solution cell is, character for character, the stub that
``tests/test_exercises.py`` runs every check against (and sees fail). Autograding all twelve releases ran the
course's cells a third time for no check that this one lacks; ``POAR_LITE_GRADE_RELEASE=all`` does it anyway.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
from exercises import exercises

pytest.importorskip("nbgrader")

ROOT = Path(__file__).resolve().parents[1]
ASSIGNMENT = "notebooks"
#: which notebooks to autograde (a glob on their names): all of them unless told
ONLY = os.environ.get("POAR_LITE_GRADE_ONLY", "*")
#: which are submitted whole, not cut after their last graded cell
WHOLE = "*" if os.environ.get("POAR_LITE_GRADE_WHOLE") == "1" else "00_*"
#: which released notebooks are autograded (the others are checked against test_exercises' stubs)
RELEASE_GRADED = "*" if os.environ.get("POAR_LITE_GRADE_RELEASE") == "all" else "0[01]_*"


def course_copy(where: Path) -> Path:
    where.mkdir(parents=True)
    shutil.copy(ROOT / "nbgrader_config.py", where)
    (where / ASSIGNMENT).mkdir()
    for path in (ROOT / ASSIGNMENT).glob(f"{ONLY}.ipynb"):
        shutil.copy(path, where / ASSIGNMENT)
    (where / "course").mkdir()
    return where


def nbgrader(root: Path, *args: str, wait: bool = True):
    """``nbgrader ARGS`` in ``root``; nbgrader runs ``alembic`` from the PATH, so the venv's bin goes first."""
    env = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    command = [sys.executable, "-m", "nbgrader", *args]
    process = subprocess.Popen(command, cwd=root, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return process.communicate()[0] if wait else process


def release(root: Path) -> Path:
    log = nbgrader(root, "generate_assignment", ASSIGNMENT, "--force")
    released = root / "course" / "release" / ASSIGNMENT
    assert "ERROR" not in log, log[-3000:]
    assert sorted(p.name for p in released.glob("*.ipynb")) == sorted(p.name for p in (root / ASSIGNMENT).glob("*.ipynb"))
    return released


def cut_after_last_grade(path: Path) -> None:
    """Drop the cells after the notebook's last graded cell, in place."""
    nb = nbformat.read(path, as_version=4)
    graded = [i for i, cell in enumerate(nb.cells) if cell.metadata.get("nbgrader", {}).get("grade")]
    assert graded, f"{path.name} has no graded cell"
    nb.cells = nb.cells[: graded[-1] + 1]
    nbformat.write(nb, path)


def submit(root: Path, student: str, notebooks: Path, only: str = "*") -> None:
    """Hand in the notebooks that the glob ``only`` names, each cut after its last graded cell unless ``WHOLE``."""
    target = root / "course" / "submitted" / student / ASSIGNMENT
    target.mkdir(parents=True)
    for path in notebooks.glob(f"{only}.ipynb"):
        shutil.copy(path, target)
        if not path.match(f"{WHOLE}.ipynb"):
            cut_after_last_grade(target / path.name)


def score(root: Path, student: str) -> tuple[float, float]:
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{root / 'course' / 'gradebook.db'}") as gradebook:
        submission = gradebook.find_submission(ASSIGNMENT, student)
        return submission.score, submission.max_score


def test_release_strips_solutions_and_autograding_scores_solution_full_and_release_zero(tmp_path):
    roots = {side: course_copy(tmp_path / side) for side in ("solution", "release")}
    released = {side: release(root) for side, root in roots.items()}
    for path in released["release"].glob("*.ipynb"):
        nb = nbformat.read(path, as_version=4)
        text = "\n".join(cell.source for cell in nb.cells)
        assert "### BEGIN SOLUTION" not in text and "### BEGIN HIDDEN TESTS" not in text, path.name
        assert all(not cell.get("outputs") for cell in nb.cells if cell.cell_type == "code"), f"{path.name} has outputs"
        assert "raise NotImplementedError()" in text, f"{path.name} has no exercise left to do"
        for exercise in exercises(roots["release"] / ASSIGNMENT / path.name):
            assert nb.cells[exercise.solution_index].source == exercise.stub, (
                f"{path.name}, {exercise.grade_id}: nbgrader's release differs from the stub test_exercises checks")
    submit(roots["solution"], "solution", roots["solution"] / ASSIGNMENT)
    submit(roots["release"], "release", released["release"], only=RELEASE_GRADED)
    graders = {side: nbgrader(root, "autograde", ASSIGNMENT, "--create", "--force", wait=False)
               for side, root in roots.items()}
    logs = {side: process.communicate()[0] for side, process in graders.items()}
    full, full_max = score(roots["solution"], "solution")
    points = sum(cell.metadata["nbgrader"].get("points", 0) for path in (roots["solution"] / ASSIGNMENT).glob("*.ipynb")
                 for cell in nbformat.read(path, as_version=4).cells if cell.metadata.get("nbgrader", {}).get("grade"))
    assert full_max == points, f"the gradebook counts {full_max} points, the notebooks hold {points}"
    assert full_max > 0 and full == full_max, f"the solutions score {full} of {full_max}\n{logs['solution'][-3000:]}"
    zero, zero_max = score(roots["release"], "release")
    assert zero_max > 0 and zero == 0, f"the release scores {zero} of {zero_max}\n{logs['release'][-3000:]}"
