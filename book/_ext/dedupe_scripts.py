"""A Sphinx extension for the book: no page declares the same inline ``const`` twice.

sphinx-thebe adds its inline configuration (``const THEBE_JS_URL = ...; const thebe_selector = ...``) each time
Sphinx is about to read the sources, and jupyter-book's build gets there twice, the second time after the theme has
changed the selectors. The two bodies differ, so Sphinx keeps both and browsers reject the second ``const`` as a
SyntaxError. This keeps, of the inline scripts that declare the same names, the last one (the final configuration).
"""
import re

CONST = re.compile(r"\bconst\s+(\w+)")


def _declared(script) -> tuple:
    body = str(getattr(script, "attributes", {}).get("body", "") or "")
    return tuple(sorted(set(CONST.findall(body))))


def _dedupe(app, pagename, templatename, context, doctree):
    scripts = list(context.get("script_files", []))
    last = {}
    for index, script in enumerate(scripts):
        if _declared(script):
            last[_declared(script)] = index
    # in place: later handlers (sphinx.ext.mathjax adds its script on pages with math) append to this same list
    context["script_files"][:] = [script for index, script in enumerate(scripts)
                                  if not _declared(script) or last[_declared(script)] == index]


def setup(app):
    app.connect("html-page-context", _dedupe, priority=100)  # before any handler that returns a template
    return {"parallel_read_safe": True, "parallel_write_safe": True}
