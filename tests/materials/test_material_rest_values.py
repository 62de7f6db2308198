"""Load cases, fits and Drucker stability (materials/loadcases.py, fitting.py, stability.py) against
numbers worked out by hand or from closed forms, and the messages of bad input.

Mooney-Rivlin 2 closed forms used throughout (incompressible, nominal stress P [MPa]):
uniaxial 2 (λ - λ⁻²)(C10 + C01/λ), equibiaxial 2 (λ - λ⁻⁵)(C10 + C01 λ²), planar 2 (λ - λ⁻³)(C10 + C01).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from lssa.errors import InputError
from lssa.materials import LoadCaseData, fit, fit_models, get_model
from lssa.materials import fitting as fitting_module
from lssa.materials import loadcases as lc
from lssa.materials import stability as stab
from lssa.materials.stability import StabilityReport


# loadcases.py ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "name, canonical",
    [
        ("uniaxial", "uniaxial"),
        ("ux", "uniaxial"),
        ("  UniAxial ", "uniaxial"),
        ("equibiaxial", "equibiaxial"),
        ("biaxial", "equibiaxial"),
        ("bx", "equibiaxial"),
        ("BX", "equibiaxial"),
        ("planar", "planar"),
        ("pure_shear", "planar"),
        ("pure-shear", "planar"),
        ("pure shear", "planar"),
        ("Pure-Shear", "planar"),
        ("ps", "planar"),
    ],
)
def test_load_case_aliases(name, canonical):
    assert lc.check_loadcase(name) == canonical


def test_unknown_load_case_message_names_value_choices_and_where():
    with pytest.raises(InputError) as info:
        lc.check_loadcase("torsion", where="data.csv, line 3")
    assert (
        str(info.value)
        == "data.csv, line 3: unknown load case 'torsion'; expected one of uniaxial, equibiaxial, planar"
    )
    assert info.value.where == "data.csv, line 3"
    with pytest.raises(InputError) as info:
        lc.check_loadcase("shear")
    assert str(info.value) == "unknown load case 'shear'; expected one of uniaxial, equibiaxial, planar"
    assert info.value.__cause__ is None and info.value.__suppress_context__


def test_load_case_names_and_astm_specimen():
    assert lc.LOADCASES == ("uniaxial", "equibiaxial", "planar")
    # ASTM D638-14 Table 1, type IV: G = 25 mm, W = 6 mm, T = 3.2 mm
    assert lc.ASTM_D638_TYPE_IV == {"gauge_length": 25.0, "width": 6.0, "thickness": 3.2}


@pytest.mark.parametrize(
    "case, lam, expected",
    [
        ("uniaxial", 4.0, (4.0, 0.5, 0.5)),  # 4^-1/2 = 0.5
        ("uniaxial", 0.25, (0.25, 2.0, 2.0)),  # compression: 0.25^-1/2 = 2
        ("equibiaxial", 2.0, (2.0, 2.0, 0.25)),  # 2^-2
        ("equibiaxial", 0.5, (0.5, 0.5, 4.0)),
        ("planar", 2.0, (2.0, 1.0, 0.5)),
        ("pure shear", 0.8, (0.8, 1.0, 1.25)),
    ],
)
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


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(gauge_length=0.0), "coupon data: gauge_length must be a positive length in mm, got 0.0"),
        (dict(gauge_length=-25.0), "coupon data: gauge_length must be a positive length in mm, got -25.0"),
        (
            dict(gauge_length=float("inf")),
            "coupon data: gauge_length must be a positive length in mm, got inf",
        ),
        (dict(width=0.0), "coupon data: width must be a positive length in mm, got 0.0"),
        (dict(width=float("nan")), "coupon data: width must be a positive length in mm, got nan"),
        (dict(thickness=-3.2), "coupon data: thickness must be a positive length in mm, got -3.2"),
        (dict(area=0.0), "coupon data: area must be a positive area in mm², got 0.0"),
        (dict(area=-1.0), "coupon data: area must be a positive area in mm², got -1.0"),
        (dict(area=float("inf")), "coupon data: area must be a positive area in mm², got inf"),
    ],
)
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


_CASES = {
    "uniaxial": lambda l: (l, l**-0.5, l**-0.5),
    "equibiaxial": lambda l: (l, l, l**-2.0),
    "planar": lambda l: (l, np.ones_like(l), 1.0 / l),
}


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
    np.testing.assert_allclose(
        margin, _mr_min_eigenvalue(C10, C01, *_CASES[case](lam)), rtol=1e-10, atol=1e-12
    )
    assert stab.drucker_tangent("mooney_rivlin_2", p, case, 1.6).shape == (2, 2)
    np.testing.assert_array_equal(
        stab.drucker_stable("mooney_rivlin_2", p, case, lam),
        _mr_min_eigenvalue(C10, C01, *_CASES[case](lam)) > 0,
    )


def test_neo_hookean_tangent_uniaxial_by_hand():
    # μ = 0.5: D11 = 2μ(λ² + 1/λ), D22 = 4μ/λ, D12 = 2μ/λ; at λ = 4: 16.25, 0.5, 0.25
    D = stab.drucker_tangent("neo_hookean", {"mu": 0.5}, "ux", 4.0)
    np.testing.assert_allclose(D, [[16.25, 0.25], [0.25, 0.5]], rtol=1e-14)
    # margin: 0.5 (16.75) - sqrt(0.25 * 15.75² + 0.0625)
    assert stab.drucker_margin("neo_hookean", {"mu": 0.5}, "uniaxial", 4.0) == pytest.approx(
        8.375 - np.sqrt(0.25 * 15.75**2 + 0.0625), rel=1e-13
    )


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
    roots = [
        brentq(f, grid[k], grid[k + 1], xtol=1e-14, rtol=1e-15)
        for k in np.flatnonzero(np.sign(values[1:]) != np.sign(values[:-1]))
    ]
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
    ((a, b),) = stab.stable_ranges("mooney_rivlin_2", MR, "bx", (0.8, 2.0), num=7)
    assert a == 0.8 and b == pytest.approx(roots[0], rel=1e-10)
    # unstable at the start: the range starts at the edge and ends at the top of the range
    ((a, b),) = stab.stable_ranges(
        "mooney_rivlin_2", {"C10": -0.1, "C01": 0.3}, "uniaxial", (0.3, 1.5), num=3
    )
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
    I1 = {
        "uniaxial": lambda l: l**2 + 2 / l,
        "planar": lambda l: l**2 + 1 + l**-2,
        "equibiaxial": lambda l: 2 * l**2 + l**-4,
    }
    report = stab.stability_report("gent", {"mu": 0.3, "Jm": Jm})
    assert report.model == "gent" and report.parameters == {"mu": 0.3, "Jm": 20.0}
    assert report.stretch_range == (0.1, 10.0)
    for case, f in I1.items():
        g = lambda l: f(l) - 3 - Jm  # noqa: E731
        top = brentq(g, 1.0, 10.0, xtol=1e-14)
        bottom = brentq(g, 0.1, 1.0, xtol=1e-14) if g(0.1) > 0 else None
        ((a, b),) = report.domain[case]
        assert b == pytest.approx(top, rel=1e-10)
        assert a == (0.1 if bottom is None else pytest.approx(bottom, rel=1e-10))
        # Gent is Drucker-stable wherever it is defined: the stable range is the domain
        ((c, d),) = report.ranges[case]
        assert (c, d) == (pytest.approx(a, rel=1e-10), pytest.approx(b, rel=1e-10))
        assert report.unstable_ranges(case) == []
        out = report.outside_domain(case)
        assert out[-1] == (b, 10.0)
        assert report.domain_dict()[case] == [list(x) for x in out]
    # uniaxial compression λ² + 2/λ = 23 has a root below 1 too (λ = 0.0872 < 0.1: outside the range)
    assert report.outside_domain("uniaxial") == [(report.domain["uniaxial"][0][1], 10.0)]
    assert (
        report.summary("uniaxial")
        == f"0.1-{report.domain['uniaxial'][0][1]:.4g} (outside the domain beyond {report.domain['uniaxial'][0][1]:.4g})"
    )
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
    assert str(r) == (
        "Drucker stability of m, stretch 0.1 to 10:\n"
        "  uniaxial     stable 0.1-0.5, 0.8-10\n"
        "  equibiaxial  stable 0.1-10\n"
        "  planar       stable none"
    )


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


# fitting.py -----------------------------------------------------------------------------------

# neo-Hookean: P = μ f(λ) with f = λ - λ⁻² (uniaxial), λ - λ⁻⁵ (equibiaxial), λ - λ⁻³ (planar)
_F = {"uniaxial": lambda l: l - l**-2, "equibiaxial": lambda l: l - l**-5, "planar": lambda l: l - l**-3}
UX = (np.array([1.0, 1.5, 2.0, 3.0]), np.array([0.0, 0.55, 0.80, 1.60]))  # made-up measurements [MPa]
BX = (np.array([1.2, 1.6]), np.array([0.50, 1.05]))


def _closed_form_neo_hooke(sets, relative):
    """μ minimizing Σ w (μ f - P)² s², s = 1/|P| (zero stresses dropped) or 1, and the objective."""
    num = den = 0.0
    for case, lam, P, w in sets:
        keep = P != 0 if relative else np.ones(P.size, bool)
        f, Pk = _F[case](lam[keep]), P[keep]
        s = 1 / np.abs(Pk) if relative else np.ones_like(Pk)
        num += w * np.sum(f * Pk * s**2)
        den += w * np.sum((f * s) ** 2)
    mu = num / den
    obj = 0.0
    for case, lam, P, w in sets:
        keep = P != 0 if relative else np.ones(P.size, bool)
        s = 1 / np.abs(P[keep]) if relative else 1.0
        obj += w * np.sum(((mu * _F[case](lam[keep]) - P[keep]) * s) ** 2)
    return mu, obj, den


@pytest.mark.parametrize("error", ["absolute", "relative"])
def test_weighted_neo_hookean_fit_equals_the_closed_form(error):
    # the weight of a load case (4, by an alias) times a data set's own weight (2.5 for the biaxial set)
    data = [LoadCaseData("uniaxial", *UX), LoadCaseData("equibiaxial", *BX, weight=2.5)]
    result = fit("neo_hookean", data, error=error, weights={"ux": 4})
    mu, obj, den = _closed_form_neo_hooke(
        [("uniaxial", *UX, 4.0), ("equibiaxial", *BX, 2.5)], error == "relative"
    )
    assert result.parameters == {"mu": pytest.approx(mu, rel=1e-12)}
    assert result.objective == pytest.approx(obj, rel=1e-10)
    assert result.error == error and result.model == "neo_hookean"
    # RMS and R² of the absolute stress error, unweighted, per load case (the zero point included)
    e_ux, e_bx = mu * _F["uniaxial"](UX[0]) - UX[1], mu * _F["equibiaxial"](BX[0]) - BX[1]
    assert result.rms == {
        "uniaxial": pytest.approx(np.sqrt(np.mean(e_ux**2)), rel=1e-10),
        "equibiaxial": pytest.approx(np.sqrt(np.mean(e_bx**2)), rel=1e-10),
    }
    r2 = lambda e, P: 1 - (e @ e) / np.sum((P - P.mean()) ** 2)  # noqa: E731
    assert result.r2_by_loadcase == {
        "uniaxial": pytest.approx(r2(e_ux, UX[1]), rel=1e-10),
        "equibiaxial": pytest.approx(r2(e_bx, BX[1]), rel=1e-10),
    }
    allP = np.concatenate([UX[1], BX[1]])
    assert result.r2 == pytest.approx(r2(np.concatenate([e_ux, e_bx]), allP), rel=1e-10)
    # one parameter: se² = s² / Σ (f s)², s² = objective / (m - 1), m the points fitted
    m = 6 if error == "absolute" else 5
    assert result.standard_errors["mu"] == pytest.approx(np.sqrt(obj / (m - 1) / den), rel=1e-8)
    np.testing.assert_allclose(result.correlation, [[1.0]], rtol=1e-12)
    assert result.converged and result.identifiable and result.rank == 1 and result.unidentified == ""
    assert result.message == "linear least squares, exact solution"
    assert (result.starts, result.starts_at_best, result.nfev) == (1, 1, 1)
    assert result.data == tuple(data) and result.strain_range is None


def test_dict_data_and_weights_default_to_one():
    a = fit("neo_hookean", {"uniaxial": UX, "bx": BX}, error="absolute")
    mu, obj, _ = _closed_form_neo_hooke([("uniaxial", *UX, 1.0), ("equibiaxial", *BX, 1.0)], False)
    assert a.parameters["mu"] == pytest.approx(mu, rel=1e-12) and a.objective == pytest.approx(obj, rel=1e-10)
    # a weight on a load case not in the data changes nothing
    b = fit("neo_hookean", {"uniaxial": UX, "bx": BX}, error="absolute", weights={"planar": 7.0})
    assert b.parameters["mu"] == pytest.approx(mu, rel=1e-12)


def test_one_point_load_case_has_no_r2():
    # a load case with one point (or all stresses equal) has no spread: R² NaN there, finite overall
    result = fit("neo_hookean", {"uniaxial": UX, "planar": ([1.5], [0.4])}, error="absolute")
    assert np.isnan(result.r2_by_loadcase["planar"]) and np.isfinite(result.r2)
    mu = result.parameters["mu"]
    assert result.rms["planar"] == pytest.approx(abs(mu * _F["planar"](1.5) - 0.4), rel=1e-10)
    # all stresses equal overall: R² NaN
    flat = fit("neo_hookean", {"uniaxial": ([1.5, 1.5], [0.4, 0.4])}, error="absolute")
    assert np.isnan(flat.r2) and np.isnan(flat.r2_by_loadcase["uniaxial"])
    assert flat.parameters["mu"] == pytest.approx(0.4 / _F["uniaxial"](1.5), rel=1e-12)


def test_strain_ranges_select_the_points_fitted():
    # uniaxial strains 0, 0.5, 1, 2: the range 0.4 to 1.0 keeps λ = 1.5 and 2
    data = [LoadCaseData("uniaxial", *UX), LoadCaseData("equibiaxial", *BX)]
    r = fit("neo_hookean", data, error="absolute", strain_range=(0.4, 1))
    # equibiaxial strains 0.2, 0.6: only 0.6 is inside
    sets = [("uniaxial", UX[0][1:3], UX[1][1:3], 1.0), ("equibiaxial", BX[0][1:], BX[1][1:], 1.0)]
    mu, obj, _ = _closed_form_neo_hooke(sets, False)
    assert r.parameters["mu"] == pytest.approx(mu, rel=1e-12) and r.objective == pytest.approx(obj, rel=1e-10)
    assert r.strain_range == (0.4, 1.0)
    e = mu * _F["uniaxial"](UX[0][1:3]) - UX[1][1:3]
    assert r.rms["uniaxial"] == pytest.approx(np.sqrt(np.mean(e**2)), rel=1e-10)
    # per load case, by alias; a load case without an entry is fitted whole
    r = fit("neo_hookean", data, error="absolute", strain_range={"ux": (0.4, 1.0)})
    assert r.strain_range == {"uniaxial": (0.4, 1.0)}
    mu, obj, _ = _closed_form_neo_hooke([sets[0], ("equibiaxial", *BX, 1.0)], False)
    assert r.parameters["mu"] == pytest.approx(mu, rel=1e-12)
    # a load case with no point in its range is left out of rms and R²
    r = fit("neo_hookean", data, error="absolute", strain_range={"equibiaxial": (5.0, 6.0)})
    assert set(r.rms) == {"uniaxial"} and set(r.r2_by_loadcase) == {"uniaxial"}
    mu, obj, _ = _closed_form_neo_hooke([("uniaxial", *UX, 1.0)], False)
    assert r.parameters["mu"] == pytest.approx(mu, rel=1e-12)
    with pytest.raises(InputError) as info:
        fit("neo_hookean", data, strain_range={"uniaxial": (1.0, 0.5)})
    assert str(info.value) == "strain range: strain range must be low < high with low > -1, got 1:0.5"
    with pytest.raises(InputError) as info:
        fit("neo_hookean", data, strain_range=(0.5, 0.2))
    assert str(info.value) == "strain range: strain range must be low < high with low > -1, got 0.5:0.2"


def test_relative_error_drops_zero_stresses_from_the_count():
    # 3 points, one at zero stress: relative fits see 2 (not enough for MR3's 3 constants)
    data = {"uniaxial": ([1.0, 1.5, 2.0], [0.0, 0.5, 0.8])}
    with pytest.raises(InputError) as info:
        fit("mooney_rivlin_3", data)
    assert str(info.value) == (
        "mooney_rivlin_3: 2 data points to fit in the data (relative error), but mooney_rivlin_3 "
        "has 3 parameters; give at least 3 points"
    )
    assert info.value.where == "mooney_rivlin_3"
    assert fit("mooney_rivlin_3", data, error="absolute").converged
    with pytest.raises(InputError) as info:
        fit("mooney_rivlin_3", data, strain_range=(0, 0.6), error="absolute")
    assert str(info.value) == (
        "mooney_rivlin_3: 2 data points to fit within the strain range 0 to 0.6 (--strain-range) "
        "(absolute error), but mooney_rivlin_3 has 3 parameters; give at least 3 points"
    )
    with pytest.raises(InputError) as info:
        fit("mooney_rivlin_3", data, strain_range={"uniaxial": (0, 0.6)}, error="absolute")
    assert "2 data points to fit within the strain ranges (absolute error)" in str(info.value)
    # exactly as many points as parameters is enough, with no degrees of freedom left for errors
    r = fit("mooney_rivlin_2", {"uniaxial": ([1.5, 2.0], [0.5, 0.8])})
    assert r.rank == 2 and not r.identifiable and r.unidentified == "standard errors not finite"
    assert all(v == np.inf for v in r.standard_errors.values()) and np.isnan(r.correlation).all()


def test_all_zero_stress_message():
    with pytest.raises(InputError) as info:
        fit("neo_hookean", {"uniaxial": ([1.0, 1.0, 1.0], [0.0, 0.0, 0.0])}, error="absolute")
    assert (
        str(info.value) == "neo_hookean: all 3 stresses fitted are zero: the data carry no stiffness to fit"
    )


@pytest.mark.parametrize("weight", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_weight_message(weight):
    with pytest.raises(InputError) as info:
        fit("neo_hookean", {"uniaxial": UX}, weights={"ux": weight})
    assert str(info.value) == f"weights: weight of uniaxial must be a positive number, got {weight!r}"


def test_bad_error_kind_and_bounds_messages():
    with pytest.raises(InputError) as info:
        fit("neo_hookean", {"uniaxial": UX}, error="rms")
    assert str(info.value) == "error: unknown error kind 'rms'; expected relative or absolute"
    with pytest.raises(InputError) as info:
        fit("mooney_rivlin_2", {"uniaxial": UX}, bounds={"mu": (0, 1)})
    assert str(info.value) == "bounds: bound on unknown parameter 'mu'; expected one of C10, C01"
    with pytest.raises(InputError) as info:
        fit("mooney_rivlin_2", {"uniaxial": UX}, bounds={"C01": (1.0, 0)})
    assert str(info.value) == "bounds: empty range for C01: 1.0 to 0"
    with pytest.raises(InputError, match="empty range for C10: 0.5 to 0.5"):
        fit("mooney_rivlin_2", {"uniaxial": UX}, bounds={"C10": (0.5, 0.5)})


def test_bounded_linear_fit_by_hand():
    # MR2 on P = 2 (λ - λ⁻²)(C10 + C01/λ) with C10 = 0.2, C01 = 0.1 exactly, C01 bounded to [0, 0.05]:
    # the optimum has C01 = 0.05 on its bound and C10 the 1-D least squares of the rest
    lam = np.linspace(1.1, 4.0, 12)
    g1, g2 = 2 * (lam - lam**-2), 2 * (lam - lam**-2) / lam
    P = 0.2 * g1 + 0.1 * g2
    r = fit("mooney_rivlin_2", {"uniaxial": (lam, P)}, error="absolute", bounds={"C01": (0.0, 0.05)})
    c10 = g1 @ (P - 0.05 * g2) / (g1 @ g1)
    assert r.parameters["C01"] == pytest.approx(0.05, abs=1e-12)
    assert r.parameters["C10"] == pytest.approx(c10, rel=1e-10)
    assert r.converged and r.message.startswith("bounded linear least squares: ")
    assert (r.starts, r.starts_at_best) == (1, 1) and r.nfev >= 1
    # the same bound from below: lower wins over the model's -inf, upper over +inf
    r = fit("mooney_rivlin_2", {"uniaxial": (lam, P)}, error="absolute", bounds={"C01": (0.15, np.inf)})
    assert r.parameters["C01"] == pytest.approx(0.15, abs=1e-12)
    r = fit("mooney_rivlin_2", {"uniaxial": (lam, P)}, error="absolute", bounds={"C10": (-np.inf, 0.1)})
    assert r.parameters["C10"] == pytest.approx(0.1, abs=1e-12)
    # a bound that holds at the optimum changes nothing
    r = fit("mooney_rivlin_2", {"uniaxial": (lam, P)}, error="absolute", bounds={"C01": (0.0, 1.0)})
    assert r.parameters == {"C10": pytest.approx(0.2, rel=1e-9), "C01": pytest.approx(0.1, rel=1e-9)}


def test_planar_mooney_rivlin_message_and_minimum_norm():
    # planar: P = 2 (λ - λ⁻³)(C10 + C01): only the sum; lstsq gives the minimum-norm split C10 = C01
    lam = np.linspace(1.2, 3.0, 8)
    P = 2 * (lam - lam**-3) * 0.3
    r = fit("mooney_rivlin_2", {"planar": (lam, P)}, error="absolute")
    assert r.message == (
        "linear least squares, exact solution; rank 1 < 2 parameters: not all parameters "
        "identifiable, minimum-norm solution"
    )
    assert r.parameters == {"C10": pytest.approx(0.15, rel=1e-10), "C01": pytest.approx(0.15, rel=1e-10)}
    assert r.rank == 1 and not r.identifiable
    assert r.unidentified == "rank 1 of 2: the data determine C10 and C01 only as C10 + 1·C01"


def test_fit_models_names_and_options():
    data = {"uniaxial": UX}
    comp = fit_models("neo_hookean", data, error="absolute")
    assert list(comp.fits) == ["neo_hookean"]
    mu, _, _ = _closed_form_neo_hooke([("uniaxial", *UX, 1.0)], False)
    assert comp.fits["neo_hookean"].parameters["mu"] == pytest.approx(mu, rel=1e-12)  # the option passed on
    assert comp.fits["neo_hookean"].error == "absolute"
    comp = fit_models([get_model("yeoh_1").name, "neo_hookean", "neo_hookean"], data)
    assert list(comp.fits) == ["yeoh_1", "neo_hookean"]  # duplicates once, in the order given
    from lssa.materials import MODELS

    every = [k for k in MODELS if k != "yeoh"]  # "yeoh" is an alias of yeoh_3
    big = {"uniaxial": (np.linspace(1.0, 3.0, 12), 0.3 * _F["uniaxial"](np.linspace(1.0, 3.0, 12)))}
    comp = fit_models(["neo_hookean", "all"], big, error="absolute", starts=1)
    assert list(comp.fits) == ["neo_hookean"] + [k for k in every if k != "neo_hookean"]
    assert all(f.error == "absolute" for f in comp.fits.values())
    assert all(f.starts == 1 for n, f in comp.fits.items() if not get_model(n).linear)


def test_uncertainty_of_a_straight_line_by_hand():
    # J = [1, x] at x = 0..3: JᵀJ = [[4, 6], [6, 14]], inverse [[0.7, -0.3], [-0.3, 0.2]];
    # objective 2 over 4 - 2 degrees of freedom: s² = 1
    J = np.array([[1.0, 0.0], [1.0, 1.0], [1.0, 2.0], [1.0, 3.0]])
    se, corr, rank, null = fitting_module._uncertainty(J, 2.0, 4, 2)
    np.testing.assert_allclose(se, [np.sqrt(0.7), np.sqrt(0.2)], rtol=1e-12)
    np.testing.assert_allclose(corr, [[1.0, -0.3 / np.sqrt(0.14)], [-0.3 / np.sqrt(0.14), 1.0]], rtol=1e-12)
    assert rank == 2 and null.shape == (0, 2)
    # a column in other units (x 1e6): its standard error in those units, the correlation the same
    se2, corr2, rank2, _ = fitting_module._uncertainty(J * [1.0, 1e6], 2.0, 4, 2)
    np.testing.assert_allclose(se2, [np.sqrt(0.7), np.sqrt(0.2) * 1e-6], rtol=1e-10)
    np.testing.assert_allclose(corr2, corr, rtol=1e-10) and rank2 == 2
    # s² = objective / (m - n): m = 6 points gives s² = 0.5
    se3, _, _, _ = fitting_module._uncertainty(J, 2.0, 6, 2)
    np.testing.assert_allclose(se3, [np.sqrt(0.35), np.sqrt(0.1)], rtol=1e-12)
    # no degrees of freedom left: standard errors infinite, correlation NaN, the rank still full
    se4, corr4, rank4, null4 = fitting_module._uncertainty(J, 2.0, 2, 2)
    assert np.all(se4 == np.inf) and np.isnan(corr4).all() and rank4 == 2 and null4.shape == (0, 2)


def test_uncertainty_rank_and_undetermined_directions():
    # two unit columns at an angle θ: singular values √(1 ± cos θ), their ratio about θ/2;
    # identifiable while the ratio is above 1/IDENTIFIABLE_COND = 1e-10
    assert fitting_module.IDENTIFIABLE_COND == 1e10
    for theta, rank in ((2e-9, 2), (2e-11, 1)):
        J = np.array([[1.0, np.cos(theta)], [0.0, np.sin(theta)], [0.0, 0.0]])
        se, corr, r, null = fitting_module._uncertainty(J, 1.0, 3, 2)
        assert r == rank
        if rank == 1:
            assert np.all(se == np.inf) and np.isnan(corr).all()
            assert null.shape == (1, 2)
            np.testing.assert_allclose(np.abs(null[0]), [np.sqrt(0.5), np.sqrt(0.5)], rtol=1e-9)
            assert null[0, 0] * null[0, 1] < 0  # C10 - C01 undetermined: only the sum is
        else:
            assert np.all(np.isfinite(se)) and null.shape == (0, 2)
    # a zero column: that parameter does nothing; the direction in parameter units
    J = np.array([[2.0, 0.0, 1.0], [1.0, 0.0, 3.0], [0.0, 0.0, 1.0]])
    se, corr, r, null = fitting_module._uncertainty(J, 1.0, 3, 3)
    assert r == 2 and null.shape == (1, 3)
    np.testing.assert_allclose(np.abs(null[0]), [0.0, 1.0, 0.0], atol=1e-12)
    # the direction is scaled back by the column norms: J = [a, 10 a] leaves 10 p1 + p2 ... p1 - p2/10 free
    a = np.array([1.0, 2.0, 2.0])  # norm 3
    se, corr, r, null = fitting_module._uncertainty(np.column_stack([a, 10 * a]), 1.0, 3, 2)
    assert r == 1
    v = null[0] / null[0, 0]
    np.testing.assert_allclose(v, [1.0, -0.1], rtol=1e-9)  # J v = a - a = 0
    # a non-finite Jacobian: nothing determined
    se, corr, r, null = fitting_module._uncertainty(
        np.array([[1.0, np.nan], [0.0, 1.0], [1.0, 1.0]]), 1.0, 3, 2
    )
    assert np.all(se == np.inf) and np.isnan(corr).all() and r == 0 and null.shape == (0, 2)


def test_describe_null_by_hand():
    names = ("C10", "C01", "C11")
    d = fitting_module._describe_null
    assert d(names, np.zeros((0, 3))) == "standard errors not finite"
    assert d(names, np.array([[0.0, 3.0, 0.0]])) == "C01 (no effect on the fitted stresses)"
    # v = (1, -1): free along C10 - C01, so C10 + C01 is determined
    assert d(names, np.array([[1.0, -1.0, 0.0]])) == "C10 and C01 only as C10 + 1·C01"
    # v = (2, 1) -> (1, 0.5): determined w = (0.5, -1) -> C10 - 2·C01 (w·v = 0.5 - 0.5 = 0)
    assert d(names, np.array([[2.0, 1.0, 0.0]])) == "C10 and C01 only as C10 - 2·C01"
    # components below 1e-6 of the largest are not involved
    assert d(names, np.array([[1.0, 5e-7, -1.0]])) == "C10 and C11 only as C10 + 1·C11"
    assert d(names, np.array([[1.0, 1e-6, -1.0]])) == "C10 and C11 only as C10 + 1·C11"  # 1e-6 itself: not
    assert d(names, np.array([[4.0, 8.0, 1e-5 * 8]]))[:4] == "C10,"
    # three involved: the direction, scaled to a largest component of 1
    assert d(names, np.array([[2.0, -1.0, 0.5]])) == (
        "C10, C01, C11 only in combination (undetermined direction +1·C10, -0.5·C01, +0.25·C11)"
    )
    # a direction that is zero or not finite, then a good one: both reported, in order
    text = d(names, np.array([[0.0, 0.0, 0.0], [np.nan, 1.0, 0.0], [0.0, 0.0, 2.0]]))
    assert text == (
        "parameters of very different magnitude only in combination; "
        "parameters of very different magnitude only in combination; C11 (no effect on the fitted stresses)"
    )


def _gent_data(noise=0.0):
    m = get_model("gent")
    truth = {"mu": 0.34, "Jm": 90.0}
    rng = np.random.default_rng(7)
    out = []
    for case, lam in (("uniaxial", np.linspace(1, 7, 20)), ("equibiaxial", np.linspace(1, 4, 12))):
        P = m.stress(case, lam, **truth)
        out.append(LoadCaseData(case, lam, P * (1 + noise * rng.standard_normal(lam.size))))
    return out


def _best_mu(data, Jm, error="relative"):
    """Gent's stress is linear in μ: for a given Jm the best μ is a 1-D least squares (public stress)."""
    m = get_model("gent")
    num = den = 0.0
    for d in data:
        keep = d.stress != 0 if error == "relative" else np.ones(d.stress.size, bool)
        a, P = m.stress(d.loadcase, d.stretch[keep], mu=1.0, Jm=Jm), d.stress[keep]
        s = 1 / np.abs(P) if error == "relative" else 1.0
        num, den = num + np.sum(a * P * s**2), den + np.sum((a * s) ** 2)
    return num / den


