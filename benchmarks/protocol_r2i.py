"""R2i identified from Fig. 6's 0 kg point through the FE, against the shipped protocol (through
Eq. 14's area): the blind Fig. 5 and Fig. 6 of each (issue 25, docs/fem.md, "The blind prediction").

Run: ``PYTHONPATH=src python benchmarks/protocol_r2i.py`` (about 2 minutes on two cores). Not a
speed benchmark (``make bench`` runs ``bench_*.py``): it measures what a choice of protocol does.

The shipped paper design takes R2i = R1o from Fig. 6's ≈ 160 N at 200 kPa and 0 kg through Eq. 14
(A1 + A2 − A3 = 798.9 mm²), so its FE blocked force there is its own (185 N). Here R2i is set
instead so that the FE's blocked force at 200 kPa is 160 N (a secant on R2i), and the wall is
re-fitted to Eq. 10 at n = 26 (the fillet 0.8 t, as shipped), twice round until t moves less than
0.2 µm. Nothing is taken from Fig. 5. Printed: each protocol's R2i, t, FK RMS against Eq. 10, Fig. 5
RMS signed and max(F, 0), Fig. 6 RMS over its 5 points and over the 4 with a load (the 0 kg point
identified R2i), and Eq. 14's blocked force at 200 kPa with that R2i.
"""

import time
import warnings
from dataclasses import replace

import numpy as np

from lssa import load_actuator
from lssa.fem.comparison import static_load_force
from lssa.fem.identify import fem_calibrate
from lssa.fem.model import solve_case, solve_pressure_cases
from lssa.io.paper import paper_experiments

warnings.simplefilter("ignore")
PAPER = load_actuator("paper")
DATA = paper_experiments()
FIG5, FIG6 = DATA["fig5"].data, DATA["fig6"].data
TOP = 0.2  # MPa: Fig. 6's 0 kg point
TARGET = float(FIG6.loc[(FIG6["load"] == 0) & np.isclose(FIG6["pressure"], TOP), "force"].iloc[0])
Y = np.arange(0.0, 41.0, 5.0)  # Eq. 10's extensions, as lssa fem-calibrate identified the shipped wall


def design(r2: float, t: float):
    g = replace(PAPER.geometry, outer_wall_radius=r2, cap_outer_radius=r2)
    return replace(
        PAPER, geometry=g, fem=dict(PAPER.fem) | {"wall_thickness": f"{t} mm", "fold_fillet": f"{0.8 * t} mm"}
    )


def blocked_top(a) -> float:
    curve = solve_case(a, "blocked", pressure=TOP)
    if not curve.complete:
        raise SystemExit(f"blocked ramp to 200 kPa: {curve.message}")
    return float(curve.force[-1])


def through_fe(r2: float, t: float) -> tuple[float, float]:
    for _ in range(4):
        xs, fs = [r2], [blocked_top(design(r2, t)) - TARGET]
        xs.append(r2 - 0.3)
        fs.append(blocked_top(design(xs[-1], t)) - TARGET)
        while abs(fs[-1]) > 0.05:
            xs.append(xs[-1] - fs[-1] * (xs[-1] - xs[-2]) / (fs[-1] - fs[-2]))
            fs.append(blocked_top(design(xs[-1], t)) - TARGET)
        r2 = xs[-1]
        fit = fem_calibrate(design(r2, t), Y, PAPER.stiffness.force(Y), free=("wall_thickness",))
        if not fit.success:
            raise SystemExit(f"wall fit at R2i = {r2:.5f} mm: {fit.message}")
        moved, t = abs(fit.parameters["wall_thickness"] - t), fit.parameters["wall_thickness"]
        if moved < 2e-4:
            break
    return r2, t


def predict(a) -> dict:
    y5, f5 = (FIG5[c].to_numpy(dtype=float) for c in ("extension", "force"))
    _, ext = solve_pressure_cases(a, 0.125, y5)
    fk = solve_case(a, "stiffness", extension=Y)
    ramp = solve_case(a, "blocked", pressure=TOP)
    p6, w6, m6 = (FIG6[c].to_numpy(dtype=float) for c in ("pressure", "load", "force"))
    f6 = static_load_force(ramp, p6, w6)
    loaded = w6 > 0
    return {
        "FK RMS [N]": float(np.sqrt(np.mean((-fk.force - PAPER.stiffness.force(Y)) ** 2))),
        "Fig. 5 RMS signed [N]": float(np.sqrt(np.mean((ext.force - f5) ** 2))),
        "Fig. 5 RMS max(F, 0) [N]": float(np.sqrt(np.mean((np.maximum(ext.force, 0) - f5) ** 2))),
        "Fig. 5 FE [N]": np.round(ext.force, 2).tolist(),
        "all trusted": bool(ext.to_frame()["trusted"].all() and ramp.to_frame()["trusted"].all()),
        "Fig. 6 RMS, 5 points [N]": float(np.sqrt(np.mean((f6 - m6) ** 2))),
        "Fig. 6 RMS, loaded [N]": float(np.sqrt(np.mean((f6[loaded] - m6[loaded]) ** 2))),
        "Eq. 14 blocked at 200 kPa [N]": float(a.blocked_force(TOP).force),
    }


def main() -> None:
    start = time.perf_counter()
    t0 = float(PAPER.fem["wall_thickness"].split()[0])
    r0 = PAPER.geometry.outer_wall_radius
    r2, t = through_fe(r0, t0)
    rows = {
        "through Eq. 14 (shipped)": (r0, t0, predict(PAPER)),
        "through the FE": (r2, t, predict(design(r2, t))),
    }
    for name, (r, tt, out) in rows.items():
        print(f"R2i {name}: {r:.4f} mm, t = {tt:.5f} mm")
        for key, value in out.items():
            print(f"  {key}: {value:.4g}" if isinstance(value, float) else f"  {key}: {value}")
    print(f"wall time {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
