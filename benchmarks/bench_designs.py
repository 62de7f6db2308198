"""Benchmark: the force model over 10⁶ designs × 50 extensions, in one call (designs as arrays).

Prints its figures and the ratio against baselines measured in the same run:

1. ``Actuator.force(P, y).force`` (Eq. 14 through :class:`lssa.ForceResult`) with a
   :class:`lssa.SleeveGeometry` whose fields are arrays of shape (10⁶, 1) and y of shape (50,),
   against one hand-written, fused numpy expression of Eq. 14 over the same arrays, written as
   the paper states it (θ by arcsin, then cos θ). Targets: <= 2 s, ratio <= 1.3.
2. The same against a second hand-written expression that already uses cos θ = sqrt(1 - sin²θ),
   the identity lssa's model uses: the ratio there is the cost of lssa's own bookkeeping (NaN
   outside the stroke, rounding at the stroke, the result object) alone.
3. The cost of building (and validating) the array of 10⁶ designs, once.
4. For information: the extension limit (a root per design, :func:`lssa.extension_limit`) of
   10⁵ of the designs in one call, against a loop of one-design calls over 10³ of them.

Run: ``python benchmarks/bench_designs.py [designs] [extensions]`` (or ``make bench``).
"""

from __future__ import annotations

import sys
import time

import numpy as np
from _timing import best_of, finish, target

import lssa


def designs(count: int, seed: int = 1) -> dict[str, np.ndarray]:
    """Random, valid designs around the paper's actuator, each field of shape (count, 1)."""
    rng = np.random.default_rng(seed)
    r1o = rng.uniform(22.0, 28.0, count)
    r2i = rng.uniform(24.0, 28.0, count)
    fields = {
        "cap_outer_radius": r1o,
        "cap_inner_radius": r1o - rng.uniform(2.0, 6.0, count),
        "outer_wall_radius": r2i,
        "inner_wall_radius": r2i - rng.uniform(3.0, 7.0, count),
        "fold_length": rng.uniform(6.0, 10.0, count),
        "fold_angle": rng.uniform(0.0, 0.3, count),
        "fold_walls": rng.integers(4, 7, count),
    }
    return {k: v[:, None] for k, v in fields.items()}


def fused_arcsin(p, y, d, c):
    # Eq. 14 as printed (Eqs 6-8 with θ(y) from the fold kinematics), one numpy expression.
    theta = np.arcsin(np.sin(d["fold_angle"]) + y / (d["fold_walls"] * d["fold_length"]))
    area = np.pi * (d["cap_outer_radius"] ** 2 - d["cap_inner_radius"] ** 2) + 2 * np.pi * d[
        "fold_length"
    ] * np.cos(theta) * (d["outer_wall_radius"] - d["inner_wall_radius"])
    return p * area - (((c[0] * y + c[1]) * y + c[2]) * y + c[3])


def fused_sqrt(p, y, d, c):
    # The same with cos θ = sqrt(1 - sin²θ) (0 <= θ <= 90°), the identity lssa uses.
    sine = np.sin(d["fold_angle"]) + y / (d["fold_walls"] * d["fold_length"])
    area = np.pi * (d["cap_outer_radius"] ** 2 - d["cap_inner_radius"] ** 2) + 2 * np.pi * d[
        "fold_length"
    ] * np.sqrt(1 - sine * sine) * (d["outer_wall_radius"] - d["inner_wall_radius"])
    return p * area - (((c[0] * y + c[1]) * y + c[2]) * y + c[3])


def main(count: int = 1_000_000, points: int = 50) -> None:
    d = designs(count)
    y = np.linspace(0.0, 30.0, points)
    p = 0.125
    c = lssa.PAPER_EQ10.coefficients
    start = time.perf_counter()
    geometry = lssa.SleeveGeometry(**d)
    build = time.perf_counter() - start
    actuator = lssa.Actuator(geometry, lssa.PAPER_EQ10)

    ours = actuator.force(p, y).force
    with np.errstate(invalid="ignore"):
        reference = fused_arcsin(p, y, d, c)
    assert ours.shape == (count, points)
    np.testing.assert_allclose(ours, reference, rtol=1e-9, atol=1e-9, equal_nan=True)
    del ours, reference

    t_lssa = best_of(lambda: actuator.force(p, y).force, repeat=5)[0]
    with np.errstate(invalid="ignore"):
        t_arcsin = best_of(lambda: fused_arcsin(p, y, d, c), repeat=5)[0]
        t_sqrt = best_of(lambda: fused_sqrt(p, y, d, c), repeat=5)[0]
    print(f"designs x extensions: {count} x {points} = {count * points:.3g} points (best of 5)")
    print(f"  SleeveGeometry of {count} designs (built and validated once): {build:.3f} s")
    ok = target("Actuator.force on the designs x extensions", t_lssa, 2.0, " s")
    print(
        f"  lssa Actuator.force(P, y).force, one call:                    {t_lssa:.3f} s  (target <= 2 s: {ok})"
    )
    print(f"  fused numpy Eq. 14, arcsin then cos (baseline):              {t_arcsin:.3f} s")
    print(
        f"  ratio lssa / fused Eq. 14:                                   {t_lssa / t_arcsin:.2f}  "
        f"(target <= 1.3: {target('Actuator.force / fused Eq. 14', t_lssa / t_arcsin, 1.3)})"
    )
    print(f"  fused numpy Eq. 14 with cos = sqrt(1 - sin^2):               {t_sqrt:.3f} s")
    print(f"  ratio lssa / fused sqrt form (bookkeeping alone):            {t_lssa / t_sqrt:.2f}")

    few = min(count, 100_000)
    sub = lssa.Actuator(lssa.SleeveGeometry(**{k: v[:few, 0] for k, v in d.items()}), lssa.PAPER_EQ10)
    start = time.perf_counter()
    limit = sub.extension_limit(p)
    t_roots = time.perf_counter() - start
    loop = min(few, 1000)
    start = time.perf_counter()
    for i in range(loop):
        lssa.Actuator(
            lssa.SleeveGeometry(**{k: v[i, 0].item() for k, v in d.items()}), lssa.PAPER_EQ10
        ).extension_limit(p)
    t_loop = (time.perf_counter() - start) * few / loop
    print(
        f"extension limit of {few} designs at {p * 1000:g} kPa, one call: {t_roots:.3f} s "
        f"({int(limit.success.sum())} converged; {limit.message})"
    )
    print(
        f"  a loop of one-design calls, extrapolated from {loop}:         {t_loop:.1f} s  (ratio {t_loop / t_roots:.0f}x)"
    )


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
    finish()
