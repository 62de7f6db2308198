"""Hysteresis fits: a Prandtl-Ishlinskii record is reproduced with the default options (the play
operators run over the whole record), and every fit says which parameters the data cannot pin
(lssa.identifiability)."""

from __future__ import annotations

import numpy as np
import pytest

from lssa.dynamics.hysteresis import PrandtlIshlinskii, cycles, fit_hysteresis, play


def sine_path(cycles_=4, n=200, amplitude=15.0):
    t = np.linspace(0, cycles_, cycles_ * n + 1)
    return t, amplitude * (1 - np.cos(2 * np.pi * t))


# thresholds on the fit's own grid: thresholds = 8, r_i = i/8 x (span + a span²)/2 with the
# record's span 30 mm (a = 0: r_i = i x 30/16 mm)
R = np.arange(8) * 30.0 / 16
W = np.array([1.0, 0.4, 0.0, 0.3, 0.0, 0.2, 0.0, 0.1])


def test_pi_record_is_reproduced_with_the_default_options():
    # Four cycles of 0-30 mm from rest (x = 0, play states 0), F = Σ w_i P_{r_i}[x] + 2 N. By
    # default the first cycle is left out (Mullins): the fit must still run the play operators
    # from the first sample, not restart them from 0 at the second cycle's start, where the true
    # states are r_i (after 0 -> 30 -> 0, a play of threshold r < 15 ends at 0 + r): restarted,
    # the model would be r_i off on every rising branch. Exact data: weights and the curve back to
    # round-off (1e-9; the normal equations of 8 columns of size 30 lose about 1e-12).
    _, x = sine_path(4)
    force = PrandtlIshlinskii(tuple(R), tuple(W))(x) + 2.0
    fit = fit_hysteresis(x, force, model="prandtl_ishlinskii")
    assert fit.cycles.skipped == 1 and fit.first == cycles(x)[1][0]
    assert fit.success and fit.parameters["envelope"] == 0.0
    np.testing.assert_allclose(fit.parameters["weights"], W, atol=1e-9)
    assert fit.parameters["offset"] == pytest.approx(2.0, abs=1e-9)
    np.testing.assert_allclose(fit.fitted[fit.first :], force[fit.first :], atol=1e-9)
    # the play states at the first fitted sample are what the first cycle left: r_i (hand value above)
    states = play(x, R)[fit.first]
    np.testing.assert_allclose(states, np.minimum(R, 15.0), atol=1e-12)


def test_generalized_pi_record_is_recovered_with_the_default_options():
    # The same with the stiffening envelope φ(x) = x + a x|x|, a = 0.01 /mm (the thresholds on
    # the fit's grid for that a: i/8 x (30 + 0.01 x 30²)/2). The envelope comes from a bounded
    # 1-D search on log a to 1e-3: a back to 1e-3 relative, the weights and curve to what that
    # error in a leaves (1e-3 of the 39 N range: 0.05 N is a safe bound).
    a = 0.01
    _, x = sine_path(4)
    r = np.arange(8) / 8 * (30.0 + a * 900.0) / 2
    force = PrandtlIshlinskii(tuple(r), tuple(W), a)(x) + 2.0
    fit = fit_hysteresis(x, force, model="prandtl_ishlinskii")
    assert fit.cycles.skipped == 1 and fit.success
    assert fit.parameters["envelope"] == pytest.approx(a, rel=1e-3)
    assert np.max(np.abs(fit.fitted[fit.first :] - force[fit.first :])) < 0.05


# -- lssa.identifiability on the three models ---------------------------------------------------


def _elastic(n_cycles=5):
    # F = 2 x + 1 N with 0.05 N of noise (seed fixed): a record with no loop at all, which cannot
    # tell the shape of a loop (Bouc-Wen's beta and gamma), nor a relaxation (Prony's g, tau)
    t, x = sine_path(n_cycles)
    return t, x, 2.0 * x + 1.0 + 0.05 * np.random.default_rng(0).standard_normal(len(x))


