"""The 3D sector model (lssa.fem.sector) against the axisymmetric model, on the paper's sleeve (issue 25, item 5).

Run: ``PYTHONPATH=src python benchmarks/bench_sector.py [--quick] [--part NAME ...] [--results DIR]
[--y 10,20] [--pressure 125] [--steps 20]`` (extensions in mm, pressure in kPa, its ramp's steps).

One section for both models, the paper design's with a coarser mesh (0.6 mm along the centre line,
2 quads through the wall; ``--quick``: 1.0 mm and the 4 fold walls of ``tests/fem/test_sector.py``),
so that the comparison measures the sector's own discretisation round the circumference, not the
section's. The parts (each in its own process where run together; ``--part`` runs some, and the
summary reads what the results directory holds):

* ``axi``: the baseline, the axisymmetric model of the same section (its contact as designed, and
  without contact): the stiffness case FK(y) and the pressure cases at 125 kPa (blocked ramp, then
  the extensions of Fig. 5).
* ``ring2``, ``ring4``, ``ring8``: the sector with the ties as a ring (the axisymmetric model's),
  2, 4 and 8 hexahedra round the half period of 22.5°: FK and the blocked force, and (``ring8``)
  the extension case; the hoop convergence (error against the axisymmetric model at each, and the
  Richardson limit of 4 and 8 at the measured rate 2).
* ``discrete8``: the same sector with the ties as 8 discrete strips (the design's ``[ties]``):
  the pressure cases and FK.

The summary prints DOFs, wall time, Newton iterations, each FK and blocked force with its
difference from the axisymmetric baseline, and, for the axisymmetric model, the ring and the
discrete sector, the net pressure area ``(F + FK) / P`` over the stroke and the RMS against Fig. 5
(112, 72, 41, 19, 0 N at 0-40 mm, 125 kPa) of the points that were reached, with the 1-minute load
of the shared machine.
"""

import json
import math
import os
import sys
import time
import warnings
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

from lssa import SleeveGeometry, load_actuator
from lssa.fem import SectionSettings
from lssa.fem.model import solve_case, solve_pressure_cases
from lssa.fem.section import section_settings
from lssa.fem.sector import SectorSettings, solve_sector_case, solve_sector_pressure_cases

warnings.simplefilter("ignore")
QUICK = "--quick" in sys.argv
PAPER = load_actuator("paper")
if QUICK:
    # a four-fold sleeve of its own (not read from paper.toml, which changes as the design is
    # identified): R2i = R1o = 25.35 mm, R3i = R1i = 20 mm, S = 4.33 mm, θ0 = 25°, the paper's
    # material and [ties]; stroke 10.0 mm (tests/fem/test_sector.py's)
    DESIGN = replace(PAPER, geometry=SleeveGeometry(25.35, 20.0, 25.35, 20.0, 4.33, math.radians(25), 4))
    SETTINGS = SectionSettings(wall_thickness=0.5, element_size=1.0, elements_through_wall=2)
    Y = [2.5, 5.0]
else:
    DESIGN = PAPER
    SETTINGS = section_settings(PAPER.fem).replace(element_size=0.6, elements_through_wall=2)
    Y = [10.0, 20.0, 30.0, 40.0]
P = 0.125  # [MPa], Fig. 5's pressure
#: Steps of the pressure ramp to P, both models (6.25 kPa: the sector has no relaxation past a snap;
#: with 12.5 kPa steps the discrete sector of --quick stops at 112.5 kPa, with 6.25 kPa it reaches 125)
STEPS = 20


def _option(name: str, default: str) -> str:
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


# --y 10,20 --pressure 50 --steps 4: fewer points (kPa), for a loaded machine
Y = [float(v) for v in _option("--y", ",".join(f"{y:g}" for y in Y)).split(",")]
P = float(_option("--pressure", f"{P * 1000:g}")) / 1000
STEPS = int(_option("--steps", str(STEPS)))
FIG5 = {0.0: 112.0, 10.0: 72.0, 20.0: 41.0, 30.0: 19.0, 40.0: 0.0}  # §3.1 of the paper [N]
PARTS = ("axi", "ring2", "ring4", "ring8", "discrete8")


