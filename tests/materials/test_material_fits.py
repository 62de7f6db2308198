"""Fits: published numbers on Treloar's data and Table 1, uncertainty, non-convergence, bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lssa.errors import InputError
from lssa.io.tensile import read_tensile_data
from lssa.materials import MODELS, TPU85A_MR5, LoadCaseData, fit, fit_models, get_model

TRELOAR = (
    Path(__file__).resolve().parents[2] / "src" / "lssa" / "data" / "treloar1944.csv"
)  # Treloar (1944), shipped
#: Ogden (1972), Proc. R. Soc. A 326, 565, for Treloar's rubber: mu = 6.3, 0.012, -0.1 kgf/cm² with
#: alpha = 1.3, 5.0, -2.0, converted with 1 kgf/cm² = 0.0980665 MPa as the data file is (not / 10).
KGF_CM2 = 0.0980665
OGDEN_1972 = {
    "mu1": 6.3 * KGF_CM2,
    "alpha1": 1.3,
    "mu2": 0.012 * KGF_CM2,
    "alpha2": 5.0,
    "mu3": -0.1 * KGF_CM2,
    "alpha3": -2.0,
}


def _ogden_nominal_by_hand(loadcase, lam, p):
    """Incompressible Ogden nominal stress, typed from W = Σ mu/alpha (λ1^a + λ2^a + λ3^a - 3)."""
    total = 0.0
    for k in (1, 2, 3):
        mu, a = p[f"mu{k}"], p[f"alpha{k}"]
        minor = {"uniaxial": -a / 2 - 1, "equibiaxial": -2 * a - 1, "planar": -a - 1}[loadcase]
        total = total + mu * (lam ** (a - 1) - lam**minor)
    return total


@pytest.fixture(scope="module")
def treloar():
    return {d.loadcase: d for d in read_tensile_data(TRELOAR)}


def test_table1_round_trip():
    # issue 4: a curve generated from Table 1 over 0-660 % strain, refitted with MR5, gives back the
    # constants to 1e-6 relative (the fit is linear least squares: the only error is rounding, ~1e-12)
    stretch = np.linspace(1.0, 7.6, 67)
    stress = MODELS["mooney_rivlin_5"].stress("uniaxial", stretch, **TPU85A_MR5)
    for error in ("relative", "absolute"):
        result = fit("mooney_rivlin_5", LoadCaseData("uniaxial", stretch, stress), error=error)
        assert result.converged
        for k, v in TPU85A_MR5.items():
            assert result.parameters[k] == pytest.approx(v, rel=1e-6)
        assert result.rms["uniaxial"] < 1e-9 and result.r2 == pytest.approx(1.0)


def test_treloar_neo_hookean_uniaxial(treloar):
    # issue 4: neo-Hookean, uniaxial, absolute least squares: mu = 0.5706 MPa on this file
    # (Steinmann et al. 2012 report 0.5673 on a coarser digitization). 4 digits as published.
    result = fit("neo_hookean", treloar["uniaxial"], error="absolute")
    assert result.parameters["mu"] == pytest.approx(0.5706, abs=5e-5)
    # independent closed form: P = mu (lam - lam^-2), so mu = sum(f P) / sum(f f)
    lam, P = treloar["uniaxial"].stretch, treloar["uniaxial"].stress
    f = lam - lam**-2
    assert result.parameters["mu"] == pytest.approx(f @ P / (f @ f), rel=1e-12)


def test_treloar_neo_hookean_matches_felupe(treloar):
    # cross-check with felupe's ConstitutiveMaterial.optimize (its own incompressible load-case view
    # and finite-difference least squares) on lssa's felupe material: the same mu to 1e-6
    pytest.importorskip("felupe")
    from lssa.materials import to_felupe

    d = treloar["uniaxial"]
    umat, res = to_felupe("neo_hookean", {"mu": 1.0}).optimize(ux=[d.stretch, d.stress], incompressible=True)
    assert res.success
    assert fit("neo_hookean", d, error="absolute").parameters["mu"] == pytest.approx(
        float(umat.kwargs["mu"]), rel=1e-6
    )


def _objective(params, data):
    model = get_model("ogden_3")
    total = 0.0
    for d in data.values():
        keep = d.stress != 0
        r = (model.stress(d.loadcase, d.stretch[keep], **params) - d.stress[keep]) / d.stress[keep]
        total += r @ r
    return total


def test_treloar_ogden3_all_load_cases(treloar):
    # issue 4: Ogden N=3 on all three load cases, relative residuals, from lssa's own starts (not
    # Ogden's constants), reaches an objective no worse than Ogden's 1972 constants on this file.
    ogden = _objective(OGDEN_1972, treloar)
    # the model's Ogden-3 stress for Ogden's constants equals the closed form typed above
    m = get_model("ogden_3")
    for lc, d in treloar.items():
        np.testing.assert_allclose(
            m.stress(lc, d.stretch, **OGDEN_1972),
            _ogden_nominal_by_hand(lc, d.stretch, OGDEN_1972),
            rtol=1e-12,
            atol=1e-15,
        )
    # and fits the data to a few percent of its range (Ogden's published fit; uniaxial is the worst,
    # 0.34 MPa of 6.3 MPa, from the upturn past λ = 6): below 6 % of the range in every load case
    for lc, d in treloar.items():
        rms = np.sqrt(np.mean((_ogden_nominal_by_hand(lc, d.stretch, OGDEN_1972) - d.stress) ** 2))
        assert rms < 0.06 * (d.stress.max() - d.stress.min()), lc
    result = fit("ogden_3", list(treloar.values()), error="relative")
    assert result.converged and result.starts == 12 and result.starts_at_best >= 2
    assert result.objective <= ogden
    assert result.objective == pytest.approx(_objective(result.parameters, treloar), rel=1e-10)
    # the optimum found has Ogden's three-term structure (the property, not the digits): a main
    # term with alpha between 1 and 2, a stiffening term with alpha between 4 and 6, a negative one
    alphas = sorted(result.parameters[f"alpha{p}"] for p in (1, 2, 3))
    assert alphas[0] < 0 and 1 < alphas[1] < 2 and 4 < alphas[2] < 6
    assert result.stable_on_data and result.stability.stable_everywhere


def test_treloar_ogden3_uniaxial_absolute(treloar):
    # the benchmark case of issue 4: felupe 11.3's optimize reaches RMS 0.0507 MPa (a peer library);
    # lssa's multi-start must do better, and no worse than a fit started from Ogden's constants
    result = fit("ogden_3", treloar["uniaxial"], error="absolute")
    assert result.rms["uniaxial"] < 0.0507
    from_ogden = fit("ogden_3", treloar["uniaxial"], error="absolute", x0=OGDEN_1972)
    assert result.objective <= from_ogden.objective * (1 + 1e-9)


def test_known_unstable_mooney_rivlin_2_is_flagged(treloar):
    # issue 4: a uniaxial-only Mooney-Rivlin 2 fit to Treloar's data has C01 < 0 (the upturn at large
    # stretch pulls it negative) and is Drucker-unstable inside the data range: flagged, ranked last
    result = fit("mooney_rivlin_2", treloar["uniaxial"], error="relative")
    assert result.parameters["C01"] < 0 < result.parameters["C10"]
    assert not result.stable_on_data and result.status == "unstable"
    ((lo, hi),) = result.stability.ranges["uniaxial"]
    assert 0.45 < lo < 0.55 and 1.8 < hi < 1.9  # stable only near the undeformed state
    absolute = fit("mooney_rivlin_2", treloar["uniaxial"], error="absolute")
    assert absolute.parameters["C10"] + absolute.parameters["C01"] < 0  # negative shear modulus
    assert absolute.stability.ranges["uniaxial"] == []
    # a hand-made unstable pair: C10 + C01 > 0 but C01 < 0 is unstable in equibiaxial tension
    from lssa.materials import drucker_stable

    assert not drucker_stable("mooney_rivlin_2", {"C10": 0.3, "C01": -0.1}, "equibiaxial", 3.0)


def test_unstable_fit_is_ranked_after_stable(treloar):
    comparison = fit_models(["mooney_rivlin_5", "yeoh_3"], list(treloar.values()), error="relative")
    assert comparison.fits["mooney_rivlin_5"].status == "unstable"
    assert comparison.ranking() == ["yeoh_3", "mooney_rivlin_5"]
    frame = comparison.to_frame()
    assert frame.loc["mooney_rivlin_5", "status"] == "unstable"


def test_non_convergence_is_reported(treloar):
    result = fit("ogden_3", list(treloar.values()), starts=1, max_nfev=2)
    assert not result.converged and "did not converge" in result.message
    assert result.status == "NOT CONVERGED"
    assert result.to_dict()["converged"] is False


def test_standard_errors_from_known_noise():
    # synthetic data with known noise: the standard error of a linear fit equals sigma sqrt(diag((A^T A)^-1))
    rng = np.random.default_rng(0)
    lam = np.linspace(1.05, 5.0, 200)
    model = MODELS["mooney_rivlin_2"]
    p = {"C10": 0.2, "C01": 0.05}
    stress = model.stress("uniaxial", lam, **p) + rng.normal(0, 0.01, lam.size)
    result = fit("mooney_rivlin_2", {"uniaxial": (lam, stress)}, error="absolute")
    A = model.stress_jacobian("uniaxial", lam, **p)
    expected = 0.01 * np.sqrt(np.diag(np.linalg.inv(A.T @ A)))
    np.testing.assert_allclose(list(result.standard_errors.values()), expected, rtol=0.15)
    assert result.correlation.shape == (2, 2) and result.correlation[0, 0] == pytest.approx(1.0)
    for k in p:
        assert abs(result.parameters[k] - p[k]) < 4 * result.standard_errors[k]


@pytest.mark.parametrize("name", ["arruda_boyce", "gent", "ogden_2", "yeoh_3"])
def test_recovers_known_parameters(name):
    truth = {
        "arruda_boyce": {"mu": 0.33, "lambda_m": 5.3},
        "gent": {"mu": 0.34, "Jm": 90.0},
        "ogden_2": {"mu1": 0.002, "alpha1": 5.0, "mu2": 0.6, "alpha2": 1.4},  # terms by falling alpha
        "yeoh_3": {"C10": 0.19, "C20": -0.0017, "C30": 4.4e-5},
    }[name]
    model = get_model(name)
    data = [
        LoadCaseData(lc, lam, model.stress(lc, lam, **truth))
        for lc, lam in (("uniaxial", np.linspace(1, 7, 20)), ("equibiaxial", np.linspace(1, 4, 12)))
    ]
    result = fit(name, data)
    assert result.converged and result.rms["uniaxial"] < 1e-8
    for k, v in truth.items():
        assert result.parameters[k] == pytest.approx(v, rel=1e-5)


def test_weights_strain_range_and_bounds(treloar):
    data = list(treloar.values())
    a = fit("yeoh_3", data, error="absolute")
    b = fit("yeoh_3", data, error="absolute", weights={"uniaxial": 100.0})
    assert b.rms["uniaxial"] < a.rms["uniaxial"]
    c = fit("yeoh_3", treloar["uniaxial"], strain_range=(0.0, 2.0))
    assert c.data[0].stretch.max() > 3  # the data set is kept whole ...
    assert c.rms["uniaxial"] < a.rms["uniaxial"]  # ... but only strains up to 200 % are fitted
    d = fit("mooney_rivlin_2", data, bounds={"C01": (0.0, 1.0)})
    assert d.converged and d.parameters["C01"] >= 0.0
    with pytest.raises(InputError, match="bound on unknown parameter 'mu'"):
        fit("mooney_rivlin_2", data, bounds={"mu": (0, 1)})


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(stretch=[1.0, -2.0], stress=[0.0, 1.0]), "stretch must be > 0, got -2"),
        (
            dict(stretch=[1.0, 2.0], stress=[0.0, -1.0]),
            "stress -1 MPa at stretch 2 has the wrong sign for uniaxial tension",
        ),
        (dict(stretch=[0.5], stress=[0.3]), "wrong sign for uniaxial compression"),
        (dict(stretch=[1.0, float("nan")], stress=[0.0, 1.0]), "stretch is nan"),
        (dict(stretch=[1.0, 2.0], stress=[0.0]), "2 stretches but 1 stresses"),
    ],
)
def test_bad_data(kwargs, message):
    with pytest.raises(InputError, match=message) as info:
        LoadCaseData("uniaxial", **kwargs)
    assert "\n" not in str(info.value)


def test_fewer_points_than_parameters():
    with pytest.raises(InputError, match="3 data points to fit .* mooney_rivlin_5 has 5 parameters"):
        fit("mooney_rivlin_5", {"uniaxial": ([1.5, 2.0, 3.0], [0.3, 0.5, 0.8])})


def test_bad_options():
    data = {"uniaxial": ([1.5, 2.0, 3.0], [0.3, 0.5, 0.8])}
    with pytest.raises(InputError, match="unknown error kind 'rms'"):
        fit("neo_hookean", data, error="rms")
    with pytest.raises(InputError, match="unknown load case 'torsion'"):
        fit("neo_hookean", {"torsion": ([1.5], [0.3])})
    with pytest.raises(InputError, match="strain range must be low < high"):
        fit("neo_hookean", data, strain_range=(2, 1))


def test_result_outputs(treloar):
    pytest.importorskip("pandas")
    result = fit("yeoh_3", list(treloar.values()))
    frame = result.to_frame()
    assert list(frame.index) == ["C10", "C20", "C30"]
    d = result.to_dict()
    assert set(d) >= {"parameters", "rms [MPa]", "r2", "stable", "converged"}
    assert "yeoh_3: ok" in str(result)


def test_plot_dashed_where_unstable(treloar):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    result = fit("mooney_rivlin_5", list(treloar.values()))
    axes = result.plot_loadcases()
    styles = {line.get_linestyle() for ax in axes for line in ax.get_lines()}
    assert "--" in styles and "-" in styles
    plt.close("all")


@settings(max_examples=25, deadline=None)
@given(
    c10=st.floats(0.05, 1.0),
    c01=st.floats(0.0, 0.5),
    top=st.floats(1.5, 6.0),
    case=st.sampled_from(["uniaxial", "equibiaxial", "planar"]),
)
def test_fit_recovers_known_parameters_and_ok_means_stable_on_the_data(c10, c01, top, case):
    # Synthetic data from Mooney-Rivlin 2 with known constants, P typed here: uniaxial
    # 2 (λ - λ⁻²)(C10 + C01/λ), equibiaxial 2 (λ - λ⁻⁵)(C10 + C01 λ²), planar 2 (λ - λ⁻³)(C10 + C01).
    lam = np.linspace(1.0, top, 15)
    stress = {
        "uniaxial": 2 * (lam - lam**-2) * (c10 + c01 / lam),
        "equibiaxial": 2 * (lam - lam**-5) * (c10 + c01 * lam**2),
        "planar": 2 * (lam - lam**-3) * (c10 + c01),
    }[case]
    result = fit("mooney_rivlin_2", LoadCaseData(case, lam, stress), error="absolute")
    assert result.converged
    if case == "planar":
        # planar tension sees only C10 + C01: the fit must recover the sum and say it cannot split it
        assert result.parameters["C10"] + result.parameters["C01"] == pytest.approx(c10 + c01, rel=1e-6)
        assert result.status == "not identifiable"
        return
    assert result.parameters["C10"] == pytest.approx(c10, rel=1e-6, abs=1e-9)
    assert result.parameters["C01"] == pytest.approx(c01, rel=1e-6, abs=1e-9)
    # the stable ranges contain the data, and the model's tangent is positive there
    assert result.stability.stable_between(case, 1.0, top)
    tangent = np.gradient(MODELS["mooney_rivlin_2"].stress(case, lam, **result.parameters), lam)
    assert (tangent > 0).all()
    # C10, C01 >= 0 is Drucker-stable everywhere: these fits are all "ok", unless the data cannot
    # tell C10 from C01 (lssa.identifiability, (c)): the correlation of the two estimates is minus
    # the cosine of the Jacobian's columns a = 2 (λ - λ^-2), b = a/λ (uniaxial) or a = 2 (λ - λ^-5),
    # b = a λ² (equibiaxial), written out here; a short stretch range makes them nearly parallel
    a = 2 * (lam - lam**-2) if case == "uniaxial" else 2 * (lam - lam**-5)
    b = a / lam if case == "uniaxial" else a * lam**2
    r = -(a @ b) / np.sqrt((a @ a) * (b @ b))
    assert result.correlation[0, 1] == pytest.approx(r, abs=1e-9)
    if abs(r) > 0.99:
        assert result.status == "not identifiable"
        assert (
            result.identifiability.not_identifiable == ("C10", "C01")
            and "correlated beyond 0.99: C10 and C01 (" in result.unidentified
        )
    else:
        assert result.status == "ok"
