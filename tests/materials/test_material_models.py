"""Strain-energy models: derivatives against finite differences, published numbers."""

from __future__ import annotations

import inspect

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lssa.materials as mat
from lssa.errors import InputError
from lssa.materials import LOADCASES, MODELS, TPU85A_MR5, get_model, ogden_convert

#: 1 kgf/cm² in MPa (9.80665 N / 100 mm²), the conversion of the original sources (Treloar, Ogden).
KGF_CM2 = 0.0980665

# a parameter set per model, in a region where every model is smooth and defined
PARAMS = {
    "neo_hookean": {"mu": 0.5},
    "mooney_rivlin_2": {"C10": 0.2, "C01": 0.05},
    "mooney_rivlin_3": {"C10": 0.2, "C01": 0.05, "C11": 0.01},
    "mooney_rivlin_5": TPU85A_MR5,
    "mooney_rivlin_9": {
        "C10": 0.2,
        "C01": 0.05,
        "C20": 0.01,
        "C11": -0.004,
        "C02": 0.003,
        "C30": 1e-4,
        "C21": -2e-4,
        "C12": 3e-4,
        "C03": -1e-4,
    },
    "yeoh_1": {"C10": 0.2},
    "yeoh_2": {"C10": 0.2, "C20": -0.002},
    "yeoh_3": {"C10": 0.19, "C20": -0.0017, "C30": 4.4e-5},
    "yeoh": {"C10": 0.19, "C20": -0.0017, "C30": 4.4e-5},
    "ogden_1": {"mu1": 0.4, "alpha1": 2.1},
    "ogden_2": {"mu1": 0.6, "alpha1": 1.3, "mu2": -0.01, "alpha2": -2.0},
    # Ogden (1972) for Treloar's rubber: mu = 6.3, 0.012, -0.1 kgf/cm² (1 kgf/cm² = 0.0980665 MPa)
    "ogden_3": {
        "mu1": 6.3 * KGF_CM2,
        "alpha1": 1.3,
        "mu2": 0.012 * KGF_CM2,
        "alpha2": 5.0,
        "mu3": -0.1 * KGF_CM2,
        "alpha3": -2.0,
    },
    "arruda_boyce": {"mu": 0.33, "lambda_m": 5.3},
    "gent": {"mu": 0.34, "Jm": 300.0},
    "polynomial_3": {
        "C10": 0.2,
        "C01": 0.05,
        "C20": 0.01,
        "C11": -0.004,
        "C02": 0.003,
        "C30": 1e-4,
        "C21": -2e-4,
        "C12": 3e-4,
        "C03": -1e-4,
    },
    "reduced_polynomial_2": {"C10": 0.2, "C20": 0.003},
    "ogden_2_abaqus": {"mu1": 0.41, "alpha1": 1.3, "mu2": 0.01, "alpha2": -2.0},
}
ALL = sorted(PARAMS)


def test_every_model_has_test_parameters():
    assert set(MODELS) <= set(PARAMS)


@pytest.mark.parametrize("name", ALL)
def test_parameter_names_are_keyword_arguments(name):
    model = get_model(name)
    assert set(model.parameter_names) == set(PARAMS[name])
    stress = model.stress("uniaxial", np.array([1.0, 2.0]), **PARAMS[name])
    assert stress.shape == (2,) and stress[0] == pytest.approx(0.0, abs=1e-14)


stretches = st.floats(0.3, 6.0)


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("loadcase", LOADCASES)
@settings(max_examples=15, deadline=None)
@given(lam=stretches)
def test_stress_is_the_derivative_of_the_energy(name, loadcase, lam):
    # work conjugacy: dW/dlambda = P (uniaxial, planar) and 2 P (equibiaxial: two stretched directions)
    model, p = get_model(name), PARAMS[name]
    h = 1e-6 * lam
    dW = (model.energy(loadcase, lam + h, **p) - model.energy(loadcase, lam - h, **p)) / (2 * h)
    factor = 2.0 if loadcase == "equibiaxial" else 1.0
    P = model.stress(loadcase, lam, **p)
    assert dW == pytest.approx(factor * P, rel=1e-6, abs=1e-8)