def _objective_of(name, params, data, error="relative"):
    m = get_model(name)
    total = 0.0
    for d in data:
        keep = d.stress != 0 if error == "relative" else np.ones(d.stress.size, bool)
        r = m.stress(d.loadcase, d.stretch[keep], **params) - d.stress[keep]
        total += float(np.sum((r / np.abs(d.stress[keep]) if error == "relative" else r) ** 2))
    return total


def test_start_inside_the_bounds_by_hand():
    # one evaluation allowed: the fit returns its start, moved from the bound 1e-6 (1 + |bound|)
    # inside, and the modulus μ best for that Jm (Gent's μ is eliminated: variable projection)
    data = _gent_data()
    r = fit("gent", data, x0={"mu": 0.3, "Jm": 50.0}, bounds={"Jm": (60.0, 200.0)}, max_nfev=1)
    assert r.parameters["Jm"] == pytest.approx(60.0 + 1e-6 * 61.0, rel=1e-15)
    assert r.parameters["mu"] == pytest.approx(_best_mu(data, 60.000061), rel=1e-10)
    assert not r.converged and r.message.startswith("did not converge: ") and r.nfev == 1
    r = fit("gent", data, x0={"mu": 0.3, "Jm": 70.0}, bounds={"Jm": (-200.0, 60.0)}, max_nfev=1)
    assert r.parameters["Jm"] == pytest.approx(60.0 - 1e-6 * 61.0, rel=1e-15)
    # from above an upper bound below the optimum (Jm = 90)
    r = fit("gent", data, x0={"mu": 0.3, "Jm": 500.0}, bounds={"Jm": (60.0, 80.0)}, max_nfev=1)
    assert r.parameters["Jm"] == pytest.approx(80.0 - 1e-6 * 81.0, rel=1e-15)
    # without a limit the bounded fit reaches the bound itself, with the best μ there
    r = fit("gent", data, x0={"mu": 0.3, "Jm": 500.0}, bounds={"Jm": (60.0, 80.0)})
    assert r.converged and r.parameters["Jm"] == pytest.approx(80.0, rel=1e-9)
    assert r.parameters["mu"] == pytest.approx(_best_mu(data, 80.0), rel=1e-8)


