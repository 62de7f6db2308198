"""Mutation testing of lssa, one module against its own tests (``make mutate``).

Run from the repository root::

    .venv/bin/python tests/mutate.py                 # every module in [tool.mutmut.modules]
    .venv/bin/python tests/mutate.py geometry force  # some of them
    .venv/bin/python tests/mutate.py --survivors geometry   # rerun only last run's survivors
    .venv/bin/python tests/mutate.py --list          # the modules and their tests
    .venv/bin/python tests/mutate.py --summary       # the table of the last runs, nothing run
    .venv/bin/python tests/mutate.py fem_section --only 'lssa.fem.section.x__segments_cross__mutmut_*'
                                                     # only the mutants of a changed function

For each module it builds a scratch copy in ``.mutmut/<module>/`` (``src/``, ``tests/`` and a
``pyproject.toml`` whose ``[tool.mutmut]`` mutates only that module's files and selects only its
tests), runs ``mutmut run`` there, then (for a module with ``fresh_process``, the patterns of its
functions that run at import) reruns each such survivor in a fresh Python process: mutmut
forks its workers from a process that has already imported the package, so a mutant in code that
runs at import time (``MODELS = _build()``) is never exercised there and would survive falsely
(or, where mutmut saw no test call it, count as "not reached": such mutants are rerun too).
A mutant that the fresh process kills is recorded as killed in mutmut's own result files (a
"not reached" one that it does not kill, as survived), so ``mutmut results`` / ``mutmut show``
in ``.mutmut/<module>/`` agree with the table printed here.

The table (mutants, killed, survived, not reached by the module's tests, score
killed/(killed+survived)) is printed and written to ``.mutmut/summary.md``, and each module's row
is written into the table of ``docs/testing.md`` between its markers, with the commit measured
(``git rev-parse --short HEAD``, "+ uncommitted changes" when the module's files or tests differ
from it) and a SHA-256 of the mutated files as measured; ``tests/test_mutation_table.py`` fails
when those files have changed since. Rows of modules not run keep their numbers if their files
are unchanged, are marked stale (numbers kept, with the commit they were measured on) if not, and
a module never measured reads "not re-measured on <commit>". ``--table`` only rewrites the table
(marks stale rows), running nothing. Mutants listed as equivalent in ``docs/testing.md`` are
counted apart (they cannot be killed by any test).
"""

from __future__ import annotations

import argparse
import datetime
import fnmatch
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORK = ROOT / ".mutmut"

# exit codes of mutmut's result files (mutmut/stats.py)
KILLED = {1, 3}
SURVIVED = {0}
NO_TESTS = {5, 33}
TIMEOUT = {36, -24, 24, 152, 255}


def _config() -> tuple[dict, dict]:
    data = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))
    base = dict(data["tool"]["mutmut"])
    modules = base.pop("modules")
    return base, modules


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {value!r} to TOML")


def _equivalent() -> set[str]:
    """Mutant names listed as equivalent in docs/testing.md (lines starting with ``- `lssa.``)."""
    text = (
        (ROOT / "docs" / "testing.md").read_text("utf-8") if (ROOT / "docs" / "testing.md").exists() else ""
    )
    names = set()
    for line in text.splitlines():
        if line.startswith("- `lssa."):
            names.update(re.findall(r"`(lssa\.[^`]+__mutmut_\d+)`", line.split(" — ")[0]))
    return names


