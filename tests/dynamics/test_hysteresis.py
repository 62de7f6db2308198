"""Hysteresis models against hand values, their own loops, an ODE, and fits of synthetic data."""

from __future__ import annotations

import math

import numpy as np
import pytest
from dyn_helpers import run_cli
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from lssa.dynamics.hysteresis import (
    PrandtlIshlinskii,
    bouc_wen,
    cycles,
    fit_hysteresis,
    loop_energy,
    play,
    prony,
)
from lssa.errors import InputError


def sine_path(cycles_=5, n=200, amplitude=15.0):
    t = np.linspace(0, cycles_, cycles_ * n + 1)
    return t, amplitude * (1 - np.cos(2 * np.pi * t))


def test_play_operator_by_hand():
    # r = 2 on 0 -> 10 -> 0: rising max(0, x - 2) reaches 8; falling min(8, x + 2) stays 8 down to
    # x = 6, then x + 2, ending at 2.
    x = np.r_[np.arange(0, 11), np.arange(9, -1, -1)].astype(float)
    z = play(x, [2.0])[:, 0]
    assert z[10] == 8.0 and z[x.tolist().index(6.0, 11)] == 8.0 and z[-1] == 2.0
    pi = PrandtlIshlinskii((0.0, 2.0), (1.0, 0.5))
    assert pi(x)[10] == pytest.approx(10 + 0.5 * 8)
    assert pi(x)[-1] == pytest.approx(0 + 0.5 * 2)


def test_pi_fit_reproduces_its_own_loops():
    # Data made by a PI model whose thresholds lie on the fit's grid (0, 1, ..., 7 × span/16 for
    # span 30): the fit gives back the weights and the loops to round-off.
    _, x = sine_path(4)
    r = np.arange(8) * 30.0 / 16
    w = np.array([1.0, 0.4, 0.0, 0.3, 0.0, 0.2, 0.0, 0.1])
    y = PrandtlIshlinskii(tuple(r), tuple(w))(x)
    fit = fit_hysteresis(x, y, model="prandtl_ishlinskii", skip_cycles=0, thresholds=8)
    assert fit.success
    assert fit.parameters["envelope"] == 0.0
    np.testing.assert_allclose(fit.parameters["weights"], w, atol=1e-9)
    assert np.max(np.abs(fit.fitted - y)) < 1e-9


@settings(max_examples=40, deadline=None)
@given(
    w=st.lists(st.floats(0.01, 2.0), min_size=1, max_size=6),
    a=st.sampled_from([0.0, 1e-3, 0.05]),
    seed=st.integers(0, 1000),
)
def test_inverse_composed_with_model_is_the_identity(w, a, seed):
    # Kuhnen's analytic inverse and φ⁻¹: x = Γ⁻¹[Γ[x]] on any path starting at 0, to 1e-9.
    r = np.r_[0.0, np.cumsum(np.random.default_rng(seed).uniform(0.5, 3.0, len(w) - 1))]
    pi = PrandtlIshlinskii(tuple(r), tuple(w), a)
    x = np.r_[0.0, np.cumsum(np.random.default_rng(seed + 1).normal(0, 1.5, 300))]
    assert np.max(np.abs(pi.inverse()(pi(x)) - x)) < 1e-9 * max(1.0, np.max(np.abs(x)))


def test_bouc_wen_first_loading_is_the_closed_form():
    # From z = 0 on a rising branch: dz/dx = 1 - (β+γ) z, so z = (1 - e^{-(β+γ) x}) / (β+γ).
    x = np.linspace(0, 20, 41)
    z = bouc_wen(x, 0.0, 1.0, 0.15, 0.05)
    np.testing.assert_allclose(z, -np.expm1(-0.2 * x) / 0.2, rtol=1e-13)


def test_bouc_wen_matches_its_ode_over_reversals():
    # The branch-wise closed form against an ODE of dz/dt = ẋ (1 - (β sgn(ẋz) + γ)|z|) for
    # x = 10 sin t over two periods, with γ > β (the softening case): to 1e-6.
    beta, gamma = 0.1, 0.25
    t = np.linspace(0, 4 * np.pi, 2001)
    x = 10 * np.sin(t)

    def rhs(tt, z):
        xd = 10 * np.cos(tt)
        return [xd * (1 - (beta * np.sign(xd * z[0]) + gamma) * abs(z[0]))]

    sol = solve_ivp(rhs, (0, t[-1]), [0.0], t_eval=t, rtol=1e-11, atol=1e-12, max_step=0.01)
    np.testing.assert_allclose(bouc_wen(x, 0.0, 1.0, beta, gamma), sol.y[0], atol=1e-6)


def test_bouc_wen_fit_recovers_synthetic_parameters():
    # 5 cycles of 0-30 mm, k = 2 N/mm, h = 3 N/mm, β = 0.15, γ = 0.05 /mm, F0 = 1 N, noise 1 % of
    # the force range (seed fixed): every parameter within two standard errors of the truth.
    _, x = sine_path(5)
    true = {"k": 2.0, "h": 3.0, "beta": 0.15, "gamma": 0.05, "offset": 1.0}
    f = bouc_wen(x, **true)
    noisy = f + 0.01 * np.ptp(f) * np.random.default_rng(0).standard_normal(len(f))
    fit = fit_hysteresis(x, noisy, model="bouc_wen")
    assert fit.success
    for key, value in true.items():
        assert abs(fit.parameters[key] - value) < 2 * fit.standard_errors[key], key
    # the model's loop dissipates what the data's does, to the noise
    assert np.nanmean(fit.cycles.model_energy) == pytest.approx(np.mean(fit.cycles.energy[1:]), rel=0.02)


