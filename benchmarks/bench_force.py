"""Benchmark: the force model over a 1000 x 1000 pressure x extension grid, and CLI start-up.

Prints its figures and the ratio against a baseline measured in the same run:

1. ``lssa.net_force`` (Eq. 14) on the grid vs one hand-written, fused numpy expression of Eq. 14
   on the same grid (target: ratio <= 1.3).
2. ``lssa --help`` wall time vs ``python -c "import numpy"`` (target: ratio <= 2).

Run: ``python benchmarks/bench_force.py`` (or ``make bench``).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from _timing import best_of, finish, target

import lssa


def fused(p, y, g, c):
    # Eq. 14 written out by hand, with the same fold kinematics, as one numpy expression.
    theta = np.arcsin(np.sin(g.fold_angle) + y / (g.fold_walls * g.fold_length))
    area = np.pi * (g.cap_outer_radius**2 - g.cap_inner_radius**2) + 2 * np.pi * g.fold_length * np.cos(
        theta
    ) * (g.outer_wall_radius - g.inner_wall_radius)
    return p * area - (((c[0] * y + c[1]) * y + c[2]) * y + c[3])


def wall_time(command: list[str], repeat: int = 7) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    actuator = lssa.load_actuator("paper")
    g, k = actuator.geometry, actuator.stiffness
    p = np.linspace(0.0, 0.2, 1000)[:, None]
    y = np.linspace(0.0, 40.0, 1000)[None, :]
    ours = lssa.net_force(p, y, g, k)
    np.testing.assert_allclose(ours, fused(p, y, g, k.coefficients), rtol=1e-12, atol=1e-9)

    t_lssa = best_of(lambda: lssa.net_force(p, y, g, k), repeat=15)[0]
    t_fused = best_of(lambda: fused(p, y, g, k.coefficients), repeat=15)[0]
    t_components = best_of(lambda: actuator.force(p, y).to_frame(), repeat=5)[0]
    points = p.size * y.size
    print("force model, 1000 x 1000 (P, y) grid, best of 15")
    print(f"  lssa.net_force          {t_lssa * 1e3:8.2f} ms  {points / t_lssa / 1e6:8.1f} Mpoints/s")
    print(
        f"  fused numpy Eq. 14      {t_fused * 1e3:8.2f} ms  {points / t_fused / 1e6:8.1f} Mpoints/s  (baseline)"
    )
    ok = target("net_force / fused Eq. 14", t_lssa / t_fused, 1.3)
    print(f"  ratio lssa / baseline   {t_lssa / t_fused:8.2f}     (target <= 1.3: {ok})")
    print(f"  with all components as a DataFrame: {t_components * 1e3:.1f} ms")

    script = Path(sys.executable).with_name("lssa")
    cli = [str(script), "--help"] if script.exists() else [sys.executable, "-m", "lssa", "--help"]
    t_help = wall_time(cli)
    t_numpy = wall_time([sys.executable, "-c", "import numpy"])
    print("start-up, median of 7")
    print(f"  lssa --help              {t_help * 1e3:8.1f} ms")
    print(f"  python -c 'import numpy' {t_numpy * 1e3:8.1f} ms  (baseline)")
    ok = target("lssa --help / import numpy", t_help / t_numpy, 2.0)
    print(f"  ratio                    {t_help / t_numpy:8.2f}     (target <= 2: {ok})")


if __name__ == "__main__":
    main()
    finish()