def _prepare(name: str, spec: dict, base: dict, fresh: bool) -> Path:
    work = WORK / name
    if fresh and work.exists():
        shutil.rmtree(work)
    work.mkdir(parents=True, exist_ok=True)
    for folder in ("src", "tests"):
        target = work / folder
        if target.exists():
            shutil.rmtree(target)
        shutil.copytree(ROOT / folder, target, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    config = dict(base)
    config["only_mutate"] = list(spec["mutate"])
    config["pytest_add_cli_args_test_selection"] = list(spec["tests"])
    lines = ["[tool.mutmut]"] + [f"{key} = {_toml_value(value)}" for key, value in config.items()]
    (work / "pyproject.toml").write_text("\n".join(lines) + "\n", "utf-8")
    return work


def _results(work: Path) -> dict[str, int | None]:
    codes: dict[str, int | None] = {}
    for meta in (work / "mutants").rglob("*.py.meta"):
        codes.update(json.loads(meta.read_text("utf-8"))["exit_code_by_key"])
    return codes


def _mark(work: Path, names: set[str], code: int) -> None:
    """Record exit `code` for the mutants `names` in mutmut's result files."""
    for meta in (work / "mutants").rglob("*.py.meta"):
        data = json.loads(meta.read_text("utf-8"))
        hit = names & data["exit_code_by_key"].keys()
        if hit:
            for key in hit:
                data["exit_code_by_key"][key] = code
            meta.write_text(json.dumps(data, indent=4), "utf-8")


def _restore(work: Path, previous: dict[str, int | None], rerun: set[str]) -> None:
    """Give the mutants a ``--survivors`` run left out their last results back.

    mutmut run with mutant names rewrites its result files with no result (None) for every other
    mutant: without this the table would count only the rerun's kills.
    """
    for meta in (work / "mutants").rglob("*.py.meta"):
        data = json.loads(meta.read_text("utf-8"))
        codes = data["exit_code_by_key"]
        back = {
            k: previous[k]
            for k, v in codes.items()
            if v is None and k not in rerun and previous.get(k) is not None
        }
        if back:
            codes.update(back)
            meta.write_text(json.dumps(data, indent=4), "utf-8")


def _fresh_recheck(work: Path, spec: dict, base: dict, survivors: list[str]) -> set[str]:
    """Run each survivor's tests in a new interpreter with the mutant active from import on."""
    killed = set()
    env = dict(os.environ, PYTHONPATH=str(work / "mutants" / "src"), PY_IGNORE_IMPORTMISMATCH="1")
    args = [a for a in base.get("pytest_add_cli_args", [])]
    for name in survivors:
        env["MUTANT_UNDER_TEST"] = name
        result = subprocess.run(
            [sys.executable, "-m", "pytest", "-x", "-q", *args, *spec.get("fresh_tests", spec["tests"])],
            cwd=work / "mutants",
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            timeout=600,
        )
        if result.returncode != 0:
            killed.add(name)
    return killed


def _import_time(survivors: list[str], spec: dict) -> list[str]:
    """The mutants in functions that run at import (the module's ``fresh_process`` patterns)."""
    patterns = spec["fresh_process"]
    return [k for k in survivors if any(fnmatch.fnmatch(k, p) for p in patterns)]


def run_module(
    name: str,
    spec: dict,
    base: dict,
    max_children: int,
    survivors_only: bool,
    summary_only: bool = False,
    recheck: bool = False,
    only: list[str] | None = None,
) -> dict:
    work = WORK / name
    start = time.monotonic()
    killed_fresh: set[str] = set()
    survived_fresh: set[str] = set()
    if not summary_only:
        previous = _results(work) if survivors_only and work.exists() else {}
        rerun = sorted(k for k, v in previous.items() if v in SURVIVED)
        stored = _stored(work)
        label, sha = commit_label(spec), files_sha256(list(spec["mutate"]))  # the code as copied
        if survivors_only and stored and stored["files sha256"] != sha:
            label += f" (survivors rerun; the first run on {stored['commit']}, other files)"
        work = _prepare(name, spec, base, fresh=not survivors_only)
        (work / "measured.json").write_text(json.dumps({"commit": label, "files sha256": sha}), "utf-8")
        command = [str(Path(sys.executable).parent / "mutmut"), "run", "--max-children", str(max_children)]
        if survivors_only:
            if not rerun:
                print(f"{name}: no survivors to rerun")
            command += rerun
        elif only:
            command += only
        if not survivors_only or rerun:
            subprocess.run(command, cwd=work, check=False)
        if survivors_only and rerun:
            _restore(work, previous, set(rerun))
    if spec.get("fresh_process") and (not summary_only or recheck):
        # only where the module runs code at import (fresh_process = true): a fresh interpreter per
        # mutant costs the whole test file again. Survivors in import-time code are rechecked, and
        # so are the import-time mutants mutmut found "not reached": its forked workers never run
        # that code, so it cannot tell which tests do; in a fresh process every test does.
        codes = _results(work)
        survivors = _import_time(sorted(k for k, v in codes.items() if v in SURVIVED), spec)
        unreached = _import_time(sorted(k for k, v in codes.items() if v in NO_TESTS), spec)
        if survivors or unreached:
            killed_fresh = _fresh_recheck(work, spec, base, survivors + unreached)
            survived_fresh = set(unreached) - killed_fresh
    if killed_fresh:
        _mark(work, killed_fresh, 1)
    if survived_fresh:
        _mark(work, survived_fresh, 0)  # run by the tests after all, and not caught: a survivor
    codes = _results(work)
    if only:  # the table counts the selected mutants only (the others were not run)
        codes = {k: v for k, v in codes.items() if any(fnmatch.fnmatch(k, p) for p in only)}
    elapsed = time.monotonic() - start
    equivalent = _equivalent()
    survived = [k for k, v in codes.items() if v in SURVIVED]
    row = {
        "module": name,
        "mutants": len(codes),
        "killed": sum(v in KILLED for v in codes.values()),
        "timeout": sum(v in TIMEOUT for v in codes.values()),
        "survived": len([k for k in survived if k not in equivalent]),
        "equivalent": len([k for k in survived if k in equivalent]),
        "not reached": sum(v in NO_TESTS for v in codes.values()),
        "fresh-process kills": len(killed_fresh),
        "seconds": round(elapsed),
        "survivors": sorted(k for k in survived if k not in equivalent),
        # a name on the list that this run killed: the list is stale (renumbered mutants)
        "listed but killed": sorted(k for k, v in codes.items() if k in equivalent and v in KILLED),
    }
    caught = row["killed"] + row["timeout"]
    row["score"] = f"{100 * caught / max(caught + row['survived'], 1):.1f} %"
    # not reached counted as survived: every mutant but the listed equivalents
    row["all-mutant score"] = f"{100 * caught / max(row['mutants'] - row['equivalent'], 1):.1f} %"
    stored = _stored(work) or {"commit": None, "files sha256": None}
    if not summary_only and stored["commit"]:  # the run's time, for a later --summary
        stored["seconds"] = row["seconds"]
        (work / "measured.json").write_text(json.dumps(stored), "utf-8")
    row["seconds"] = stored.get("seconds", row["seconds"])
    row["commit"], row["files sha256"] = stored["commit"], stored["files sha256"]
    return row


def _stored(work: Path) -> dict | None:
    """The commit and files' hash a module's last run measured (``.mutmut/<module>/measured.json``)."""
    path = work / "measured.json"
    return json.loads(path.read_text("utf-8")) if path.exists() else None


DOCS = ROOT / "docs" / "testing.md"
BEGIN = "<!-- mutation-table: begin (written by tests/mutate.py, `make mutate`; do not edit by hand) -->"
END = "<!-- mutation-table: end -->"
DOC_COLUMNS = (
    "module",
    "commit",
    "files sha256",
    "mutants",
    "killed",
    "timeout",
    "survived",
    "equivalent",
    "not reached",
    "score",
    "all-mutant score",
    "seconds",
)
NOT_MEASURED = "not re-measured on"
STALE = "stale:"


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()


def files_sha256(paths: list[str], root: Path = ROOT) -> str:
    """The first 12 hex digits of SHA-256 over the files' contents in order (a module's sources)."""
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.encode() + b"\0" + (root / path).read_bytes() + b"\0")
    return digest.hexdigest()[:12]


