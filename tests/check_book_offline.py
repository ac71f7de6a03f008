"""The built book loads no script, stylesheet or font from the network (a course lab, a train), no page declares a
name twice with ``const`` or ``let`` in its inline scripts (a SyntaxError in the browser), every local script and
stylesheet a page loads exists, and every page with math loads MathJax (else its equations show as raw TeX):
``make book`` runs this.

    python tests/check_book_offline.py book/_build/html

Exits 1, listing each page and address, if any page's <script src>, <link href> or CSS url() is remote, a name is
declared twice with const or let on one page, a local script or stylesheet is missing, or a page has math and no
MathJax script.
"""
from __future__ import annotations

import re
import sys
from pathlib import Path

REMOTE = re.compile(r"""<script[^>]*\ssrc=["'](https?:)?//[^"']+|<link[^>]*\shref=["'](https?:)?//[^"']+"""
                    r"""|url\(\s*["']?(https?:)?//[^)"']+""")


def remote_loads(root: Path) -> list[str]:
    found = []
    for page in sorted(root.rglob("*.html")) + sorted(root.rglob("*.css")):
        for match in REMOTE.finditer(page.read_text(errors="replace")):
            tag = match.group(0)
            if tag.startswith("<link") and not re.search(r"""rel=["'](stylesheet|preload|icon)""", tag):
                continue  # a plain hyperlink-like <link> (canonical, next/prev) loads nothing
            found.append(f"{page.relative_to(root)}: {tag[:160]}")
    return found


INLINE = re.compile(r"<script(?![^>]*\ssrc=)[^>]*>(.*?)</script>", re.S)  # any inline script, attributes or not
DECLARED = re.compile(r"\b(?:const|let)\s+(\w+)")


def top_level(script: str) -> str:
    """``script`` without what its braces enclose: a ``let`` inside a function or block is local to it, and only a
    top-level ``const`` or ``let`` collides with another script's on the same page."""
    out, depth = [], 0
    for char in script:
        depth += char == "{"
        if depth == 0:
            out.append(char)
        depth -= char == "}" and depth > 0
    return "".join(out)


def repeated_declarations(root: Path) -> list[str]:
    """Each page and name that the page's inline scripts declare at their top level with const or let more than
    once."""
    found = []
    for page in sorted(root.rglob("*.html")):
        names = [name for body in INLINE.findall(page.read_text(errors="replace"))
                 for name in DECLARED.findall(top_level(body))]
        found += [f"{page.relative_to(root)}: {name}" for name in sorted(set(names)) if names.count(name) > 1]
    return found


LOADS = re.compile(r"<script[^>]*>|<link[^>]*>")
ATTRIBUTE = {name: re.compile(rf"""\s{name}=["']([^"']*)["']""") for name in ("src", "href", "rel")}


def missing_files(root: Path) -> list[str]:
    """Each page and local script or stylesheet it loads that is not in the build (a browser gets a 404 and says
    nothing on the page)."""
    found = []
    for page in sorted(root.rglob("*.html")):
        if page.relative_to(root).parts[0] == "_static":
            continue  # the theme's Jinja macros, copied as they are: templates, not pages
        for tag in LOADS.findall(page.read_text(errors="replace")):
            values = {name: match[1] for name, pattern in ATTRIBUTE.items() if (match := pattern.search(tag))}
            if tag.startswith("<link") and values.get("rel") != "stylesheet":
                continue  # canonical, next/prev and the like load nothing
            target = (values.get("src") or values.get("href") or "").split("?")[0].split("#")[0]
            if target and ":" not in target and not target.startswith("//") \
                    and not (page.parent / target).resolve().is_file():
                found.append(f"{page.relative_to(root)}: {target}")
    return found


MATH = re.compile(r'class="math')
MATHJAX = re.compile(r"""<script[^>]*\ssrc=["'][^"']*mathjax[^"']*["']""", re.I)


def math_without_mathjax(root: Path) -> list[str]:
    """Each page that has math (Sphinx marks it ``class="math..."``) but loads no MathJax script: its equations
    would show as raw TeX."""
    return [str(page.relative_to(root)) for page in sorted(root.rglob("*.html"))
            if MATH.search(text := page.read_text(errors="replace")) and not MATHJAX.search(text)]


def main(argv: list[str]) -> int:
    root = Path(argv[0] if argv else "book/_build/html")
    if not root.is_dir():
        print(f"{root} is not a built book: run `make book` first", file=sys.stderr)
        return 1
    found, repeated, raw = remote_loads(root), repeated_declarations(root), math_without_mathjax(root)
    missing = missing_files(root)
    for line in found:
        print(f"remote load: {line}", file=sys.stderr)
    for line in missing:
        print(f"missing file: {line}", file=sys.stderr)
    for line in repeated:
        print(f"declared twice: {line}", file=sys.stderr)
    for line in raw:
        print(f"math but no MathJax: {line}", file=sys.stderr)
    print(f"{root}: {'no page loads anything from the network' if not found else f'{len(found)} remote loads'}; "
          f"{'no name declared twice' if not repeated else f'{len(repeated)} names declared twice'}; "
          f"{'every page with math loads MathJax' if not raw else f'{len(raw)} pages with math and no MathJax'}; "
          f"{'every local script and stylesheet exists' if not missing else f'{len(missing)} missing files'}")
    return 1 if found or repeated or raw or missing else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