def test_bouc_wen_that_cannot_pin_beta_says_so():
    t, x, f = _elastic()
    fit = fit_hysteresis(x, f, model="bouc_wen")
    assert fit.success and fit.status == "not identifiable"
    ident = fit.identifiability
    assert "beta" in ident.not_identifiable and "gamma" in ident.not_identifiable
    assert ident["k"].verdict == "identified" and ident["offset"].verdict == "identified"
    # the slope is pinned to the noise: k = 2 N/mm within 1e-3 (se about 2e-4)
    assert fit.parameters["k"] == pytest.approx(2.0, abs=1e-3)
    assert (
        "NOT IDENTIFIABLE from these data: " in fit.message
        and "beta" in fit.message.split("NOT IDENTIFIABLE")[1]
    )
    d = fit.to_dict()
    assert d["status"] == "not identifiable" and d["identifiable"] is False
    assert d["identifiability"]["beta"]["verdict"] == "not identifiable"
    assert 'status = "not identifiable"' in fit.toml() and '"beta" = "not identifiable"' in fit.toml()


def test_prony_of_a_record_without_relaxation_says_so():
    t, x, f = _elastic()
    fit = fit_hysteresis(x, f, model="prony", time=t)
    assert fit.success and fit.status == "not identifiable"
    assert any(name.startswith(("g[", "tau[")) for name in fit.identifiability.not_identifiable)


def test_pi_envelope_has_a_standard_error():
    # the envelope's standard error comes from the Jacobian's column dF/da (it was NaN): finite,
    # and on a record with no stiffening a = 0 is merely not significant (0 ± se), not unpinned
    t, x, f = _elastic()
    fit = fit_hysteresis(x, f, model="prandtl_ishlinskii")
    assert np.isfinite(fit.standard_errors["envelope"]) and fit.standard_errors["envelope"] > 0
    assert fit.parameters["envelope"] == 0.0 and fit.identifiability["envelope"].verdict == "not significant"
    assert fit.status == "converged" and "not significant (indistinguishable from zero): " in fit.message


def test_a_well_identified_bouc_wen_fit_is_not_flagged():
    # the record of test_hysteresis's recovery test: 5 cycles, k = 2, h = 3, beta = 0.15,
    # gamma = 0.05, F0 = 1, noise 1 % of the range: every parameter identified
    from lssa.dynamics.hysteresis import bouc_wen

    _, x = sine_path(5)
    f = bouc_wen(x, 2.0, 3.0, 0.15, 0.05, 1.0)
    noisy = f + 0.01 * np.ptp(f) * np.random.default_rng(0).standard_normal(len(f))
    fit = fit_hysteresis(x, noisy, model="bouc_wen")
    assert fit.status == "converged" and fit.identifiability.identifiable
    assert set(fit.identifiability.verdicts.values()) == {"identified"}
    assert "IDENTIFIABLE" not in fit.message and "not significant" not in fit.message


def test_cli_fit_hysteresis_shows_the_flag_in_the_table_and_json(tmp_path):
    import json

    from dyn_helpers import run_cli

    t, x, f = _elastic()
    data = tmp_path / "elastic.csv"
    data.write_text(
        "time [s],extension [mm],force [N]\n" + "".join(f"{a},{b},{c}\n" for a, b, c in zip(t, x, f)),
        encoding="utf-8",
    )
    table = run_cli("fit-hysteresis", str(data), "--model", "bouc_wen")
    assert table.returncode == 0, table.stderr
    status = next(line for line in table.stdout.splitlines() if line.startswith("status"))
    assert "NOT IDENTIFIABLE from these data: " in status and "beta" in status
    js = run_cli("fit-hysteresis", str(data), "--model", "bouc_wen", "--format", "json")
    assert "NOT IDENTIFIABLE" in json.loads(js.stdout)["status"] and "null" not in js.stdout
