"""The checks ``make book`` runs on the built site (``check_book_offline.py``, ``check_book_js.py``), on made-up
pages: each catches the fault it names and passes a page without it."""
from __future__ import annotations

import shutil

import pytest
from check_book_js import browser, main as open_pages
from check_book_offline import math_without_mathjax, missing_files, remote_loads, repeated_declarations

GOOD = """<html><head><script src="_static/mathjax/tex-chtml.js"></script>
<link rel="stylesheet" href="_static/theme.css"><link rel="canonical" href="https://example.org/page.html">
<script data-cfasync="false">function f() { let i = 0; return i; }</script>
<script>function g() { let i = 1; return i; } const shared = 1;</script></head>
<body><span class="math notranslate">\\(x\\)</span></body></html>"""


def site(tmp_path, **pages):
    for name, text in pages.items():
        (tmp_path / f"{name}.html").write_text(text)
    return tmp_path


def site_with_files(tmp_path, **pages):
    root = site(tmp_path, **pages)
    (root / "_static" / "mathjax").mkdir(parents=True)
    (root / "_static" / "mathjax" / "tex-chtml.js").write_text("")
    (root / "_static" / "theme.css").write_text("")
    return root


def test_a_clean_page_passes_every_static_check(tmp_path):
    root = site_with_files(tmp_path, good=GOOD)
    assert remote_loads(root) == [] and repeated_declarations(root) == [] and math_without_mathjax(root) == []
    assert missing_files(root) == []


def test_a_local_script_or_stylesheet_not_in_the_build_is_caught(tmp_path):
    root = site_with_files(tmp_path, good=GOOD)
    (root / "_static" / "theme.css").unlink()
    assert missing_files(root) == ["good.html: _static/theme.css"]
    # attributes in another order, a query string: the same file, still missing
    site(root, reordered=GOOD.replace('rel="stylesheet" href="_static/theme.css"',
                                      'href="_static/theme.css?v=1" rel="stylesheet"'))
    assert missing_files(root) == ["good.html: _static/theme.css", "reordered.html: _static/theme.css"]


def test_a_remote_script_or_stylesheet_is_caught(tmp_path):
    root = site(tmp_path, cdn=GOOD.replace('src="_static/mathjax', 'src="https://cdn.example.org/mathjax'),
                font=GOOD.replace('href="_static/theme.css"', 'href="//fonts.example.org/font.css"'))
    assert [line.split(":")[0] for line in remote_loads(root)] == ["cdn.html", "font.html"]


def test_a_name_declared_twice_at_top_level_is_caught_in_any_inline_script(tmp_path):
    twice = GOOD.replace("<script data-cfasync=\"false\">", "<script data-cfasync=\"false\">const shared = 2; ")
    root = site(tmp_path, twice=twice)
    assert repeated_declarations(root) == ["twice.html: shared"]


def test_math_without_mathjax_is_caught(tmp_path):
    root = site(tmp_path, raw=GOOD.replace("mathjax/tex-chtml.js", "theme.js"))
    assert math_without_mathjax(root) == ["raw.html"]


@pytest.mark.skipif(browser() is None, reason="no Chromium on this machine (apt-get install chromium)")
def test_the_browser_check_catches_an_uncaught_error(tmp_path, capsys):
    clean = tmp_path / "clean"
    clean.mkdir()
    (clean / "page.html").write_text("<html><body><script>const a = 1;</script></body></html>")
    assert open_pages(clean) == 0
    broken = tmp_path / "broken"
    shutil.copytree(clean, broken)
    (broken / "error.html").write_text("<html><body><script>const a = 1;</script><script>const a = 2;</script>"
                                       "</body></html>")
    assert open_pages(broken) == 1
    assert "error.html: Uncaught SyntaxError" in capsys.readouterr().out
