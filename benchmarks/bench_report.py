"""What the main job costs: the paper's report built and written, its figures, and its FE cases.

Run: ``PYTHONPATH=src python benchmarks/bench_report.py [--fem]``. Prints wall and CPU time of

* building the paper's report without FE, and of writing it with its figures rendered serially
  (the baseline) and in two forked workers (what ``Report.write`` does): their ratio;
* with ``--fem``: the three FE cases solved one after the other (the baseline) and in parallel
  worker processes (what the report does), their ratio, and reading them back from the cache.

On a shared machine the wall times depend on the load; the ratios are measured in the same run.
"""

import sys
import tempfile
import time
from pathlib import Path


def clock(label, fn):
    wall, cpu = time.perf_counter(), time.process_time()
    out = fn()
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    print(f"{label:58} {wall:7.2f} s wall {cpu:7.2f} s CPU (this process)")
    return out, wall


def main() -> None:
    from lssa.report import paper_report
    from lssa.report.build import render_figures
    from lssa.report.style import to_png

    report, _ = clock("paper report built (no FE)", lambda: paper_report(fem=False))
    figures = [f for s in report.sections for f in s.figures]
    _, serial = clock(
        f"{len(figures)} figures rendered one after the other (baseline)",
        lambda: [to_png(f.figure) for f in figures],
    )
    _, parallel = clock(f"{len(figures)} figures rendered in two workers", lambda: render_figures(figures))
    print(f"figures: parallel / serial = {parallel / serial:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        clock("report written (HTML, PNG, JSON)", lambda: report.write(Path(tmp) / "report"))
    if "--fem" not in sys.argv:
        return
    from lssa import load_actuator
    from lssa.fem.runner import solve_cases
    from lssa.report.build import Context
    from lssa.report.sections.fem import _jobs

    actuator = load_actuator("paper")
    _, jobs = _jobs(Context(actuator, [], paper=True))
    _, one = clock(
        "FE: three cases one after the other (baseline)", lambda: solve_cases(actuator, jobs, parallel=False)
    )
    with tempfile.TemporaryDirectory() as cache:
        _, many = clock(
            "FE: three cases in parallel workers", lambda: solve_cases(actuator, jobs, cache=cache)
        )
        _, cached = clock(
            "FE: the same, read from the cache", lambda: solve_cases(actuator, jobs, cache=cache)
        )
    print(f"FE: parallel / one after the other = {many / one:.2f}; cached / fresh = {cached / many:.3f}")


if __name__ == "__main__":
    main()