def test_never_above_the_start_returns_the_start():
    # a start on the upper bound Jm = 80 with its best μ: one evaluation only moves it inside the
    # bound, where the objective is larger (the optimum is at Jm = 90): the start itself is returned
    data = _gent_data()
    start = {"mu": _best_mu(data, 80.0), "Jm": 500.0}
    r = fit("gent", data, x0=start, bounds={"Jm": (60.0, 80.0)}, max_nfev=1)
    assert r.parameters == {"mu": start["mu"], "Jm": 80.0}
    assert not r.converged
    inside = {"mu": _best_mu(data, 80.0 - 81e-6), "Jm": 80.0 - 81e-6}
    above, at = (
        _objective_of("gent", inside, data),
        _objective_of("gent", {"mu": start["mu"], "Jm": 80.0}, data),
    )
    assert above > at
    assert (
        r.message == f"the optimizer ended above its best start ({above:.6g} > {at:.6g}); returned the start"
    )
    assert r.objective == pytest.approx(at, rel=1e-10)


def test_bounded_moduli_are_not_eliminated():
    # a bound on Gent's μ (linear) makes the fit iterate on both parameters: the bound holds
    data = _gent_data()
    for bound, value in (((-np.inf, 0.2), 0.2), ((0.5, np.inf), 0.5), ((0.1, 0.3), 0.3)):
        r = fit("gent", data, bounds={"mu": bound})
        assert r.parameters["mu"] == pytest.approx(value, abs=1e-9), bound
        assert r.converged and r.starts == 3


