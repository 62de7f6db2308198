"""The discrete-tie study of the 3D sector at other strip widths (issue 25, item 5; docs/fem.md,
"A 3D sector with discrete ties"): what the assumed width of the tie strips does to the pressure
area over the stroke and to the blind Fig. 5.

Run: ``PYTHONPATH=src python benchmarks/study_strip_width.py [WIDTH_MM ...]`` (default 1 and 4 mm,
in two worker processes; about 5 minutes on two cores). Not a speed benchmark (``make bench`` runs
``bench_*.py``): it measures what an assumption does.

The paper publishes neither the count nor the width of the tie-restraining layers; the shipped
design assumes 8 strips 2 mm wide (``[ties]``), and the report's study (``lssa reproduce
--fe-sector``) runs that. Here the same study (:func:`lssa.fem.sector.solve_tie_study`, the strips
end only: the ring does not depend on the width) runs with the width changed and nothing else, at
125 kPa and y = 0, 10, 20, 30, 40 mm. Printed per width: the net pressure area (F + F_K) / P at each
extension (flagged where the point is not a result: the sector has no contact, so folds that pass
through each other are flagged) and the blind Fig. 5 RMS over the points that are results.
"""

import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace

import numpy as np

from lssa import load_actuator
from lssa.fem.runner import one_blas_thread
from lssa.fem.sector import solve_tie_study
from lssa.io.paper import paper_experiments

warnings.simplefilter("ignore")
P = 0.125  # MPa: Fig. 5's pressure
Y = np.array([0.0, 10.0, 20.0, 30.0, 40.0])  # mm: the extensions at which §3.1 quotes Fig. 5


def study(width: float):
    a = load_actuator("paper")
    a = replace(a, ties=dict(a.ties) | {"width": f"{width} mm"})
    start = time.perf_counter()
    with one_blas_thread():
        _, extension, stiffness = solve_tie_study(a, P, Y, "discrete")
    return width, extension, stiffness, time.perf_counter() - start


def main(widths):
    fig5 = paper_experiments()["fig5"].data
    measured = dict(zip(fig5["extension"].to_numpy(float), fig5["force"].to_numpy(float)))
    with ProcessPoolExecutor(max_workers=min(2, len(widths))) as pool:
        results = list(pool.map(study, widths))
    print(f"8 strips (the shipped count), the report's study section, {P * 1000:g} kPa")
    for width, ex, st, seconds in results:
        fk = dict(zip(st.extension, -st.force))
        rows, errors = [], []
        for y, f, ok in zip(ex.extension, ex.force, ex.trusted):
            area = (f + fk.get(y, np.nan)) / P
            rows.append(f"{y:g} mm {area:.0f}{'' if ok else ' (flagged)'}")
            if ok and y in measured:
                errors.append(f - measured[y])
        rms = (
            f"{np.sqrt(np.mean(np.square(errors))):.1f} N over {len(errors)} points" if errors else "no point"
        )
        print(f"width {width:g} mm ({seconds:.0f} s; {ex.message}):")
        print(f"  pressure area (F + FK)/P [mm²]: {', '.join(rows)}")
        print(
            f"  forces [N]: {', '.join(f'{f:.2f}' for f in ex.force)}; blind Fig. 5 RMS where results: {rms}"
        )


if __name__ == "__main__":
    main([float(w) for w in sys.argv[1:]] or [1.0, 4.0])
