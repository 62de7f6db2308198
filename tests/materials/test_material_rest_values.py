"""Load cases, fits and Drucker stability (materials/loadcases.py, fitting.py, stability.py) against
numbers worked out by hand or from closed forms, and the messages of bad input.

Mooney-Rivlin 2 closed forms used throughout (incompressible, nominal stress P [MPa]):
uniaxial 2 (λ - λ⁻²)(C10 + C01/λ), equibiaxial 2 (λ - λ⁻⁵)(C10 + C01 λ²), planar 2 (λ - λ⁻³)(C10 + C01).
"""

from __future__ import annotations

import numpy as np
import pytest

from lssa.errors import InputError
from lssa.materials import loadcases as lc


# loadcases.py ---------------------------------------------------------------------------------
@pytest.mark.parametrize("name, canonical", [
    ("uniaxial", "uniaxial"), ("ux", "uniaxial"), ("  UniAxial ", "uniaxial"),
    ("equibiaxial", "equibiaxial"), ("biaxial", "equibiaxial"), ("bx", "equibiaxial"), ("BX", "equibiaxial"),
    ("planar", "planar"), ("pure_shear", "planar"), ("pure-shear", "planar"), ("pure shear", "planar"),
    ("Pure-Shear", "planar"), ("ps", "planar"),
])
def test_load_case_aliases(name, canonical):
    assert lc.check_loadcase(name) == canonical


def test_unknown_load_case_message_names_value_choices_and_where():
    with pytest.raises(InputError) as info:
        lc.check_loadcase("torsion", where="data.csv, line 3")
    assert str(info.value) == "data.csv, line 3: unknown load case 'torsion'; expected one of uniaxial, equibiaxial, planar"
    assert info.value.where == "data.csv, line 3"
    with pytest.raises(InputError) as info:
        lc.check_loadcase("shear")
    assert str(info.value) == "unknown load case 'shear'; expected one of uniaxial, equibiaxial, planar"
    assert info.value.__cause__ is None and info.value.__suppress_context__


def test_load_case_names_and_astm_specimen():
    assert lc.LOADCASES == ("uniaxial", "equibiaxial", "planar")
    # ASTM D638-14 Table 1, type IV: G = 25 mm, W = 6 mm, T = 3.2 mm
    assert lc.ASTM_D638_TYPE_IV == {"gauge_length": 25.0, "width": 6.0, "thickness": 3.2}


@pytest.mark.parametrize("case, lam, expected", [
    ("uniaxial", 4.0, (4.0, 0.5, 0.5)),          # 4^-1/2 = 0.5
    ("uniaxial", 0.25, (0.25, 2.0, 2.0)),        # compression: 0.25^-1/2 = 2
    ("equibiaxial", 2.0, (2.0, 2.0, 0.25)),      # 2^-2
    ("equibiaxial", 0.5, (0.5, 0.5, 4.0)),
    ("planar", 2.0, (2.0, 1.0, 0.5)),
    ("pure shear", 0.8, (0.8, 1.0, 1.25)),
])
def test_principal_stretches_by_hand(case, lam, expected):
    scalar = lc.principal_stretches(case, lam)
    assert all(type(x) is float for x in scalar)
    assert scalar == pytest.approx(expected, rel=1e-15)
    arrays = lc.principal_stretches(case, [lam, 1.0])
    for got, want in zip(arrays, expected):
        assert isinstance(got, np.ndarray) and got.shape == (2,)
        np.testing.assert_allclose(got, [want, 1.0], rtol=1e-15)


def test_principal_stretches_keep_the_shape_and_accept_integers():
    lam = np.array([[1, 4], [9, 16]])  # integers: read as floats, 4^-1/2 etc. exactly
    l1, l2, l3 = lc.principal_stretches("uniaxial", lam)
    assert l1.dtype == float and l1.shape == (2, 2)
    np.testing.assert_array_equal(l2, [[1.0, 0.5], [1 / 3, 0.25]])
    l1, l2, l3 = lc.principal_stretches("planar", lam)
    np.testing.assert_array_equal(l2, np.ones((2, 2)))
    np.testing.assert_array_equal(l3, [[1.0, 0.25], [1 / 9, 1 / 16]])
    l1, l2, l3 = lc.principal_stretches("equibiaxial", 2)  # an int scalar
    assert (l1, l2, l3) == (2.0, 2.0, 0.25)


