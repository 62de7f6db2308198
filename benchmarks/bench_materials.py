"""Benchmark: hyperelastic fits by lssa and by felupe's ConstitutiveMaterial.optimize on Treloar's data.

Run: ``python benchmarks/bench_materials.py``. Prints, per model and load-case combination, the median
fit time, the absolute RMS per load case and the time ratio felupe / lssa, all in this run.

felupe fits the same models (lssa's felupe material, ``lssa.materials.to_felupe``, so both minimize
the same function; felupe's own MR/Yeoh/Ogden need tensortrax or jax) from the same starting point
(lssa's first start), with its default least-squares settings (finite-difference Jacobian).
felupe's ``optimize`` mis-pairs load cases when planar data is given, so the comparison uses the
combinations it handles: uniaxial, and uniaxial + equibiaxial. lssa's fit of all three load cases is
shown on its own. The status column is lssa's verdict (only "ok" is trustworthy). The last block states
issue 4's target (Ogden 3 uniaxial absolute RMS <= 0.045 MPa) with its configuration: the unbounded default
meets it; so does |alpha| <= 30; all three are flagged degenerate on these 25 points.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from _timing import finish, target  # noqa: E402 (benchmarks/ is the script's folder, on sys.path)

from lssa.io.tensile import read_tensile_data  # noqa: E402
from lssa.materials import fit, get_model, to_felupe  # noqa: E402
from lssa.materials.loadcases import principal_stretches  # noqa: E402
from lssa.materials.models import _stack  # noqa: E402

TRELOAR = ROOT / "src" / "lssa" / "data" / "treloar1944.csv"  # Treloar (1944), shipped with lssa

MODELS = [
    "neo_hookean",
    "mooney_rivlin_2",
    "mooney_rivlin_5",
    "mooney_rivlin_9",
    "yeoh_3",
    "ogden_1",
    "ogden_3",
    "arruda_boyce",
    "gent",
]


def median_time(fn, repeats):
    times, result = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), result


def rms(model, params, data):
    m = get_model(model)
    return {
        d.loadcase: float(np.sqrt(np.mean((m.stress(d.loadcase, d.stretch, **params) - d.stress) ** 2)))
        for d in data
    }


def first_start(model, data):
    m = get_model(model)
    if m.linear:
        return {k: 0.1 for k in m.parameter_names}
    lam = np.concatenate([_stack(principal_stretches(d.loadcase, d.stretch)) for d in data], axis=1)
    return m.parameters(m.start(lam, np.concatenate([d.stress for d in data]))[0])


def felupe_fit(model, data, relative):
    import felupe  # noqa: F401

    umat = to_felupe(model, first_start(model, data))
    by = {d.loadcase: [d.stretch, d.stress] for d in data}
    new, res = umat.optimize(
        ux=by.get("uniaxial"), bx=by.get("equibiaxial"), incompressible=True, relative=relative
    )
    params = {k: float(np.asarray(v).ravel()[0]) for k, v in new.kwargs.items()}
    return params, bool(res.success)


def main():
    data = {d.loadcase: d for d in read_tensile_data(TRELOAR)}
    cases = [
        ("uniaxial, absolute", [data["uniaxial"]], "absolute", True),
        ("uniaxial + equibiaxial, relative", [data["uniaxial"], data["equibiaxial"]], "relative", True),
        ("all three, relative", list(data.values()), "relative", False),
    ]
    try:
        import felupe

        have_felupe = True
        felupe_version = felupe.__version__
    except ImportError:  # pragma: no cover
        have_felupe, felupe_version = False, "not installed"
    print(f"Treloar 1944 ({TRELOAR.name}); lssa vs felupe {felupe_version} ConstitutiveMaterial.optimize")
    head = (
        f"{'model':<16} {'data':<33} {'lssa [ms]':>10} {'status':>10} {'RMS ux/bx/ps [MPa]':>24} "
        f"{'felupe [ms]':>12} {'conv':>5} {'RMS ux/bx/ps [MPa]':>24} {'ratio':>7}"
    )
    print(head)
    print("-" * len(head))
    for name, (label, ds, error, compare) in ((m, c) for c in cases for m in MODELS):
        repeats = 50 if get_model(name).linear else 10
        t, result = median_time(lambda: fit(name, ds, error=error), repeats)
        r = "/".join(
            f"{result.rms.get(lc, float('nan')):.4f}"
            for lc in ("uniaxial", "equibiaxial", "planar")
            if lc in result.rms
        )
        line = f"{name:<16} {label:<33} {t * 1e3:10.3f} {result.status[:10]:>10} {r:>24}"
        if compare and have_felupe:
            tf, (params, ok) = median_time(lambda: felupe_fit(name, ds, error == "relative"), 3)
            rf = rms(name, params, ds)
            rfs = "/".join(f"{v:.4f}" for v in rf.values())
            line += f" {tf * 1e3:12.1f} {str(ok):>5} {rfs:>24} {tf / t:7.0f}"
        print(line)
    print("\nTimes are medians (lssa: 50 repeats linear, 10 nonlinear incl. all Ogden starts; felupe: 3).")
    print("Ogden fits in lssa: 12 starts, moduli eliminated (variable projection), exact Jacobian.")
    # issue 4's target (Ogden 3 multi-start <= 100 ms, uniaxial absolute RMS <= 0.045 MPa), stated
    # with its configuration: lssa's default, unbounded exponents (the least-squares optimum, which
    # is degenerate on these 25 points), and |alpha| <= 30 (the tightest bound that meets 0.045)
    ux = [data["uniaxial"]]
    print("\nIssue 4 target, ogden_3, uniaxial, absolute (RMS <= 0.045 MPa, <= 100 ms):")
    for label, bounds in (("unbounded (default)", None), ("|alpha| <= 30", 30.0), ("|alpha| <= 20", 20.0)):
        b = None if bounds is None else {f"alpha{p}": (-bounds, bounds) for p in (1, 2, 3)}
        t, result = median_time(lambda: fit("ogden_3", ux, error="absolute", bounds=b), 10)
        rmsv = result.rms["uniaxial"]
        if bounds == 30.0:  # the configuration the target is stated for (above): it must meet both
            target("ogden_3 |alpha| <= 30, uniaxial RMS", rmsv, 0.045, " MPa")
            target("ogden_3 |alpha| <= 30, multi-start fit", t * 1e3, 100.0, " ms")
        print(
            f"  {label:<20} {t * 1e3:8.1f} ms  RMS {rmsv:.6f} MPa  {'meets' if rmsv <= 0.045 else 'misses'} 0.045  "
            f"status {result.status}"
        )


if __name__ == "__main__":
    main()
    finish()