@pytest.mark.parametrize("name", ALL)
@settings(max_examples=15, deadline=None)
@given(l1=st.floats(0.4, 4.0), l2=st.floats(0.4, 4.0))
def test_log_strain_derivatives(name, l1, l2):
    # g = dPsi/de and h = d2Psi/de2 against central differences of the energy and of g, at a
    # general (not only load-case) isochoric state; e = ln(lambda), unconstrained Psi
    model, p = get_model(name), PARAMS[name]
    pv = model.vector(p)
    lam = np.array([l1, l2, 1.0 / (l1 * l2)])
    g, hmat = model.log_strain_derivatives(lam, **p)
    eps = 1e-6
    for a in range(3):
        d = np.zeros(3)
        d[a] = eps
        up, dn = lam * np.exp(d), lam * np.exp(-d)
        assert (model._energy(up, pv) - model._energy(dn, pv)) / (2 * eps) == pytest.approx(
            g[a], rel=1e-6, abs=1e-8
        )
        dg = (model._g(up, pv) - model._g(dn, pv)) / (2 * eps)
        np.testing.assert_allclose(hmat[a], dg, rtol=1e-5, atol=1e-7)


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("loadcase", LOADCASES)
def test_stress_jacobian_against_finite_differences(name, loadcase):
    model, p = get_model(name), PARAMS[name]
    lam = np.array([0.5, 0.9, 1.5, 3.0, 5.0])
    J = model.stress_jacobian(loadcase, lam, **p)
    for k, key in enumerate(model.parameter_names):
        h = 1e-6 * max(abs(p[key]), 1e-3)
        up, dn = dict(p), dict(p)
        up[key] += h
        dn[key] -= h
        fd = (model.stress(loadcase, lam, **up) - model.stress(loadcase, lam, **dn)) / (2 * h)
        np.testing.assert_allclose(J[:, k], fd, rtol=1e-5, atol=1e-8 * np.abs(fd).max() + 1e-12)


INVARIANT = [n for n in ALL if isinstance(get_model(n), mat.InvariantModel)]


@pytest.mark.parametrize("name", INVARIANT)
@settings(max_examples=15, deadline=None)
@given(l1=st.floats(0.5, 4.0), l2=st.floats(0.5, 4.0))
def test_invariant_derivatives(name, l1, l2):
    model, p = get_model(name), PARAMS[name]
    l3 = 1 / (l1 * l2)
    I1 = l1**2 + l2**2 + l3**2
    I2 = (l1 * l2) ** 2 + (l2 * l3) ** 2 + (l3 * l1) ** 2
    h = 1e-6 * I1
    W1, W2 = model.dW(I1, I2, **p)
    W11, W12, W22 = model.d2W(I1, I2, **p)
    assert (model.W(I1 + h, I2, **p) - model.W(I1 - h, I2, **p)) / (2 * h) == pytest.approx(
        W1, rel=1e-6, abs=1e-9
    )
    assert (model.W(I1, I2 + h, **p) - model.W(I1, I2 - h, **p)) / (2 * h) == pytest.approx(
        W2, rel=1e-6, abs=1e-9
    )
    up, dn = model.dW(I1 + h, I2, **p), model.dW(I1 - h, I2, **p)
    assert (up[0] - dn[0]) / (2 * h) == pytest.approx(W11, rel=1e-5, abs=1e-9)
    assert (up[1] - dn[1]) / (2 * h) == pytest.approx(W12, rel=1e-5, abs=1e-9)
    up, dn = model.dW(I1, I2 + h, **p), model.dW(I1, I2 - h, **p)
    assert (up[1] - dn[1]) / (2 * h) == pytest.approx(W22, rel=1e-5, abs=1e-9)