def test_starts_and_their_count():
    data = _gent_data()
    # exact data: every start reaches the optimum (objective ~1e-30), and the message says so
    r = fit("gent", data)
    assert r.converged and r.starts == 3 and r.starts_at_best == 3
    assert r.message.endswith("; 3 of 3 starts reached the best objective")
    assert r.parameters == {"mu": pytest.approx(0.34, rel=1e-9), "Jm": pytest.approx(90.0, rel=1e-9)}
    # starts=0 and 1: the first start only, no count in the message; 2: two of them
    for n, expected in ((0, 1), (1, 1), (2, 2), (5, 3)):
        r = fit("gent", data, starts=n)
        assert r.starts == expected and r.converged
        assert r.message.endswith(f"; {expected} of {expected} starts reached the best objective") == (
            expected > 1
        )
    # a single start given: one start
    r = fit("gent", data, x0={"mu": 1.0, "Jm": 120.0})
    assert r.starts == 1 and r.starts_at_best == 1 and "starts reached" not in r.message


def test_the_moduli_of_a_start_do_not_matter():
    # the moduli are eliminated (variable projection): starts that differ only in them give the
    # same iterations, hence bitwise the same result, for one-term models too (Gent, Arruda-Boyce, Ogden 1)
    data = _gent_data(noise=0.02)
    a = fit("gent", data, x0={"mu": 0.01, "Jm": 120.0})
    b = fit("gent", data, x0={"mu": 5.0, "Jm": 120.0})
    assert a.parameters == b.parameters and a.nfev == b.nfev
    m = get_model("arruda_boyce")
    ab = [
        LoadCaseData(
            d.loadcase,
            d.stretch,
            m.stress(d.loadcase, d.stretch, mu=0.3, lambda_m=4.0) * (1 + 0.01 * np.sin(7 * d.stretch)),
        )
        for d in data
    ]
    a = fit("arruda_boyce", ab, x0={"mu": 0.01, "lambda_m": 3.0})
    b = fit("arruda_boyce", ab, x0={"mu": 2.0, "lambda_m": 3.0})
    assert a.parameters == b.parameters and a.nfev == b.nfev
    m = get_model("ogden_1")
    og = [
        LoadCaseData(
            d.loadcase,
            d.stretch,
            m.stress(d.loadcase, d.stretch, mu1=0.6, alpha1=1.7) * (1 + 0.01 * np.sin(5 * d.stretch)),
        )
        for d in data
    ]
    a = fit("ogden_1", og, x0={"mu1": 0.01, "alpha1": 3.0})
    b = fit("ogden_1", og, x0={"mu1": -2.0, "alpha1": 3.0})
    assert a.parameters == b.parameters and a.nfev == b.nfev