def test_stretch_from_strain():
    assert lc.stretch_from_strain(6.6) == 7.6 and type(lc.stretch_from_strain(6.6)) is float
    assert lc.stretch_from_strain(0) == 1.0 and type(lc.stretch_from_strain(0)) is float
    got = lc.stretch_from_strain([0, 1, -0.5])  # integers too
    assert isinstance(got, np.ndarray) and got.dtype == float
    np.testing.assert_array_equal(got, [1.0, 2.0, 0.5])


def test_coupon_default_is_astm_type_iv():
    # F = 19.2 N on 6 mm x 3.2 mm = 19.2 mm² is 1 MPa; 25 mm on a 25 mm gauge is stretch 2
    stretch, stress = lc.coupon_to_stretch_stress([0.0, 19.2, 38.4], [0.0, 25.0, 12.5])
    np.testing.assert_allclose(stretch, [1.0, 2.0, 1.5], rtol=1e-15)
    np.testing.assert_allclose(stress, [0.0, 1.0, 2.0], rtol=1e-15)


def test_coupon_geometry_arguments():
    # gauge 50 mm, 10 mm x 2 mm: 20 mm²; 100 N is 5 MPa, 25 mm is stretch 1.5
    stretch, stress = lc.coupon_to_stretch_stress([100], [25], gauge_length=50.0, width=10.0, thickness=2.0)
    assert stretch.tolist() == [1.5] and stress.tolist() == [5.0]
    # an area given wins over width x thickness: 100 N on 40 mm² is 2.5 MPa
    _, stress = lc.coupon_to_stretch_stress([100], [25], width=10.0, thickness=2.0, area=40.0)
    assert stress.tolist() == [2.5]
    # integer input is read as floats (no integer division): 1 N on 3 mm², 1 mm on 3 mm
    stretch, stress = lc.coupon_to_stretch_stress([1], [1], gauge_length=3, area=3)
    assert stretch.tolist() == [1 + 1 / 3] and stress.tolist() == [1 / 3]


@pytest.mark.parametrize("kwargs, message", [
    (dict(gauge_length=0.0), "coupon data: gauge_length must be a positive length in mm, got 0.0"),
    (dict(gauge_length=-25.0), "coupon data: gauge_length must be a positive length in mm, got -25.0"),
    (dict(gauge_length=float("inf")), "coupon data: gauge_length must be a positive length in mm, got inf"),
    (dict(width=0.0), "coupon data: width must be a positive length in mm, got 0.0"),
    (dict(width=float("nan")), "coupon data: width must be a positive length in mm, got nan"),
    (dict(thickness=-3.2), "coupon data: thickness must be a positive length in mm, got -3.2"),
    (dict(area=0.0), "coupon data: area must be a positive area in mm², got 0.0"),
    (dict(area=-1.0), "coupon data: area must be a positive area in mm², got -1.0"),
    (dict(area=float("inf")), "coupon data: area must be a positive area in mm², got inf"),
])
def test_coupon_bad_geometry_messages(kwargs, message):
    with pytest.raises(InputError) as info:
        lc.coupon_to_stretch_stress([0.0, 1.0], [0.0, 1.0], **kwargs)
    assert str(info.value) == message
    assert info.value.where == "coupon data"


