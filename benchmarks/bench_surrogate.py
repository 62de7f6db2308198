"""Benchmark: the stiffness surrogate's prediction over 10⁶ designs, beside the fixed-stiffness sweep.

Prints, in one run:

1. Baseline: :func:`lssa.design.sweep.evaluate` of 10⁶ Sobol designs of ``examples/surrogate.toml``
   with ``stiffness = "fixed"`` (every output of a sweep chunk, FK(y) the base design's Eq. 10).
2. :meth:`lssa.design.surrogate.Surrogate.predict` of the same 10⁶ designs: FK at 0, 5, ..., 40 mm
   with its standard deviation (nine GPs) and the inside-the-sampled-space flag. The model is the
   one at MODEL (``lssa surrogate examples/surrogate.toml -o DIR``: DIR/model.json), or, without
   one, a model of the same size (16 designs) trained on a closed-form stand-in for the FE (the
   prediction's cost depends on the number of training designs and parameters, not on the FE).
3. With MODEL: its held-out FE error at 20 and 40 mm against the issue's target (<= 5 % of FK).

Run: ``python benchmarks/bench_surrogate.py [MODEL] [designs]`` (default designs 1000000).
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
from _timing import best_of, finish, target

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "examples" / "surrogate.toml"


def stand_in(space, row, extension):
    theta0, s, t = row
    y = np.asarray(extension, dtype=float)
    k = 2.1 * (t / 0.793) ** 3 * (4.5 / s) ** 2 * (1 + 0.8 * np.sin(theta0 - np.radians(25)))
    return {"stiffness": list(k * y + 4.1e-4 * y**3), "complete": True, "message": "stand-in", "seconds": 0.0}


def main() -> None:
    from lssa.design import read_spec
    from lssa.design import surrogate as S
    from lssa.design.sweep import evaluate

    model_path = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] != "-" else None
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1_000_000
    space = read_spec(SPEC)
    fixed = replace(space, stiffness="fixed")
    x = space.sample(n, "sobol")
    base, _ = best_of(lambda: evaluate(fixed.designs(x)), repeat=2)
    print(f"baseline: sweep outputs (fixed FK) of {n} designs: {base:.2f} s")
    if model_path:
        model = S.load(model_path)
        what = f"model {model_path} ({model.x.shape[0]} FE designs)"
    else:
        with tempfile.TemporaryDirectory() as tmp:
            model = S.train(
                space,
                tmp,
                samples=16,
                held_out=0,
                solve=stand_in,
                key=lambda s, r, e: "k" + "-".join(map(str, r)),
            ).model
        what = "a 16-design model of a closed-form stand-in"
    took, p = best_of(lambda: model.predict(x), repeat=2)
    print(
        f"surrogate: FK at {model.extension.size} extensions + std + inside flag of {n} designs, {what}: "
        f"{took:.2f} s ({took / base:.2f}x the baseline; {1e6 * took / n:.2f} s per 10^6 designs); "
        f"{100 * p.inside.mean():.1f} % inside the sampled space"
    )
    if model_path and model.held_out is not None:
        h = model.held_out
        for y, rms, top in zip(h.extension, h.rms_percent, h.max_percent):
            print(
                f"held-out FE error at {y:g} mm: RMS {rms:.2f} %, max {top:.2f} % (target <= 5 %): "
                + target(f"held-out max error at {y:g} mm", top, 5.0, " %")
            )
    finish()


if __name__ == "__main__":
    main()
