"""Axial stiffness polynomial (Eqs 9-12) and its least-squares fit (Fig. 4 procedure)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import lssa
from lssa import PAPER_EQ10, StiffnessPolynomial, fit_stiffness


def test_eq12_is_the_derivative_of_eq10():
    # Eq. 12 of the paper: K = 1.24443e-3 y² + 2.5730e-2 y + 2.0789 [N/mm]; the printed digits are
    # exactly 3 × 4.1481e-4 and 2 × 1.2865e-2, so the match is to rounding (1e-12).
    np.testing.assert_allclose(
        PAPER_EQ10.derivative().coefficients, (1.24443e-3, 2.5730e-2, 2.0789), rtol=1e-12
    )


def test_eq10_hand_computed():
    # FK(40) = 26.54784 + 20.584 + 83.156 - 0.2246 = 130.06324 N
    assert float(PAPER_EQ10.force(40.0)) == pytest.approx(130.06324, abs=1e-9)
    # K(40) = 1.24443e-3·1600 + 2.5730e-2·40 + 2.0789 = 5.099188 N/mm
    assert float(PAPER_EQ10.stiffness(40.0)) == pytest.approx(5.099188, abs=1e-9)


def test_stiffness_matches_finite_difference():
    y = np.linspace(0, 40, 17)
    h = 1e-5
    numeric = (PAPER_EQ10.force(y + h) - PAPER_EQ10.force(y - h)) / (2 * h)
    np.testing.assert_allclose(PAPER_EQ10.stiffness(y), numeric, rtol=1e-8)


def test_fit_recovers_known_polynomial_within_standard_errors():
    # Points from Eq. 10 plus 0.5 N Gaussian noise (a 1 % load cell at ≈ 50 N): the fitted
    # coefficients must lie within 4 standard errors of the truth (a 4σ band fails by chance
    # with probability ≈ 6e-5 per coefficient; the seed is fixed anyway).
    rng = np.random.default_rng(2024)
    y = np.linspace(0, 40, 41)
    force = PAPER_EQ10.force(y) + rng.normal(0, 0.5, y.size)
    fit = fit_stiffness(y, force, degree=3)
    deviation = np.abs(np.array(fit.coefficients) - PAPER_EQ10.coefficients) / fit.standard_errors
    assert (deviation < 4).all(), deviation
    assert fit.r2 > 0.999
    assert fit.rms == pytest.approx(0.5, rel=0.3)


def test_fit_standard_errors_match_monte_carlo():
    # The analytic standard errors equal the spread of the coefficients over repeated noisy fits.
    rng = np.random.default_rng(7)
    y = np.linspace(0, 40, 21)
    fits = [fit_stiffness(y, PAPER_EQ10.force(y) + rng.normal(0, 1.0, y.size)) for _ in range(400)]
    spread = np.std([f.coefficients for f in fits], axis=0)
    typical = np.median([f.standard_errors for f in fits], axis=0)
    np.testing.assert_allclose(typical, spread, rtol=0.15)


@given(st.integers(0, 5))
def test_fit_exact_polynomial_of_any_degree(degree):
    coefficients = np.arange(1, degree + 2, dtype=float) / 10.0
    y = np.linspace(0, 30, degree + 4)
    fit = fit_stiffness(y, np.polyval(coefficients, y), degree)
    np.testing.assert_allclose(fit.coefficients, coefficients, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize(
    "y, f, degree, message",
    [
        ([0, 1, 2], [0, 1, 2], 3, "3 points: a degree-3 polynomial needs at least 4"),
        ([0, 1, 2, np.nan], [0, 1, 2, 3], 1, "extension[3] = nan: must be a finite number"),
        ([0, 1, 2], [0, 1], 1, "extension has 3 values but force has 2"),
        ([0, 1, 2], [0, 1, 2], -1, "degree = -1: must be a whole number >= 0"),
        ([1, 1, 1, 1], [0, 1, 2, 3], 1, "1 distinct extensions: a degree-1 polynomial needs at least 2"),
    ],
)
def test_fit_bad_input(y, f, degree, message):
    with pytest.raises(lssa.InputError, match=message.replace("[", r"\[").replace("]", r"\]")):
        fit_stiffness(y, f, degree)


def test_polynomial_validation():
    with pytest.raises(lssa.InputError, match="must be finite"):
        StiffnessPolynomial((1.0, float("inf")))
    with pytest.raises(lssa.InputError, match="at least one coefficient"):
        StiffnessPolynomial(())


# A linear fit by hand: y = 0, 1, 2, 3 and F = 1, 2, 2, 5 N.
# ȳ = 1.5, F̄ = 2.5, Sxy = 2.25 + 0.25 - 0.25 + 3.75 = 6, Sxx = 5 -> slope 1.2 N/mm, intercept
# 2.5 - 1.2 · 1.5 = 0.7 N; fitted 0.7, 1.9, 3.1, 4.3; residuals 0.3, 0.1, -1.1, 0.7;
# SSR = 1.8, SST = 9 -> R² = 0.8, RMS = √(1.8/4) = 0.670820 N; s² = 1.8 / (4 - 2) = 0.9;
# SE(slope) = √(s²/Sxx) = √0.18 = 0.424264; SE(intercept) = √(s² (1/n + ȳ²/Sxx)) = √0.63 = 0.793725.
HAND_Y, HAND_F = [0.0, 1.0, 2.0, 3.0], [1.0, 2.0, 2.0, 5.0]


def test_linear_fit_by_hand():
    fit = fit_stiffness(HAND_Y, HAND_F, degree=1)
    np.testing.assert_allclose(fit.coefficients, (1.2, 0.7), rtol=1e-12)
    np.testing.assert_allclose(fit.standard_errors, (0.424264069, 0.793725393), rtol=1e-8)
    assert fit.r2 == pytest.approx(0.8, rel=1e-12)
    assert fit.rms == pytest.approx(0.670820393, rel=1e-8)
    np.testing.assert_allclose(fit.residuals, [0.3, 0.1, -1.1, 0.7], atol=1e-12)
    assert fit.polynomial.source == "least-squares fit"
    np.testing.assert_array_equal(fit.extension, HAND_Y)
    np.testing.assert_array_equal(fit.force, HAND_F)


def test_constant_fit_by_hand_and_all_extensions_zero():
    # degree 0 on y = 0, 0, 0: the mean 2 N, s² = (1 + 0 + 1) / 2 = 1, SE = √(1/3) = 0.577350.
    fit = fit_stiffness([0.0, 0.0, 0.0], [1.0, 2.0, 3.0], degree=0)
    assert fit.coefficients == pytest.approx((2.0,), rel=1e-12)
    assert fit.standard_errors[0] == pytest.approx(0.5773502692, rel=1e-9)
    assert fit.r2 == pytest.approx(0.0, abs=1e-12)


def test_exactly_determined_fit_has_no_standard_errors_and_flat_data_no_r2():
    fit = fit_stiffness([0.0, 2.0], [1.0, 5.0], degree=1)  # a line through two points: slope 2, 1 N
    np.testing.assert_allclose(fit.coefficients, (2.0, 1.0), rtol=1e-12)
    assert all(np.isnan(fit.standard_errors)) and fit.r2 == pytest.approx(1.0)
    flat = fit_stiffness([0.0, 1.0, 2.0], [3.0, 3.0, 3.0], degree=1)
    assert np.isnan(flat.r2) and flat.rms == pytest.approx(0.0, abs=1e-12)


def test_fit_is_scale_invariant_in_extension():
    # Scaling y by 100 divides the slope by 100 and leaves the intercept (the scaling inside
    # fit_stiffness must be undone exactly, power by power).
    fit = fit_stiffness(np.array(HAND_Y) * 100.0, HAND_F, degree=1)
    np.testing.assert_allclose(fit.coefficients, (0.012, 0.7), rtol=1e-12)
    np.testing.assert_allclose(fit.standard_errors, (0.00424264069, 0.793725393), rtol=1e-8)
    cubic = fit_stiffness(np.linspace(0, 40, 9), PAPER_EQ10.force(np.linspace(0, 40, 9)), degree=3)
    np.testing.assert_allclose(cubic.coefficients, PAPER_EQ10.coefficients, rtol=1e-9)


@pytest.mark.parametrize(
    "y, f, degree, message",
    [
        ([0, 1, 2], [0, np.inf, 2], 1, "force[1] = inf: must be a finite number"),
        ([0, 1, 2], [0, 1, 2], True, "degree = True: must be a whole number >= 0"),
        ([0, 1, 2], [0, 1, 2], 1.5, "degree = 1.5: must be a whole number >= 0"),
        ([1, 1, 2, 2], [0, 1, 2, 3], 2, "2 distinct extensions: a degree-2 polynomial needs at least 3"),
    ],
)
def test_fit_bad_input_exact_message(y, f, degree, message):
    with pytest.raises(lssa.InputError) as info:
        fit_stiffness(y, f, degree)
    assert str(info.value) == message


def test_degree_given_as_float_whole_number():
    fit = fit_stiffness(HAND_Y, HAND_F, degree=1.0)
    assert fit.polynomial.degree == 1 and len(fit.coefficients) == 2


def test_polynomial_normalisation_and_messages():
    p = StiffnessPolynomial(["1", 2, np.float32(0.5)])
    assert p.coefficients == (1.0, 2.0, 0.5) and all(type(c) is float for c in p.coefficients)
    assert p.degree == 2
    with pytest.raises(lssa.InputError) as info:
        StiffnessPolynomial(("a", 1.0))
    assert str(info.value) == "coefficients = ('a', 1.0): must be numbers"
    with pytest.raises(lssa.InputError) as info:
        StiffnessPolynomial(None)
    assert str(info.value) == "coefficients = None: must be numbers"
    with pytest.raises(lssa.InputError) as info:
        StiffnessPolynomial((1.0, float("nan")))
    assert str(info.value) == "coefficients = (1.0, nan): must be finite"
    with pytest.raises(lssa.InputError) as info:
        StiffnessPolynomial(())
    assert str(info.value) == "coefficients = (): a stiffness polynomial needs at least one coefficient"


def test_derivative_by_hand():
    # d/dy (2 y³ - y² + 4 y + 7) = 6 y² - 2 y + 4; d/dy of a constant is 0.
    p = StiffnessPolynomial((2.0, -1.0, 4.0, 7.0), source="hand")
    d = p.derivative()
    assert d.coefficients == (6.0, -2.0, 4.0) and d.source == "d/dy of hand"
    assert StiffnessPolynomial((7.0,)).derivative().coefficients == (0.0,)
    assert StiffnessPolynomial((7.0,)).derivative().source == ""
    # K(2) = 24 - 4 + 4 = 24 N/mm, FK(2) = 16 - 4 + 8 + 7 = 27 N
    assert float(p.stiffness(2.0)) == 24.0 and float(p.force(2.0)) == 27.0


def test_str_of_eq10():
    # "%+.6g" of each coefficient, the leading "+" dropped.
    assert str(PAPER_EQ10) == "FK(y) = 0.00041481 y^3 +0.012865 y^2 +2.0789 y -0.2246  [N, y in mm]"
    assert str(StiffnessPolynomial((-2.0, 1.0))) == "FK(y) = -2 y +1  [N, y in mm]"


def test_fit_to_frame():
    frame = fit_stiffness(np.linspace(0, 40, 9), PAPER_EQ10.force(np.linspace(0, 40, 9))).to_frame()
    assert list(frame.columns) == ["power", "coefficient", "standard error", "unit", "identifiability"]
    assert frame["identifiability"].tolist() == ["identified"] * 4  # lssa.identifiability: exact data
    assert frame["power"].tolist() == [3, 2, 1, 0]
    assert frame["unit"].tolist() == ["N/mm^3", "N/mm^2", "N/mm", "N"]
    np.testing.assert_allclose(frame["coefficient"], PAPER_EQ10.coefficients, rtol=1e-9)
    linear = fit_stiffness(HAND_Y, HAND_F, degree=1).to_frame()
    np.testing.assert_allclose(linear["standard error"], (0.424264069, 0.793725393), rtol=1e-8)


def test_fit_plot_draws_data_fit_and_stiffness():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fit = fit_stiffness([1.0, 2.0, 3.0, 4.0], [2.0, 3.0, 3.0, 6.0], degree=1)  # the hand fit shifted by 1 mm
    ax = fit.plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    measured, fitted = ax.get_lines()
    assert (
        measured.get_label() == "measured" and measured.get_marker() == "o" and measured.get_markersize() == 4
    )
    assert measured.get_linestyle() == "None"
    np.testing.assert_array_equal(measured.get_xdata(), [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(measured.get_ydata(), [2.0, 3.0, 3.0, 6.0])
    assert fitted.get_label() == "fit, degree 1 (R² = 0.8000)" and fitted.get_linestyle() == "-"
    x = fitted.get_xdata()
    assert len(x) == 200 and x[0] == 0.0 and x[-1] == 4.0  # from min(0, y) to max(y)
    np.testing.assert_allclose(fitted.get_ydata(), 1.2 * x + 0.5, atol=1e-12)  # F + 1 at y + 1: 0.7 + 1 - 1.2
    assert ax.get_xlabel() == "extension y [mm]" and ax.get_ylabel() == "stiffness force $F_K$ [N]"
    twin = [other for other in ax.figure.axes if other is not ax][0]
    (k,) = twin.get_lines()
    assert k.get_label() == "$K_{axial}$" and k.get_linestyle() == "--" and k.get_color() == "C2"
    np.testing.assert_allclose(k.get_ydata(), 1.2)
    assert twin.get_ylabel() == "axial stiffness $K_{axial}$ [N/mm]"
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [
        "measured",
        "fit, degree 1 (R² = 0.8000)",
        "$K_{axial}$",
    ]
    assert legend._loc == 2  # "upper left"
    plt.close(ax.figure)
    fig, given_ax = plt.subplots()
    assert fit.plot(ax=given_ax) is given_ax
    negative = fit_stiffness([-2.0, 1.0, 3.0], [0.0, 1.0, 2.0], degree=1).plot(ax=given_ax)
    assert negative.get_lines()[-1].get_xdata()[0] == -2.0  # min(0, y) with y below 0
    plt.close(fig)


def test_three_point_fit_by_hand_one_degree_of_freedom_small_forces():
    # y = 0, 1, 2 mm; F = 0, 0.2, 0.1 N: slope 0.05 N/mm, intercept 0.05 N; fitted 0.05, 0.1, 0.15;
    # residuals -0.05, 0.1, -0.05: SSR = 0.015, SST = 0.02 (below 1: R² must still be computed),
    # R² = 0.25; s² = 0.015 / 1; SE(slope) = √(0.015 / 2) = 0.0866025, SE(intercept) =
    # √(0.015 (1/3 + 1/2)) = 0.1118034.
    fit = fit_stiffness([0, 1, 2], [0, 0.2, 0.1], degree=1)
    np.testing.assert_allclose(fit.coefficients, (0.05, 0.05), rtol=1e-12)
    np.testing.assert_allclose(fit.standard_errors, (0.0866025404, 0.1118033989), rtol=1e-9)
    assert fit.r2 == pytest.approx(0.25, rel=1e-12)
    assert fit.extension.dtype == float and fit.force.dtype == float  # integer input read as float


def test_fit_reads_any_real_numbers():
    from fractions import Fraction

    fit = fit_stiffness(
        [Fraction(0), Fraction(1), Fraction(2), Fraction(3)], [Fraction(1), 2, 2, 5], degree=1
    )
    np.testing.assert_allclose(fit.coefficients, (1.2, 0.7), rtol=1e-12)


def test_fit_plot_stiffness_line_shares_the_extension_axis():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fit = fit_stiffness([1.0, 2.0, 3.0, 4.0], [2.0, 3.0, 3.0, 6.0], degree=1)
    ax = fit.plot()
    twin = [other for other in ax.figure.axes if other is not ax][0]
    np.testing.assert_allclose(twin.get_lines()[0].get_xdata(), ax.get_lines()[1].get_xdata())
    plt.close(ax.figure)
