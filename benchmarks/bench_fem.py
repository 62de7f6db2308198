"""Mesh convergence, cost and checks of the FE model of the paper's sleeve (issue 8, item 6).

Run: ``PYTHONPATH=src python benchmarks/bench_fem.py [--quick] [--variants]``. Prints, for each mesh: DOFs,
Newton iterations (failed attempts included), wall time, FK at 15 mm and 40 mm (stiffness case,
0-40 mm, zero pressure) and the blocked force at 75 kPa (below the limit point of the pressure
ramp), each against the finest mesh and against the limit extrapolated through the wall; then the three cases of the default mesh with the checks of
every point (stable, lowest eigenvalue, penetration), the time of the stiffness case against the
3 s target, of all three cases against 10 s (one after the other, and in two worker processes as
the report solves them), of the FE identification of the wall thickness against
60 s, and the load of the machine (1-minute load average
over the cores) at the start and the end, since the machine is shared. Last, the default (adaptive)
load ramp against fixed steps (its baseline) on the paper design, to 200 kPa blocked and over the
stroke at 125 kPa, and with ``--variants`` on the audit's variants of issue 25 (n = 20-28 fold
walls, wall 0.45-0.8 mm, ties x1-x30).

The baseline of the ratio is the stiffness case of the old default mesh (Q1 0.5 mm x 2), measured in the
same run.
"""

import multiprocessing
import os
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from _timing import finish, target

from lssa import load_actuator
from lssa.fem import SectionSettings
from lssa.fem.identify import fem_calibrate
from lssa.fem.model import solve_case, solve_pressure_cases
from lssa.fem.runner import one_blas_thread
from lssa.fem.section import section_settings

warnings.simplefilter("ignore")
QUICK = "--quick" in sys.argv


def load() -> str:
    one, _, _ = os.getloadavg()
    return f"load average {one:.2f} on {os.cpu_count()} cores"


print(f"start: {load()}")
actuator = load_actuator("paper")
y = np.linspace(5.0, 40.0, 8)
# Q1/P0 and Q2/P0 (felupe's nearly-incompressible solid: constant pressure and volume ratio in
# each cell). Through the wall both converge from below, about as 1/m² in the number m of cells
# through it (with P0 a cell may bend with a volume change varying across it; more cells enforce
# incompressibility more closely): the 9-node series 0.25 mm x4, 0.25 mm x5, 0.2 mm x6 follows
# f(m) = f_inf - C/m² to 0.3 %. The reference is that series' limit, extrapolated from x6 and x7
# (both 0.2 mm along the wall, so that only the cells through it differ).
meshes = [
    ("Q1 0.5 mm x2 (old default)", SectionSettings(element_size=0.5, elements_through_wall=2)),
    ("Q1 0.25 mm x3", SectionSettings(element_size=0.25, elements_through_wall=3)),
    ("Q1 0.25 mm x4 (default)", SectionSettings()),
]
if not QUICK:
    meshes += [
        ("Q1 0.2 mm x4", SectionSettings(element_size=0.2, elements_through_wall=4)),
        ("Q2 0.25 mm x4", SectionSettings(element_size=0.25, elements_through_wall=4, element_order=2)),
        ("Q2 0.25 mm x5", SectionSettings(element_size=0.25, elements_through_wall=5, element_order=2)),
        ("Q2 0.2 mm x6", SectionSettings(element_size=0.2, elements_through_wall=6, element_order=2)),
        (
            "Q2 0.2 mm x7 (finest)",
            SectionSettings(element_size=0.2, elements_through_wall=7, element_order=2),
        ),
    ]
rows = []
head = f"{'mesh':27} {'dofs':>6} {'newton':>7} {'time [s]':>9} {'FK(15) [N]':>11} {'FK(40) [N]':>11} {'F(75 kPa) [N]':>14}  checks"
print(head)
for name, s in meshes:
    st = solve_case(actuator, "stiffness", extension=y, settings=s)
    bl = solve_case(actuator, "blocked", pressure=0.075, settings=s, pressure_steps=3)
    fk15, fk40 = -st.force[list(st.extension).index(15.0)], -st.force[-1]
    ok = bool(st.trusted.all() and bl.trusted.all())
    rows.append((name, st, bl, fk15, fk40, bl.force[-1]))
    iters = st.newton_iterations + bl.newton_iterations
    print(
        f"{name:27} {st.dofs:>6} {iters:>7} {st.wall_time + bl.wall_time:>9.2f} {fk15:>11.3f} {fk40:>11.2f} {bl.force[-1]:>14.2f}  "
        f"{'all stable, no penetration' if ok else 'UNTRUSTED POINTS'}; {st.message}"
    )