def test_no_start_with_finite_residuals():
    # Ogden with α = 2000: λ^2000 overflows at every stretch above 1.43; the start is returned as it is
    data = _gent_data()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = fit("ogden_1", data, x0={"mu1": 1.0, "alpha1": 2000.0})
    assert r.parameters == {"mu1": 1.0, "alpha1": 2000.0}
    assert not r.converged and r.nfev == 0 and r.starts == 1 and r.starts_at_best == 0
    assert r.message == "no start gave finite residuals; objective not finite"
    assert not np.isfinite(r.objective)


def test_bounds_within_the_models_domain():
    # Gent is defined for Jm > max(I1 - 3) over the data: uniaxial λ = 7 gives 49 + 2/7 - 3 = 46.29;
    # a bound below that is empty, one across it starts at the model's limit
    data = _gent_data()
    with pytest.raises(InputError) as info:
        fit("gent", data, bounds={"Jm": (0, 40)})
    assert str(info.value) == "bounds: empty range for Jm: 0 to 40"
    r = fit("gent", data, x0={"mu": 0.3, "Jm": 10.0}, bounds={"Jm": (0.0, 200.0)}, max_nfev=1)
    xmax = 49 + 2 / 7 - 3
    lo = xmax * (1 + 1e-9) + 1e-12  # the model's limit, just past the data
    assert r.parameters["Jm"] == pytest.approx(lo + 1e-6 * (1 + lo), rel=1e-14)


def test_coupon_small_specimens_and_exact_numbers():
    # lengths and areas below 1 mm (mm²) are valid: a 0.5 mm gauge, 0.8 mm x 0.5 mm section
    stretch, stress = lc.coupon_to_stretch_stress([0.2], [0.25], gauge_length=0.5, width=0.8, thickness=0.5)
    assert stretch.tolist() == [1.5] and stress.tolist() == [0.5]
    _, stress = lc.coupon_to_stretch_stress([0.2], [0.25], area=0.4)
    assert stress.tolist() == [0.5]
    # numbers that are not floats (Fraction) are read as floats: float arrays come back
    from fractions import Fraction

    stretch, stress = lc.coupon_to_stretch_stress([Fraction(96, 5)], [Fraction(25, 2)])
    assert stretch.dtype == float and stress.dtype == float
    assert stretch.tolist() == [1.5] and stress.tolist() == [pytest.approx(1.0, rel=1e-15)]  # 6 x 3.2 rounds
    got = lc.stretch_from_strain([Fraction(1, 2), Fraction(3, 2)])
    assert got.dtype == float and got.tolist() == [1.5, 2.5]


def test_stable_ranges_look_only_at_the_samples_asked_for():
    # MR2 (C10 = 0.3, C01 = -0.1) is stable in uniaxial only between about 0.54 and 1.73: with the
    # two ends of 0.5 to 3 as the only samples (both unstable) no change of stability is seen
    assert stab.stable_ranges("mooney_rivlin_2", MR, "uniaxial", (0.5, 3.0), num=2) == []
    ((a, b),) = stab.stable_ranges("mooney_rivlin_2", MR, "uniaxial", (0.5, 3.0), num=5)
    _, roots = _edges("uniaxial", MR, 0.5, 3.0)
    assert (a, b) == (pytest.approx(roots[0], rel=1e-10), pytest.approx(roots[1], rel=1e-10))


def test_unstable_sliver_relative_to_its_end():
    # 5e-9 at a stretch of 10 is below 1e-9 x 10: rounding; 5e-9 at a stretch of 2 is above 2e-9
    r = _report({"uniaxial": [(0.1, 10.0 - 5e-9)]}, {"uniaxial": [(0.1, 10.0)]})
    assert r.unstable_ranges("uniaxial") == []
    r = _report({"uniaxial": [(0.1, 2.0)]}, {"uniaxial": [(0.1, 2.0 + 5e-9)]}, rng=(0.1, 3.0))
    assert r.unstable_ranges("uniaxial") == [(2.0, 2.0 + 5e-9)]


