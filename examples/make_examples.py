"""Write examples/cyclic.csv, log.tsv and coupon.csv: synthetic tests made with lssa's own models.

Neither file is a measurement. Each is what an instrument would record if the sleeve behaved
exactly as the stated model, plus Gaussian noise of the stated size (fixed seeds, so the files are
reproducible; tests/test_examples.py checks that this script writes them byte for byte).

Run from the repository's root: ``.venv/bin/python examples/make_examples.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import lssa
from lssa.dynamics.hysteresis import bouc_wen

HERE = Path(__file__).resolve().parent

#: coupon.csv: a uniaxial coupon of TPU 85A pulled to 660 % (§2.1), nominal stress from Table 1's
#: 5-parameter Mooney-Rivlin (lssa.materials.TPU85A, Eq. 1 corrected), every 10 % of strain, with
#: noise of sd 1 % of the stress plus 0.01 MPa (a load cell's relative and zero errors).
COUPON_STRAIN = (0.0, 660.0, 10.0)
COUPON_NOISE = {"relative": 0.01, "absolute": 0.01}
COUPON_SEED = 85

#: cyclic.csv: Bouc–Wen (n = 1) F = k y + h z + offset, parameters as lssa.dynamics.hysteresis.bouc_wen's
#: (k: about Eq. 10's slope at rest, 2.0789 N/mm, and its intercept; the loop ±h/(β+γ) = ±3 N wide).
CYCLIC = {"k": 2.0, "h": 2.4, "beta": 0.5, "gamma": 0.3, "offset": -0.2246}
CYCLIC_UNITS = {"k": "N/mm", "h": "N/mm", "beta": "1/mm", "gamma": "1/mm", "offset": "N"}
#: 5 cycles 0-20 mm, extension 10 (1 - cos(2 pi t / 20 s)) mm, sampled at 10 Hz; force noise [N]
CYCLIC_PATH = {"cycles": 5, "amplitude": 10.0, "period": 20.0, "rate": 10.0}
CYCLIC_NOISE = 0.2
CYCLIC_SEED = 26

#: log.tsv: the design examples/my-sleeve.toml at 125 kPa (Eq. 14's net force, Actuator.force), each
#: extension held 5 s with 1 s ramps,
#: sampled at 50 Hz; noise of each signal [kPa, mm, N].
LOG_PRESSURE = 125.0
LOG_EXTENSIONS = (0.0, 10.0, 20.0, 30.0)
LOG_TIMING = {"hold": 5.0, "ramp": 1.0, "rate": 50.0}
LOG_NOISE = {"pressure": 0.3, "extension": 0.02, "force": 0.5}
LOG_SEED = 125


def coupon_text() -> str:
    """examples/coupon.csv's text."""
    start, stop, step = COUPON_STRAIN
    strain = np.arange(start, stop + step / 2, step)
    stress = np.asarray(lssa.materials.TPU85A.stress("uniaxial", 1.0 + strain / 100.0), dtype=float)
    rng = np.random.default_rng(COUPON_SEED)
    noisy = stress * (1.0 + rng.normal(0.0, COUPON_NOISE["relative"], strain.size))
    noisy += rng.normal(0.0, COUPON_NOISE["absolute"], strain.size)
    noisy[0] = 0.0  # the machine zeroes its load cell before the test
    head = (
        "# test: uniaxial\n"
        "# specimen: synthetic TPU 85A coupon (examples/make_examples.py)\n"
        "# source: SYNTHETIC, not a measurement: Table 1's Mooney-Rivlin 5 (lssa.materials.TPU85A) to "
        f"{stop:g} % in {step:g} % steps; noise sd {100 * COUPON_NOISE['relative']:g} % of the stress + "
        f"{COUPON_NOISE['absolute']:g} MPa, seed {COUPON_SEED}\n"
        "strain [%],nominal stress [MPa]\n"
    )
    return head + "".join(f"{a:g},{b:.4f}\n" for a, b in zip(strain, noisy))


def cyclic_text() -> str:
    """examples/cyclic.csv's text."""
    n = int(CYCLIC_PATH["cycles"] * CYCLIC_PATH["period"] * CYCLIC_PATH["rate"])
    t = np.arange(n + 1) / CYCLIC_PATH["rate"]
    y = CYCLIC_PATH["amplitude"] * (1.0 - np.cos(2.0 * np.pi * t / CYCLIC_PATH["period"]))
    force = bouc_wen(y, **CYCLIC) + np.random.default_rng(CYCLIC_SEED).normal(0.0, CYCLIC_NOISE, t.size)
    truth = ", ".join(f"{k} = {v:g} {CYCLIC_UNITS[k]}" for k, v in CYCLIC.items())
    head = (
        "# test: cyclic\n"
        "# specimen: synthetic sleeve (examples/make_examples.py)\n"
        f"# source: SYNTHETIC, not a measurement: Bouc-Wen (n = 1) {truth}; "
        f"{CYCLIC_PATH['cycles']} cycles 0-{2 * CYCLIC_PATH['amplitude']:g} mm of {CYCLIC_PATH['period']:g} s "
        f"at {CYCLIC_PATH['rate']:g} Hz; force noise sd {CYCLIC_NOISE:g} N, seed {CYCLIC_SEED}\n"
        "time [s],extension [mm],force [N]\n"
    )
    return head + "".join(f"{a:.2f},{b:.4f},{c:.4f}\n" for a, b, c in zip(t, y, force))


def log_text() -> str:
    """examples/log.tsv's text (an instrument's log: tab-separated, units in parentheses)."""
    design = lssa.load_actuator(HERE / "my-sleeve.toml")
    forces = design.force(LOG_PRESSURE / 1000.0, np.array(LOG_EXTENSIONS)).force
    hold, ramp, rate = LOG_TIMING["hold"], LOG_TIMING["ramp"], LOG_TIMING["rate"]
    knots_t, knots_p, knots_y, knots_f = [0.0], [0.0], [0.0], [0.0]
    t = ramp
    for y, f in zip(LOG_EXTENSIONS, forces):
        knots_t += [t, t + hold]
        knots_p += [LOG_PRESSURE, LOG_PRESSURE]
        knots_y += [y, y]
        knots_f += [float(f), float(f)]
        t += hold + ramp
    time = np.arange(int(round(knots_t[-1] * rate)) + 1) / rate
    rng = np.random.default_rng(LOG_SEED)
    p = np.interp(time, knots_t, knots_p) + rng.normal(0.0, LOG_NOISE["pressure"], time.size)
    y = np.interp(time, knots_t, knots_y) + rng.normal(0.0, LOG_NOISE["extension"], time.size)
    f = np.interp(time, knots_t, knots_f) + rng.normal(0.0, LOG_NOISE["force"], time.size)
    lines = ["Time (s)\tPressure (kPa)\tDisplacement (mm)\tForce (N)"]
    lines += [f"{a:.2f}\t{b:.3f}\t{c:.3f}\t{d:.3f}" for a, b, c, d in zip(time, p, y, f)]
    return "\n".join(lines) + "\n"


FILES = {"coupon.csv": coupon_text, "cyclic.csv": cyclic_text, "log.tsv": log_text}


def main(folder: Path = HERE) -> None:
    for name, make in FILES.items():
        (folder / name).write_text(make(), encoding="utf-8", newline="\n")
        print(f"wrote {folder / name}", file=sys.stderr)


if __name__ == "__main__":
    main()