@pytest.mark.parametrize(
    "loadcase,formula",
    [
        ("uniaxial", lambda l, W1, W2: 2 * (l - l**-2) * (W1 + W2 / l)),
        ("equibiaxial", lambda l, W1, W2: 2 * (l - l**-5) * (W1 + l**2 * W2)),
        ("planar", lambda l, W1, W2: 2 * (l - l**-3) * (W1 + W2)),
    ],
)
def test_closed_form_load_cases(loadcase, formula):
    # the closed forms for invariant models
    model = MODELS["mooney_rivlin_5"]
    lam = np.linspace(0.5, 7.6, 9)
    l1, l2, l3 = mat.principal_stretches(loadcase, lam)
    I1, I2 = l1**2 + l2**2 + l3**2, (l1 * l2) ** 2 + (l2 * l3) ** 2 + (l3 * l1) ** 2
    W1, W2 = model.dW(I1, I2, **TPU85A_MR5)
    np.testing.assert_allclose(model.stress(loadcase, lam, **TPU85A_MR5), formula(lam, W1, W2), rtol=1e-12)


def test_table1_uniaxial_stress_at_660_percent():
    # DESIGN.md / issue 4: Table 1 gives about 35.1 MPa at 660 % strain (lambda = 7.6). Computed here
    # independently from W = C10 x + C01 y + C20 x^2 + C11 x y + C02 y^2 by hand-written derivatives.
    C10, C01, C20, C11, C02 = (TPU85A_MR5[k] for k in ("C10", "C01", "C20", "C11", "C02"))
    lam = 7.6
    x, y = lam**2 + 2 / lam - 3, 2 * lam + lam**-2 - 3
    W1 = C10 + 2 * C20 * x + C11 * y
    W2 = C01 + C11 * x + 2 * C02 * y
    expected = 2 * (lam - lam**-2) * (W1 + W2 / lam)
    assert expected == pytest.approx(35.1, abs=0.05)  # the published "about 35 MPa", to its 3 digits
    assert MODELS["mooney_rivlin_5"].stress("uniaxial", lam, **TPU85A_MR5) == pytest.approx(
        expected, rel=1e-12
    )


def test_misprinted_eq1_would_give_gigapascals():
    # DESIGN.md: Eq. 1 as printed (C10 twice, C02 with (I1-3)^2) gives about 1.5 GPa at 660 % strain
    C = TPU85A_MR5
    lam = 7.6
    x, y = lam**2 + 2 / lam - 3, 2 * lam + lam**-2 - 3
    W1 = 2 * C["C10"] + 2 * C["C20"] * x + C["C11"] * y + 2 * C["C02"] * x
    W2 = C["C01"] + C["C11"] * x
    misprinted = 2 * (lam - lam**-2) * (W1 + W2 / lam)
    assert 1.3e3 < misprinted < 1.7e3


def test_initial_shear_moduli():
    # mu0 = 2 (C10 + C01) for Mooney-Rivlin; 1/2 sum mu_p alpha_p for Ogden. Ogden 1972's Treloar
    # constants: 1/2 (6.3 · 1.3 + 0.012 · 5 + 0.1 · 2) = 4.225 kgf/cm² = 4.225 · 0.0980665 = 0.414331 MPa
    # (not 0.4225: 1 kgf/cm² is 0.0980665 MPa, not 0.1).
    assert get_model("mooney_rivlin_5").initial_shear_modulus(**TPU85A_MR5) == pytest.approx(
        2 * (-3.1992 + 6.977), rel=1e-14
    )
    assert get_model("ogden_3").initial_shear_modulus(**PARAMS["ogden_3"]) == pytest.approx(
        0.414331, abs=5e-7
    )
    ab = get_model("arruda_boyce")
    lm = 5.3
    series = 1 + 3 / (5 * lm**2) + 99 / (175 * lm**4) + 513 / (875 * lm**6) + 42039 / (67375 * lm**8)
    assert ab.initial_shear_modulus(mu=0.33, lambda_m=lm) == pytest.approx(0.33 * series, rel=1e-12)
    # and each equals the small-strain slope dP/dlambda / 3 of the uniaxial curve
    for name in ALL:
        model = get_model(name)
        slope = model.stress("uniaxial", 1 + 1e-7, **PARAMS[name]) / 1e-7
        assert slope / 3 == pytest.approx(model.initial_shear_modulus(**PARAMS[name]), rel=1e-5)


