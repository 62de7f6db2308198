"""Fold kinematics and geometry validation (§2.4; the kinematics θ(y) is lssa's model)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import lssa
from lssa import SleeveGeometry, fold_angle_at, stroke


def test_stroke_hand_computed():
    # n S (1 - sin θ0) with n = 4, S = 10 mm, θ0 = 30°: 40 (1 - 0.5) = 20 mm exactly.
    assert float(stroke(math.radians(30), 10.0, 4)) == pytest.approx(20.0, rel=1e-12)


def test_inner_fold_reach_hand_computed():
    # R3i + S cos θ0 with R3i = 12 mm, S = 10 mm, θ0 = 60°: 12 + 10 × 0.5 = 17 mm exactly; for an
    # array of designs, one reach each (θ0 = 0: the folds lie flat, 12 + 10 = 22 mm)
    g = SleeveGeometry(
        cap_outer_radius=20.0,
        cap_inner_radius=12.0,
        outer_wall_radius=20.0,
        inner_wall_radius=12.0,
        fold_length=10.0,
        fold_angle=math.radians(60),
        fold_walls=4,
    )
    assert g.inner_fold_reach == pytest.approx(17.0, rel=1e-12)
    both = SleeveGeometry(
        cap_outer_radius=25.0,
        cap_inner_radius=12.0,
        outer_wall_radius=25.0,
        inner_wall_radius=12.0,
        fold_length=10.0,
        fold_angle=np.radians([60.0, 0.0]),
        fold_walls=4,
    )
    assert np.allclose(both.inner_fold_reach, [17.0, 22.0], rtol=1e-12)


def test_fold_angle_hand_computed():
    # sin θ = sin 30° + 10 / 40 = 0.75 -> θ = asin(0.75) = 48.590378°.
    theta = fold_angle_at(10.0, math.radians(30), 10.0, 4)
    assert math.degrees(float(theta)) == pytest.approx(48.590378, abs=1e-6)


def test_fold_angle_at_rest_and_at_stroke(simple):
    assert float(simple.fold_angle_at(0.0)) == 0.0
    assert float(simple.fold_angle_at(simple.stroke)) == pytest.approx(math.pi / 2)


def test_outside_the_stroke_is_nan(simple):
    theta = simple.fold_angle_at(np.array([-1.0, 0.0, 40.0, 40.5]))
    assert np.isnan(theta[0]) and np.isnan(theta[3])
    assert np.isfinite(theta[1:3]).all()


def test_the_stroke_is_not_set_from_fig5(paper):
    # Issue 25: the stroke is no longer set to Fig. 5's ≈ 40 mm end of travel (that made the
    # FE lock up at Fig. 5's last point). It follows from the fold count identified from Eq. 10
    # (n = 26) and the assumed S = 4.5 mm, θ0 = 25°: n S (1 - sin θ0) = 26 · 4.5 · 0.5773817 =
    # 67.5537 mm (sin 25° = 0.4226183, typed by hand).
    g = paper.geometry
    assert (g.fold_walls, g.fold_length) == (26, 4.5)
    assert g.stroke == pytest.approx(67.5537, abs=1e-4)


def test_the_paper_design_says_where_each_value_comes_from(paper):
    # Issue 25: every parameter's origin is one of Table 1, Eq. 10, Fig. 6 or assumed, none Fig. 5
    origin = dict(paper.metadata["origin"])
    assert set(origin.values()) <= {
        "Table 1",
        "Eq. 10",
        "Fig. 6",
        "assumed",
        "assumed (0.8 x wall_thickness)",
        "assumed (a 0.5 mm TPU web at every fold level)",
    }
    assert origin["outer_wall_radius"] == origin["cap_outer_radius"] == "Fig. 6"
    assert origin["fold_walls"] == origin["wall_thickness"] == "Eq. 10"
    assert not any("fig5" in str(v) for v in dict(paper.metadata["identified_from"]).values())


@given(
    y=st.floats(0, 1),
    theta0=st.floats(0, 1.5),
    length=st.floats(0.1, 50),
    walls=st.integers(1, 20),
)
def test_kinematics_invert(y, theta0, length, walls):
    # y = n S (sin θ - sin θ0) must give back the extension, anywhere in the stroke.
    extension = y * float(stroke(theta0, length, walls))
    theta = float(fold_angle_at(extension, theta0, length, walls))
    assert walls * length * (math.sin(theta) - math.sin(theta0)) == pytest.approx(
        extension, abs=1e-9 * length * walls
    )


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"cap_inner_radius": 30.0},
            "cap_inner_radius = 30 mm: must be smaller than cap_outer_radius = 25 mm",
        ),
        ({"cap_outer_radius": -1.0}, "cap_outer_radius = -1 mm: must be positive"),
        ({"fold_length": 0.0}, "fold_length = 0 mm: must be positive"),
        (
            {"inner_wall_radius": 26.0},
            "inner_wall_radius = 26 mm: must be smaller than outer_wall_radius = 25 mm (the internal wall lies inside the external one)",
        ),
        ({"fold_angle": math.radians(90)}, "fold_angle = 90 deg: must be in [0, 90) deg"),
        ({"fold_walls": 2.5}, "fold_walls = 2.5: must be a whole number >= 1"),
        ({"fold_walls": 0}, "fold_walls = 0: must be a whole number >= 1"),
        ({"fold_length": float("nan")}, "fold_length = nan: must be finite"),
        ({"fold_length": "8 mm"}, "fold_length = '8 mm': must be a number"),
    ],
)
def test_invalid_geometry_names_field_and_value(simple, change, message):
    values = {f: getattr(simple, f) for f in simple.__dataclass_fields__}
    with pytest.raises(lssa.InputError) as info:
        SleeveGeometry(**(values | change))
    assert str(info.value) == message


def test_boundaries_that_are_valid_are_accepted():
    # Each limit of __post_init__ on its valid side: small radii (< 1 mm), a solid cap (R1i = 0),
    # a fractional R1i, a steep fold (89.9°), one fold wall.
    g = SleeveGeometry(0.9, 0.0, 0.9, 0.5, 0.8, math.radians(89.9), 1)
    assert g.cap_inner_radius == 0.0 and g.fold_walls == 1
    assert SleeveGeometry(0.9, 0.5, 0.9, 0.5, 0.8, math.radians(60), 2).cap_inner_radius == 0.5


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"cap_inner_radius": 25.0},
            "cap_inner_radius = 25 mm: must be smaller than cap_outer_radius = 25 mm",
        ),
        (
            {"inner_wall_radius": 25.0},
            "inner_wall_radius = 25 mm: must be smaller than outer_wall_radius = 25 mm (the internal wall lies inside the external one)",
        ),
        ({"cap_inner_radius": -0.5}, "cap_inner_radius = -0.5 mm: must not be negative"),
        ({"outer_wall_radius": 0.0}, "outer_wall_radius = 0 mm: must be positive"),
        ({"inner_wall_radius": -2.0}, "inner_wall_radius = -2 mm: must be positive"),
        ({"fold_angle": -0.01}, "fold_angle = -0.572958 deg: must be in [0, 90) deg"),
        ({"fold_walls": True}, "fold_walls = True: must be a number"),
        ({"fold_length": float("inf")}, "fold_length = inf: must be finite"),
    ],
)
def test_invalid_geometry_at_the_limits(simple, change, message):
    values = {f: getattr(simple, f) for f in simple.__dataclass_fields__}
    with pytest.raises(lssa.InputError) as info:
        SleeveGeometry(**(values | change))
    assert str(info.value) == message


def test_fields_are_normalised_to_float_and_int():
    g = SleeveGeometry(25, 20, 25, 20, 8, 0, 5.0)
    assert type(g.fold_walls) is int and g.fold_walls == 5
    for name in (
        "cap_outer_radius",
        "cap_inner_radius",
        "outer_wall_radius",
        "inner_wall_radius",
        "fold_length",
        "fold_angle",
    ):
        assert type(getattr(g, name)) is float, name


@pytest.mark.parametrize(
    "theta0_deg, walls, length",
    [(0.0, 6, 8.068), (10.0, 6, 8.068), (2.0, 3, 7.3), (2.5, 3, 3.3), (45.0, 1, 8.0)],
)
def test_at_the_stroke_the_walls_are_vertical_despite_rounding(theta0_deg, walls, length):
    # sin θ0 + n S (1 - sin θ0) / (n S) rounds to 1 ± 1 ulp (2°, n = 3, S = 7.3 mm gives 1 + 2.2e-16):
    # θ must be π/2, not NaN and not the arcsin of a number above 1.
    theta0 = math.radians(theta0_deg)
    y = float(stroke(theta0, length, walls))
    assert float(fold_angle_at(y, theta0, length, walls)) == pytest.approx(math.pi / 2, abs=1e-7)


def test_far_outside_the_stroke_is_nan_without_a_warning():
    # y = -100 mm gives sin θ = -2.5: NaN, and no RuntimeWarning from arcsin.
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        theta = fold_angle_at(np.array([-100.0, 100.0]), 0.0, 8.0, 5)
    assert np.isnan(theta).all()


def test_extension_of_any_real_type_is_read_as_float():
    # A Fraction (or a Decimal) is a real number; sin θ = 20 / 40 = 0.5 -> 30°.
    from fractions import Fraction

    theta = fold_angle_at([Fraction(20)], 0.0, 10.0, 4)
    assert theta.dtype == float
    assert math.degrees(float(theta[0])) == pytest.approx(30.0, abs=1e-12)


def test_fields_given_as_other_numpy_number_types_are_one_design():
    # np.int16(5) and np.float16(8.5) (exact in half precision) are one number each: n = 5 stays a whole
    # number (an int), S = 8.5 mm stays 8.5 (not 8), and the stroke is n S (1 - sin 0) = 5 × 8.5 =
    # 42.5 mm exactly. A 0-d array is not a number of the design file's kind: refused.
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.float16(8.5), np.float16(0.0), np.int16(5))
    assert type(g.fold_walls) is int and g.fold_walls == 5
    assert type(g.fold_length) is float and g.fold_length == 8.5
    assert g.shape == () and g.stroke == 42.5
    with pytest.raises(lssa.InputError, match=r"^fold_walls = 2\.5: must be a whole number >= 1$"):
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, np.float16(2.5))
    with pytest.raises(lssa.InputError, match=r"^fold_length = nan: must be finite$"):
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.float16("nan"), 0.0, 5)
    with pytest.raises(lssa.InputError, match=r"^fold_length = array\(8\.5\): must be a number$"):
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array(8.5), 0.0, 5)


@pytest.mark.parametrize(
    "value, shown",
    [
        (1j, "1j"),  # a complex length has no place on a drawing
        ([[8.0, 9.0], [8.0]], "[[8.0, 9.0], [8.0]]"),  # ragged: no array of designs
        (np.array([8, 9], dtype="m8[s]"), "array([8, 9], dtype='timedelta64[s]')"),  # a duration
        (np.array(["2026-12-24"], dtype="M8[D]"), "array(['2026-12-24'], dtype='datetime64[D]')"),  # a date
    ],
)
def test_values_that_are_not_lengths_are_refused(value, shown):
    with pytest.raises(lssa.InputError) as info:
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, value, 0.0, 5)
    assert str(info.value) == f"fold_length = {shown}: must be a number"


def test_arrays_that_do_not_broadcast_are_named_with_their_shapes():
    with pytest.raises(lssa.InputError) as info:
        SleeveGeometry(np.full(3, 25.0), 20.0, 25.0, 20.0, np.full(2, 8.0), 0.0, 5)
    assert str(info.value) == (
        "the geometry's arrays do not broadcast together: cap_outer_radius (3,), fold_length (2,)"
    )


def test_a_single_design_cannot_be_indexed():
    with pytest.raises(TypeError) as info:
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)[0]
    assert str(info.value) == "a single SleeveGeometry cannot be indexed"


def test_hash_follows_equality_by_value():
    # θ0 = -0.0 is θ0 = 0 (they compare equal), so the designs are equal and must hash alike (as one
    # design and as arrays); designs that differ in a value, or in shape only, hash differently
    # (distinct keys of a cache).
    g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)
    assert SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, -0.0, 5) == g
    assert hash(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, -0.0, 5)) == hash(g)
    a = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, np.array([0.0, 0.1]), 5)
    b = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, np.array([-0.0, 0.1]), 5)
    assert a == b and hash(a) == hash(b)
    assert hash(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.5, 0.0, 5)) != hash(g)
    assert hash(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 6)) != hash(g)
    assert hash(SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, np.array([0.0, 0.2]), 5)) != hash(a)
    assert hash(a.expand_dims()) != hash(a) and hash(a.expand_dims(0)) != hash(a.expand_dims())


def test_fold_cosine_of_an_extension_of_any_real_type():
    # y = 20 mm as a Fraction, and as an int: sin θ = 20 / 40 = 0.5 -> cos θ = sqrt(0.75), a float
    # (the extension is read as float, as in fold_angle_at)
    from fractions import Fraction

    from lssa.model.geometry import fold_cosine

    for y in ([Fraction(20)], np.array([20]), Fraction(20), 20):
        c = fold_cosine(y, 0.0, 10.0, 4)
        assert np.asarray(c).dtype == float
        np.testing.assert_allclose(c, math.sqrt(0.75), rtol=1e-15)


@pytest.mark.parametrize("flag", [True, np.True_])
def test_a_boolean_inside_an_object_array_is_not_a_count(flag):
    from fractions import Fraction

    with pytest.raises(lssa.InputError, match="^fold_walls = array.*: must be a number$"):
        SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, np.array([Fraction(5), flag], dtype=object))
