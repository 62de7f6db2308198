"""Ogden fits: the projected (variable-projection) problem, its Jacobian, and monotone fits from a point."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from lssa.io.tensile import read_tensile_data
from lssa.materials import fit, get_model
from lssa.materials.fitting import _linear_part, _projected
from lssa.materials.loadcases import principal_stretches
from lssa.materials.models import _stack

TRELOAR = (
    Path(__file__).resolve().parents[2] / "src" / "lssa" / "data" / "treloar1944.csv"
)  # Treloar (1944), shipped

# felupe 11.3's Hyperelastic(ogden).optimize(ux=...) on Treloar's uniaxial data, absolute residuals,
# in felupe's 2 mu / alpha^2 convention: RMS 0.0507 MPa
FELUPE_MU = np.array([3.71254176e-01, 1.31739679e-02, 1.66388709e-13])
FELUPE_ALPHA = np.array([1.14250094, 4.12195512, 16.83758914])
FELUPE_POINT = {
    k: v
    for p in range(3)
    for k, v in ((f"mu{p + 1}", 2 * FELUPE_MU[p] / FELUPE_ALPHA[p]), (f"alpha{p + 1}", FELUPE_ALPHA[p]))
}


@pytest.fixture(scope="module")
def treloar():
    return {d.loadcase: d for d in read_tensile_data(TRELOAR)}


def _objective(name, params, data, error):
    """Sum of squared residuals, computed from the public stress function."""
    m = get_model(name)
    total = 0.0
    for d in data:
        keep = d.stress != 0 if error == "relative" else np.ones(d.stress.size, bool)
        r = m.stress(d.loadcase, d.stretch[keep], **params) - d.stress[keep]
        if error == "relative":
            r = r / d.stress[keep]
        total += float(r @ r)
    return total


def _problem(name, data, error="absolute"):
    m = get_model(name)
    lam = np.concatenate([_stack(principal_stretches(d.loadcase, d.stretch)) for d in data], axis=1)
    P = np.concatenate([d.stress for d in data])
    s = 1.0 / np.where(P != 0, np.abs(P), 1.0) if error == "relative" else np.ones_like(P)
    n = len(m.parameter_names)
    lin = np.array(m.linear_indices)
    nl = np.array([i for i in range(n) if i not in set(lin)])

    def jacobian(p):
        return m._jacobian_lam(lam, p) * s[:, None]

    return m, jacobian, P * s, lin, nl, n


def test_projected_objective_at_felupes_point(treloar):
    # the defect: at felupe's exponents the columns of A differ by 14 orders of magnitude; a rank
    # cut-off on the unscaled A dropped two moduli and the optimizer saw RMS 0.302 instead of the
    # true minimum over the moduli, <= 0.0507 (felupe's own moduli)
    m, jacobian, b, lin, nl, n = _problem("ogden_3", [treloar["uniaxial"]])
    fun, _, moduli = _projected(jacobian, b, lin, nl, n, paired=True)
    r = fun(FELUPE_ALPHA)
    assert np.sqrt(np.mean(r**2)) <= np.sqrt(
        _objective("ogden_3", FELUPE_POINT, [treloar["uniaxial"]], "absolute") / 25
    )
    assert np.sqrt(np.mean(r**2)) == pytest.approx(0.050692, abs=2e-6)
    # the moduli returned are those of the objective: the same residuals through the model
    p = np.zeros(n)
    p[nl], p[lin] = FELUPE_ALPHA, moduli(FELUPE_ALPHA)
    np.testing.assert_allclose(
        m._stress_lam(_stack(principal_stretches("uniaxial", treloar["uniaxial"].stretch)), p) - b,
        r,
        rtol=0,
        atol=1e-9,
    )


@pytest.mark.parametrize("name", ["ogden_3", "ogden_3_abaqus", "ogden_2"])
def test_paired_linear_part_equals_general(treloar, name):
    m, jacobian, b, lin, nl, n = _problem(name, list(treloar.values()), "relative")
    x = np.array([5.2, 1.3, -2.1][: nl.size])
    A1, D1 = _linear_part(jacobian, lin, nl, n, x, paired=False)
    A2, D2 = _linear_part(jacobian, lin, nl, n, x, paired=True)
    np.testing.assert_allclose(A2, A1, rtol=1e-14, atol=0)
    np.testing.assert_allclose(D2, D1, rtol=1e-14, atol=0)


@pytest.mark.parametrize(
    "name, error, x",
    [
        ("ogden_3", "absolute", FELUPE_ALPHA),
        (
            "ogden_3",
            "absolute",
            [155.19, -4.36, -16.85],
        ),  # near the unbounded optimum: column norms 1e136 : 1
        ("ogden_3", "relative", [5.2, 1.3, -2.1]),
        ("ogden_3", "relative", [2.0, 1.999, -3.0]),  # nearly collinear columns
        ("ogden_3_abaqus", "absolute", [7.0, 1.1, -0.6]),
        ("ogden_2", "relative", [-6.0, 3.0]),
        ("arruda_boyce", "absolute", [2.9]),
        ("gent", "relative", [90.0]),
    ],
)
def test_projected_jacobian_matches_finite_differences(treloar, name, error, x):
    # Golub-Pereyra's exact Jacobian of the projected residuals against central differences
    data = [treloar["uniaxial"]] if error == "absolute" else list(treloar.values())
    m, jacobian, b, lin, nl, n = _problem(name, data, error)
    fun, jac, _ = _projected(jacobian, b, lin, nl, n, paired=getattr(m, "paired_terms", False))
    x = np.asarray(x, dtype=float)
    J = jac(x)
    fd = np.empty_like(J)
    for k in range(x.size):
        h = 1e-6 * max(1.0, abs(x[k]))
        e = np.zeros_like(x)
        e[k] = h
        fd[:, k] = (fun(x + e) - fun(x - e)) / (2 * h)
    scale = np.abs(fd).max(axis=0)
    assert np.all(scale > 0)
    np.testing.assert_allclose(J / scale, fd / scale, rtol=0, atol=1e-6)


def test_fit_from_felupes_point_improves_it(treloar):
    d = treloar["uniaxial"]
    start = _objective("ogden_3", FELUPE_POINT, [d], "absolute")
    result = fit("ogden_3", d, error="absolute", x0=FELUPE_POINT)
    assert result.objective <= start
    assert result.objective == pytest.approx(
        _objective("ogden_3", result.parameters, [d], "absolute"), rel=1e-10
    )
    assert result.rms["uniaxial"] < 0.0507


_alpha = st.floats(-20.0, 20.0).filter(lambda a: abs(a) > 0.2)
_mu = st.floats(-1.0, 1.0)


def _best_moduli(alphas, data, error):
    """Moduli minimizing the objective for given exponents: lstsq on unit-norm columns (independent of fit)."""
    m = get_model("ogden_3")
    cols, rhs = [], []
    for d in data:
        keep = d.stress != 0 if error == "relative" else np.ones(d.stress.size, bool)
        w = 1.0 / np.abs(d.stress[keep]) if error == "relative" else np.ones(keep.sum())
        cols.append(
            np.column_stack(
                [
                    m.stress(
                        d.loadcase,
                        d.stretch[keep],
                        **{f"mu{q + 1}": float(q == p) for q in range(3)},
                        **{f"alpha{q + 1}": alphas[q] for q in range(3)},
                    )
                    * w
                    for p in range(3)
                ]
            )
        )
        rhs.append(d.stress[keep] * w)
    A, b = np.concatenate(cols), np.concatenate(rhs)
    c = np.linalg.norm(A, axis=0)
    return np.linalg.lstsq(A / c, b, rcond=None)[0] / c


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    alphas=st.tuples(_alpha, _alpha, _alpha),
    mus=st.tuples(_mu, _mu, _mu),
    best=st.booleans(),
    case=st.sampled_from(["uniaxial absolute", "all relative"]),
)
@example(alphas=tuple(FELUPE_ALPHA), mus=(0.0, 0.0, 0.0), best=True, case="uniaxial absolute")  # the defect
def test_fit_never_ends_above_its_start(treloar, alphas, mus, best, case):
    # a fit started from a point never ends with a larger objective than at that point; the start's
    # moduli are random, or the best for its exponents (a good start, where the defect showed)
    data, error = (
        ([treloar["uniaxial"]], "absolute")
        if case == "uniaxial absolute"
        else (list(treloar.values()), "relative")
    )
    if best:
        mus = _best_moduli(alphas, data, error)
    x0 = {k: v for p in range(3) for k, v in ((f"mu{p + 1}", mus[p]), (f"alpha{p + 1}", alphas[p]))}
    start = _objective("ogden_3", x0, data, error)
    result = fit("ogden_3", data, error=error, x0=x0)
    assert result.objective <= start * (1 + 1e-12) + 1e-300
    assert result.objective == pytest.approx(
        _objective("ogden_3", result.parameters, data, error), rel=1e-9, abs=1e-15
    )


def test_treloar_uniaxial_absolute_is_a_degenerate_optimum_flagged_as_such(treloar):
    # issue 4: better than felupe's 0.0507 MPa. The uniaxial-only optimum of Ogden-3 on these 25 points
    # is degenerate (a spike term with a huge exponent and a vanishing modulus acting only at the last
    # points; a third term that is negligible and undetermined). No digits of it come from outside the
    # code, so the test asserts what matters: no worse than named starts (felupe's exponents, Ogden's
    # 1972 constants), better than felupe, stable on the data, and flagged "degenerate".
    result = fit("ogden_3", treloar["uniaxial"], error="absolute")
    assert result.converged and result.starts_at_best >= 2
    assert result.rms["uniaxial"] < 0.0507
    kgf = 0.0980665
    named = [
        {
            "mu1": 6.3 * kgf,
            "alpha1": 1.3,
            "mu2": 0.012 * kgf,
            "alpha2": 5.0,
            "mu3": -0.1 * kgf,
            "alpha3": -2.0,
        },
        {f"{k}{p + 1}": v for p in range(3) for k, v in (("mu", 0.1), ("alpha", FELUPE_ALPHA[p]))},
    ]
    for x0 in named:
        other = fit("ogden_3", treloar["uniaxial"], error="absolute", x0=x0)
        assert result.objective <= other.objective * (1 + 1e-9)
    assert result.stable_on_data
    p = result.parameters
    spike = max((1, 2, 3), key=lambda k: abs(p[f"alpha{k}"]))
    assert abs(p[f"alpha{spike}"]) > 50 and abs(p[f"mu{spike}"] * p[f"alpha{spike}"]) < 1e-20
    # degenerate, and before that (the status says the first that applies) not identifiable: the
    # spike's mu and alpha are correlated beyond 0.99 (lssa.identifiability, (c))
    assert result.degenerate and result.status == "not identifiable"
    assert (
        f"mu{spike} and alpha{spike} (" in result.unidentified
        and "correlated beyond 0.99" in result.unidentified
    )


def test_treloar_uniaxial_bounded_exponents(treloar):
    # with |alpha| bounded the optimum has one exponent on the bound; a tighter bound cannot fit
    # better (the feasible set shrinks), and the unbounded fit is at least as good as both
    results = {}
    for bound in (20, 30):
        bounds = {f"alpha{p}": (-bound, bound) for p in (1, 2, 3)}
        result = fit("ogden_3", treloar["uniaxial"], error="absolute", bounds=bounds)
        assert result.converged
        assert max(abs(result.parameters[f"alpha{p}"]) for p in (1, 2, 3)) == pytest.approx(bound, rel=1e-6)
        results[bound] = result.rms["uniaxial"]
    free = fit("ogden_3", treloar["uniaxial"], error="absolute").rms["uniaxial"]
    assert free <= results[30] * (1 + 1e-9) <= results[20] * (1 + 1e-9) and results[20] < 0.0507
