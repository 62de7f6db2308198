"""Benchmark: FE stiffness samples on a local Dask cluster, two workers against one.

Prints, in one run, the wall time of :func:`lssa.design.surrogate.fe_samples` for the same designs
(Sobol samples of ``examples/surrogate.toml``, the FE stiffness case 0-40 mm in 5 mm steps, one
design a task, each into an empty directory so nothing is read back):

1. Baseline: a ``LocalCluster`` of one worker process (one thread).
2. The same on two worker processes. Target: >= 1.6x the baseline (the issue's figure on the
   2-core machine; the ideal is 2x, less the workers' start-up and the client's writes).

Both clusters are started and warmed (felupe imported on every worker) before the clock starts, so
the figures are of the FE samples, not of process start-up. The same forces must come back from
both: a speed-up that changed an answer is no speed-up.

Run: ``python benchmarks/bench_distributed.py [designs]`` (default 6).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import finish, target

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "examples" / "surrogate.toml"


def _warm() -> str:
    import felupe

    import lssa.fem  # noqa: F401

    return felupe.__version__


def _run(space, x, workers: int):
    from lssa.design import distributed
    from lssa.design.surrogate import fe_samples

    client = distributed.connect(workers=workers)
    try:
        client.run(_warm)  # every worker imports felupe and lssa.fem before the clock starts
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            samples = fe_samples(space, x, tmp, client=client)
            took = time.perf_counter() - start
    finally:
        distributed.close(client)
    return took, np.array([s.stiffness for s in samples])


def main() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from lssa.design import read_spec

    n = int(sys.argv[1]) if len(sys.argv) > 1 else 6
    space = read_spec(SPEC)
    x = space.sample(n, "sobol")
    print(f"{n} FE stiffness samples of {SPEC.name} (0-40 mm, 9 extensions each), one design a task")
    one, fk1 = _run(space, x, 1)
    print(f"  one local worker (baseline):  {one:6.2f} s ({one / n:.2f} s a design)")
    two, fk2 = _run(space, x, 2)
    speedup = one / two
    print(
        f"  two local workers:            {two:6.2f} s, {speedup:.2f}x the baseline "
        f"(target >= 1.6x: {target('two workers against one', speedup, 1.6, 'x', at_least=True)})"
    )
    same = np.array_equal(fk1, fk2, equal_nan=True)
    print(f"  the same FK(y) from both: {'yes, to the bit' if same else 'NO'}")
    target("the same forces from one and two workers", 0.0 if same else 1.0, 0.0)
    print(f"  load average at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    finish()


if __name__ == "__main__":
    main()