def load() -> str:
    one, _, _ = os.getloadavg()
    return f"load average {one:.2f} on {os.cpu_count()} cores"


def _record(curve) -> dict:
    return {
        "extension": curve.extension.tolist(),
        "pressure": curve.pressure.tolist(),
        "force": curve.force.tolist(),
        "trusted": curve.trusted.tolist(),
        "stable": curve.stable.tolist(),
        "min eigenvalue": curve.min_eigenvalue.tolist(),
        "penetration": curve.penetration.tolist(),
        "volume": curve.chamber_volume.tolist(),
        "iterations": int(curve.newton_iterations),
        "complete": bool(curve.complete),
        "message": curve.message,
        "dofs": int(curve.dofs),
    }


def run_part(name: str, results: Path) -> str:
    start = time.perf_counter()
    out: dict = {"name": name}
    if name == "axi":
        for label, settings in (("contact", SETTINGS), ("no contact", SETTINGS.replace(contact_penalty=0.0))):
            t = time.perf_counter()
            out[f"stiffness, {label}"] = _record(
                solve_case(DESIGN, "stiffness", extension=Y, settings=settings)
            )
            blocked, extension = solve_pressure_cases(DESIGN, P, Y, settings=settings, pressure_steps=STEPS)
            out[f"blocked, {label}"] = _record(blocked)
            out[f"extension, {label}"] = _record(extension)
            out[f"time, {label}"] = time.perf_counter() - t
    else:
        layout = "ring" if name.startswith("ring") else "discrete"
        sector = SectorSettings(int(name[len(layout) :]), tie_layout=layout)
        t = time.perf_counter()
        out["stiffness"] = _record(
            solve_sector_case(DESIGN, "stiffness", extension=Y, settings=SETTINGS, sector=sector)
        )
        out["time, stiffness"] = time.perf_counter() - t
        t = time.perf_counter()
        if name in ("ring8", "discrete8"):
            blocked, extension = solve_sector_pressure_cases(
                DESIGN, P, Y, settings=SETTINGS, sector=sector, pressure_steps=STEPS
            )
            out["extension"] = _record(extension)
        else:
            blocked = solve_sector_case(
                DESIGN, "blocked", pressure=P, settings=SETTINGS, sector=sector, pressure_steps=STEPS
            )
        out["blocked"] = _record(blocked)
        out["time, pressure"] = time.perf_counter() - t
    out["wall time"] = time.perf_counter() - start
    out["load"] = load()
    (results / f"{name}.json").write_text(json.dumps(out, indent=1), encoding="utf-8")
    return f"{name}: {out['wall time']:.0f} s ({out['load']})"


def _at(record: dict, y: float) -> float:
    """The record's force at extension y, NaN where it was not reached (or not trusted)."""
    for yy, f, ok in zip(record["extension"], record["force"], record["trusted"]):
        if abs(yy - y) < 1e-9:
            return f if ok else np.nan
    return np.nan