def _measured_files(spec: dict) -> list[str]:
    """The module's files and its test files (``-k`` expressions and options left out)."""
    tests, skip = [], False
    for arg in spec["tests"]:
        if skip:
            skip = False
        elif arg in ("-k", "-m"):
            skip = True
        elif not arg.startswith("-"):
            tests.append(arg)
    return list(spec["mutate"]) + tests


def commit_label(spec: dict) -> str:
    """``abc1234`` or ``abc1234 + uncommitted changes`` (the module's files or tests differ from HEAD)."""
    head = _git("rev-parse", "--short", "HEAD")
    dirty = _git("status", "--porcelain", "--", *_measured_files(spec))
    return f"`{head}` + uncommitted changes" if dirty else f"`{head}`"


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def read_table(text: str) -> dict[str, dict[str, str]]:
    """The rows of the docs' table between the markers, by module name."""
    if BEGIN not in text or END not in text:
        return {}
    body = text.split(BEGIN, 1)[1].split(END, 1)[0]
    rows = {}
    for line in body.splitlines():
        if line.startswith("| ") and not line.startswith("| module |"):
            cells = _cells(line)
            rows[cells[0]] = dict(zip(DOC_COLUMNS, cells))
    return rows


def _doc_row(row: dict, label: str, sha: str) -> dict[str, str]:
    cells = {c: str(row[c]) for c in DOC_COLUMNS if c in row}
    cells.update({"commit": label, "files sha256": f"`{sha}`"})
    return cells


def _unmeasured(name: str, head: str) -> dict[str, str]:
    return {c: "-" for c in DOC_COLUMNS} | {"module": name, "commit": f"{NOT_MEASURED} `{head}`"}