def test_ogden_conventions_convert_and_agree():
    p = PARAMS["ogden_3"]
    q = ogden_convert(p, source="ogden", target="abaqus")
    # abaqus mu = ogden mu · alpha / 2: 6.3 · 0.0980665 · 1.3 / 2 = 0.401582 MPa
    assert q["mu1"] == pytest.approx(6.3 * 0.0980665 * 1.3 / 2, rel=1e-14)
    assert q["mu1"] == pytest.approx(0.401582, abs=5e-7)
    assert ogden_convert(q, source="abaqus", target="ogden") == pytest.approx(p)
    lam = np.linspace(0.5, 6, 7)
    for lc in LOADCASES:
        np.testing.assert_allclose(
            get_model("ogden_3_abaqus").stress(lc, lam, **q), get_model("ogden_3").stress(lc, lam, **p)
        )


def test_names_and_aliases():
    assert MODELS["yeoh"] is MODELS["yeoh_3"]
    assert get_model("neo_hooke") is MODELS["neo_hookean"]
    assert get_model("mooney_rivlin_9").parameter_names == get_model("polynomial_3").parameter_names
    assert get_model("reduced_polynomial_3").parameter_names == ("C10", "C20", "C30")


@pytest.mark.parametrize("bad", ["mooney", "ogden_0", "polynomial_10", "yeoh_abaqus"])
def test_unknown_model(bad):
    with pytest.raises(InputError, match="unknown model .* expected one of neo_hookean"):
        get_model(bad)


def test_bad_parameters():
    with pytest.raises(InputError, match="missing C02; expected"):
        MODELS["mooney_rivlin_5"].stress("uniaxial", 2.0, C10=1, C01=1, C20=0, C11=0)
    with pytest.raises(InputError, match="unknown mu"):
        MODELS["mooney_rivlin_2"].stress("uniaxial", 2.0, C10=1, C01=1, mu=2)
    with pytest.raises(InputError, match="C10 must be finite"):
        MODELS["mooney_rivlin_2"].stress("uniaxial", 2.0, C10=float("nan"), C01=1)
    with pytest.raises(InputError, match="unknown load case 'shear'"):
        MODELS["neo_hookean"].stress("shear", 2.0, mu=1)


def test_loadcases_and_coupons():
    assert mat.check_loadcase("biaxial") == "equibiaxial"
    l1, l2, l3 = mat.principal_stretches("planar", np.array([2.0]))
    assert (l1 * l2 * l3) == pytest.approx(1.0)
    assert mat.stretch_from_strain(6.6) == pytest.approx(7.6)
    # ASTM D638 type IV: 6 mm x 3.2 mm section, 25 mm gauge length
    lam, P = mat.coupon_to_stretch_stress([0.0, 96.0], [0.0, 50.0])
    np.testing.assert_allclose(lam, [1.0, 3.0])
    np.testing.assert_allclose(P, [0.0, 5.0])
    lam, P = mat.coupon_to_stretch_stress([10.0], [65.0], gauge_length=65.0, area=10.0)
    assert (lam[0], P[0]) == (2.0, 1.0)
    with pytest.raises(InputError, match="width must be a positive length"):
        mat.coupon_to_stretch_stress([1.0], [1.0], width=0.0)


PUBLIC = [getattr(mat, n) for n in mat.__all__ if inspect.isfunction(getattr(mat, n))]


@pytest.mark.parametrize("function", PUBLIC, ids=lambda f: f.__name__)
def test_every_argument_is_documented(function):
    doc = inspect.getdoc(function) or ""
    assert doc, f"{function.__name__} has no docstring"
    for name, parameter in inspect.signature(function).parameters.items():
        if parameter.kind in (parameter.VAR_POSITIONAL, parameter.VAR_KEYWORD):
            continue
        assert f"{name} :" in doc or f", {name} :" in doc or f"{name}, " in doc, (
            f"{function.__name__}: {name!r} undocumented"
        )


# -- W and P pinned by closed forms typed here, independently of lssa.materials ------------------


def _principal(loadcase, lam):
    return {
        "uniaxial": (lam, lam**-0.5, lam**-0.5),
        "equibiaxial": (lam, lam, lam**-2),
        "planar": (lam, 1.0, 1 / lam),
    }[loadcase]