def test_coupon_bad_data_messages():
    with pytest.raises(InputError) as info:
        lc.coupon_to_stretch_stress([0.0, 1.0, 2.0], [0.0, 1.0])
    assert str(info.value) == "coupon data: force has 3 values but displacement has 2"
    with pytest.raises(InputError) as info:
        lc.coupon_to_stretch_stress([0.0, 1.0, float("nan")], [0.0, 1.0, 2.0])
    assert str(info.value) == "coupon data: force is not a number at row 3"
    with pytest.raises(InputError) as info:
        lc.coupon_to_stretch_stress([0.0, 1.0, 2.0], [0.0, float("inf"), float("nan")])
    assert str(info.value) == "coupon data: displacement is not a number at row 2"
    # the lengths and areas are checked before the data: a bad width wins over a NaN force
    with pytest.raises(InputError, match="width"):
        lc.coupon_to_stretch_stress([float("nan")], [0.0], width=0.0)


# stability.py ---------------------------------------------------------------------------------
import warnings

from lssa.materials import stability as stab
from lssa.materials.stability import StabilityReport

_CASES = {"uniaxial": lambda l: (l, l**-0.5, l**-0.5), "equibiaxial": lambda l: (l, l, l**-2.0),
          "planar": lambda l: (l, np.ones_like(l), 1.0 / l)}


def _mr_tangent(C10, C01, l1, l2, l3):
    """D of Mooney-Rivlin by hand: Ψ(ε1, ε2) = C10 (e^2ε1 + e^2ε2 + e^-2(ε1+ε2) - 3)
    + C01 (e^-2ε1 + e^-2ε2 + e^2(ε1+ε2) - 3) (I2 = Σ λa⁻² when λ1 λ2 λ3 = 1); each exponential's second
    derivative is 4 times itself, so D11 = 4 C10 (λ1² + λ3²) + 4 C01 (λ1⁻² + λ3⁻²), D22 alike with λ2,
    D12 = 4 C10 λ3² + 4 C01 λ3⁻²."""
    D11 = 4 * C10 * (l1**2 + l3**2) + 4 * C01 * (l1**-2 + l3**-2)
    D22 = 4 * C10 * (l2**2 + l3**2) + 4 * C01 * (l2**-2 + l3**-2)
    D12 = 4 * C10 * l3**2 + 4 * C01 * l3**-2
    return D11, D12, D22


def _mr_min_eigenvalue(C10, C01, l1, l2, l3):
    D11, D12, D22 = _mr_tangent(C10, C01, l1, l2, l3)
    return np.linalg.eigvalsh(np.moveaxis(np.array([[D11, D12], [D12, D22]]), (0, 1), (-2, -1)))[..., 0]


MR = {"C10": 0.3, "C01": -0.1}  # C01 < 0: Drucker-unstable at large equibiaxial stretch


@pytest.mark.parametrize("case", list(_CASES))
@pytest.mark.parametrize("C10, C01", [(0.3, -0.1), (0.2, 0.05), (0.0, 0.4)])
def test_tangent_and_margin_equal_the_closed_form(case, C10, C01):
    lam = np.array([0.3, 0.7, 1.0, 1.6, 4.0])
    p = {"C10": C10, "C01": C01}
    D11, D12, D22 = _mr_tangent(C10, C01, *_CASES[case](lam))
    D = stab.drucker_tangent("mooney_rivlin_2", p, case, lam)
    assert D.shape == (5, 2, 2)
    # rounding only, but the model sums terms of the Hessian h that cancel (equibiaxial λ = 0.3:
    # terms of order 1e2 for D12 = 0.013): 1e-12 of the largest entry at each stretch
    tol = 1e-12 * np.max(np.abs([D11, D12, D22]), axis=0)
    for got, want in ((D[:, 0, 0], D11), (D[:, 0, 1], D12), (D[:, 1, 0], D12), (D[:, 1, 1], D22)):
        assert np.all(np.abs(got - want) <= tol)
    margin = stab.drucker_margin("mooney_rivlin_2", p, case, lam)
    np.testing.assert_allclose(margin, _mr_min_eigenvalue(C10, C01, *_CASES[case](lam)), rtol=1e-10, atol=1e-12)
    assert stab.drucker_tangent("mooney_rivlin_2", p, case, 1.6).shape == (2, 2)
    np.testing.assert_array_equal(stab.drucker_stable("mooney_rivlin_2", p, case, lam),
                                  _mr_min_eigenvalue(C10, C01, *_CASES[case](lam)) > 0)