def test_prony_fit_recovers_a_known_relaxation():
    # Ramp to 10 mm in 0.1 s, held 20 s; Fe = 0.5 y... here Fe = 2 y + 0.5 [N], g = (0.3, 0.2),
    # τ = (0.5, 5) s; noise 0.1 % of the range: g and τ back to 1 % and within 2 standard errors.
    t = np.linspace(0, 20, 4001)
    x = np.minimum(t / 0.1, 1.0) * 10.0
    f = prony(t, x, [2.0, 0.5], [0.3, 0.2], [0.5, 5.0])
    noisy = f + 1e-3 * np.ptp(f) * np.random.default_rng(1).standard_normal(len(f))
    fit = fit_hysteresis(x, noisy, model="prony", time=t, skip_cycles=0)
    assert fit.success
    for key, true in (("g", [0.3, 0.2]), ("tau", [0.5, 5.0])):
        got, se = fit.parameters[key], fit.standard_errors[key]
        order = np.argsort(fit.parameters["tau"])
        np.testing.assert_allclose(got[order], true, rtol=1e-2)
        assert np.all(np.abs(got[order] - true) < 2 * se[order] + 1e-12) or np.allclose(
            got[order], true, rtol=2e-3
        )


def test_prony_step_response_by_hand():
    # An instantaneous step of Fe to 2 N relaxes as 2 (1 + g e^{-t/τ}).
    t = np.linspace(0, 3, 3001)
    x = np.where(t > 0, 1.0, 0.0)
    f = prony(t, x, [2.0, 0.0], [0.5], [1.0])
    np.testing.assert_allclose(f[1:], 2 * (1 + 0.5 * np.exp(-(t[1:] - t[1]))), rtol=2e-3)


def test_loop_energy_of_a_circle():
    # x = 1 - cos θ, F = sin θ: ∮ F dx = ∫ sin² θ dθ over 2π = π (N·mm for mm and N).
    theta = np.linspace(0, 2 * np.pi, 20001)
    assert loop_energy(1 - np.cos(theta), np.sin(theta))[0] == pytest.approx(math.pi, rel=1e-6)


def test_first_cycle_softening_is_reported_apart():
    # Cycle 1 stiffer by 10 % (Mullins): softening = (peak 1 - mean later peak) / peak 1, the
    # peaks read off the data (the virgin cycle's own peak differs slightly from the later ones).
    _, x = sine_path(4)
    f = bouc_wen(x, 2.0, 3.0, 0.15, 0.05)
    spans = cycles(x)
    first = spans[0]
    f[first[0] : first[1] + 1] *= 1.1
    fit = fit_hysteresis(x, f, model="bouc_wen")
    assert fit.cycles.skipped == 1
    p1 = f[first[0] : first[1] + 1].max()
    later = np.mean([f[a : b + 1].max() for a, b in spans[1:]])
    assert fit.cycles.softening == pytest.approx(100 * (p1 - later) / p1, rel=1e-9)
    assert 8.5 < fit.cycles.softening < 9.5  # about 1 - 1/1.1 = 9.1 %
    assert fit.rms < 1e-3 * np.ptp(f)


def test_bad_hysteresis_input():
    with pytest.raises(InputError, match="model"):
        fit_hysteresis(np.arange(20.0), np.arange(20.0), model="preisach")
    with pytest.raises(InputError, match="needs a time"):
        fit_hysteresis(np.arange(20.0), np.arange(20.0), model="prony")


def test_cli_fit_hysteresis(tmp_path):
    t, x = sine_path(4, 100)
    f = bouc_wen(x, 2.0, 3.0, 0.15, 0.05, 1.0)
    data = tmp_path / "cyclic.csv"
    data.write_text(
        "time [s],extension [mm],force [N]\n" + "".join(f"{a},{b},{c}\n" for a, b, c in zip(t, x, f)),
        encoding="utf-8",
    )
    out, fig = tmp_path / "fit.toml", tmp_path / "loops.png"
    r = run_cli("fit-hysteresis", str(data), "--model", "bouc_wen", "-o", str(out), "--plot", str(fig))
    assert r.returncode == 0, r.stderr
    import tomllib

    fitted = tomllib.loads(out.read_text(encoding="utf-8"))["hysteresis"]
    assert fitted["parameters"]["k"] == pytest.approx(2.0, rel=1e-4)
    assert fitted["cycles"]["count"] == 4
    assert fig.stat().st_size > 1000
    bad = tmp_path / "bad.csv"
    bad.write_text("time [s],force [N]\n0,1\n1,2\n", encoding="utf-8")
    r = run_cli("fit-hysteresis", str(bad), "-o", str(tmp_path / "x.toml"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "missing column 'extension'" in r.stderr
    assert not (tmp_path / "x.toml").exists()
