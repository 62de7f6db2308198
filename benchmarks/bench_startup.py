"""Benchmark: each command's whole-process time beside ``python -c "import numpy"`` (issue 9).

Every command is run as a user runs it, a fresh process from the console script, and timed as a
whole (start, imports, work, exit); the baseline, ``python -c "import numpy"``, is measured in the
same run, interleaved with the commands so that a busy machine slows both alike. Median of
``--repeat`` runs (at least 5). Targets: ``force``, ``limits``, ``pressure`` and ``--help`` at most
2x the baseline, ``fit-material`` on one file at most 3x.

Run: ``python benchmarks/bench_startup.py [--repeat 7]`` (or ``make bench``). With
``--before DIR`` (a checkout of an earlier version, e.g. ``git archive REV src | tar -x -C DIR``)
each command is also run from ``DIR/src`` in the same run, both as ``python -m lssa``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _timing import finish
from _timing import target as check

ROOT = Path(__file__).resolve().parents[1]
TRELOAR = ROOT / "src" / "lssa" / "data" / "treloar1944.csv"

#: (label, arguments after ``lssa``, target ratio)
COMMANDS = [
    ("lssa --help", ["--help"], 2.0),
    ("force", ["force", "paper", "-p", "125kPa", "-y", "0:40:10"], 2.0),
    ("limits", ["limits", "paper", "-p", "50,125,200kPa"], 2.0),
    ("pressure", ["pressure", "paper", "--target", "50N", "-y", "0:30:10"], 2.0),
    ("fit-material (1 file)", ["fit-material", str(TRELOAR), "--model", "neo_hookean"], 3.0),
]


def lssa_command() -> list[str]:
    script = Path(sys.executable).with_name("lssa")
    return [str(script)] if script.exists() else [sys.executable, "-m", "lssa"]


def once(command: list[str], cwd: str, env: dict | None = None) -> float:
    start = time.perf_counter()
    done = subprocess.run(command, capture_output=True, cwd=cwd, env=env)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{done.stderr.decode(errors='replace')}")
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="runs per command (median; at least 5)")
    parser.add_argument(
        "--before", default=None, help="a checkout of an earlier version to time beside this one"
    )
    options = parser.parse_args()
    repeat = max(5, options.repeat)
    baseline = [sys.executable, "-c", "import numpy"]
    versions = {"now": (lssa_command(), None)}
    if options.before:
        module = [sys.executable, "-m", "lssa"]
        versions = {
            "before": (module, dict(os.environ, PYTHONPATH=str(Path(options.before).resolve() / "src"))),
            "now": (module, dict(os.environ, PYTHONPATH=str(ROOT / "src"))),
        }
    times: dict[tuple[str, str], list[float]] = {}
    numpy_times: list[float] = []
    with tempfile.TemporaryDirectory() as cwd:
        env_cwd = os.fspath(cwd)
        once(baseline, env_cwd)  # warm the file cache for everything once
        for command, env in versions.values():
            for _, args, _ in COMMANDS:
                once([*command, *args], env_cwd, env)
        for _ in range(repeat):  # interleaved: baseline, then every command of every version
            numpy_times.append(once(baseline, env_cwd))
            for version, (command, env) in versions.items():
                for label, args, _ in COMMANDS:
                    times.setdefault((version, label), []).append(once([*command, *args], env_cwd, env))
    base = statistics.median(numpy_times)
    print(f"whole-process start-up, median of {repeat} (interleaved with the baseline)")
    head = "".join(f" {v + ' [ms]':>12} {'ratio':>6}" for v in versions)
    print(f"  {'command':<24}{head} {'target':>7}")
    print(f"  {'python -c import numpy':<24} {base * 1e3:12.1f} {1.0:6.2f}   (baseline)")
    for label, _, target in COMMANDS:
        cells = ""
        for version in versions:
            t = statistics.median(times[(version, label)])
            cells += f" {t * 1e3:12.1f} {t / base:6.2f}"
        now = statistics.median(times[("now", label)]) / base
        print(
            f"  {label:<24}{cells} {target:6.1f}x  {check(f'{label} start-up / import numpy', now, target)}"
        )


if __name__ == "__main__":
    main()
    finish()
