"""The instructor page's table of graded exercises, from the notebooks' nbgrader markup and the kept wrong answers:

    python tests/exercise_table.py      # Markdown, for book/instructors.md
"""
from __future__ import annotations

from exercises import exercises, notebook_files, wrong_answers


def rows() -> list[dict]:
    out = []
    for path in notebook_files():
        kept = wrong_answers(path.name)
        for exercise in exercises(path):
            out.append({"notebook": path.stem, "grade_id": exercise.grade_id, "points": exercise.points,
                        "hidden": exercise.has_hidden_tests, "wrong": len(kept.get(exercise.grade_id, []))})
    return out


if __name__ == "__main__":
    table = rows()
    print("| notebook | exercise (grade id) | points | hidden tests | wrong answers it must fail |")
    print("|---|---|---|---|---|")
    for r in table:
        print(f"| {r['notebook']} | `{r['grade_id']}` | {r['points']:g} | {'yes' if r['hidden'] else 'no'} | {r['wrong']} |")
    print(f"\n{len(table)} exercises, {sum(r['points'] for r in table):g} points, "
          f"{sum(r['hidden'] for r in table)} with hidden tests, {sum(r['wrong'] for r in table)} wrong answers kept")