def summary(results: Path) -> None:
    data = {
        p: json.loads((results / f"{p}.json").read_text()) for p in PARTS if (results / f"{p}.json").exists()
    }
    if "axi" not in data:
        print("no axisymmetric baseline in", results)
        return
    axi = data["axi"]
    print(
        f"section: element_size {SETTINGS.element_size} mm, {SETTINGS.elements_through_wall} through the wall; {load()}"
    )
    print("\nbaseline, axisymmetric (same section):")
    for label in ("contact", "no contact"):
        st, bl = axi[f"stiffness, {label}"], axi[f"blocked, {label}"]
        fk = ", ".join(f"{-_at(st, y):.2f}" for y in Y)
        print(
            f"  {label:>10}: {st['dofs']} dofs, FK({', '.join(f'{y:g}' for y in Y)} mm) = {fk} N; blocked "
            f"{bl['force'][-1]:.2f} N at {bl['pressure'][-1] * 1000:.4g} kPa ({bl['message'][:60]}); {axi[f'time, {label}']:.0f} s"
        )
    ref = axi["stiffness, contact"]
    ref_blocked = axi["blocked, contact"]
    print("\nsector, ties as a ring (against the axisymmetric model with contact):")
    errors = {}
    for name in ("ring2", "ring4", "ring8"):
        if name not in data:
            continue
        d = data[name]
        st, bl = d["stiffness"], d["blocked"]
        diffs = [-_at(st, y) / -_at(ref, y) - 1 for y in Y]
        errors[name] = diffs
        b = bl["force"][-1] if bl["force"] else np.nan
        reached = bl["pressure"][-1] * 1000 if bl["pressure"] else 0.0
        db = b / ref_blocked["force"][-1] - 1 if abs(reached - P * 1000) < 1e-6 else np.nan
        print(
            f"  {name}: {st['dofs']} dofs; FK {', '.join(f'{-_at(st, y):.2f}' for y in Y)} N "
            f"({', '.join(f'{100 * e:+.2f}' for e in diffs)} %); blocked {b:.2f} N at {reached:.4g} kPa ({100 * db:+.2f} %); "
            f"{st['iterations']} + {bl['iterations']} Newton iterations, {d['time, stiffness']:.0f} + {d['time, pressure']:.0f} s; "
            f"{st['message'][:50]} / {bl['message'][:50]}"
        )
    if "ring4" in data and "ring8" in data:
        # Richardson at the rate 2 measured in tests/fem/test_sector.py: f = f8 + (f8 - f4) / 3
        limit = []
        for y in Y:
            f4, f8 = -_at(data["ring4"]["stiffness"], y), -_at(data["ring8"]["stiffness"], y)
            limit.append(f8 + (f8 - f4) / 3)
        print(
            "  Richardson limit (4, 8; rate 2): FK "
            + ", ".join(f"{f:.2f} ({100 * (f / -_at(ref, y) - 1):+.2f} %)" for f, y in zip(limit, Y))
        )
    print(
        f"\nnet pressure area (F + FK) / P [mm^2] at {P * 1000:g} kPa, and Fig. 5 (125 kPa, the paper's sleeve only):"
    )
    rows = [("axisymmetric", axi["stiffness, contact"], axi["extension, contact"])]
    for name in ("ring8", "discrete8"):
        if name in data and "extension" in data[name]:
            rows.append((name, data[name]["stiffness"], data[name]["extension"]))
    ys = [0.0, *Y]
    print("  " + " " * 14 + "".join(f"{y:>10g}" for y in ys) + "   RMS vs Fig. 5 (points reached)")
    for label, st, ex in rows:
        forces = [_at(ex, y) for y in ys]
        fk = [0.0 if y == 0 else -_at(st, y) for y in ys]
        area = [(f + k) / P for f, k in zip(forces, fk)]
        at_fig5 = abs(P - 0.125) < 1e-12 and not QUICK  # Fig. 5 is the paper's sleeve at 125 kPa
        got = [(f, FIG5[y]) for f, y in zip(forces, ys) if at_fig5 and y in FIG5 and np.isfinite(f)]
        rms = np.sqrt(np.mean([(a - b) ** 2 for a, b in got])) if got else np.nan
        print(
            f"  {label:>12} F "
            + "".join(f"{f:10.2f}" for f in forces)
            + f"   {rms:.2f} N over {len(got)} points"
        )
        print(f"  {'':>12} A " + "".join(f"{a:10.1f}" for a in area))
    if QUICK:
        print("\n(--quick: the four-fold sleeve, not the paper's; Fig. 5 is not its test)")


def main() -> None:
    results = (
        Path(sys.argv[sys.argv.index("--results") + 1])
        if "--results" in sys.argv
        else Path("out/bench_sector")
    )
    results.mkdir(parents=True, exist_ok=True)
    parts = [a for a in sys.argv[1:] if a in PARTS]
    if "--part" in sys.argv or parts:
        for name in parts:
            print(run_part(name, results), flush=True)
    elif "--summary" not in sys.argv:
        print(f"start: {load()}", flush=True)
        with ProcessPoolExecutor(max_workers=2) as pool:
            for line in pool.map(run_part, PARTS[::-1], [results] * len(PARTS)):
                print(line, flush=True)
    summary(results)


if __name__ == "__main__":
    main()
