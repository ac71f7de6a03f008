"""Once the repository is public: Colab badges and a setup cell in every notebook, launch buttons in the book.

    python book/publish.py https://github.com/OWNER/NAME [--branch main]

* each notebook's first cell gets an "Open in Colab" badge under its title, pointing at the notebook on ``--branch``;
* each notebook gets a first code cell (id ``colab-setup``, hidden in the book) that installs the course from the
  repository where ``poar_lite`` cannot be imported (a fresh Colab machine) and does nothing where it can (``make
  lab``, nbval, Binder, your own ``.venv``), so the stored outputs and nbval are unchanged;
* ``book/_config.yml`` gets the repository, its button, and Binder and Colab launch buttons.

Running it again with the same arguments changes nothing; with another URL it replaces the old one. Commit what
it changed. (The repository's address is not known before it is published, which is why this is a command.)
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
GITHUB = re.compile(r"^https://github\.com/(?P<owner>[A-Za-z0-9-]+)/(?P<name>[A-Za-z0-9._-]+?)(\.git)?/?$")
BADGE = "[![Open in Colab](https://colab.research.google.com/assets/colab-badge.svg)]"
SETUP_ID = "colab-setup"
SETUP = '''\
# On Colab (or wherever poar_lite is not installed) this installs the course from its repository, a few minutes;
# where it is installed already (make lab, nbval, Binder, your own .venv) it does nothing.
import importlib.util

if importlib.util.find_spec("poar_lite") is None:
    %pip install --quiet "poar_lite @ git+{url}@{branch}"
    importlib.invalidate_caches()'''


def parse_repository(url: str) -> tuple[str, str]:
    """``(owner, name)`` of a GitHub repository URL; a ValueError naming the argument otherwise."""
    match = GITHUB.match(url.strip())
    if match is None:
        raise ValueError(f"repository: expected https://github.com/OWNER/NAME, got {url!r}")
    return match["owner"], match["name"]


def colab_link(owner: str, name: str, branch: str, notebook: str) -> str:
    return f"https://colab.research.google.com/github/{owner}/{name}/blob/{branch}/notebooks/{notebook}"


def publish_notebook(path: Path, owner: str, name: str, branch: str) -> None:
    """The badge under the first cell's title line and the setup cell before the first code cell, in place."""
    nb = nbformat.read(path, as_version=4)
    first = nb.cells[0]
    if first.cell_type != "markdown" or not first.source.startswith("# "):
        raise ValueError(f"{path.name}: the first cell must be the markdown title ('# ...')")
    title, _, rest = first.source.partition("\n")
    rest = "\n".join(line for line in rest.split("\n") if not line.startswith(BADGE)).lstrip("\n")
    first.source = f"{title}\n\n{BADGE}({colab_link(owner, name, branch, path.name)})\n\n{rest}".rstrip("\n")
    nb.cells = [cell for cell in nb.cells if cell.get("id") != SETUP_ID]
    setup = nbformat.v4.new_code_cell(SETUP.format(url=f"https://github.com/{owner}/{name}", branch=branch))
    setup.id = SETUP_ID
    setup.metadata["tags"] = ["remove-cell"]  # the book has launch buttons instead
    code = next(i for i, cell in enumerate(nb.cells) if cell.cell_type == "code")
    nb.cells.insert(code, setup)
    nbformat.write(nb, path)


def publish_config(path: Path, owner: str, name: str, branch: str) -> None:
    """``repository`` and ``launch_buttons`` blocks in the book's ``_config.yml``, its two buttons on, in place."""
    text = path.read_text()
    text = text.split("\n# published: ")[0]  # an earlier run's blocks, at the end
    text = text.replace("use_repository_button: false", "use_repository_button: true")
    text = text.replace("use_issues_button: false", "use_issues_button: true")
    blocks = (f"# published: python book/publish.py https://github.com/{owner}/{name} --branch {branch}\n"
              f"repository:\n  url: https://github.com/{owner}/{name}\n"
              # paths from the top of the repository: the notebooks live in notebooks/ (book/notebooks is a link,
              # which GitHub does not follow)
              f"  path_to_book: \"\"\n  branch: {branch}\n"
              "launch_buttons:\n  binderhub_url: https://mybinder.org\n"
              "  colab_url: https://colab.research.google.com\n  notebook_interface: jupyterlab\n")
    path.write_text(text.rstrip("\n") + "\n" + blocks)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python book/publish.py", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("repository", help="https://github.com/OWNER/NAME")
    parser.add_argument("--branch", default="main")
    parser.add_argument("--root", type=Path, default=ROOT, help="the repository's folder (default: this one)")
    args = parser.parse_args(argv)
    try:
        owner, name = parse_repository(args.repository)
    except ValueError as error:
        print(error, file=sys.stderr)
        return 2
    notebooks = sorted((args.root / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    for path in notebooks:
        publish_notebook(path, owner, name, args.branch)
    publish_config(args.root / "book" / "_config.yml", owner, name, args.branch)
    print(f"{len(notebooks)} notebooks and book/_config.yml now point at https://github.com/{owner}/{name} "
          f"({args.branch}); commit them")
    return 0


if __name__ == "__main__":
    sys.exit(main())