references = [("the finest mesh", rows[-1][3:])]
if not QUICK:  # from f(m) = f_inf - C/m²: f_inf = f7 + (f7 - f6) 36/13
    f6, f7 = np.array(rows[-2][3:]), np.array(rows[-1][3:])
    limit = f7 + (f7 - f6) * 36.0 / (49.0 - 36.0)
    print(
        f"\nextrapolated through the wall (Q2, m -> inf): FK(15) {limit[0]:.3f} N, FK(40) {limit[1]:.2f} N, F(75 kPa) {limit[2]:.2f} N"
    )
    references.insert(0, ("the extrapolated limit", tuple(limit)))
for label, ref in references:
    print(f"\nagainst {label}:")
    for name, st, bl, fk15, fk40, fb in rows:
        d = [100 * (v / f - 1) for v, f in zip((fk15, fk40, fb), ref)]
        flag = "within 2 %" if max(map(abs, d)) <= 2 else "NOT within 2 %"
        print(f"  {name:27} FK(15) {d[0]:+6.2f} %   FK(40) {d[1]:+6.2f} %   blocked {d[2]:+6.2f} %   {flag}")

# all three cases at 125 kPa on the default mesh: the shipped paper design (its [fem] table: the wall
# identified from Fig. 4, as `lssa fem paper` and the report solve it; the target is for this one),
# and the default section's 0.5 mm wall (its snap at 125 kPa relaxes in another number of iterations)
sections = [
    (
        f"the shipped paper design (wall {section_settings(actuator.fem).wall_thickness:.4g} mm, identified)",
        section_settings(actuator.fem),
    ),
    ("the default section (wall 0.5 mm)", SectionSettings()),
]
times = {}
for label, s in sections:
    print(
        f"\nthe default mesh, {label}, all three cases at 125 kPa (blocked and extension from one pressure ramp):"
    )
    start = time.perf_counter()
    st = solve_case(actuator, "stiffness", extension=np.linspace(5.0, 40.0, 8), settings=s)
    t_st = time.perf_counter() - start
    bl, ex = solve_pressure_cases(actuator, 0.125, [10.0, 20.0, 30.0, 40.0], settings=s)  # the default ramp
    total = time.perf_counter() - start
    times[label] = (t_st, total, st, ex)
    for curve in (st, bl, ex):
        print(
            f"  {curve.case}: {curve.message}; {curve.dofs} dofs, {curve.newton_iterations} Newton iterations (failed included)"
        )
        for i in range(len(curve.extension)):
            print(
                f"    y = {curve.extension[i]:5.1f} mm  P = {curve.pressure[i] * 1000:6.1f} kPa  F = {curve.force[i]:9.3f} N  "
                f"stable {str(bool(curve.stable[i])):5}  λmin = {curve.min_eigenvalue[i]:9.3g} N/mm  "
                f"penetration {curve.penetration[i]:.3g} mm  V = {curve.chamber_volume[i]:.0f} mm³  newton {curve.iterations[i]}"
            )
base = rows[0][1].wall_time
print()
for label, (t_st, total, _, _) in times.items():
    if label == sections[0][0]:  # the targets are for the default mesh (above)
        target(f"{label}: FE stiffness case 0-40 mm", t_st, 3.0, " s")
        target(f"{label}: the three FE cases one after the other", total, 10.0, " s")
    print(
        f"{label}: stiffness 0-40 mm {t_st:.2f} s (target 3 s; {t_st / base:.2f} x the old default mesh's {base:.2f} s in this run), "
        f"all three cases {total:.2f} s one after the other"
        + (" (target 10 s)" if label == sections[0][0] else "")
    )
