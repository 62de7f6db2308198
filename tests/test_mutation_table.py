"""The mutation table of docs/testing.md describes today's code, or says that it does not.

`make mutate` (tests/mutate.py) writes the table between its markers, each row with the commit it
measured and a SHA-256 of the mutated files as copied for the run. These tests fail when a row
claims numbers for files that have changed since, unless the row says it is stale.
"""

from __future__ import annotations

import importlib.util
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("lssa_mutate", ROOT / "tests" / "mutate.py")
mutate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(mutate)

COMMIT = r"`([0-9a-f]{7,40})`"
has_git = pytest.mark.skipif(
    shutil.which("git") is None or not (ROOT / ".git").exists(), reason="needs the git checkout"
)


def _modules() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["tool"]["mutmut"]["modules"]


def _rows() -> dict[str, dict[str, str]]:
    text = (ROOT / "docs" / "testing.md").read_text("utf-8")
    assert mutate.BEGIN in text and mutate.END in text, "docs/testing.md lost the mutation table's markers"
    return mutate.read_table(text)


def _is_commit(sha: str) -> bool:
    return subprocess.run(["git", "cat-file", "-e", f"{sha}^{{commit}}"], cwd=ROOT).returncode == 0


def test_the_table_has_a_row_with_a_commit_line_for_every_module():
    rows = _rows()
    assert set(rows) == set(_modules()), "the table's modules are not [tool.mutmut.modules]"
    for name, row in rows.items():
        assert re.fullmatch(
            rf"({mutate.NOT_MEASURED} {COMMIT}|{COMMIT}( \+ uncommitted changes)?( \(.*\))?"
            rf"|{mutate.STALE} measured on .*)",
            row["commit"],
        ), f"{name}: commit cell {row['commit']!r}"


@has_git
def test_each_measured_row_names_a_commit_whose_files_equal_todays_or_says_it_is_stale():
    modules = _modules()
    for name, row in _rows().items():
        sha = re.search(COMMIT, row["commit"]).group(1)
        assert _is_commit(sha), f"{name}: {sha} is not a commit of this repository"
        if row["commit"].startswith((mutate.NOT_MEASURED, mutate.STALE)):
            continue  # no claim about today's code
        files = list(modules[name]["mutate"])
        assert row["files sha256"].strip("`") == mutate.files_sha256(files), (
            f"{name}: {', '.join(files)} changed since the mutation run on {sha}; rerun `make mutate "
            f"MODULES={name}` (or `tests/mutate.py --table` to mark the row stale)"
        )
        if "+ uncommitted changes" not in row["commit"]:
            diff = subprocess.run(["git", "diff", "--quiet", sha, "--", *files], cwd=ROOT)
            assert diff.returncode == 0, f"{name}: {', '.join(files)} differ from {sha}"


def test_geometry_and_force_score_at_least_95_percent_on_todays_code():
    # issue 26: geometry and force (with the array tests) >= 95 % of the mutants their tests reach,
    # the survivors left listed as equivalent with why
    rows = _rows()
    for name in ("geometry", "force"):
        row = rows[name]
        assert not row["commit"].startswith(mutate.NOT_MEASURED), f"{name} not measured"
        if row["commit"].startswith(mutate.STALE):
            continue  # the table says so; the hash test above holds it to that
        assert float(row["score"].rstrip(" %")) >= 95.0, f"{name}: {row['score']}"


def test_render_marks_a_row_stale_when_its_files_change_and_fills_in_missing_modules(tmp_path):
    # the writer itself, on a scratch tree: a measured row survives a rewrite while its file is
    # unchanged, turns stale (numbers kept, with the commit they were measured on) when the file
    # changes, and a module never measured gets "not re-measured on <HEAD>" and no numbers.
    (tmp_path / "a.py").write_text("x = 1\n")
    modules = {"a": {"mutate": ["a.py"], "tests": ["t.py"]}, "b": {"mutate": ["b.py"], "tests": ["t.py"]}}
    row = {"module": "a", "mutants": 10, "killed": 9, "survived": 1, "score": "90.0 %"}
    sha = mutate.files_sha256(["a.py"], tmp_path)
    text = "# doc\n"
    text = mutate.render_table(
        text, {"a": mutate._doc_row(row, "`1234567`", sha)}, modules, "1234567", tmp_path
    )
    assert text.startswith("# doc\n") and text.count(mutate.BEGIN) == 1
    rows = mutate.read_table(text)
    assert rows["a"]["commit"] == "`1234567`" and rows["a"]["killed"] == "9"
    assert rows["b"]["commit"] == f"{mutate.NOT_MEASURED} `1234567`" and rows["b"]["killed"] == "-"
    again = mutate.read_table(mutate.render_table(text, {}, modules, "89abcde", tmp_path))
    assert again["a"] == rows["a"] and again["b"]["commit"] == f"{mutate.NOT_MEASURED} `89abcde`"
    (tmp_path / "a.py").write_text("x = 2\n")
    stale = mutate.read_table(mutate.render_table(text, {}, modules, "89abcde", tmp_path))
    assert stale["a"]["commit"] == f"{mutate.STALE} measured on `1234567`, files changed since"
    assert stale["a"]["killed"] == "9"  # kept, now labelled with the commit it was measured on
    assert mutate.files_sha256(["a.py"], tmp_path) != sha