def _with_starts(name, starts):
    """The model `name` with its own starting points replaced (a model object is fitted as it is)."""
    from lssa.materials.models import Gent, Ogden

    model = Ogden(int(name[-1])) if name.startswith("ogden") else Gent()
    model.start = lambda lam, stress: [np.array(s, dtype=float) for s in starts]
    return model


def test_a_start_without_finite_residuals_is_skipped_not_the_end():
    # two starts: Ogden α = 2000 overflows (skipped), the next one fits the data exactly
    m = get_model("ogden_1")
    lam = np.linspace(1.0, 3.0, 9)
    data = {"uniaxial": (lam, m.stress("uniaxial", lam, mu1=0.6, alpha1=1.7))}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = fit(_with_starts("ogden_1", [[1.0, 2000.0], [0.5, 1.0]]), data)
    assert r.converged and r.starts == 2 and r.starts_at_best == 1
    assert r.parameters == {"mu1": pytest.approx(0.6, rel=1e-9), "alpha1": pytest.approx(1.7, rel=1e-9)}
    assert r.message.endswith("; 1 of 2 starts reached the best objective")


def test_the_best_start_is_the_lowest_not_the_last():
    # the start on the bound Jm = 80 with its best μ (objective `at`) before a worse one (μ = 0.3):
    # one evaluation each ends inside the bound, above `at`, so the first start is returned
    data = _gent_data()
    good = [_best_mu(data, 80.0), 500.0]
    model = _with_starts("gent", [good, [0.3, 500.0]])
    r = fit(model, data, bounds={"Jm": (60.0, 80.0)}, max_nfev=1)
    assert r.parameters == {"mu": good[0], "Jm": 80.0} and not r.converged
    assert r.message.startswith("the optimizer ended above its best start (")
    assert r.message.endswith("; returned the start; 2 of 2 starts reached the best objective")
    # and from below a lower bound above the optimum (Jm = 90): the start clipped up to the bound
    start = {"mu": _best_mu(data, 100.0), "Jm": 10.0}
    r = fit("gent", data, x0=start, bounds={"Jm": (100.0, 200.0)}, max_nfev=1)
    assert r.parameters == {"mu": start["mu"], "Jm": 100.0}
    assert r.message.startswith("the optimizer ended above its best start (")


def test_one_sided_bounds_raise_no_warnings():
    data = _gent_data()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = fit("gent", data, bounds={"Jm": (60.0, np.inf)})
        s = fit("gent", data, bounds={"Jm": (-np.inf, 200.0)})
    for x in (r, s):
        assert x.converged and x.parameters == {
            "mu": pytest.approx(0.34, rel=1e-9),
            "Jm": pytest.approx(90.0, rel=1e-9),
        }
        assert not x.message.startswith("did not converge")


def test_starts_at_best_and_evaluations_count_every_start():
    # Ogden 3 on Gent's curves, 12 starts: rerun each start alone (x0) and count by hand those within
    # 1e-6 of the best objective; the evaluations of all starts add up
    from lssa.materials.models import _stack

    data = _gent_data()
    model = get_model("ogden_3")
    lam = np.concatenate(
        [_stack(lc.principal_stretches(d.loadcase, d.stretch[d.stress != 0])) for d in data], axis=1
    )
    P = np.concatenate([d.stress[d.stress != 0] for d in data])
    starts = model.start(lam, P)
    assert len(starts) == 12
    singles = [fit("ogden_3", data, x0=model.parameters(s)) for s in starts]
    whole = fit("ogden_3", data)
    best = min(s.objective for s in singles)
    assert whole.objective == pytest.approx(best, rel=1e-9)
    expected = sum(s.objective <= best * (1 + 1e-6) + 1e-14 for s in singles)
    # more than one start reaches the best, so the count has something to count (with scipy 1.17
    # some starts end elsewhere; with scipy 1.15's least_squares all twelve reach it)
    assert 1 < expected <= 12
    assert whole.starts_at_best == expected and whole.starts == 12
    assert whole.message.endswith(f"; {expected} of 12 starts reached the best objective")
    assert whole.nfev == sum(s.nfev for s in singles)


def _ogden_problem(n, lam):
    """Ogden (n terms) on uniaxial points, absolute residuals: the projected problem's pieces."""
    from lssa.materials.models import _stack

    m = get_model(f"ogden_{n}")
    L = _stack(lc.principal_stretches("uniaxial", lam))
    b = get_model("ogden_1").stress("uniaxial", lam, mu1=0.6, alpha1=1.7)
    lin, nl = np.array(m.linear_indices), np.array([i for i in range(2 * n) if i not in m.linear_indices])
    return m, (lambda p: m._jacobian_lam(L, p)), b, lin, nl


def test_projected_outside_the_numerical_range():
    # α = 2000: λ^2000 overflows above λ = 1.43; residuals 1e100 and a zero Jacobian, asked twice (cached)
    lam = np.linspace(1.0, 3.0, 9)
    m, jac_fn, b, lin, nl = _ogden_problem(1, lam)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        fun, jac, moduli = fitting_module._projected(jac_fn, b, lin, nl, 2, paired=True)
        for _ in range(2):
            np.testing.assert_array_equal(fun(np.array([2000.0])), np.full(9, 1e100))
            np.testing.assert_array_equal(jac(np.array([2000.0])), np.zeros((9, 1)))
            assert moduli(np.array([2000.0])) is None
    # and back inside: exact data, the right exponent gives zero residuals and μ = 0.6
    np.testing.assert_allclose(fun(np.array([1.7])), 0.0, atol=1e-14)
    assert moduli(np.array([1.7])) == pytest.approx([0.6], rel=1e-12)


def test_projected_with_a_column_of_zeros_or_two_equal_columns():
    # Ogden's column λ^(α-1) - λ^(-α/2-1) is zero at α = 0, and two terms with the same α have
    # equal columns: either way the fit is that of one term, μ split by minimum norm
    lam = np.linspace(1.0, 3.0, 9)
    b = get_model("ogden_1").stress("uniaxial", lam, mu1=0.6, alpha1=1.7)
    m, jac_fn, b2, lin, nl = _ogden_problem(2, lam)
    fun, jac, moduli = fitting_module._projected(jac_fn, b2, lin, nl, 4, paired=True)
    np.testing.assert_allclose(fun(np.array([1.7, 0.0])), 0.0, atol=1e-13)
    np.testing.assert_allclose(moduli(np.array([1.7, 0.0])), [0.6, 0.0], rtol=1e-10, atol=1e-13)
    np.testing.assert_allclose(fun(np.array([1.7, 1.7])), 0.0, atol=1e-13)
    np.testing.assert_allclose(moduli(np.array([1.7, 1.7])), [0.3, 0.3], rtol=1e-8)
    # one exponent wrong (α = 1.0): the residual is the one-term projection's on the column at 1.7
    col = lambda a: lam ** (a - 1) - lam ** (-a / 2 - 1)  # noqa: E731
    A = np.column_stack([col(1.7), col(1.0)])
    mu = np.linalg.lstsq(A, b, rcond=None)[0]
    np.testing.assert_allclose(fun(np.array([1.7, 1.0])), A @ mu - b, atol=1e-13)


def test_linear_part_of_a_model_with_more_moduli_than_exponents():
    # P = μ1 x^a + μ2 x^(2a): columns x^a and x^(2a); their derivatives by a are ln x x^a and 2 ln x x^(2a)
    x = np.array([1.5, 2.0, 3.0])

    def jacobian(p):
        mu1, mu2, a = p
        return np.column_stack(
            [x**a, x ** (2 * a), mu1 * np.log(x) * x**a + 2 * mu2 * np.log(x) * x ** (2 * a)]
        )

    A, D = fitting_module._linear_part(jacobian, np.array([0, 1]), np.array([2]), 3, np.array([0.5]))
    np.testing.assert_allclose(A, np.column_stack([x**0.5, x]), rtol=1e-15)
    assert D.shape == (3, 2, 1)  # (points, moduli, exponents)
    np.testing.assert_allclose(D[:, 0, 0], np.log(x) * x**0.5, rtol=1e-15)
    np.testing.assert_allclose(D[:, 1, 0], 2 * np.log(x) * x, rtol=1e-15)