label, s = sections[0]
t_st, _, st, ex = times[label]


def _stiffness():
    with one_blas_thread():  # as the report's workers run (lssa.fem.runner)
        return solve_case(actuator, "stiffness", extension=np.linspace(5.0, 40.0, 8), settings=s)


def _pressure():
    with one_blas_thread():
        return solve_pressure_cases(actuator, 0.125, [10.0, 20.0, 30.0, 40.0], settings=s)


# as the report solves them: the pressure ramp in one worker process, the stiffness case in the other
if os.cpu_count() and os.cpu_count() > 1 and "fork" in multiprocessing.get_all_start_methods():
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("fork")) as pool:
        jobs = [pool.submit(_pressure), pool.submit(_stiffness)]
        same = [j.result() for j in jobs]
    both = time.perf_counter() - start
    agree = same[0][1].force.tolist() == ex.force.tolist() and same[1].force.tolist() == st.force.tolist()
    target(f"{label}: the three FE cases in two worker processes", both, 10.0, " s")
    print(
        f"{label}, all three cases in two worker processes as the report solves them: {both:.2f} s "
        f"(target 10 s; the same forces: {agree})"
    )

# the identification of item 5: the paper design's wall thickness from Eq. 10 at 0-40 mm (5 mm steps)
y_id = np.arange(0.0, 40.01, 5.0)
start = time.perf_counter()
fit = fem_calibrate(actuator, y_id, actuator.stiffness.force(y_id), free=("wall_thickness",))
t_id = time.perf_counter() - start
target("FE identification of the wall from Eq. 10", t_id, 60.0, " s")
print(
    f"FE identification of the wall from Eq. 10 (9 points): {t_id:.2f} s (target 60 s; {fit.evaluations} FE stiffness runs, "
    f"{t_id / max(fit.evaluations, 1) / t_st:.2f} x this run's default-mesh stiffness case each): "
    f"{fit.parameters['wall_thickness']:.4f} ± {fit.standard_errors['wall_thickness']:.4f} mm, RMS {fit.rmse:.1f} N"
)


# issue 25 item 6: the default (adaptive) ramp against fixed steps (the baseline: 20 kPa to 200 kPa
# blocked, 12.5 kPa then 10 mm steps to the stroke at 125 kPa), on the paper design and (--variants)
# on audit variants of it; every reported point must be a result (trusted) to count as reaching the end
def _reach(label, a, s, ties=None):
    stroke = a.geometry.stroke
    y = np.arange(10.0, stroke + 1e-9, 10.0)
    for case, p, kw in (("blocked", 0.2, {}), ("extension", 0.125, {"extension": y})):
        row = []
        for mode in ("fixed", "default"):
            start = time.process_time()
            c = solve_case(
                a,
                case,
                pressure=p,
                settings=s,
                ties=ties,
                pressure_steps=10 if mode == "fixed" else None,
                **kw,
            )
            cpu = time.process_time() - start
            end = f"{c.pressure[-1] * 1000:.4g} kPa" if case == "blocked" else f"{c.extension[-1]:.4g} mm"
            ok = c.complete and bool(c.trusted.all())
            row.append(
                f"{mode}: {'END' if ok else 'stops'} at {end} ({len(c.force)} points, {cpu:.1f} s cpu)"
            )
        print(f"  {label} {case:9}: " + "; ".join(row))


print("\nthe default ramp against fixed steps (blocked to 200 kPa, extension at 125 kPa in 10 mm steps):")
_reach("paper", actuator, s)
if "--variants" in sys.argv:
    from dataclasses import replace

    from lssa.fem.ties import tie_settings

    # the audit's variants have the ties as springs (x k: k times the strips), whatever the design meshes
    ties0 = tie_settings(actuator.ties).replace(representation="springs")
    for n, t, k in ((20, 0.45, 1), (24, 0.719, 10), (28, 0.785, 10), (28, 0.8, 30)):
        a = replace(actuator, geometry=replace(actuator.geometry, fold_walls=n))
        _reach(f"n={n} t={t} ties x{k}", a, replace(s, wall_thickness=t), ties0.replace(count=8 * k))
print(f"end: {load()}")
finish()
