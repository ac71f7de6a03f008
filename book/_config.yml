title: poar_lite
author: the poar_lite authors
copyright: "2026"
only_build_toc_files: true
exclude_patterns: [_build, "**/.ipynb_checkpoints"]

execute:
  execute_notebooks: "off"   # the notebooks are committed executed; nbval checks they still agree

html:
  use_repository_button: false
  use_issues_button: false

sphinx:
  # MathJax from the package, not a CDN: the book reads offline (tests/check_book_offline.py checks every page)
  extra_extensions: ["sphinx-mathjax-offline"]
  local_extensions:
    dedupe_scripts: _ext   # each page declares sphinx-thebe's configuration once (book/_ext/dedupe_scripts.py)
  config:
    html_show_copyright: false
    nb_merge_streams: true
    myst_heading_anchors: 3   # links such as glossary.md#greedy-return
    suppress_warnings: ["mystnb.unknown_mime_type"]