def test_uncertainty_more_cases_by_hand():
    J = np.array([[1.0, 0.0], [1.0, 1.0], [1.0, 2.0], [1.0, 3.0]])
    # a column in tiny units (x 1e-11): unscaled, JᵀJ would look singular (cond 1e23); scaled, it is not
    se, corr, rank, null = fitting_module._uncertainty(J * [1.0, 1e-11], 2.0, 4, 2)
    assert rank == 2 and null.shape == (0, 2)
    np.testing.assert_allclose(se, [np.sqrt(0.7), np.sqrt(0.2) * 1e11], rtol=1e-8)
    # orthogonal unit columns: singular values exactly 1; se = sqrt(s²) with s² = 3 / (3 - 2)
    se, corr, rank, null = fitting_module._uncertainty(
        np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]), 3.0, 3, 2
    )
    assert rank == 2
    np.testing.assert_allclose(se, [np.sqrt(3.0), np.sqrt(3.0)], rtol=1e-14)
    np.testing.assert_allclose(corr, np.eye(2), atol=1e-15)
    # one degree of freedom: s² = objective; J = [1, x] at x = 0, 1, 2: JᵀJ = [[3, 3], [3, 5]], inverse
    # [[5, -3], [-3, 3]] / 6
    se, corr, rank, null = fitting_module._uncertainty(J[:3], 1.2, 3, 2)
    np.testing.assert_allclose(se, [np.sqrt(5 / 6 * 1.2), np.sqrt(3 / 6 * 1.2)], rtol=1e-12)
    # every column zero: nothing determined, each parameter its own free direction
    se, corr, rank, null = fitting_module._uncertainty(np.zeros((3, 2)), 1.0, 3, 2)
    assert rank == 0 and null.shape == (2, 2) and np.all(se == np.inf)
    np.testing.assert_allclose(np.abs(null), np.eye(2), atol=1e-15)


def test_weights_below_one_and_bounds_that_hold():
    data = [LoadCaseData("uniaxial", *UX), LoadCaseData("equibiaxial", *BX)]
    r = fit("neo_hookean", data, error="absolute", weights={"bx": 0.5})
    mu, obj, _ = _closed_form_neo_hooke([("uniaxial", *UX, 1.0), ("equibiaxial", *BX, 0.5)], False)
    assert r.parameters["mu"] == pytest.approx(mu, rel=1e-12) and r.objective == pytest.approx(obj, rel=1e-10)
    # a bound that does not bind: solved exactly with no iteration (one evaluation), on the bound:
    # exactly the bound (BVLS fixes an active variable at its bound)
    lam = np.linspace(1.1, 4.0, 12)
    g1, g2 = 2 * (lam - lam**-2), 2 * (lam - lam**-2) / lam
    P = 0.2 * g1 + 0.1 * g2
    r = fit("mooney_rivlin_2", {"uniaxial": (lam, P)}, error="absolute", bounds={"C01": (0.0, 1.0)})
    assert r.nfev == 1
    r = fit("mooney_rivlin_2", {"uniaxial": (lam, P)}, error="absolute", bounds={"C01": (0.0, 0.05)})
    assert r.parameters["C01"] == 0.05


def test_stable_ranges_from_two_samples_and_a_zero_margin():
    # only the two ends sampled, a change between them: bisected to the hand edge
    _, roots = _edges("equibiaxial", MR, 0.8, 2.0)
    ((a, b),) = stab.stable_ranges("mooney_rivlin_2", MR, "equibiaxial", (0.8, 2.0), num=2)
    assert a == 0.8 and b == pytest.approx(roots[0], rel=1e-10)
    # C10 = -C01: D22 = 4 C10 (2/λ - 2λ) and D11 = 4 C10 (λ² + 1/λ - λ⁻² - λ) make the margin negative on
    # both sides of λ = 1 and exactly zero at 1, which is sampled (ln 0.5, 0, ln 2): stable nowhere
    p = {"C10": 0.25, "C01": -0.25}
    assert stab.stable_ranges("mooney_rivlin_2", p, "uniaxial", (0.5, 2.0), num=3) == []
    assert stab.stable_ranges("mooney_rivlin_2", p, "uniaxial", (1.0, 2.0)) == []


def test_small_stretch_edges_to_1e_10_of_the_stretch():
    # Gent Jm = 5000 in equibiaxial compression: defined (and stable) above 2λ² + λ⁻⁴ - 3 = 5000, λ = 0.1189;
    # the bisection stops at 1e-10 of the stretch: its midpoint within 5e-11 relative
    from scipy.optimize import brentq

    edge = brentq(lambda l: 2 * l**2 + l**-4 - 3 - 5000.0, 0.1, 0.5, xtol=1e-16, rtol=1e-15)
    report = stab.stability_report("gent", {"mu": 1.0, "Jm": 5000.0})
    ((a, b),) = report.domain["equibiaxial"]
    ((c, d),) = report.ranges["equibiaxial"]
    assert abs(a - edge) <= 5e-11 * edge and abs(c - edge) <= 5e-11 * edge
    assert b == 10.0 and d == 10.0


def test_stability_report_overflowing_model_without_warnings():
    # Ogden α = 350 overflows (10^350) at large stretch: that is "outside the domain", silently
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        report = stab.stability_report("ogden_1", {"mu1": 1.0, "alpha1": 350.0})
        gent = stab.stability_report("gent", {"mu": 0.3, "Jm": 20.0})
    # 10^(350 (λ - 1))-like growth: λ^349 overflows (1.8e308) above λ = 7.6
    assert report.outside_domain("uniaxial")[-1][1] == 10.0
    assert 6.0 < report.outside_domain("uniaxial")[-1][0] < 7.7
    assert gent.outside_domain("uniaxial")


def test_projected_where_only_the_derivatives_overflow():
    # Ogden α = 364.5 on λ up to 7: the column 7^363.5 = 1e307 is finite, its derivative by α
    # (times ln 7 = 1.95) is not: still outside the numerical range (1e100 residuals)
    lam = np.linspace(1.0, 7.0, 20)
    m, jac_fn, b, lin, nl = _ogden_problem(1, lam)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        J = jac_fn(np.array([1.0, 364.5]))
        assert np.isfinite(J[:, 0]).all() and not np.isfinite(J[:, 1]).all()
        fun, jac, moduli = fitting_module._projected(jac_fn, b, lin, nl, 2, paired=True)
        np.testing.assert_array_equal(fun(np.array([364.5])), np.full(20, 1e100))
        # a fit from there: no start, but the start's own residuals are finite (μ = 1e-300)
        r = fit("ogden_1", {"uniaxial": (lam, b)}, x0={"mu1": 1e-300, "alpha1": 364.5})
    assert r.message == "no start gave finite residuals" and not r.converged and np.isfinite(r.objective)


def test_projected_moduli_cut_off_as_numpy_lstsq():
    # two nearly equal exponents (1.7 and 1.7 (1 + 1.4e-13)) on 100 points: the smaller singular value of
    # the unit-norm columns, 2.3e-14, lies below lstsq's cut-off eps · 100 · S[0] = 3.1e-14: numpy's own
    # lstsq on the same scaled columns drops it too, and gives the same minimum-norm moduli
    lam = np.linspace(1.0, 3.0, 100)
    m, jac_fn, b, lin, nl = _ogden_problem(2, lam)
    fun, jac, moduli = fitting_module._projected(jac_fn, b, lin, nl, 4, paired=True)
    x = np.array([1.7, 1.7 * (1 + 1.4e-13)])
    col = lambda a: lam ** (a - 1) - lam ** (-a / 2 - 1)  # noqa: E731
    A = np.column_stack([col(a) for a in x])
    c = np.linalg.norm(A, axis=0)
    S = np.linalg.svd(A / c, compute_uv=False)
    assert np.finfo(float).eps * 100 / S[0] < S[1] < np.finfo(float).eps * 100 * S[0]
    expected = np.linalg.lstsq(A / c, b, rcond=None)[0] / c
    np.testing.assert_allclose(moduli(x), expected, rtol=1e-6)
    np.testing.assert_allclose(moduli(x), [0.3, 0.3], rtol=1e-6)