def _energy_by_hand(name, loadcase, lam, p):
    l1, l2, l3 = _principal(loadcase, lam)
    I1 = l1**2 + l2**2 + l3**2
    I2 = (l1 * l2) ** 2 + (l2 * l3) ** 2 + (l3 * l1) ** 2
    if name == "neo_hookean":
        return p["mu"] / 2 * (I1 - 3)
    if name == "arruda_boyce":
        c = [1 / 2, 1 / 20, 11 / 1050, 19 / 7000, 519 / 673750]  # Arruda & Boyce 1993, Eq. 19
        return p["mu"] * sum(c[k - 1] / p["lambda_m"] ** (2 * k - 2) * (I1**k - 3**k) for k in range(1, 6))
    if name == "gent":
        return -p["mu"] * p["Jm"] / 2 * np.log(1 - (I1 - 3) / p["Jm"])
    if name.startswith("ogden"):
        n = len(p) // 2
        weight = (lambda mu, a: 2 * mu / a**2) if name.endswith("abaqus") else (lambda mu, a: mu / a)
        return sum(
            weight(p[f"mu{k}"], p[f"alpha{k}"])
            * (l1 ** p[f"alpha{k}"] + l2 ** p[f"alpha{k}"] + l3 ** p[f"alpha{k}"] - 3)
            for k in range(1, n + 1)
        )
    # polynomial family (Mooney-Rivlin, Yeoh, reduced and full polynomial): Σ Cij (I1-3)^i (I2-3)^j
    return sum(c * (I1 - 3) ** int(k[1]) * (I2 - 3) ** int(k[2]) for k, c in p.items())


@pytest.mark.parametrize("name", ALL)
@pytest.mark.parametrize("loadcase", LOADCASES)
def test_energy_and_stress_against_closed_forms(name, loadcase):
    # W from the model's formula typed here; P = dW/dλ (uniaxial, planar) or dW/dλ / 2
    # (equibiaxial), by a central difference of that W (step 1e-5 λ: error ~1e-10 relative).
    model, p = get_model(name), PARAMS[name]
    factor = 2.0 if loadcase == "equibiaxial" else 1.0
    for lam in (0.6, 1.7, 3.2):
        w = _energy_by_hand(name, loadcase, lam, p)
        assert float(model.energy(loadcase, lam, **p)) == pytest.approx(w, rel=1e-10, abs=1e-13)
        h = 1e-5 * lam
        slope = (
            _energy_by_hand(name, loadcase, lam + h, p) - _energy_by_hand(name, loadcase, lam - h, p)
        ) / (2 * h)
        assert float(model.stress(loadcase, lam, **p)) == pytest.approx(slope / factor, rel=1e-7, abs=1e-10)


def test_neo_hookean_by_hand():
    # μ = 0.5 MPa, uniaxial λ = 2: I1 = 4 + 2/2 = 5, W = 0.25 · 2 = 0.5 MPa; P = μ (λ - λ⁻²) = 0.875 MPa.
    # equibiaxial λ = 2: I1 = 8 + 1/16, W = 0.25 · 5.0625 = 1.265625; P = μ (λ - λ⁻⁵) = 0.984375 MPa.
    nh = get_model("neo_hookean")
    assert float(nh.energy("uniaxial", 2.0, mu=0.5)) == pytest.approx(0.5, rel=1e-14)
    assert float(nh.stress("uniaxial", 2.0, mu=0.5)) == pytest.approx(0.875, rel=1e-14)
    assert float(nh.energy("equibiaxial", 2.0, mu=0.5)) == pytest.approx(1.265625, rel=1e-14)
    assert float(nh.stress("equibiaxial", 2.0, mu=0.5)) == pytest.approx(0.984375, rel=1e-14)
    assert nh.initial_shear_modulus(mu=0.5) == 0.5


