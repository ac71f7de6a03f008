"""nbgrader's settings for this course (``make student`` writes the student release; see the book's instructor page).

The source is ``notebooks/`` itself: the assignment is called ``notebooks``. Everything nbgrader writes goes under
``course/`` (git ignores it): ``course/release/notebooks/`` (what students get: solutions stubbed, hidden tests
removed, outputs cleared), ``course/submitted/<student>/notebooks/``, ``course/autograded/``, ``course/feedback/``
and the gradebook ``course/gradebook.db``.
"""
import os

c = get_config()  # noqa: F821  (nbgrader provides it)

c.CourseDirectory.course_id = "poar_lite"
ROOT = os.path.dirname(os.path.abspath(__file__))  # the folder of this file
os.makedirs(os.path.join(ROOT, "course"), exist_ok=True)  # the gradebook's folder must exist

c.CourseDirectory.root = ROOT
c.CourseDirectory.source_directory = "."
c.CourseDirectory.release_directory = "course/release"
c.CourseDirectory.submitted_directory = "course/submitted"
c.CourseDirectory.autograded_directory = "course/autograded"
c.CourseDirectory.feedback_directory = "course/feedback"
c.CourseDirectory.solution_directory = "course/solution"
c.CourseDirectory.db_url = f"sqlite:///{os.path.join(ROOT, 'course', 'gradebook.db')}"
# the run folders and caches a notebook writes beside itself are not part of the release
c.CourseDirectory.ignore = [".ipynb_checkpoints", "*.pyc", "__pycache__", "runs", "*.gif", "*.png"]
# the longest cell (a training run) takes a few minutes on 2 laptop cores; nbgrader's default stops it after 30 s
c.ExecutePreprocessor.timeout = 1200
c.Execute.timeout = 1200