def test_neo_hookean_tangent_uniaxial_by_hand():
    # μ = 0.5: D11 = 2μ(λ² + 1/λ), D22 = 4μ/λ, D12 = 2μ/λ; at λ = 4: 16.25, 0.5, 0.25
    D = stab.drucker_tangent("neo_hookean", {"mu": 0.5}, "ux", 4.0)
    np.testing.assert_allclose(D, [[16.25, 0.25], [0.25, 0.5]], rtol=1e-14)
    # margin: 0.5 (16.75) - sqrt(0.25 * 15.75² + 0.0625)
    assert stab.drucker_margin("neo_hookean", {"mu": 0.5}, "uniaxial", 4.0) == pytest.approx(
        8.375 - np.sqrt(0.25 * 15.75**2 + 0.0625), rel=1e-13)


def test_zero_margin_is_not_stable():
    # C10 = -C01: at λ = 1 every term of D cancels exactly (D = 8 (C10 + C01) [[1, 1/2], [1/2, 1]] = 0)
    p = {"C10": 0.25, "C01": -0.25}
    assert stab.drucker_margin("mooney_rivlin_2", p, "uniaxial", 1.0) == 0.0
    assert not stab.drucker_stable("mooney_rivlin_2", p, "uniaxial", 1.0)
    assert stab.drucker_stable("mooney_rivlin_2", {"C10": 0.25, "C01": 0.0}, "uniaxial", 1.0)
    lam = np.ones((1, 3))
    assert stab.drucker_stable_at("mooney_rivlin_2", p, lam).tolist() == [False]


def test_stable_outside_gents_domain_is_false_without_warnings():
    # Gent, Jm = 20: uniaxial I1 - 3 = λ² + 2/λ - 3 = 20 at λ = 4.7508...; beyond it no stress (NaN)
    p = {"mu": 0.3, "Jm": 20.0}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        flags = stab.drucker_stable("gent", p, "uniaxial", [2.0, 6.0])
        at = stab.drucker_stable_at("gent", p, np.array([[2.0, 2**-0.5, 2**-0.5], [6.0, 6**-0.5, 6**-0.5]]))
    assert flags.tolist() == [True, False] and at.tolist() == [True, False]
    assert np.isnan(stab.drucker_margin("gent", p, "uniaxial", 6.0))


def test_drucker_stable_at_general_states():
    # random coaxial states, isochoric or not (J = 0.5 to 2): the criterion at λ J^-1/3 by hand
    rng = np.random.default_rng(3)
    lam = np.exp(rng.uniform(-1.2, 1.2, (200, 3)))
    iso = lam / np.prod(lam, axis=1, keepdims=True) ** (1 / 3)
    expected = _mr_min_eigenvalue(MR["C10"], MR["C01"], iso[:, 0], iso[:, 1], iso[:, 2]) > 0
    assert 20 < expected.sum() < 180  # both kinds of state are drawn
    got = stab.drucker_stable_at("mooney_rivlin_2", MR, lam)
    assert got.shape == (200,) and got.dtype == bool
    np.testing.assert_array_equal(got, expected)
    # a state with a positive trace of D but a negative determinant: equibiaxial 1.5, λ3 = 1/2.25,
    # D11 = D22 = 1.2 (2.25 + 0.1975) - 0.4 (0.4444 + 5.0625) = 0.734, D12 = 1.2 (0.1975) - 0.4 (5.0625) = -1.788
    l3 = np.array([1.5, 1.5, 1 / 2.25])
    D11, D12, D22 = _mr_tangent(MR["C10"], MR["C01"], *l3)
    assert D11 + D22 > 0 > D11 * D22 - D12**2
    assert stab.drucker_stable_at("mooney_rivlin_2", MR, l3[None]).tolist() == [False]
    # any shape (..., 3) and a plain list
    assert stab.drucker_stable_at("mooney_rivlin_2", MR, lam.reshape(10, 20, 3)).shape == (10, 20)
    assert stab.drucker_stable_at("mooney_rivlin_2", MR, [1.2, 1.0, 1 / 1.2]).shape == ()