def test_gent_at_and_beyond_its_limit():
    # x = I1 - 3 < Jm: W = -μ Jm/2 ln(1 - x/Jm), dW/dI1 = μ Jm / (2 (Jm - x)), d²W/dI1² = μ Jm / (2 (Jm - x)²);
    # half a unit below the limit (μ = 0.34, Jm = 300): dW/dI1 = 0.34 · 300 / (2 · 0.5) = 102 MPa.
    # At and beyond the limit the model is not defined: NaN, without a floating-point warning.
    import warnings

    gent = get_model("gent")
    p = {"mu": 0.34, "Jm": 300.0}
    x = np.array([[299.5, 300.0], [301.0, 10.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = gent.W(3 + x, 3 + x, **p)
        dw1, dw2 = gent.dW(3 + x, 3 + x, **p)
        hessian = gent.d2W(3 + x, 3 + x, **p)
    assert w.dtype == float and w.shape == (2, 2)
    assert w[0, 0] == pytest.approx(-0.5 * 0.34 * 300 * np.log(0.5 / 300), rel=1e-12)
    assert w[1, 1] == pytest.approx(-0.5 * 0.34 * 300 * np.log(1 - 10 / 300), rel=1e-12)
    assert np.isnan(w[0, 1]) and np.isnan(w[1, 0])
    assert dw1[0, 0] == pytest.approx(102.0, rel=1e-12) and dw1[1, 1] == pytest.approx(
        0.34 * 300 / (2 * 290), rel=1e-12
    )
    assert np.isnan(dw1[0, 1]) and np.isnan(dw1[1, 0])
    assert np.shape(dw2) == (2, 2) and not np.any(dw2)
    d11 = hessian[0]
    assert d11[0, 0] == pytest.approx(0.34 * 300 / (2 * 0.25), rel=1e-12)
    assert np.isnan(d11[0, 1]) and np.isnan(d11[1, 0])
    assert all(np.shape(h) == (2, 2) for h in hessian)


def test_invariant_models_on_arrays_and_real_numbers():
    # W, dW, d²W take I1, I2 of any shape (broadcast) and any real type; Arruda-Boyce's series
    # on a 2 x 3 grid equals the closed form point by point (Arruda & Boyce 1993, Eq. 19).
    from fractions import Fraction

    c = [1 / 2, 1 / 20, 11 / 1050, 19 / 7000, 519 / 673750]
    I1 = np.array([[3.0, 4.0, 9.0], [3.5, 12.0, 20.0]])
    ab, p = get_model("arruda_boyce"), PARAMS["arruda_boyce"]
    expected = p["mu"] * sum(c[k - 1] / p["lambda_m"] ** (2 * k - 2) * (I1**k - 3**k) for k in range(1, 6))
    np.testing.assert_allclose(ab.W(I1, I1, **p), expected, rtol=1e-12, atol=1e-15)
    slope = p["mu"] * sum(k * c[k - 1] / p["lambda_m"] ** (2 * k - 2) * I1 ** (k - 1) for k in range(1, 6))
    dw1, dw2 = ab.dW(I1, I1, **p)
    np.testing.assert_allclose(dw1, slope, rtol=1e-12)
    assert np.shape(dw2) == (2, 3) and not np.any(dw2)
    curvature = p["mu"] * sum(
        k * (k - 1) * c[k - 1] / p["lambda_m"] ** (2 * k - 2) * I1 ** (k - 2) for k in range(2, 6)
    )
    hessian = ab.d2W(I1, I1, **p)
    np.testing.assert_allclose(hessian[0], curvature, rtol=1e-12)
    assert all(np.shape(h) == (2, 3) for h in hessian)
    for name in ("mooney_rivlin_5", "arruda_boyce", "gent"):
        model = get_model(name)
        exact = model.W(Fraction(5), Fraction(4), **PARAMS[name])
        assert np.asarray(exact).dtype == float
        assert float(exact) == pytest.approx(float(model.W(5.0, 4.0, **PARAMS[name])), rel=1e-15)
        for f, g in zip(
            model.dW(Fraction(5), Fraction(4), **PARAMS[name]), model.dW(5.0, 4.0, **PARAMS[name])
        ):
            assert np.asarray(f).dtype == float and float(f) == pytest.approx(float(g), rel=1e-15)
        for f, g in zip(
            model.d2W(Fraction(5), Fraction(4), **PARAMS[name]), model.d2W(5.0, 4.0, **PARAMS[name])
        ):
            assert np.asarray(f).dtype == float and float(f) == pytest.approx(float(g), rel=1e-15, abs=1e-300)