def render_table(
    text: str, new_rows: dict[str, dict[str, str]], modules: dict, head: str, root: Path = ROOT
) -> str:
    """`text` (docs/testing.md) with its table rewritten: `new_rows` replace their modules' rows; other
    rows are kept if their files still hash as measured, marked stale if not; missing modules are
    marked not re-measured on `head`."""
    old = read_table(text)
    lines = [
        BEGIN,
        "",
        f"Table written {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC at HEAD `{head}` "
        "(each row's commit is the one it was measured on).",
        "",
        "| " + " | ".join(DOC_COLUMNS) + " |",
        "|" + "---|" * len(DOC_COLUMNS),
    ]
    for name, spec in modules.items():
        if name in new_rows:
            row = new_rows[name]
        elif name in old and not old[name]["commit"].startswith(NOT_MEASURED):
            row = dict(old[name])
            measured = row["files sha256"].strip("`")
            if not row["commit"].startswith(STALE) and measured != files_sha256(list(spec["mutate"]), root):
                row["commit"] = f"{STALE} measured on {row['commit']}, files changed since"
        else:
            row = _unmeasured(name, head)
        lines.append("| " + " | ".join(row.get(c, "-") for c in DOC_COLUMNS) + " |")
    lines += ["", END]
    table = "\n".join(lines)
    if BEGIN in text and END in text:
        before, rest = text.split(BEGIN, 1)
        return before + table + rest.split(END, 1)[1]
    return text.rstrip("\n") + "\n\n" + table + "\n"


def write_docs_table(new_rows: dict[str, dict[str, str]], modules: dict) -> None:
    """Rewrite docs/testing.md's table in place (atomically)."""
    text = DOCS.read_text("utf-8")
    out = render_table(text, new_rows, modules, _git("rev-parse", "--short", "HEAD"))
    tmp = DOCS.with_suffix(".md.tmp")
    tmp.write_text(out, "utf-8")
    tmp.replace(DOCS)


COLUMNS = (
    "module",
    "mutants",
    "killed",
    "timeout",
    "survived",
    "equivalent",
    "not reached",
    "score",
    "seconds",
)


def _table(rows: list[dict]) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(str(r[c]) for c in COLUMNS) + " |" for r in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("modules", nargs="*", help="names from [tool.mutmut.modules] (default: all)")
    parser.add_argument("--max-children", type=int, default=1, help="parallel mutmut workers (default 1)")
    parser.add_argument("--survivors", action="store_true", help="rerun only the last run's survivors")
    parser.add_argument("--list", action="store_true", help="print the modules and their tests")
    parser.add_argument("--summary", action="store_true", help="only print the table of the last runs")
    parser.add_argument(
        "--recheck",
        action="store_true",
        help="with --summary: the fresh-process recheck of the last run's survivors",
    )
    parser.add_argument(
        "--only",
        action="append",
        metavar="PATTERN",
        help="run (and count) only the mutants whose names match this fnmatch pattern (repeatable)",
    )
    parser.add_argument(
        "--table",
        action="store_true",
        help="only rewrite docs/testing.md's table (rows whose files changed marked stale), run nothing",
    )
    args = parser.parse_args(argv)
    base, modules = _config()
    if args.table:
        write_docs_table({}, modules)
        return 0
    if args.list:
        for name, spec in modules.items():
            print(f"{name}: {' '.join(spec['mutate'])}  <-  {' '.join(spec['tests'])}")
        return 0
    unknown = [m for m in args.modules if m not in modules]
    if unknown:
        parser.error(f"unknown module {unknown[0]!r}; known: {', '.join(modules)}")
    rows = []
    for name in args.modules or list(modules):
        if args.summary and not (WORK / name / "mutants").exists():
            continue
        row = run_module(
            name,
            modules[name],
            base,
            args.max_children,
            args.survivors,
            args.summary,
            args.recheck,
            args.only,
        )
        rows.append(row)
        print(_table([row]))
        for key in row["survivors"]:
            print(f"  survived: {key}")
        for key in row["listed but killed"]:
            print(f"  listed as equivalent in docs/testing.md but killed (a stale name?): {key}")
    if not args.only:  # --only counts a part of the mutants: not a module's score
        measured = {r["module"]: _doc_row(r, r["commit"], r["files sha256"]) for r in rows if r["commit"]}
        write_docs_table(measured, modules)
    WORK.mkdir(exist_ok=True)
    summary = _table(rows)
    (WORK / "summary.md").write_text(summary + "\n", "utf-8")
    print(summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
