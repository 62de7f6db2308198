"""Shared by the benchmark scripts (each runs as ``python benchmarks/bench_*.py``).

Each target a benchmark prints is checked with :func:`target`, which prints the verdict and records a
missed one; :func:`finish` (the script's last call) exits with status 1 when any was missed, so that
``make bench`` fails on a missed target instead of printing it and exiting 0.
"""

import math
import sys
import time

#: Targets missed in this run: (what, text of the value against the target).
MISSED: list[tuple[str, str]] = []
#: How many targets this run checked.
CHECKED = [0]


def best_of(function, repeat: int = 5) -> tuple[float, object]:
    """The shortest of `repeat` wall times of ``function()`` [s], and its last result."""
    best, out = math.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        out = function()
        best = min(best, time.perf_counter() - start)
    return best, out


def target(what: str, value: float, limit: float, unit: str = "", *, at_least: bool = False) -> str:
    """Check `value` against its target (``value <= limit``, or ``>=`` with `at_least`).

    Returns "OK" or "MISSED" (for the benchmark's own line); a missed target, or a value that is
    not a number, is recorded for :func:`finish`.
    """
    CHECKED[0] += 1
    ok = math.isfinite(value) and (value >= limit if at_least else value <= limit)
    if not ok:
        MISSED.append(
            (what, f"{value:.4g}{unit} against the target {'>=' if at_least else '<='} {limit:g}{unit}")
        )
    return "OK" if ok else "MISSED"


def finish() -> None:
    """End the benchmark: a summary line, and exit status 1 when a target was missed."""
    name = sys.argv[0].rsplit("/", 1)[-1]
    if MISSED:
        print(f"{name}: {len(MISSED)} of {CHECKED[0]} targets MISSED:", file=sys.stderr)
        for what, text in MISSED:
            print(f"  {what}: {text}", file=sys.stderr)
        raise SystemExit(1)
    print(f"{name}: all {CHECKED[0]} targets met")
