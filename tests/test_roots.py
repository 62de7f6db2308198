"""lssa.model.roots.find_root: the roots scipy's elementwise find_root finds, without importing scipy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lssa.model.roots import CONVERGED, MAX_ITERATIONS, SIGN_ERROR, VALUE_ERROR, find_root


def test_closed_form_roots():
    # x² = c has the root √c; cos x = x has the Dottie number 0.7390851332151607 (OEIS A003957)
    r = find_root(
        lambda x, c: x * x - c, (np.zeros(4), np.full(4, 10.0)), args=(np.array([1.0, 2.0, 9.0, 150.0]),)
    )
    assert r.x[:3] == pytest.approx([1.0, math.sqrt(2.0), 3.0], rel=4e-16, abs=0)
    assert r.status.tolist() == [0, 0, 0, SIGN_ERROR] and np.isnan(r.x[3])
    d = find_root(lambda x: np.cos(x) - x, (0.0, 1.0))
    assert float(d.x) == pytest.approx(0.7390851332151607, rel=2e-16) and bool(d.success)


def test_exact_ends_nonfinite_and_max_iterations():
    r = find_root(lambda x: x - 1.0, (np.array([1.0, 0.0]), np.array([2.0, 1.0])))
    assert r.x.tolist() == [1.0, 1.0] and r.status.tolist() == [CONVERGED, CONVERGED]
    nan = find_root(lambda x: np.where(x > 0.5, np.nan, x - 0.7), (0.0, 1.0))
    assert int(nan.status) == VALUE_ERROR and np.isnan(nan.x)
    slow = find_root(
        lambda x: x - 0.3, (0.0, 1.0), maxiter=1, tolerances={"xatol": 1e-300, "xrtol": 0.0, "fatol": 0.0}
    )
    assert int(slow.status) == MAX_ITERATIONS and not bool(slow.success)


@settings(max_examples=400, deadline=None)
@given(
    coefficients=st.lists(
        st.floats(-10, 10).filter(lambda c: c == 0 or abs(c) >= 1e-3), min_size=2, max_size=5
    ),
    a=st.floats(-5, 0),
    width=st.floats(0.1, 10),
    shift=st.floats(-3, 3),
)
def test_same_roots_as_scipy(coefficients, a, width, shift):
    # polynomials plus a sine, coefficients 0 or of magnitude 1e-3 to 10 (roots in denormals are
    # a different matter: both methods then creep, at different speeds)
    from scipy.optimize.elementwise import find_root as scipy_find_root

    def f(x, s):
        return np.polyval(coefficients, x) + np.sin(x) * s

    b = a + width
    ours = find_root(f, (a, b), args=(shift,))
    theirs = scipy_find_root(f, (a, b), args=(shift,))
    fa, fb = f(np.array(a), shift), f(np.array(b), shift)
    if np.sign(fa) == np.sign(fb) and fa != 0 and fb != 0:
        assert int(ours.status) == SIGN_ERROR
        return
    assert bool(ours.success) == bool(theirs.success)
    if theirs.success:
        # both bracket a sign change to within a few ulps of the bracket: the same root unless
        # the bracket holds several (then each must still be a root of f)
        scale = max(1.0, abs(float(theirs.x)))
        same = abs(float(ours.x) - float(theirs.x)) <= 1e-12 * scale
        assert same or abs(float(ours.f_x)) <= 1e-9 * max(1.0, np.abs(coefficients).max())
        assert (
            int(ours.nfev) <= 2 * int(theirs.nfev) + 20
        )  # about as many evaluations as scipy (x³ at 0: 388 both)


def test_no_scipy_import():
    import subprocess
    import sys

    code = (
        "import sys, numpy as np; from lssa.model.roots import find_root; find_root(lambda x: x - 1, (0.0, 2.0)); "
        "print('scipy' in sys.modules)"
    )
    assert (
        subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout.strip()
        == "False"
    )


# --- what the result says, by hand (issue 13) ---

TINY, EPS = np.finfo(float).tiny, np.finfo(float).eps


def _consistent(r, f):
    """What every converged result must satisfy (scipy's documented meaning of the fields)."""
    ok = r.status == CONVERGED
    lo, hi = r.bracket
    flo, fhi = r.f_bracket
    assert r.nit.dtype.kind == "i" and r.nfev.dtype.kind == "i" and r.x.dtype == float
    np.testing.assert_array_equal(r.success, ok)
    np.testing.assert_array_equal(r.f_x[ok], f(r.x[ok]))  # f_x is f at x
    np.testing.assert_array_equal(flo, f(lo))  # the bracket's values are f at its ends
    np.testing.assert_array_equal(fhi, f(hi))
    assert (lo <= hi).all() and (lo[ok] <= r.x[ok]).all() and (r.x[ok] <= hi[ok]).all()
    # x is the end of the final bracket where |f| is smaller
    assert (np.abs(r.f_x[ok]) <= np.minimum(np.abs(flo[ok]), np.abs(fhi[ok]))).all()
    assert np.isnan(r.x[~ok]).all() and np.isnan(r.f_x[~ok]).all()


def test_bisection_stops_where_the_bracket_is_within_the_relative_tolerance():
    # A step function (f = -1 below 1.7, +1 above) defeats the interpolation (its φ is 0 or 1,
    # outside Chandrupatla's criterion), so every step halves the bracket: after k steps from
    # (1, 2) its width is 2^-k. The iteration stops once tl = xtol / width > 1/2, with
    # xtol = 2 · 4 eps |x| + 4 tiny and |x| ≈ 1.7, i.e. 2^-k < 16 · 2^-52 · 1.7 = 1.7 · 2^-48:
    # k = 47 gives 2 · 2^-48 (not below), k = 48 gives 2^-48 (below): 48 iterations, 50 evaluations.
    def step(x):
        return np.where(x > 1.7, 1.0, -1.0)

    r = find_root(step, (1.0, 2.0))
    assert int(r.nit) == 48 and int(r.nfev) == 50 and int(r.status) == CONVERGED
    lo, hi = r.bracket
    assert float(hi - lo) == 2.0**-48 and float(lo) <= 1.7 <= float(hi)
    _consistent(r, step)


def test_bisection_stops_where_the_bracket_is_within_the_absolute_tolerance():
    # f = sign(x) on (-4, 5): halving from width 9, the bracket never lands on 0 exactly
    # (-4 + 9 m / 2^k = 0 has no integer solution), and the root 0 gives no relative tolerance, so
    # the test is 9 · 2^-k < 2 xtol = 8 tiny (+ 8 eps |x|, below 1 ulp of the width there):
    # k = 1022 gives 9 tiny (not below), k = 1023 gives 4.5 tiny: 1023 iterations.
    r = find_root(np.sign, (-4.0, 5.0))
    assert int(r.nit) == 1023 and int(r.status) == CONVERGED
    lo, hi = r.bracket
    assert float(hi - lo) == 4.5 * TINY and float(lo) < 0.0 < float(hi)
    _consistent(r, np.sign)
    # with the tolerance given, xatol = 1e-6 alone: 9 · 2^-k < 2e-6 first at k = 23 (9/2^22 =
    # 2.15e-6, 9/2^23 = 1.07e-6)
    r = find_root(np.sign, (-4.0, 5.0), tolerances={"xatol": 1e-6, "xrtol": 0.0})
    assert int(r.nit) == 23 and float(r.bracket[1] - r.bracket[0]) == 9 * 2.0**-23


def test_function_tolerances():
    # f = x - 0.375 on (0, 1): the first step is the midpoint, f(0.5) = 0.125, which fatol = 0.125
    # accepts (|f| <= fatol): done after one iteration, at 0.5.
    r = find_root(lambda x: x - 0.375, (0.0, 1.0), tolerances={"fatol": 0.125})
    assert float(r.x) == 0.5 and int(r.nit) == 1 and float(r.f_x) == 0.125
    # frtol scales with the smaller end value: 0.1 · min(0.3, 0.7) = 0.03, which f(0.5) = 0.2 is
    # not within; the root found must be
    f = lambda x: x - 0.3  # noqa: E731
    r = find_root(f, (0.0, 1.0), tolerances={"frtol": 0.1})
    assert abs(float(r.f_x)) <= 0.03 and int(r.status) == CONVERGED
    _consistent(r, f)


def test_exact_ends_need_no_iteration():
    # f(a) = 0, f(b) = 0, both zero (then a, the first end), and f(b) = 1 (not a root)
    f = lambda x: x * (x - 1.0)  # noqa: E731
    r = find_root(f, (np.array([0.0, -1.0, 0.0]), np.array([0.5, 1.0, 1.0])))
    assert r.x.tolist() == [0.0, 1.0, 0.0] and r.status.tolist() == [CONVERGED] * 3
    assert r.nit.tolist() == [0, 0, 0] and r.nfev.tolist() == [2, 2, 2] and r.f_x.tolist() == [0.0, 0.0, 0.0]
    one = find_root(lambda x: x, (-0.5, 1.0))  # f(1) = 1: the root is 0, reached by iterating
    assert float(one.x) == 0.0 and int(one.nit) > 0


def test_a_non_finite_end_value_stops_at_once():
    # NaN at b (root 0.3 inside), or NaN at a with f(b) = 0: status -3 before any iteration,
    # x and f_x NaN
    r = find_root(lambda x: np.where(x > 0.9, np.nan, x - 0.3), (0.0, 1.0))
    assert int(r.status) == VALUE_ERROR and int(r.nit) == 0 and int(r.nfev) == 2
    assert np.isnan(r.x) and np.isnan(r.f_x) and not bool(r.success)
    r = find_root(lambda x: np.where(x < 0.5, np.nan, x - 1.0), (0.0, 1.0))
    assert int(r.status) == VALUE_ERROR and np.isnan(r.x)


def test_iterations_and_evaluations_are_counted():
    # two evaluations at the ends, then one per iteration; x² - c from (0, 3): √1 and √2 and √4
    r = find_root(lambda x, c: x**2 - c, (np.zeros(3), np.full(3, 3.0)), args=(np.array([1.0, 2.0, 4.0]),))
    assert (r.nit > 0).all() and r.nfev.tolist() == (r.nit + 2).tolist()
    _consistent(r, lambda x: x**2 - np.array([1.0, 2.0, 4.0]))


SMOOTH = [
    (lambda x: np.cos(x) - x, (0.0, 1.0)),
    (lambda x: x**3 - 2.0, (0.0, 3.0)),
    (lambda x: np.exp(x) - 5.0, (-1.0, 4.0)),
    (lambda x: np.tanh(10 * (x - 0.2)), (-1.0, 1.0)),
    (lambda x: x**2 - 2.0, (0.0, 10.0)),
    (lambda x: x**5 - x - 1.0, (0.0, 2.0)),
    # polynomials plus a sine on which the interpolation is rejected now and then, and which
    # takes the same steps as scipy's all the same (found among random ones of this kind)
    (lambda x: np.polyval([-4.18, 3.55, 3.61], x) + 2.26 * np.sin(x), (-2.64, 0.17)),
    (lambda x: np.polyval([-3.63, 0.56], x) + 0.44 * np.sin(x), (-4.34, 2.85)),
    (lambda x: np.polyval([1.94, -0.12, 4.47, 2.92], x) + 0.68 * np.sin(x), (-2.12, 4.7)),
]


@pytest.mark.parametrize("f, init", SMOOTH)
def test_steps_are_scipys_on_smooth_functions(f, init):
    # The same method (Chandrupatla 1997) takes the same steps as scipy's until our safeguard
    # (two steps that did not halve the bracket) steps in, which it does not on these: the same
    # number of iterations and evaluations, the same root to 2 ulps (the last step's choice of end).
    from scipy.optimize.elementwise import find_root as scipy_find_root

    ours, theirs = find_root(f, init), scipy_find_root(f, init)
    assert int(ours.nit) == int(theirs.nit) and int(ours.nfev) == int(theirs.nfev)
    assert float(ours.x) == pytest.approx(float(theirs.x), rel=2 * EPS, abs=0)
    _consistent(ours, f)


def test_real_number_brackets_are_read_as_floats():
    from fractions import Fraction

    r = find_root(lambda x: x * x - 2.0, (Fraction(0), Fraction(3)))
    assert r.x.dtype == float and float(r.x) == pytest.approx(math.sqrt(2.0), rel=4 * EPS)
    r = find_root(lambda x: x - 1.0, (1, 2))  # an exact end: the result is still float
    assert r.x.dtype == float and r.bracket[0].dtype == float and r.f_bracket[0].dtype == float


def test_no_warning_from_degenerate_brackets_or_flat_steps():
    import warnings

    # a bracket of zero width (a = b, no sign change), and a step function (f3 = f2: the
    # interpolation divides by zero), with and without tolerances on x: numpy must not warn
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = find_root(lambda x: x - 0.3, (np.array([1.0, 0.0]), np.array([1.0, 1.0])))
        assert r.status.tolist() == [SIGN_ERROR, CONVERGED]
        r = find_root(
            lambda x: x - 0.3,
            (np.array([1.0, 0.0]), np.array([1.0, 1.0])),
            tolerances={"xatol": 0.0, "xrtol": 0.0},
        )
        assert r.status.tolist() == [SIGN_ERROR, CONVERGED]
        assert int(find_root(np.sign, (-4.0, 5.0)).status) == CONVERGED


def test_a_bracket_exactly_twice_the_tolerance_is_not_yet_converged():
    # The test is tl = xtol / width > 1/2, strictly: with xatol = 2^-20 (xrtol 0) the step function
    # of above halves (1, 2) to 2^-19 after 19 steps, tl = 1/2 exactly, not done; done after 20.
    r = find_root(
        lambda x: np.where(x > 1.7, 1.0, -1.0), (1.0, 2.0), tolerances={"xatol": 2.0**-20, "xrtol": 0.0}
    )
    assert int(r.nit) == 20 and float(r.bracket[1] - r.bracket[0]) == 2.0**-20


@settings(max_examples=150, deadline=None)
@given(
    coefficients=st.lists(st.floats(-5, 5), min_size=2, max_size=5),
    s=st.floats(-3, 3),
    a=st.floats(-5, 0),
    width=st.floats(0.1, 10),
)
def test_no_evaluation_within_the_tolerance_of_an_earlier_one(coefficients, s, a, width):
    # Chandrupatla's step is clipped to [tl, 1 - tl] of the bracket, so a new point is never closer
    # than xtol (= xatol with xrtol = 0) to either end, and every earlier point lies at an end
    # or outside the bracket: no two evaluations closer than xatol (less rounding, 1e-9).
    b = a + width
    points = []

    def f(x):
        points.extend(np.atleast_1d(x).tolist())
        return np.polyval(coefficients, x) + s * np.sin(x)

    xatol = 1e-3 * width
    r = find_root(f, (a, b), tolerances={"xatol": xatol, "xrtol": 0.0})
    p = np.array(points)
    for i in range(2, p.size):
        assert np.abs(p[i] - p[:i]).min() >= xatol * (1 - 1e-9)
    assert p.size == int(r.nfev)
