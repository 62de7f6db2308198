"""Designs as arrays: one call over many designs equals the loop of one-design calls."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lssa
from lssa import PAPER_EQ10, Actuator, SleeveGeometry, StiffnessPolynomial
from lssa.model.force import cap_area, chamber_volume, pressure_area, virtual_work_area


@st.composite
def design_arrays(draw, max_designs: int = 6):
    """Valid designs as (k,) arrays of every geometry field."""
    k = draw(st.integers(1, max_designs))
    floats = lambda lo, hi: st.lists(st.floats(lo, hi), min_size=k, max_size=k).map(np.array)  # noqa: E731
    r1o = draw(floats(10.0, 40.0))
    r2i = draw(floats(10.0, 40.0))
    return {
        "cap_outer_radius": r1o,
        "cap_inner_radius": r1o * draw(floats(0.0, 0.95)),
        "outer_wall_radius": r2i,
        "inner_wall_radius": r2i * draw(floats(0.3, 0.95)),
        "fold_length": draw(floats(2.0, 12.0)),
        "fold_angle": draw(floats(0.0, 1.2)),
        "fold_walls": np.array(draw(st.lists(st.integers(1, 8), min_size=k, max_size=k))),
    }


def one(fields, i) -> SleeveGeometry:
    return SleeveGeometry(**{name: v[i].item() for name, v in fields.items()})


@settings(max_examples=40, deadline=None)
@given(design_arrays(), st.floats(0.0, 0.3))
def test_force_over_designs_equals_loop_of_scalar_calls(fields, pressure):
    y = np.linspace(0.0, 60.0, 13)  # beyond some strokes: NaN there, in both
    designs = SleeveGeometry(**{k: v[:, None] for k, v in fields.items()})
    grid = lssa.net_force(pressure, y, designs, PAPER_EQ10)
    assert grid.shape == (len(fields["fold_walls"]), y.size)
    for i in range(grid.shape[0]):
        np.testing.assert_allclose(
            grid[i],
            lssa.net_force(pressure, y, one(fields, i), PAPER_EQ10),
            rtol=1e-12,
            atol=1e-9,
            equal_nan=True,
        )
        np.testing.assert_allclose(
            pressure_area(y, designs)[i], pressure_area(y, one(fields, i)), rtol=1e-12, equal_nan=True
        )
        np.testing.assert_allclose(
            virtual_work_area(y, designs)[i], virtual_work_area(y, one(fields, i)), rtol=1e-12, equal_nan=True
        )
        np.testing.assert_allclose(
            chamber_volume(y, designs)[i], chamber_volume(y, one(fields, i)), rtol=1e-12, equal_nan=True
        )


@settings(max_examples=25, deadline=None)
@given(
    design_arrays(max_designs=4), st.lists(st.floats(0.0, 0.3), min_size=1, max_size=3), st.floats(0.0, 30.0)
)
def test_solvers_over_designs_equal_loop_of_scalar_calls(fields, pressures, load):
    p = np.array(pressures)
    stiffness = StiffnessPolynomial((2.0, 0.0))
    many = Actuator(SleeveGeometry(**{k: v[:, None] for k, v in fields.items()}), stiffness)
    eq = many.equilibrium_extension(p, load)
    blocked = many.blocked_force(p)
    need = many.pressure_for_force(load, 0.5 * many.geometry.stroke)
    assert eq.extension.shape == blocked.force.shape == (len(fields["fold_walls"]), p.size)
    for i in range(eq.extension.shape[0]):
        single = Actuator(one(fields, i), stiffness)
        e1 = single.equilibrium_extension(p, load)
        np.testing.assert_allclose(eq.extension[i], e1.extension, rtol=1e-10, atol=1e-9)
        assert eq.limited_by[i].tolist() == e1.limited_by.tolist()
        assert eq.status[i].tolist() == e1.status.tolist()
        np.testing.assert_allclose(blocked.force[i], single.blocked_force(p).force, rtol=1e-12)
        np.testing.assert_allclose(
            need.pressure[i],
            single.pressure_for_force(load, 0.5 * single.geometry.stroke).pressure,
            rtol=1e-12,
        )


def test_hand_computed_two_designs():
    # Two designs differing only in S (7 and 8 mm), θ0 = 0, n = 5, R2i - R3i = 5 mm:
    # A(0) = π (25² - 20²) + 2π S · 5 = 225 π + 10 π S = 295 π and 305 π mm² (Eqs 6-8).
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([7.0, 8.0]), 0.0, 5)
    np.testing.assert_allclose(pressure_area(0.0, g), [295 * math.pi, 305 * math.pi], rtol=1e-14)
    np.testing.assert_allclose(g.stroke, [35.0, 40.0])
    assert g.shape == (2,) and g.size == 2


def test_design_arrays_validated_elementwise_naming_the_value():
    with pytest.raises(
        lssa.InputError, match="cap_inner_radius = 26 mm: must be smaller than cap_outer_radius = 25 mm"
    ):
        SleeveGeometry(25.0, np.array([20.0, 26.0]), 25.0, 20.0, 8.0, 0.0, 5)
    with pytest.raises(lssa.InputError, match="fold_walls = 2.5: must be a whole number"):
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, np.array([5, 2.5]))
    with pytest.raises(lssa.InputError, match="do not broadcast"):
        SleeveGeometry(np.ones(3) * 25, 20.0, 25.0, 20.0, np.ones(2) * 8, 0.0, 5)
    with pytest.raises(lssa.InputError, match="fold_length = nan: must be finite"):
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([8.0, np.nan]), 0.0, 5)


def test_geometry_and_actuator_hashable_and_equal_by_value():
    a = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([7.0, 8.0]), 0.0, 5)
    b = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([7.0, 8.0]), 0.0, 5)
    assert a == b and hash(a) == hash(b) and a != a.expand_dims()
    paper = lssa.load_actuator("paper")
    assert {paper: 1}[lssa.load_actuator("paper")] == 1  # a frozen Actuator is hashable
    assert a[1] == SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)


def test_array_fields_are_read_only():
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([7.0, 8.0]), 0.0, 5)
    with pytest.raises(ValueError):
        g.fold_length[0] = 1.0
    assert isinstance(SleeveGeometry(25, 20, 25, 20, 8, 0, 5).cap_outer_radius, float)


def test_cap_area_broadcasts():
    # π (R1o² - R1i²) for (2, 1) × (3,): a 2 × 3 table
    table = cap_area(np.array([[2.0], [3.0]]), np.array([0.0, 1.0, 1.5]))
    np.testing.assert_allclose(table, np.pi * np.array([[4, 3, 1.75], [9, 8, 6.75]]))


def test_force_frame_of_designs_has_their_fields():
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([[7.0], [8.0]]), 0.0, 5)
    frame = Actuator(g, PAPER_EQ10).force(0.1, np.array([0.0, 10.0, 20.0])).to_frame()
    assert len(frame) == 6 and frame["fold_length [mm]"].tolist() == [7.0] * 3 + [8.0] * 3
    assert frame["pressure [kPa]"].tolist() == [100.0] * 6


@settings(max_examples=200, deadline=None)
@given(st.floats(-5.0, 80.0), st.floats(0.0, 1.5), st.floats(1.0, 12.0), st.integers(1, 8))
def test_fold_cosine_is_cos_of_fold_angle(y, theta0, s, n):
    # cos θ by sqrt(1 - sin² θ) (what the areas use) against cos(arcsin(...)), NaN in the same places.
    # atol 2e-6: at the stroke the square root turns a rounding of 1e-12 in sin θ into sqrt(2e-12) = 1.4e-6.
    from lssa.model.geometry import fold_angle_at, fold_cosine

    expected = np.cos(fold_angle_at(y, theta0, s, n))
    np.testing.assert_allclose(fold_cosine(y, theta0, s, n), expected, rtol=1e-9, atol=2e-6, equal_nan=True)
    np.testing.assert_allclose(
        fold_cosine(np.array([y, y]), theta0, s, n), [expected] * 2, rtol=1e-9, atol=2e-6, equal_nan=True
    )


def test_fold_cosine_at_the_stroke_itself():
    # y = n S (1 - sin θ0) exactly: the walls stand vertical, cos θ = 0, not NaN despite rounding
    from lssa.model.geometry import fold_cosine, stroke

    theta0, s, n = 0.3, 7.3, 6
    assert float(fold_cosine(float(stroke(theta0, s, n)), theta0, s, n)) == pytest.approx(0.0, abs=2e-6)
    assert np.isnan(fold_cosine(float(stroke(theta0, s, n)) + 1e-6, theta0, s, n))


def test_a_design_file_holds_one_design():
    many = Actuator(SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([7.0, 8.0]), 0.0, 5), PAPER_EQ10)
    with pytest.raises(lssa.InputError, match="a design file holds one design, not an array of 2"):
        lssa.design_toml(many)
    assert 'fold_length = "8 mm"' in lssa.design_toml(many.replace(geometry=many.geometry[1]))


@settings(max_examples=10, deadline=None)
@given(st.integers(0, 2**32 - 1), st.booleans(), st.booleans())
def test_large_grids_computed_in_blocks_equal_the_direct_expression(seed, pressure_per_design, extension_2d):
    # Above 2**16 points net_force works in blocks of rows; the result must equal the one-pass
    # expression P (A1 + A2 - A3) - FK (Eq. 14) and the scalar calls, wherever P and y vary.
    rng = np.random.default_rng(seed)
    d = 3000
    r1o, r2i = rng.uniform(22, 28, d), rng.uniform(24, 28, d)
    g = SleeveGeometry(
        r1o[:, None],
        (r1o - rng.uniform(2, 6, d))[:, None],
        r2i[:, None],
        (r2i - rng.uniform(3, 7, d))[:, None],
        rng.uniform(6, 10, d)[:, None],
        rng.uniform(0, 0.3, d)[:, None],
        rng.integers(4, 7, d)[:, None],
    )
    y = rng.uniform(-1, 45, (d, 50)) if extension_2d else np.linspace(0, 45, 50)
    p = rng.uniform(0, 0.2, (d, 1)) if pressure_per_design else 0.125
    f = lssa.net_force(p, y, g, PAPER_EQ10)
    assert f.shape == (d, 50)
    np.testing.assert_allclose(
        f, p * pressure_area(y, g) - PAPER_EQ10.force(y), rtol=1e-12, atol=1e-9, equal_nan=True
    )
    for i in rng.integers(0, d, 5):
        yi = y[i] if extension_2d else y
        pi = p[i, 0] if pressure_per_design else p
        np.testing.assert_allclose(
            f[i], lssa.net_force(pi, yi, g[i, 0], PAPER_EQ10), rtol=1e-12, atol=1e-9, equal_nan=True
        )


# -- invalid array designs: the array path of SleeveGeometry's checks --------------------------------
# The base design is valid (R1o = 25, R1i = 20, R2i = 25, R3i = 20, S = 8 mm, θ0 = 0, n = 5); each case
# makes one field a 2-element array whose FIRST element is valid and whose second breaks one limit of
# §2.4 (radii positive, R1i >= 0, R1i < R1o, R3i < R2i, 0 <= θ0 < 90°, n a whole number >= 1). The
# error must name the field and the offending element's value, not the first element's, and an array
# whose every element is valid must be accepted.
_BASE = dict(
    cap_outer_radius=25.0,
    cap_inner_radius=20.0,
    outer_wall_radius=25.0,
    inner_wall_radius=20.0,
    fold_length=8.0,
    fold_angle=0.0,
    fold_walls=5,
)
_WALLS = "(the internal wall lies inside the external one)"


@pytest.mark.parametrize(
    "change, message",
    [
        # a fold angle of 100° is past vertical: the walls would fold inwards
        ({"fold_angle": np.radians([10.0, 100.0])}, "fold_angle = 100 deg: must be in [0, 90) deg"),
        # exactly 90°: the walls already vertical at rest, no stroke (n S (1 - sin 90°) = 0)
        ({"fold_angle": np.array([0.0, math.pi / 2])}, "fold_angle = 90 deg: must be in [0, 90) deg"),
        ({"fold_angle": np.radians([10.0, -1.0])}, "fold_angle = -1 deg: must be in [0, 90) deg"),
        # a zero fold length: no wall, and y / (n S) divides by zero
        ({"fold_length": np.array([8.0, 0.0])}, "fold_length = 0 mm: must be positive"),
        ({"cap_outer_radius": np.array([25.0, -1.0])}, "cap_outer_radius = -1 mm: must be positive"),
        ({"outer_wall_radius": np.array([25.0, 0.0])}, "outer_wall_radius = 0 mm: must be positive"),
        ({"inner_wall_radius": np.array([20.0, -2.0])}, "inner_wall_radius = -2 mm: must be positive"),
        ({"cap_inner_radius": np.array([0.0, -0.5])}, "cap_inner_radius = -0.5 mm: must not be negative"),
        # equal radii: a cap of zero width, and walls with no chamber between them
        (
            {"cap_inner_radius": np.array([20.0, 25.0])},
            "cap_inner_radius = 25 mm: must be smaller than cap_outer_radius = 25 mm",
        ),
        (
            {"inner_wall_radius": np.array([20.0, 25.0])},
            f"inner_wall_radius = 25 mm: must be smaller than outer_wall_radius = 25 mm {_WALLS}",
        ),
        (
            {"outer_wall_radius": np.array([25.0, 20.0])},
            f"inner_wall_radius = 20 mm: must be smaller than outer_wall_radius = 20 mm {_WALLS}",
        ),
        ({"fold_walls": np.array([5, 0])}, "fold_walls = 0: must be a whole number >= 1"),
        ({"fold_walls": np.array([5, -3])}, "fold_walls = -3: must be a whole number >= 1"),
        ({"fold_walls": np.array([5.0, 2.5])}, "fold_walls = 2.5: must be a whole number >= 1"),
        # booleans are not counts (True would read as n = 1)
        (
            {"fold_walls": np.array([True, True])},
            "fold_walls = array([ True,  True]): must be a number, not a boolean",
        ),
        ({"fold_walls": np.True_}, f"fold_walls = {np.True_!r}: must be a number"),  # numpy 1/2 reprs
        ({"fold_walls": [True, True]}, "fold_walls = [True, True]: must be a number, not a boolean"),
        ({"fold_length": np.array([8.0, np.inf])}, "fold_length = inf: must be finite"),
        ({"fold_angle": np.array([np.nan, 0.0])}, "fold_angle = nan: must be finite"),
        # text is not a length, even when it reads as a number; None is not NaN
        (
            {"fold_length": np.array(["8", "9"])},
            "fold_length = array(['8', '9'], dtype='<U1'): must be a number",
        ),
        (
            {"fold_length": np.array([8.0, None])},
            "fold_length = array([8.0, None], dtype=object): must be a number",
        ),
    ],
)
def test_invalid_array_designs_name_the_offending_value(change, message):
    with pytest.raises(lssa.InputError) as info:
        SleeveGeometry(**(_BASE | change))
    assert str(info.value) == message


def test_invalid_array_designs_name_the_first_bad_design_of_a_broadcast_grid():
    # R3i (2, 1) = [[20], [25]] against R2i (3,) = [30, 25, 26]: the pairs (R3i, R2i) that fail R3i < R2i
    # are (25, 25) at [1, 1] only; the message names that pair, read through the broadcast.
    walls = {
        "inner_wall_radius": np.array([[20.0], [25.0]]),
        "outer_wall_radius": np.array([30.0, 25.0, 26.0]),
    }
    with pytest.raises(lssa.InputError) as info:
        SleeveGeometry(**(_BASE | walls))
    assert (
        str(info.value)
        == f"inner_wall_radius = 25 mm: must be smaller than outer_wall_radius = 25 mm {_WALLS}"
    )
    # the first of several bad lengths, in C order: 0 before -1
    with pytest.raises(lssa.InputError, match=r"^fold_length = 0 mm: must be positive$"):
        SleeveGeometry(**(_BASE | {"fold_length": np.array([8.0, 0.0, -1.0])}))


def test_array_designs_at_the_valid_side_of_every_limit_are_accepted():
    # θ0 = 0 and 89.9°, R1i = 0 (a solid cap), n = 1, radii below 1 mm: every limit's valid side, as
    # arrays; the stroke n S (1 - sin θ0) by hand: 1 × 0.8 × (1 - 0) = 0.8 mm and
    # 2 × 0.8 × (1 - sin 89.9°) = 1.6 × 1.523e-6 = 2.437e-6 mm.
    g = SleeveGeometry(
        np.array([0.9, 0.9]),
        np.array([0.0, 0.5]),
        np.array([0.9, 0.9]),
        np.array([0.5, 0.5]),
        np.array([0.8, 0.8]),
        np.radians([0.0, 89.9]),
        np.array([1, 2]),
    )
    assert g.fold_walls.dtype == np.int64 and g.fold_walls.tolist() == [1, 2]
    # real numbers of any Python type are numbers: a Fraction array reads as the floats it holds
    from fractions import Fraction

    exact = SleeveGeometry(**(_BASE | {"fold_length": np.array([Fraction(15, 2), 8], dtype=object)}))
    assert exact.fold_length.dtype == float and exact.fold_length.tolist() == [7.5, 8.0]
    np.testing.assert_allclose(g.stroke, [0.8, 1.6 * (1 - math.cos(math.radians(0.1)))], rtol=1e-9)


def test_fold_cosine_over_an_extension_array_at_and_around_the_stroke():
    # θ0 = 0, S = 10 mm, n = 4: stroke 40 mm, sin θ = y / 40. By hand: y = 0 -> cos θ = 1; y = 20 ->
    # sqrt(1 - 0.25) = sqrt(0.75); y = 40 (the stroke) -> 0; y = 40 - 4e-11 -> sin θ = 1 - 1e-12,
    # cos θ = sqrt(2e-12 - 1e-24) = 1.41421e-6 (rtol 1e-3: y / 40 is rounded to 1e-16, 1e-4 of the
    # 1e-12 gap); y = 40.001 (sin θ = 1.000025) and y = -1 are outside the stroke -> NaN.
    from lssa.model.geometry import fold_cosine

    y = np.array([0.0, 20.0, 40.0, 40.0 - 4e-11, 40.001, -1.0])
    c = fold_cosine(y, 0.0, 10.0, 4)
    assert c[0] == 1.0 and c[2] == 0.0
    np.testing.assert_allclose(c[1], math.sqrt(0.75), rtol=1e-15)
    np.testing.assert_allclose(c[3], math.sqrt(2e-12), rtol=1e-3)
    assert np.isnan(c[4]) and np.isnan(c[5])


@pytest.mark.parametrize("as_arrays", ["extension", "designs"])
def test_fold_cosine_at_the_stroke_with_arrays_despite_rounding(as_arrays):
    # At y = n S (1 - sin θ0) the walls stand vertical: cos θ = 0. sin θ0 + y / (n S) rounds to
    # 1 + 2.2e-16 for (2°, n = 3, S = 7.3 mm) and (2.5°, 3, 3.3 mm): 1 - sin² θ is then -4.4e-16, which
    # must give 0 (not NaN, not the root of a negative number); to 1 - 1.1e-16 for (10°, 6, 8.068 mm):
    # cos θ = sqrt(2.2e-16) = 1.5e-8 (hence abs 2e-8). Just past the stroke (1e-6 mm) it is NaN.
    from lssa.model.geometry import fold_cosine, stroke

    theta0 = np.radians([2.0, 2.5, 10.0, 0.0])
    s = np.array([7.3, 3.3, 8.068, 8.068])
    n = np.array([3, 3, 6, 6])
    y = stroke(theta0, s, n)
    if as_arrays == "extension":  # one design at a time, the extension an array
        c = np.array([fold_cosine(np.array([y[i], y[i] + 1e-6]), theta0[i], s[i], n[i]) for i in range(4)])
    else:  # the designs an array, one extension each
        c = np.stack([fold_cosine(y, theta0, s, n), fold_cosine(y + 1e-6, theta0, s, n)], axis=1)
    np.testing.assert_allclose(c[:, 0], 0.0, atol=2e-8)
    assert c[0, 0] == 0.0 and c[1, 0] == 0.0  # the rounded-above-1 cases: exactly vertical
    assert np.isnan(c[:, 1]).all()