def test_models_without_moduli_or_exponents_fit_all_parameters():
    # a model that declares no moduli (linear_indices empty) is fitted on all its parameters at once
    import copy

    from lssa.materials.models import Gent

    data = _gent_data()
    gent = Gent()
    gent.linear_indices = ()
    r = fit(gent, data)
    assert r.converged and r.parameters == {
        "mu": pytest.approx(0.34, rel=1e-8),
        "Jm": pytest.approx(90.0, rel=1e-8),
    }
    # a model marked nonlinear whose only parameter is a modulus: least squares on it, the closed form
    nh = copy.copy(get_model("neo_hookean"))
    nh.linear, nh.linear_indices = False, (0,)
    r = fit(nh, {"uniaxial": UX}, error="absolute")
    mu, obj, _ = _closed_form_neo_hooke([("uniaxial", *UX, 1.0)], False)
    assert r.converged and r.parameters["mu"] == pytest.approx(mu, rel=1e-9)


def test_overflowing_start_is_skipped_silently():
    m = get_model("ogden_1")
    lam = np.linspace(1.0, 3.0, 9)
    data = {"uniaxial": (lam, m.stress("uniaxial", lam, mu1=0.6, alpha1=1.7))}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = fit(_with_starts("ogden_1", [[1.0, 2000.0], [0.5, 1.0]]), data)
    assert r.converged and r.parameters["alpha1"] == pytest.approx(1.7, rel=1e-9)


def test_bounded_modulus_fit_by_its_own_optimum():
    # μ bounded to 0.2 (the truth is 0.34): the optimum has μ = 0.2 and Jm where the derivative of
    # the relative objective by Jm vanishes (central differences of the public stress, brentq)
    from scipy.optimize import brentq

    data = _gent_data()
    m = get_model("gent")

    def slope(Jm, h=1e-4):
        total = 0.0
        for d in data:
            k = d.stress != 0
            lam, P = d.stretch[k], d.stress[k]
            r = (m.stress(d.loadcase, lam, mu=0.2, Jm=Jm) - P) / P**2
            ds = (
                m.stress(d.loadcase, lam, mu=0.2, Jm=Jm + h) - m.stress(d.loadcase, lam, mu=0.2, Jm=Jm - h)
            ) / (2 * h)
            total += r @ ds
        return total

    Jm = brentq(slope, 50.0, 80.0, xtol=1e-14, rtol=1e-15)
    r = fit("gent", data, bounds={"mu": (-np.inf, 0.2)})
    assert r.parameters["mu"] == pytest.approx(0.2, rel=1e-12)
    # trf stops on ftol = 1e-10, a relative change of the objective: along this flat valley that leaves
    # Jm to a few 1e-7 (3e-7 seen); scipy's default 1e-8 stops 2e-6 short
    assert r.parameters["Jm"] == pytest.approx(Jm, rel=1e-6)
    # a start already inside the bounds is kept as it is (one evaluation allowed)
    r = fit("gent", data, x0={"mu": 0.1, "Jm": 120.0}, bounds={"mu": (0.0, 0.2)}, max_nfev=1)
    assert r.parameters == {"mu": 0.1, "Jm": 120.0}


def test_starts_within_a_factor_two_are_not_at_the_best():
    # Treloar's equibiaxial data, Ogden 2: the starts end at several optima (some 18 % above the best);
    # recount by rerunning each start alone
    from pathlib import Path

    from lssa.io.tensile import read_tensile_data
    from lssa.materials.models import _stack

    path = Path(__file__).resolve().parents[2] / "src" / "lssa" / "data" / "treloar1944.csv"
    data = [d for d in read_tensile_data(path) if d.loadcase == "equibiaxial"]
    model = get_model("ogden_2")
    lam = np.concatenate(
        [_stack(lc.principal_stretches(d.loadcase, d.stretch[d.stress != 0])) for d in data], axis=1
    )
    P = np.concatenate([d.stress[d.stress != 0] for d in data])
    singles = [fit("ogden_2", data, x0=model.parameters(s)) for s in model.start(lam, P)]
    whole = fit("ogden_2", data)
    best = min(s.objective for s in singles)
    expected = sum(s.objective <= best * (1 + 1e-6) + 1e-14 for s in singles)
    near = sum(best * (1 + 1e-6) + 1e-14 < s.objective <= 2 * best for s in singles)
    assert near >= 1  # a start that ends within a factor 2 of the best, but not at it
    assert whole.starts_at_best == expected


def test_rms_and_r2_skip_an_empty_load_case_first_and_r2_is_scale_free():
    data = [LoadCaseData("equibiaxial", *BX), LoadCaseData("uniaxial", *UX)]
    r = fit("neo_hookean", data, error="absolute", strain_range={"equibiaxial": (5.0, 6.0)})
    assert set(r.rms) == {"uniaxial"} and set(r.r2_by_loadcase) == {"uniaxial"}
    # R² does not depend on the unit of stress: the same data in kPa-sized numbers (x 0.01)
    big = fit("neo_hookean", {"uniaxial": UX, "bx": BX}, error="absolute")
    small = fit(
        "neo_hookean", {"uniaxial": (UX[0], 0.01 * UX[1]), "bx": (BX[0], 0.01 * BX[1])}, error="absolute"
    )
    assert np.isfinite(small.r2) and small.r2 == pytest.approx(big.r2, rel=1e-12)
    assert small.r2_by_loadcase == {k: pytest.approx(v, rel=1e-12) for k, v in big.r2_by_loadcase.items()}


def test_fit_models_all_after_a_name_keeps_the_order():
    from lssa.materials import MODELS

    lam = np.linspace(1.0, 3.0, 12)
    big = {"uniaxial": (lam, 0.3 * _F["uniaxial"](lam))}
    comp = fit_models(["yeoh_3", "all"], big, error="absolute", starts=1)
    assert list(comp.fits) == ["yeoh_3"] + [k for k in MODELS if k not in ("yeoh", "yeoh_3")]


def test_drucker_stable_at_small_tangents_and_exact_numbers():
    # neo-Hookean μ = 0.1 at rest: D = 2μ [[2, 1], [1, 2]], trace 0.8 (below 1) and positive definite
    assert stab.drucker_stable_at("neo_hookean", {"mu": 0.1}, np.ones((1, 3))).tolist() == [True]
    from fractions import Fraction

    lam = [[Fraction(3, 2), Fraction(3, 2), Fraction(4, 9)], [Fraction(2), Fraction(1), Fraction(1, 2)]]
    got = stab.drucker_stable_at("mooney_rivlin_2", MR, lam)
    assert got.dtype == bool
    np.testing.assert_array_equal(
        got, stab.drucker_stable_at("mooney_rivlin_2", MR, np.array(lam, dtype=float))
    )


def test_a_narrow_bound_fixes_a_parameter():
    # bug (issue 13): a bound range narrower than 2e-6 (1 + |bound|) put every start outside the
    # bounds; the fit said "no start gave finite residuals" and returned an exponent outside them.
    # The start is now moved in by at most a quarter of the range, and the fit runs within it.
    m = get_model("ogden_1")
    lam = np.linspace(1.0, 3.0, 9)
    data = {"uniaxial": (lam, m.stress("uniaxial", lam, mu1=0.6, alpha1=1.7))}
    lo, hi = 1.7, 1.7 + 1e-6
    r = fit("ogden_1", data, bounds={"alpha1": (lo, hi)})
    assert r.converged and lo <= r.parameters["alpha1"] <= hi
    assert r.parameters["mu1"] == pytest.approx(0.6, rel=1e-5)  # α within 1e-6 of the truth
    # one evaluation: the start (α = 2 from above) moved in by a quarter of the range, 2.5e-7
    r = fit("ogden_1", data, x0={"mu1": 0.5, "alpha1": 2.0}, bounds={"alpha1": (lo, hi)}, max_nfev=1)
    assert r.parameters["alpha1"] == pytest.approx(hi - 0.25e-6, rel=1e-15)
    r = fit("ogden_1", data, x0={"mu1": 0.5, "alpha1": 1.0}, bounds={"alpha1": (lo, hi)}, max_nfev=1)
    assert r.parameters["alpha1"] == pytest.approx(lo + 0.25e-6, rel=1e-15)
