format: jb-book
root: intro
chapters:
  - file: notebooks/00_environments
  - file: symbols
