"""Material hysteresis inside the simulation: the ODE's states follow the closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from lssa.dynamics import PWM, BoucWenForce, Mechanics, Pneumatics, PronyForce, Step, System, Valve, simulate
from lssa.dynamics.hysteresis import bouc_wen, fit_hysteresis, loop_energy, prony
from lssa.dynamics.hysteresis_forces import from_fit
from lssa.errors import InputError


def system(paper, term):
    return System.from_actuator(
        paper,
        Pneumatics(0.125, Valve(1.0e7, 0.3), dead_volume=2000.0),
        Mechanics(1e-3, damping=0.05, material=(term,)),
    )


def test_bouc_wen_term_follows_its_closed_form_along_the_path(paper):
    # The ODE's z along the simulated path y(t) is Bouc-Wen's rate-independent z[y], which the
    # branch-wise closed form gives from the sampled path (10 kHz: the path between samples is
    # monotone but at reversals; 0.5 % of the saturation h/(β+γ) = 15 N).
    term = BoucWenForce(3.0, 0.15, 0.05)
    run = simulate(system(paper, term), PWM(2.0, 0.5), 1.5, output_rate=10000, rtol=1e-7)
    assert run.success
    expected = (
        bouc_wen(run.extension, 0.0, 3.0, 0.15, 0.05, z0=0.0)
        - bouc_wen(run.extension[:1], 0.0, 3.0, 0.15, 0.05)[0]
    )
    assert np.max(np.abs(run.material_force - expected)) < 5e-3 * 15.0
    # it dissipates: the loops of the material force (the strokes, and the small rebounds between
    # them) enclose positive work in all
    loops = loop_energy(run.extension, run.material_force)
    assert loops.sum() > 0 and loops.max() > 100.0


def test_prony_term_follows_its_closed_form(paper):
    # q_i with dq/dt = g K(y) ẏ - q/τ is the Prony overstress of Fe = FK along y(t): the
    # recursive exact convolution on the sampled path (prony() - FK) agrees to 0.1 N.
    term = PronyForce((0.3, 0.2), (0.02, 0.3))
    run = simulate(system(paper, term), Step(0.01), 0.6, output_rate=20000, rtol=1e-7)
    assert run.success
    c = paper.stiffness.coefficients
    expected = prony(run.time, run.extension, c, [0.3, 0.2], [0.02, 0.3]) - np.polyval(c, run.extension)
    assert np.max(np.abs(run.material_force - expected)) < 0.1
    assert np.max(np.abs(run.material_force)) > 1.0  # it does something


def test_a_fit_becomes_a_force_term():
    t = np.linspace(0, 4, 801)
    x = 15 * (1 - np.cos(2 * np.pi * t))
    fit = fit_hysteresis(x, bouc_wen(x, 2.0, 3.0, 0.15, 0.05), model="bouc_wen")
    term = from_fit(fit)
    assert isinstance(term, BoucWenForce) and term.h == pytest.approx(3.0, rel=1e-6)
    with pytest.raises(InputError, match="not a force term"):
        Mechanics(1e-3, material=("no",))


def test_cli_simulate_with_a_fitted_hysteresis(tmp_path):
    from dyn_helpers import run_cli

    t = np.linspace(0, 4, 801)
    x = 15 * (1 - np.cos(2 * np.pi * t))
    f = bouc_wen(x, 2.0, 3.0, 0.15, 0.05)
    data = tmp_path / "cyc.csv"
    data.write_text(
        "extension [mm],force [N]\n" + "".join(f"{a},{b}\n" for a, b in zip(x, f)), encoding="utf-8"
    )
    fit = tmp_path / "fit.toml"
    assert run_cli("fit-hysteresis", str(data), "-o", str(fit)).returncode == 0
    out = tmp_path / "run.csv"
    r = run_cli(
        "simulate",
        "paper",
        "--supply",
        "125kPa",
        "--valve",
        "C=1 dm3/(s*bar), b=0.3",
        "--mass",
        "1kg",
        "--damping",
        "0.05",
        "--hysteresis",
        str(fit),
        "--duration",
        "0.3s",
        "-o",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text("[x]\n", encoding="utf-8")
    r = run_cli(
        "simulate",
        "paper",
        "--supply",
        "125kPa",
        "--valve",
        "C=1 dm3/(s*bar), b=0.3",
        "--hysteresis",
        str(bad),
    )
    assert r.returncode == 2 and "not a hysteresis fit" in r.stderr
