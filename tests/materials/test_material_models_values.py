"""Strain-energy models: the catalogue as documented, messages, shapes and types, and the fit's
starts and bounds, each against numbers or texts worked out here (issue 13, mutation testing).

The closed forms of W and P are pinned in ``test_material_models.py``; this file covers what those
do not reach: the names, formulas and references of the catalogue, the parameter checks' messages,
arrays of any shape and exact (Fraction) input, and the starting points and bounds that the fits
(``lssa.materials.fitting``) take from each model.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest

from lssa.errors import InputError
from lssa.materials import MODELS, get_model, ogden_convert

_RS = "Rivlin & Saunders, Phil. Trans. R. Soc. A 243 (1951) 251; Mooney, J. Appl. Phys. 11 (1940) 582"
_YEOH = "Yeoh, Rubber Chem. Technol. 66 (1993) 754"
_OGDEN = "Ogden, Proc. R. Soc. A 326 (1972) 565"
_OGDEN_W = "W = sum_p mu_p / alpha_p (l1^alpha_p + l2^alpha_p + l3^alpha_p - 3)"
_ABAQUS_W = "W = sum_p 2 mu_p / alpha_p^2 (l1^alpha_p + l2^alpha_p + l3^alpha_p - 3)"

# The catalogue as the module docstring and the literature write it: the strain-energy function
# of each model, term by term (I1 - 3 and I2 - 3 to the powers of the polynomial series), and
# where it comes from.
CATALOGUE = {
    "neo_hookean": (("mu",), "W = mu / 2 (I1 - 3)", "Treloar, Trans. Faraday Soc. 39 (1943) 241"),
    "mooney_rivlin_2": (("C10", "C01"), "W = C10 (I1 - 3) + C01 (I2 - 3)", _RS),
    "mooney_rivlin_3": (
        ("C10", "C01", "C11"),
        "W = C10 (I1 - 3) + C01 (I2 - 3) + C11 (I1 - 3) (I2 - 3)",
        _RS,
    ),
    "mooney_rivlin_5": (
        ("C10", "C01", "C20", "C11", "C02"),
        "W = C10 (I1 - 3) + C01 (I2 - 3) + C20 (I1 - 3)^2 + C11 (I1 - 3) (I2 - 3) + C02 (I2 - 3)^2",
        _RS,
    ),
    "mooney_rivlin_9": (
        ("C10", "C01", "C20", "C11", "C02", "C30", "C21", "C12", "C03"),
        "W = C10 (I1 - 3) + C01 (I2 - 3) + C20 (I1 - 3)^2 + C11 (I1 - 3) (I2 - 3) + C02 (I2 - 3)^2"
        " + C30 (I1 - 3)^3 + C21 (I1 - 3)^2 (I2 - 3) + C12 (I1 - 3) (I2 - 3)^2 + C03 (I2 - 3)^3",
        _RS,
    ),
    "yeoh_1": (("C10",), "W = C10 (I1 - 3)", _YEOH),
    "yeoh_2": (("C10", "C20"), "W = C10 (I1 - 3) + C20 (I1 - 3)^2", _YEOH),
    "yeoh_3": (("C10", "C20", "C30"), "W = C10 (I1 - 3) + C20 (I1 - 3)^2 + C30 (I1 - 3)^3", _YEOH),
    "ogden_1": (("mu1", "alpha1"), _OGDEN_W, _OGDEN),
    "ogden_2": (("mu1", "alpha1", "mu2", "alpha2"), _OGDEN_W, _OGDEN),
    "ogden_3": (("mu1", "alpha1", "mu2", "alpha2", "mu3", "alpha3"), _OGDEN_W, _OGDEN),
    "arruda_boyce": (
        ("mu", "lambda_m"),
        "W = mu sum_k c_k lambda_m^(2-2k) (I1^k - 3^k), k = 1..5",
        "Arruda & Boyce, J. Mech. Phys. Solids 41 (1993) 389",
    ),
    "gent": (
        ("mu", "Jm"),
        "W = -mu Jm / 2 ln(1 - (I1 - 3) / Jm)",
        "Gent, Rubber Chem. Technol. 69 (1996) 59",
    ),
}


def test_catalogue_names_formulas_and_references():
    # every model of the catalogue under its own name, with its formula and its source; "yeoh" is
    # the three-term Yeoh model itself
    assert set(MODELS) == set(CATALOGUE) | {"yeoh"}
    assert MODELS["yeoh"] is MODELS["yeoh_3"]
    for key, (names, formula, reference) in CATALOGUE.items():
        model = MODELS[key]
        assert (model.name, model.parameter_names, model.formula, model.reference) == (
            key,
            names,
            formula,
            reference,
        )


def test_catalogue_polynomial_terms():
    # (parameter, power of I1 - 3, power of I2 - 3, factor): the neo-Hookean mu / 2 (I1 - 3) is
    # the polynomial term of factor 1/2; Mooney-Rivlin 3 is C10, C01 and the cross term C11
    def terms(name):
        return [(t.parameter, t.i, t.j, t.scale) for t in get_model(name).terms]

    assert terms("neo_hookean") == [("mu", 1, 0, 0.5)]
    assert terms("mooney_rivlin_3") == [("C10", 1, 0, 1.0), ("C01", 0, 1, 1.0), ("C11", 1, 1, 1.0)]
    assert terms("mooney_rivlin_5") == [
        ("C10", 1, 0, 1.0),
        ("C01", 0, 1, 1.0),
        ("C20", 2, 0, 1.0),
        ("C11", 1, 1, 1.0),
        ("C02", 0, 2, 1.0),
    ]
    assert terms("yeoh_3") == [("C10", 1, 0, 1.0), ("C20", 2, 0, 1.0), ("C30", 3, 0, 1.0)]
    assert terms("reduced_polynomial_2") == [("C10", 1, 0, 1.0), ("C20", 2, 0, 1.0)]


def test_catalogue_made_on_request():
    # polynomial_N is the full series of total degree N, reduced_polynomial_N the I1 part of it,
    # and any N from 1 to 9 is accepted (spelled with hyphens too)
    p1 = get_model("polynomial_1")
    assert (p1.name, p1.parameter_names, p1.formula, p1.reference) == (
        "polynomial_1",
        ("C10", "C01"),
        CATALOGUE["mooney_rivlin_2"][1],
        _RS,
    )
    r1 = get_model("reduced_polynomial_1")
    assert (r1.name, r1.parameter_names, r1.formula, r1.reference) == (
        "reduced_polynomial_1",
        ("C10",),
        "W = C10 (I1 - 3)",
        _RS,
    )
    r3 = get_model("reduced_polynomial_3")
    assert r3.formula == CATALOGUE["yeoh_3"][1] and r3.reference == _RS
    assert get_model("polynomial_2").formula == CATALOGUE["mooney_rivlin_5"][1]
    assert (
        get_model("polynomial_9").parameter_names[-1] == "C09"
        and len(get_model("polynomial_9").parameter_names) == 54
    )
    assert get_model("ogden_9").parameter_names[-2:] == ("mu9", "alpha9")
    assert get_model("ogden-1-abaqus").name == "ogden_1_abaqus"
    assert get_model(" Mooney-Rivlin-5 ") is MODELS["mooney_rivlin_5"]


@pytest.mark.parametrize("n", [1, 2, 4])
def test_ogden_catalogue_entries(n):
    # the Ogden model of n terms, in both conventions: parameter names, the exponents without a
    # unit, the formula of each convention (Ogden 1972's mu_p/alpha_p, Abaqus' 2 mu_p/alpha_p^2)
    alphas = {f"alpha{p}" for p in range(1, n + 1)}
    names = tuple(x for p in range(1, n + 1) for x in (f"mu{p}", f"alpha{p}"))
    for convention, suffix, formula in (("ogden", "", _OGDEN_W), ("abaqus", "_abaqus", _ABAQUS_W)):
        model = get_model(f"ogden_{n}{suffix}")
        assert (model.name, model.n, model.convention) == (f"ogden_{n}{suffix}", n, convention)
        assert model.parameter_names == names and model.dimensionless == alphas
        assert (model.formula, model.reference) == (formula, _OGDEN)
        assert [model.parameter_unit(k) for k in names] == ["MPa", "-"] * n


def test_parameter_units_and_repr():
    # moduli in MPa, exponents and limits without a unit
    assert [get_model("gent").parameter_unit(k) for k in ("mu", "Jm")] == ["MPa", "-"]
    assert [get_model("arruda_boyce").parameter_unit(k) for k in ("mu", "lambda_m")] == ["MPa", "-"]
    assert get_model("mooney_rivlin_5").parameter_unit("C10") == "MPa"
    assert repr(get_model("mooney_rivlin_2")) == "<PolynomialModel mooney_rivlin_2(C10, C01)>"
    assert repr(get_model("ogden_2")) == "<Ogden ogden_2(mu1, alpha1, mu2, alpha2)>"
    assert repr(get_model("gent")) == "<Gent gent(mu, Jm)>"


def test_parameters_from_a_vector():
    # the inverse of vector(): names in parameter_names order, Python floats
    d = get_model("ogden_2").parameters(np.array([0.5, 2, 0.25, -2]))
    assert d == {"mu1": 0.5, "alpha1": 2.0, "mu2": 0.25, "alpha2": -2.0}
    assert list(d) == ["mu1", "alpha1", "mu2", "alpha2"] and all(type(v) is float for v in d.values())


def test_unknown_model_message_lists_every_choice():
    with pytest.raises(InputError) as info:
        get_model("ogden_10")
    assert str(info.value) == (
        "unknown model 'ogden_10'; expected one of neo_hookean, mooney_rivlin_2, mooney_rivlin_3, mooney_rivlin_5, "
        "mooney_rivlin_9, yeoh_1, yeoh_2, yeoh_3, yeoh, ogden_1, ogden_2, ogden_3, arruda_boyce, gent, polynomial_N, "
        "reduced_polynomial_N, ogden_N or ogden_N_abaqus (N = 1..9)"
    )
    for bad in ("polynomial_0", "reduced_polynomial_10", "polynomial_2_abaqus"):
        with pytest.raises(InputError, match="unknown model"):
            get_model(bad)


def test_parameter_messages_name_the_model_and_the_parameter():
    mr2, mr5 = get_model("mooney_rivlin_2"), get_model("mooney_rivlin_5")
    cases = [
        (
            mr5,
            dict(C10=1, C01=1, C20=0, C11=0),
            "mooney_rivlin_5: parameters missing C02; expected C10, C01, C20, C11, C02",
        ),
        (
            mr5,
            dict(C10=1, C01=1, C20=0),
            "mooney_rivlin_5: parameters missing C11, C02; expected C10, C01, C20, C11, C02",
        ),
        (mr2, dict(C10=1, C01=1, mu=2), "mooney_rivlin_2: parameters unknown mu; expected C10, C01"),
        (
            mr2,
            dict(C10=1, mu=2, nu=3),
            "mooney_rivlin_2: parameters missing C01; unknown mu, nu; expected C10, C01",
        ),
        (mr2, dict(C10="abc", C01=1), "mooney_rivlin_2: parameter C10 must be a number, got 'abc'"),
        (mr2, dict(C10=1, C01=None), "mooney_rivlin_2: parameter C01 must be a number, got None"),
        (mr2, dict(C10=1, C01=math.inf), "mooney_rivlin_2: parameter C01 must be finite, got inf"),
    ]
    for model, parameters, message in cases:
        with pytest.raises(InputError) as info:
            model.stress("uniaxial", 2.0, **parameters)
        assert str(info.value) == message
        assert info.value.where == model.name
    with pytest.raises(InputError) as info:
        mr2.vector({"C10": 1, "C01": "x"})
    assert (
        info.value.__cause__ is None and info.value.__suppress_context__
    )  # one line, no chained float() error


def test_ogden_conventions_by_default_and_unknown():
    # ogden_convert defaults to Ogden's convention -> Abaqus': mu_abaqus = mu alpha / 2
    # (0.63 * 1.3 / 2 = 0.4095), exponents unchanged
    assert ogden_convert({"mu1": 0.63, "alpha1": 1.3}) == pytest.approx(
        {"mu1": 0.4095, "alpha1": 1.3}, rel=1e-14
    )
    assert ogden_convert({"mu1": 0.4095, "alpha1": 1.3}, source="abaqus") == pytest.approx(
        {"mu1": 0.4095, "alpha1": 1.3}
    )
    assert ogden_convert({"mu1": 0.4095, "alpha1": 1.3}, source="abaqus", target="ogden")[
        "mu1"
    ] == pytest.approx(0.63, rel=1e-14)
    for call in (
        lambda: ogden_convert({"mu1": 1.0, "alpha1": 2.0}, source="ansys"),
        lambda: ogden_convert({"mu1": 1.0, "alpha1": 2.0}, target="ansys"),
        lambda: get_model("ogden_1").__class__(2, "ansys"),
    ):
        with pytest.raises(InputError) as info:
            call()
        assert str(info.value) == "unknown Ogden convention 'ansys'; expected one of ogden, abaqus"


# -- shapes and exact input -----------------------------------------------------------------------


def test_invariant_functions_take_exact_arrays():
    # Fractions in arrays are read as floats (float results, not object arrays): W = C10 x + C01 y
    # + C20 x^2 + C11 x y + C02 y^2 with x = I1 - 3 = 2, 3 and y = I2 - 3 = 1, 1/2, by hand
    mr5 = get_model("mooney_rivlin_5")
    c = {"C10": 0.2, "C01": 0.05, "C20": 0.01, "C11": -0.004, "C02": 0.003}
    I1 = np.array([Fraction(5), Fraction(6)], dtype=object)
    I2 = np.array([Fraction(4), Fraction(7, 2)], dtype=object)
    x, y = np.array([2.0, 3.0]), np.array([1.0, 0.5])
    w = mr5.W(I1, I2, **c)
    assert w.dtype == float
    np.testing.assert_allclose(w, 0.2 * x + 0.05 * y + 0.01 * x**2 - 0.004 * x * y + 0.003 * y**2, rtol=1e-14)
    w1, w2 = mr5.dW(I1, I2, **c)
    assert w1.dtype == float and w2.dtype == float
    np.testing.assert_allclose(w1, 0.2 + 0.02 * x - 0.004 * y, rtol=1e-14)
    np.testing.assert_allclose(w2, 0.05 - 0.004 * x + 0.006 * y, rtol=1e-14)
    w11, w12, w22 = mr5.d2W(I1, I2, **c)
    assert all(a.dtype == float for a in (w11, w12, w22))
    np.testing.assert_allclose([w11, w12, w22], [[0.02, 0.02], [-0.004, -0.004], [0.006, 0.006]], rtol=1e-14)


def test_invariant_functions_broadcast_i1_against_i2():
    # I1 of shape (2, 1) against I2 of shape (3,): (2, 3), including the terms whose derivative
    # vanishes (dW1/dC01 = 0 for Mooney-Rivlin 2: W1 = C10, W2 = C01 everywhere)
    mr2 = get_model("mooney_rivlin_2")
    I1, I2 = np.array([[3.5], [4.0]]), np.array([3.0, 3.2, 4.0])
    w1, w2 = mr2.dW(I1, I2, C10=0.2, C01=0.05)
    assert np.shape(w1) == (2, 3) and np.shape(w2) == (2, 3)
    np.testing.assert_allclose(w1, 0.2) and np.testing.assert_allclose(w2, 0.05)
    np.testing.assert_allclose(mr2.W(I1, I2, C10=0.2, C01=0.05), 0.2 * (I1 - 3) + 0.05 * (I2 - 3), rtol=1e-14)
    hessian = mr2.d2W(I1, I2, C10=0.2, C01=0.05)
    assert all(np.shape(h) == (2, 3) and not np.any(h) for h in hessian)


def test_log_strain_derivatives_of_exact_stretches():
    # neo-Hookean (mu = 0.5): g_a = mu lambda_a^2 and h_ab = 2 mu lambda_a^2 delta_ab; at the
    # exact stretches (2, 1/2, 1): g = (2, 0.125, 0.5), h = diag(4, 0.25, 1), as floats
    g, h = get_model("neo_hookean").log_strain_derivatives([Fraction(2), Fraction(1, 2), Fraction(1)], mu=0.5)
    assert g.dtype == float and h.dtype == float
    np.testing.assert_allclose(g, [2.0, 0.125, 0.5], rtol=1e-15)
    np.testing.assert_allclose(h, np.diag([4.0, 0.25, 1.0]), rtol=1e-15, atol=1e-15)


@pytest.mark.parametrize(
    "name,parameters",
    [
        ("mooney_rivlin_5", {"C10": 0.2, "C01": 0.05, "C20": 0.01, "C11": -0.004, "C02": 0.003}),
        ("ogden_2", {"mu1": 0.6, "alpha1": 1.3, "mu2": -0.01, "alpha2": -2.0}),
    ],
)
@pytest.mark.parametrize("shape", [(4,), (3,), (2, 3)])
def test_log_strain_derivatives_of_many_states(name, parameters, shape):
    # stretches of shape (3, ...) give g (3, ...) and h (3, 3, ...), each state as if alone
    model = get_model(name)
    rng = np.random.default_rng(3)
    l1, l2 = rng.uniform(0.5, 3.0, shape), rng.uniform(0.5, 3.0, shape)
    lam = np.stack([l1, l2, 1 / (l1 * l2)])
    g, h = model.log_strain_derivatives(lam, **parameters)
    assert g.shape == (3,) + shape and h.shape == (3, 3) + shape
    for index in np.ndindex(*shape):
        gi, hi = model.log_strain_derivatives(lam[(slice(None),) + index], **parameters)
        np.testing.assert_allclose(g[(slice(None),) + index], gi, rtol=1e-13)
        np.testing.assert_allclose(h[(slice(None), slice(None)) + index], hi, rtol=1e-13, atol=1e-15)


def test_gent_with_a_zero_limit_is_nowhere_defined_and_silent():
    # Jm = 0 leaves no room for I1 - 3 >= 0: W is NaN everywhere, without a floating-point warning
    # (x / Jm is 0/0 at the undeformed state and x/0 beyond)
    gent = get_model("gent")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        w = gent.W(np.array([3.0, 5.0]), np.array([3.0, 4.0]), mu=0.34, Jm=0.0)
        w1, _ = gent.dW(np.array([3.0, 5.0]), np.array([3.0, 4.0]), mu=0.34, Jm=0.0)
    assert np.all(np.isnan(w)) and np.all(np.isnan(w1))


# -- what the fits take from the models: starts, bounds, degenerate terms --------------------------


def _uniaxial(lam):
    lam = np.asarray(lam, dtype=float)
    return np.stack([lam, lam**-0.5, lam**-0.5])


# Mooney-Rivlin data (C10 = 0.2, C01 = 0.05 MPa) in uniaxial tension: P = 2 (λ - λ⁻²)(C10 + C01/λ)
LAM = np.array([1.0001, 1.5, 2.0, 3.0, 4.0])
STRESS = 2 * (LAM - LAM**-2) * (0.2 + 0.05 / LAM)


def test_neo_hookean_start_of_arruda_boyce_and_gent():
    # mu by linear least squares of the neo-Hookean P = mu (λ - λ⁻²): mu = Σ f s / Σ f², f = λ - λ⁻²
    f = LAM - LAM**-2
    mu = float(np.sum(f * STRESS) / np.sum(f * f))
    ab = get_model("arruda_boyce").start(_uniaxial(LAM), STRESS)
    np.testing.assert_allclose(ab, [[mu, 2.0], [mu, 4.0], [mu, 8.0]], rtol=1e-12)
    # Gent: Jm from 1.5, 4 and 20 times the largest I1 - 3 (λ = 4: 16 + 2/4 - 3 = 13.5), plus 1
    gent = get_model("gent").start(_uniaxial(LAM), STRESS)
    np.testing.assert_allclose(
        gent, [[mu, 1.5 * 13.5 + 1], [mu, 4 * 13.5 + 1], [mu, 20 * 13.5 + 1]], rtol=1e-12
    )


def test_neo_hookean_start_falls_back_to_one():
    # a negative least-squares mu (compressive stresses in tension), or data with no strain at
    # all (Σ f² = 0), start at mu = 1 MPa, without a 0/0 warning
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert get_model("arruda_boyce").start(_uniaxial(LAM), -STRESS)[0][0] == 1.0
        assert get_model("gent").start(_uniaxial([1.0, 1.0]), np.array([0.0, 0.1]))[0][0] == 1.0


def test_bounds_of_the_fits():
    # Arruda-Boyce: lambda_m >= 1 (the root of a chain's segment count); Gent: Jm beyond the data's
    # largest I1 - 3 (13.5 here), by a relative margin under 1e-8; moduli free; the polynomial
    # models (linear fits) unbounded
    lo, hi = get_model("arruda_boyce").bounds(_uniaxial(LAM))
    assert lo.tolist() == [-math.inf, 1.0] and hi.tolist() == [math.inf, math.inf]
    lo, hi = get_model("gent").bounds(_uniaxial(LAM))
    assert lo[0] == -math.inf and hi.tolist() == [math.inf, math.inf]
    assert 13.5 < lo[1] < 13.5 * (1 + 1e-8)
    lo, hi = get_model("gent").bounds(_uniaxial([1.0]))  # no strain: the limit still above 0
    assert 0.0 < lo[1] < 1e-9
    lo, hi = get_model("mooney_rivlin_5").bounds(_uniaxial(LAM))
    assert lo.tolist() == [-math.inf] * 5 and hi.tolist() == [math.inf] * 5
    assert [s.tolist() for s in get_model("mooney_rivlin_5").start(_uniaxial(LAM), STRESS)] == [[1.0] * 5]


def test_ogden_first_start_is_the_weighted_least_squares_modulus():
    # ogden_1's first start: alpha = 2, and mu minimising Σ ((mu f - s) w)² with f = λ - λ⁻²
    # (P of one Ogden term with alpha = 2) and the relative weights w = 1 / max(|s|, 1e-3 max|s|)
    # (the floor is what λ = 1.0001 gets): mu = Σ w² f s / Σ w² f²
    f = LAM - LAM**-2
    w = 1 / np.maximum(np.abs(STRESS), 1e-3 * np.max(np.abs(STRESS)))
    assert w[0] == 1 / (1e-3 * STRESS[-1])  # the floor applies
    mu = np.sum(w**2 * f * STRESS) / np.sum(w**2 * f * f)
    starts = get_model("ogden_1").start(_uniaxial(LAM), STRESS)
    assert starts[0][1] == 2.0
    assert starts[0][0] == pytest.approx(mu, rel=1e-12)


def test_ogden_first_starts_recover_exact_terms():
    # data made of two Ogden terms with the first start's exponents (2, -2) and of three with
    # (2, -2, 5): the moduli come out exactly, whatever the weights
    # (P = Σ mu_p (λ^(alpha_p - 1) - λ^(-alpha_p/2 - 1)), Ogden's convention)
    def stress(terms):
        return sum(m * (LAM ** (a - 1) - LAM ** (-a / 2 - 1)) for m, a in terms)

    two = [(0.4, 2.0), (-0.05, -2.0)]
    np.testing.assert_allclose(
        get_model("ogden_2").start(_uniaxial(LAM), stress(two))[0], [0.4, 2.0, -0.05, -2.0], rtol=1e-9
    )
    three = [(0.4, 2.0), (-0.05, -2.0), (1e-4, 5.0)]
    np.testing.assert_allclose(
        get_model("ogden_3").start(_uniaxial(LAM), stress(three))[0],
        [0.4, 2.0, -0.05, -2.0, 1e-4, 5.0],
        rtol=1e-8,
        atol=1e-12,
    )
    # in Abaqus' convention P = Σ 2 mu_p / alpha_p (...): the same data, moduli times alpha_p / 2
    np.testing.assert_allclose(
        get_model("ogden_2_abaqus").start(_uniaxial(LAM), stress(two))[0], [0.4, 2.0, 0.05, -2.0], rtol=1e-9
    )


@pytest.mark.parametrize("n", [1, 2, 3, 6, 9])
def test_ogden_starts_spread_and_reproducible(n):
    # nstarts starts, the first with exponents (2, -2, 5, 1, 8, -4, 3, -6, 6)[:n] (ogden_7 to
    # ogden_9 had no first start: the list stopped at six), the others spread over
    # [-8, 8], each sorted by falling exponent and none closer to 0 than 0.3 (a term of exponent 0
    # does nothing); the same every time (seeded)
    model = get_model(f"ogden_{n}")
    starts = model.start(_uniaxial(LAM), STRESS)
    again = model.start(_uniaxial(LAM), STRESS)
    assert len(starts) == model.nstarts == 12
    assert all(np.array_equal(a, b) for a, b in zip(starts, again))
    assert starts[0][1::2].tolist() == [2.0, -2.0, 5.0, 1.0, 8.0, -4.0, 3.0, -6.0, 6.0][:n]
    exponents = np.array([s[1::2] for s in starts[1:]])
    assert np.all(np.abs(exponents) >= 0.3) and np.all(np.abs(exponents) <= 8.0)
    assert np.all(np.diff(exponents, axis=1) <= 0)
    assert len({tuple(e) for e in exponents}) == model.nstarts - 1


def test_ogden_canonical_order():
    # terms by falling exponent, the moduli travelling with their exponents; equal exponents keep
    # their order
    ogden = get_model("ogden_3")
    assert ogden.canonical(np.array([1.0, 2.0, 3.0, 5.0, 4.0, -1.0])).tolist() == [
        3.0,
        5.0,
        1.0,
        2.0,
        4.0,
        -1.0,
    ]
    assert ogden.canonical(np.array([1.0, 2.0, 3.0, 2.0, 4.0, 2.0])).tolist() == [
        1.0,
        2.0,
        3.0,
        2.0,
        4.0,
        2.0,
    ]
    assert get_model("mooney_rivlin_2").canonical(np.array([2.0, 1.0])).tolist() == [2.0, 1.0]


def test_ogden_degenerate_terms():
    # a term whose |mu alpha| (Abaqus: |2 mu / alpha * alpha|) is under 1e-6 of the total does
    # nothing at small strain: 1e-9 * 2 against 0.5 * 2 is 2e-9 of it
    o2, o2a = get_model("ogden_2"), get_model("ogden_2_abaqus")
    assert o2.degenerate_terms([0.5, 2.0, 0.25, -2.0]) == []
    assert o2.degenerate_terms([0.5, 2.0, 1e-9, -2.0]) == [
        "term 2 has negligible mu*alpha (1e-09 * -2); its exponent is not determined by the data"
    ]
    assert o2.degenerate_terms([1e-9, 3.0, 0.5, 2.0]) == [
        "term 1 has negligible mu*alpha (1e-09 * 3); its exponent is not determined by the data"
    ]
    # just above the threshold (|mu alpha| = 2e-6 of 1 + 2e-6): not degenerate
    assert o2.degenerate_terms([0.5, 2.0, 1e-6, -2.0]) == []
    assert o2a.degenerate_terms([0.5, 2.0, 1e-9, -2.0]) == [
        "term 2 has negligible mu*alpha (-1e-09 * -2); its exponent is not determined by the data"
    ]
    assert o2.degenerate_terms([0.5, 2.0, math.nan, -2.0]) == [
        "term 2 has negligible mu*alpha (nan * -2); its exponent is not determined by the data"
    ]
    assert get_model("gent").degenerate_terms([0.3, 10.0]) == []


def test_neo_hookean_start_at_small_strains_and_zero_stress():
    # small strains (Σ f² = 0.012, under 1): still the least-squares mu = Σ f s / Σ f², here of
    # exact neo-Hookean data, mu = 0.7 MPa; stresses all 0 give mu = 0, no modulus: start at 1 MPa
    lam = np.array([1.01, 1.02, 1.03])
    f = lam - lam**-2
    assert np.sum(f * f) < 0.02
    assert get_model("arruda_boyce").start(_uniaxial(lam), 0.7 * f)[0][0] == pytest.approx(0.7, rel=1e-12)
    assert get_model("gent").start(_uniaxial(lam), np.zeros(3))[0][0] == 1.0


def test_exponents_pushed_away_from_zero():
    # a start's exponents under 0.3 in magnitude become ±0.3 with their own sign, 0 becomes +0.3
    from lssa.materials.models import _away_from_zero

    out = _away_from_zero(np.array([0.1, -0.1, 0.0, -0.0, 2.0, -0.3, 0.29999, -8.0]), 0.3)
    assert out.tolist() == [0.3, -0.3, 0.3, 0.3, 2.0, -0.3, 0.3, -8.0]


def test_ogden_canonical_order_is_stable_for_many_ties():
    # 30 terms, exponents 2 and 1 alternating, moduli 1..30: the moduli of equal exponents keep
    # their order (2: moduli 1, 3, ..., 29, then 1: moduli 2, 4, ..., 30)
    from lssa.materials import Ogden

    p = np.empty(60)
    p[0::2], p[1::2] = np.arange(1.0, 31.0), np.tile([2.0, 1.0], 15)
    q = Ogden(30).canonical(p)
    assert q[0::2].tolist() == list(range(1, 31, 2)) + list(range(2, 31, 2))
    assert q[1::2].tolist() == [2.0] * 15 + [1.0] * 15


def test_ogden_degenerate_terms_weigh_modulus_times_exponent():
    # the share of a term is |mu alpha| (mu alpha / 2 sums to the initial shear modulus):
    # mu = 1e-6, alpha = 0.5 is 5e-7 against 0.5 * 4 = 2: degenerate (|mu / alpha| would be 2e-6
    # against 0.125, not); mu = 1e-3, alpha = 2 against mu = 1000, alpha = 2 is 1e-6 of the total:
    # degenerate (a threshold 1e-6 / total would not be); all moduli 0: every term; exact input
    # (Fractions) reads as floats
    o2 = get_model("ogden_2")
    message = "term 2 has negligible mu*alpha ({}); its exponent is not determined by the data"
    assert o2.degenerate_terms([0.5, 4.0, 1e-6, 0.5]) == [message.format("1e-06 * 0.5")]
    assert o2.degenerate_terms([1000.0, 2.0, 1e-3, 2.0]) == [message.format("0.001 * 2")]
    assert o2.degenerate_terms([0.0, 2.0, 0.0, -2.0]) == [
        "term 1 has negligible mu*alpha (0 * 2); its exponent is not determined by the data",
        message.format("0 * -2"),
    ]
    assert o2.degenerate_terms([Fraction(1, 2), 2, Fraction(1, 10**9), -2]) == [message.format("1e-09 * -2")]
