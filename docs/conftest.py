"""pytest in docs/: the Markdown pages' doctests only (`--doctest-glob=*.md`).

The Sphinx configuration and the gallery are not modules to import under `--doctest-modules`
(the gallery's scripts run in `make docs`), nor is what a build writes.
"""

collect_ignore = ["conf.py"]
collect_ignore_glob = ["gallery/*", "auto_examples/*", "_build/*"]
