"""Benchmark: ``lssa sweep`` of 10⁶ designs × 50 extensions to Parquet, and 10⁷ designs in bounded memory.

Prints its figures, each beside a baseline measured in the same run:

1. Baseline: the bare vectorised force evaluation, ``Actuator.force(P, y).force`` over the same
   10⁶ designs (fields of shape (10⁶, 1)) and 50 extensions, in one call (what
   ``bench_designs.py`` times).
2. The sweep end to end: :func:`lssa.design.sweep.run_sweep` of ``examples/design-space.toml``
   with 10⁶ Sobol designs and 50 extensions each (sampling, designs, force grid, extension limit,
   every output, constraints, Parquet parts written), in this process after the imports.
   Target: <= 2 s. Also: the same ``lssa sweep`` as a fresh process (imports included).
3. Peak memory of a sweep of 10⁷ designs: the same, in a subprocess, its peak resident set
   (``VmHWM`` of ``/proc/self/status``; ``resource.getrusage(RUSAGE_SELF).ru_maxrss`` elsewhere, which
   on Linux keeps the parent's size at the fork) against that of a subprocess that only imports the
   same modules. Target: <= 1 GiB. Run first, while this process is small.

Run: ``python benchmarks/bench_sweep.py [designs] [big]`` (defaults 1000000 10000000; ``0`` for
``big`` skips step 3). The datasets go to a temporary directory, removed afterwards.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import best_of, finish, target

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "examples" / "design-space.toml"

_CHILD = """
import resource, sys, time
from lssa.design import read_spec
from lssa.design.sweep import run_sweep
import scipy.stats, pyarrow.parquet
n = int(sys.argv[1])
if n:
    start = time.perf_counter()
    result = run_sweep(read_spec(sys.argv[2]), sys.argv[3], samples=n)
    print(result.designs, time.perf_counter() - start)
else:
    print(0, 0.0)
# the peak resident set of this process: VmHWM (kB), which starts afresh at exec; ru_maxrss
# (resource.getrusage) would carry the parent's size at the fork over the exec, on Linux
status = dict(line.split(":", 1) for line in open("/proc/self/status"))
hwm = int(status["VmHWM"].split()[0])
print(hwm if hwm else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
"""


def _cpu(f) -> float:
    """CPU time of this process (all its threads) that one call of `f` takes. [s]"""
    start = time.process_time()
    f()
    return time.process_time() - start


def main(count: int = 1_000_000, big: int = 10_000_000) -> None:
    import lssa
    from lssa.design import read_spec
    from lssa.design.sweep import run_sweep

    space = read_spec(SPEC)
    points = space.operating.points
    with tempfile.TemporaryDirectory() as tmp:
        # 3. (first, while this process is small) peak memory of a sweep of `big` designs, against the bare imports
        if big:
            rows = []
            for n in (0, big):
                run = subprocess.run(
                    [sys.executable, "-c", _CHILD, str(n), str(SPEC), str(Path(tmp) / "big.parquet")],
                    check=True,
                    capture_output=True,
                    text=True,
                )
                done, seconds, peak = run.stdout.split()
                rows.append((int(done), float(seconds), int(peak) / 1024))
            (_, _, base), (done, seconds, peak) = rows
            ok = target(f"peak memory, a sweep of {done} designs", peak, 1024.0, " MiB")
            print(
                f"peak resident memory, a sweep of {done} designs: {peak:.0f} MiB (target <= 1024 MiB: {ok})"
            )
            print(f"  the same imports alone (baseline):                          {base:.0f} MiB")
            print(f"  its wall time: {seconds:.1f} s ({done / seconds:.3g} designs/s)")

        # 1. the bare force evaluation of the same designs on 50 extensions (the baseline)
        designs = space.designs(space.sample(count))
        geometry = designs.geometry().expand_dims(-1)
        actuator = lssa.Actuator(geometry, space.base.stiffness)
        y = np.linspace(0.0, 30.0, points)
        t_force = best_of(lambda: actuator.force(space.operating.pressure, y).force, repeat=3)[0]
        # CPU time too: on a machine shared with other work, wall time counts the waits for a core
        cpu_force = min(_cpu(lambda: actuator.force(space.operating.pressure, y).force) for _ in range(3))
        designs = geometry = actuator = None  # free the 10⁶ designs before the sweep

        # 2. the sweep, end to end to Parquet
        times, cpus = [], []
        for i in range(3):
            start, cpu = time.perf_counter(), time.process_time()
            result = run_sweep(space, Path(tmp) / f"s{i}.parquet", samples=count)
            times.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu)
        t_sweep, cpu_sweep = min(times), min(cpus)
        size = sum(p.stat().st_size for p in (Path(tmp) / "s0.parquet").glob("*.parquet"))
        start = time.perf_counter()
        subprocess.run(
            [
                sys.executable,
                "-m",
                "lssa",
                "sweep",
                str(SPEC),
                "-o",
                str(Path(tmp) / "cli.parquet"),
                "--samples",
                str(count),
            ],
            check=True,
            capture_output=True,
        )
        t_cli = time.perf_counter() - start

        print(f"designs x extensions: {count} x {points} = {count * points:.3g} points")
        print(f"  bare force evaluation, Actuator.force(P, y).force (baseline):  {t_force:.3f} s (best of 3)")
        print(
            f"  run_sweep to Parquet, end to end (in process):                {t_sweep:.3f} s (best of 3; "
            f"target <= 2 s: {target('run_sweep to Parquet', t_sweep, 2.0, ' s')}), {t_sweep / t_force:.1f}x the baseline"
        )
        print(f"    {result.chunks} chunks, {size / 1e6:.0f} MB of Parquet")
        print(
            f"  CPU time (all threads): sweep {cpu_sweep:.3f} s, bare force evaluation {cpu_force:.3f} s, "
            f"ratio {cpu_sweep / cpu_force:.1f}"
        )
        print(f"  load average at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
        print(f"  lssa sweep as a fresh process (imports, progress, summary):   {t_cli:.3f} s")


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
    finish()