def test_drucker_stable_at_collapsed_points_and_shape_message():
    lam = np.array([[1.2, 1.0, 1 / 1.2], [0.0, 1.0, 1.0], [-1.0, -1.0, 1.0], [1.0, 1.0, -2.0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no NaN from a negative volume reaches the user as a warning
        got = stab.drucker_stable_at("neo_hookean", {"mu": 1.0}, lam)
    assert got.tolist() == [True, False, False, False]
    with pytest.raises(InputError) as info:
        stab.drucker_stable_at("neo_hookean", {"mu": 1.0}, np.ones((4, 2)))
    assert str(info.value) == "stretches of shape (4, 2): the last axis must hold the 3 principal stretches"
    with pytest.raises(InputError, match=r"stretches of shape \(\)"):
        stab.drucker_stable_at("neo_hookean", {"mu": 1.0}, 1.0)


def _edges(case, p, lo=0.1, hi=10.0):
    """Where the hand-computed smaller eigenvalue changes sign in [lo, hi]: a fine grid and brentq."""
    from scipy.optimize import brentq

    f = lambda x: float(_mr_min_eigenvalue(p["C10"], p["C01"], *_CASES[case](np.float64(x))))  # noqa: E731
    grid = np.exp(np.linspace(np.log(lo), np.log(hi), 20001))
    values = np.array([f(x) for x in grid])
    roots = [brentq(f, grid[k], grid[k + 1], xtol=1e-14, rtol=1e-15)
             for k in np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))]
    return values[0] > 0, roots


@pytest.mark.parametrize("case", list(_CASES))
def test_stable_ranges_equal_the_closed_form_edges(case):
    start_stable, roots = _edges(case, MR)
    assert roots  # each case has an edge in 0.1 to 10 for these constants
    ranges = stab.stable_ranges("mooney_rivlin_2", MR, case)
    ends = [0.1] * int(start_stable) + roots + [10.0] * ((len(roots) + int(start_stable)) % 2)
    expected = list(zip(ends[::2], ends[1::2]))
    assert len(ranges) == len(expected)
    for (a, b), (c, d) in zip(ranges, expected):
        # bisection to 1e-10 relative; the midpoint of the last bracket is within 5e-11 of the edge
        assert a == pytest.approx(c, rel=1e-10) and b == pytest.approx(d, rel=1e-10)
    assert all(type(x) is float for r in ranges for x in r)


def test_stable_ranges_of_a_given_range_and_sample_count():
    # equibiaxial with C10 = 0.3, C01 = -0.1: stable from 0.8 to an edge near 1.36 (hand edge)
    start_stable, roots = _edges("equibiaxial", MR, 0.8, 2.0)
    assert start_stable and len(roots) == 1
    (a, b), = stab.stable_ranges("mooney_rivlin_2", MR, "bx", (0.8, 2.0), num=7)
    assert a == 0.8 and b == pytest.approx(roots[0], rel=1e-10)
    # unstable at the start: the range starts at the edge and ends at the top of the range
    (a, b), = stab.stable_ranges("mooney_rivlin_2", {"C10": -0.1, "C01": 0.3}, "uniaxial", (0.3, 1.5), num=3)
    start_stable, roots = _edges("uniaxial", {"C10": -0.1, "C01": 0.3}, 0.3, 1.5)
    assert not start_stable and len(roots) == 1
    assert a == pytest.approx(roots[0], rel=1e-10) and b == 1.5
    assert stab.stable_ranges("mooney_rivlin_2", {"C10": -0.1, "C01": -0.1}, "planar") == []
    assert stab.stable_ranges("neo_hookean", {"mu": 1.0}, "planar", (0.2, 3)) == [(0.2, 3.0)]


def test_gent_domain_in_the_report():
    # Gent Jm = 20: defined while I1 - 3 < 20. Uniaxial λ² + 2/λ = 23, planar λ² + 1/λ² = 22,
    # equibiaxial 2λ² + λ⁻⁴ = 23 (tension) and again in compression: roots by brentq
    from scipy.optimize import brentq

    Jm = 20.0
    I1 = {"uniaxial": lambda l: l**2 + 2 / l, "planar": lambda l: l**2 + 1 + l**-2, "equibiaxial": lambda l: 2 * l**2 + l**-4}
    report = stab.stability_report("gent", {"mu": 0.3, "Jm": Jm})
    assert report.model == "gent" and report.parameters == {"mu": 0.3, "Jm": 20.0}
    assert report.stretch_range == (0.1, 10.0)
    for case, f in I1.items():
        g = lambda l: f(l) - 3 - Jm  # noqa: E731
        top = brentq(g, 1.0, 10.0, xtol=1e-14)
        bottom = brentq(g, 0.1, 1.0, xtol=1e-14) if g(0.1) > 0 else None
        (a, b), = report.domain[case]
        assert b == pytest.approx(top, rel=1e-10)
        assert a == (0.1 if bottom is None else pytest.approx(bottom, rel=1e-10))
        # Gent is Drucker-stable wherever it is defined: the stable range is the domain
        (c, d), = report.ranges[case]
        assert (c, d) == (pytest.approx(a, rel=1e-10), pytest.approx(b, rel=1e-10))
        assert report.unstable_ranges(case) == []
        out = report.outside_domain(case)
        assert out[-1] == (b, 10.0)
        assert report.domain_dict()[case] == [list(x) for x in out]
    # uniaxial compression λ² + 2/λ = 23 has a root below 1 too (λ = 0.0872 < 0.1: outside the range)
    assert report.outside_domain("uniaxial") == [(report.domain["uniaxial"][0][1], 10.0)]
    assert report.summary("uniaxial") == f"0.1-{report.domain['uniaxial'][0][1]:.4g} (outside the domain beyond {report.domain['uniaxial'][0][1]:.4g})"
    assert not report.stable_everywhere


def _report(ranges, domain=None, rng=(0.1, 10.0)):
    return StabilityReport("m", {"a": 1.0}, rng, ranges, domain if domain is not None else {})


def test_complement_by_hand():
    assert stab._complement([(0.2, 0.5), (0.7, 1.0)], (0.1, 2.0)) == [(0.1, 0.2), (0.5, 0.7), (1.0, 2.0)]
    assert stab._complement([(0.1, 0.5)], (0.1, 2.0)) == [(0.5, 2.0)]  # no empty piece at the start
    assert stab._complement([(0.3, 2.0)], (0.1, 2.0)) == [(0.1, 0.3)]  # ... nor at the end
    assert stab._complement([(0.1, 2.0)], (0.1, 2.0)) == []
    assert stab._complement([], (0.1, 2.0)) == [(0.1, 2.0)]


def test_report_queries_on_hand_made_ranges():
    r = _report({"uniaxial": [(0.1, 0.5), (0.8, 10.0)], "equibiaxial": [(0.1, 10.0)], "planar": []})
    assert not r.stable_everywhere
    assert _report({"uniaxial": [(0.1, 10.0)], "planar": [(0.1, 10.0)]}).stable_everywhere
    assert not _report({"uniaxial": [(0.1, 10.0)], "planar": [(0.1, 9.0)]}).stable_everywhere
    # stable_between: inside one interval, the ends included
    assert r.stable_between("uniaxial", 0.1, 0.5) and r.stable_between("ux", 0.2, 0.3)
    assert r.stable_between("uniaxial", 0.8, 10.0)
    assert not r.stable_between("uniaxial", 0.09, 0.5) and not r.stable_between("uniaxial", 0.1, 0.51)
    assert not r.stable_between("uniaxial", 0.4, 0.9)  # across the unstable gap
    assert not r.stable_between("planar", 1.0, 1.0)
    # unstable ranges, the domain being all of the range
    assert r.unstable_ranges("uniaxial") == [(0.5, 0.8)]
    assert r.unstable_ranges("equibiaxial") == [] and r.unstable_ranges("pure shear") == [(0.1, 10.0)]
    assert r.outside_domain("uniaxial") == []
    assert r.summary("uniaxial") == "0.1-0.5, 0.8-10" and r.summary("planar") == "none"
    assert r.to_dict() == {"uniaxial": [[0.1, 0.5], [0.8, 10.0]], "equibiaxial": [[0.1, 10.0]], "planar": []}
    assert r.domain_dict() == {"uniaxial": [], "equibiaxial": [], "planar": []}
    assert str(r) == ("Drucker stability of m, stretch 0.1 to 10:\n"
                      "  uniaxial     stable 0.1-0.5, 0.8-10\n"
                      "  equibiaxial  stable 0.1-10\n"
                      "  planar       stable none")


def test_report_with_a_domain():
    # defined from 0.3 to 0.5 and from 0.6 to 7.6123456 only; stable in part of it
    domain = {"uniaxial": [(0.3, 0.5), (0.6, 7.6123456)]}
    r = _report({"uniaxial": [(0.3, 0.4), (0.6, 7.6123456)]}, domain)
    assert r.outside_domain("uniaxial") == [(0.1, 0.3), (0.5, 0.6), (7.6123456, 10.0)]
    assert r.summary("uniaxial") == "0.3-0.4, 0.6-7.612 (outside the domain below 0.3, 0.5-0.6, beyond 7.612)"
    assert r.unstable_ranges("uniaxial") == [(0.4, 0.5)]  # the parts outside the domain are not instability
    assert r.domain_dict() == {"uniaxial": [[0.1, 0.3], [0.5, 0.6], [7.6123456, 10.0]]}
    # a sliver shorter than 1e-9 of its end is rounding of the bisection, not an unstable range
    r = _report({"uniaxial": [(0.1, 2.0)]}, {"uniaxial": [(0.1, 2.0 + 1e-10)]})
    assert r.unstable_ranges("uniaxial") == []
    r = _report({"uniaxial": [(0.1, 2.0)]}, {"uniaxial": [(0.1, 2.0 + 1e-8)]})
    assert r.unstable_ranges("uniaxial") == [(2.0, 2.0 + 1e-8)]
    r = _report({"uniaxial": [(0.1, 2.0)]}, {"uniaxial": [(0.1, 2.0), (2.0 + 1e-8, 10.0)]})
    assert r.unstable_ranges("uniaxial") == [(2.0 + 1e-8, 10.0)]


def test_stability_report_of_a_given_range():
    # neo-Hookean: stable everywhere, in any range; the range is kept as floats
    report = stab.stability_report("neo_hookean", {"mu": 0.5}, (1, 4))
    assert report.stretch_range == (1.0, 4.0) and all(type(x) is float for x in report.stretch_range)
    assert report.ranges == {"uniaxial": [(1.0, 4.0)], "equibiaxial": [(1.0, 4.0)], "planar": [(1.0, 4.0)]}
    assert report.domain == report.ranges and report.stable_everywhere
    assert str(report).splitlines()[0] == "Drucker stability of neo_hookean, stretch 1 to 4:"
    # MR2 with C01 < 0: each load case's edges as by hand
    report = stab.stability_report(stab.get_model("mooney_rivlin_2"), MR, (0.2, 5.0))
    for case in _CASES:
        start_stable, roots = _edges(case, MR, 0.2, 5.0)
        flat = [x for r in report.ranges[case] for x in r]
        inner = [x for x in flat if x not in (0.2, 5.0)]
        assert inner == pytest.approx(roots, rel=1e-10)
        assert (flat[0] == 0.2) == start_stable
