"""Projected areas and the force balance (Eqs 2-8, 13-14), against hand-computed numbers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import lssa
from conftest import earlier_paper
from lssa import PAPER_EQ10, cap_area, inner_wall_area, net_force, outer_wall_area, pressure_area


def test_cap_area_eq6():
    # π (25² - 20²) = 225 π = 706.858347 mm²
    assert float(cap_area(25.0, 20.0)) == pytest.approx(225 * math.pi, rel=1e-14)


def test_wall_areas_eq7_eq8():
    # Eq. 7: π (30 + 8 cos 60°)² - π 30² = π (34² - 30²) = 256 π
    assert float(outer_wall_area(30.0, 8.0, math.radians(60))) == pytest.approx(256 * math.pi, rel=1e-12)
    # Eq. 8: π (20 + 8 cos 60°)² - π 20² = π (24² - 20²) = 176 π
    assert float(inner_wall_area(20.0, 8.0, math.radians(60))) == pytest.approx(176 * math.pi, rel=1e-12)


def test_net_force_eq14_hand_computed(simple):
    # θ0 = 0, n S = 40: at y = 20 mm sin θ = 0.5, cos θ = √3/2.
    # A = 225 π + 2π · 8 · (√3/2) · 5 = 225 π + 40√3 π = 294.28203 π = 924.5143 mm²
    # FK(20) = 3.31848 + 5.146 + 41.578 - 0.2246 = 49.81788 N
    # Fy = 0.125 · 924.5143 - 49.81788 = 65.74641 N
    area = 225 * math.pi + 40 * math.sqrt(3) * math.pi
    fk = 4.1481e-4 * 8000 + 1.2865e-2 * 400 + 2.0789 * 20 - 0.2246
    assert float(pressure_area(20.0, simple)) == pytest.approx(area, rel=1e-12)
    assert float(net_force(0.125, 20.0, simple, PAPER_EQ10)) == pytest.approx(0.125 * area - fk, rel=1e-12)


def test_components_add_up_eq2(simple):
    result = lssa.force_response(
        np.array([0.05, 0.125, 0.2])[:, None], np.linspace(0, 40, 9), simple, PAPER_EQ10
    )
    total = result.cap_force + result.outer_wall_force - result.inner_wall_force - result.stiffness_force
    np.testing.assert_allclose(total, result.force, rtol=1e-12, atol=1e-12)
    assert result.force.shape == (3, 9)


def test_identification_reproduces_its_own_target_the_160_N_blocked_force_of_fig6(paper):
    # Circular by construction: paper.toml sets R1o = R2i so that the blocked force at 200 kPa is
    # the ≈ 160 N of Fig. 6 with no load (issue 25: it was Fig. 5's 112 N at 125 kPa, so that
    # Fig. 5's y = 0 point was fitted). This only checks that the identification was carried out;
    # ±0.05 N covers the rounding of R2i to 0.1 µm (0.2 MPa · 2π 29 mm · 5e-5 mm = 0.002 N).
    assert float(paper.blocked_force(0.2).force) == pytest.approx(160.0, abs=0.05)
    # Fig. 5's y = 0 point is then predicted: P A(0) - FK(0) = 0.125 · 798.877 + 0.2246 = 100.08 N
    # (A(0) = (160 - 0.2246) / 0.2 by hand), against the paper's ≈ 112 N
    assert float(paper.blocked_force(0.125).force) == pytest.approx(100.0845, abs=0.01)


def _paper_force_by_hand(pressure, y):
    """Eqs 6-8, 10, 14 for the earlier paper geometry (conftest.earlier_paper), typed independently of lssa."""
    r1o, r1i, r2i, r3i, s, theta0, n = 24.600, 20.0, 25.0, 20.0, 8.068, math.radians(10), 6
    sin_theta = math.sin(theta0) + y / (n * s)
    cos_theta = math.sqrt(1.0 - sin_theta**2)
    a1 = math.pi * (r1o**2 - r1i**2)
    a2 = math.pi * (r2i + s * cos_theta) ** 2 - math.pi * r2i**2
    a3 = math.pi * (r3i + s * cos_theta) ** 2 - math.pi * r3i**2
    fk = 4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
    return pressure * (a1 + a2 - a3) - fk


@pytest.mark.parametrize(
    "y, by_hand",
    [
        # y = 10: sin θ = 0.173648 + 10/48.408 = 0.380226, cos θ = 0.924894;
        # A1 = π (24.6² - 20²) = 644.53, A2 - A3 = 2π 8.068 · 0.924894 · 5 = 234.42 -> 878.95 mm²;
        # FK = 0.41481 + 1.2865 + 20.789 - 0.2246 = 22.266 N -> Fy = 109.87 - 22.27 = 87.60 N
        (10.0, 87.60),
        # y = 20: sin θ = 0.586804, cos θ = 0.809708 -> A = 644.53 + 205.23 = 849.76 mm²;
        # FK = 3.31848 + 5.146 + 41.578 - 0.2246 = 49.818 N -> Fy = 106.22 - 49.82 = 56.40 N
        (20.0, 56.40),
        # y = 30: sin θ = 0.793382, cos θ = 0.608724 -> A = 644.53 + 154.29 = 798.82 mm²;
        # FK = 11.19987 + 11.5785 + 62.367 - 0.2246 = 84.921 N -> Fy = 99.85 - 84.92 = 14.93 N
        (30.0, 14.93),
    ],
)
def test_earlier_paper_design_away_from_its_fitted_point_by_hand(earlier, y, by_hand):
    paper = earlier
    # Independent of the identification: only y = 0 (112 N) and the 40 mm stroke were used to set
    # the geometry; the forces at 10-30 mm follow from Eqs 6-8, 10, 14 by hand (±0.02 N: the
    # hand values are rounded to 0.01 N) and the helper above, typed independently.
    assert float(paper.force(0.125, y).force) == pytest.approx(by_hand, abs=0.02)
    assert float(paper.force(0.125, y).force) == pytest.approx(_paper_force_by_hand(0.125, y), rel=1e-12)
    # Fig. 5 measured 72, 41 and 19 N there: the model is 15 N above at 10-20 mm (DESIGN.md: no
    # shrinking area can follow the data); this is a finding the report shows, not a tolerance.
    measured = {10.0: 72.0, 20.0: 41.0, 30.0: 19.0}[y]
    assert abs(by_hand - measured) < 16.0


def test_components_hand_computed(simple):
    # simple: θ0 = 0, n S = 40, R1o 25, R1i 20, R2i 25, R3i 20, S 8. At y = 20 mm, cos θ = √3/2:
    # F1 = P · 225 π; F2 = P π ((25 + 4√3)² - 625); F3 = P π ((20 + 4√3)² - 400); FK(20) = 49.81788 N.
    result = lssa.force_response(np.array([[0.1], [0.2]]), np.array([0.0, 20.0]), simple, PAPER_EQ10)
    c = 4 * math.sqrt(3)
    p = np.array([[0.1], [0.2]])
    np.testing.assert_allclose(result.cap_force, p * 225 * math.pi * np.ones(2), rtol=1e-12)
    np.testing.assert_allclose(
        result.outer_wall_force[:, 1], p[:, 0] * math.pi * ((25 + c) ** 2 - 625), rtol=1e-12
    )
    np.testing.assert_allclose(
        result.inner_wall_force[:, 1], p[:, 0] * math.pi * ((20 + c) ** 2 - 400), rtol=1e-12
    )
    # at y = 0 (θ = 0): F2 = P π (33² - 25²) = 464 π P, F3 = P π (28² - 20²) = 384 π P
    np.testing.assert_allclose(result.outer_wall_force[:, 0], p[:, 0] * 464 * math.pi, rtol=1e-12)
    np.testing.assert_allclose(result.inner_wall_force[:, 0], p[:, 0] * 384 * math.pi, rtol=1e-12)
    np.testing.assert_allclose(result.stiffness_force, [[-0.2246, 49.81788]] * 2, atol=1e-9)
    np.testing.assert_allclose(result.fold_angle, [0.0, math.pi / 6], atol=1e-12)
    np.testing.assert_allclose(
        result.pressure_area,
        [225 * math.pi + 80 * math.pi, 225 * math.pi + 40 * math.sqrt(3) * math.pi],
        rtol=1e-12,
    )
    # dV/dy at θ = 30°: 225 π + π S gap cos 60° / cos 30° = 225 π + 40 π · 0.5 / (√3/2)
    np.testing.assert_allclose(
        result.virtual_work_area,
        [265 * math.pi, 225 * math.pi + 40 * math.pi * 0.5 / (math.sqrt(3) / 2)],
        rtol=1e-12,
    )


def test_force_grid_1000_by_1000(paper):
    p = np.linspace(0, 0.2, 1000)[:, None]
    y = np.linspace(0, 40, 1000)[None, :]
    assert paper.force(p, y).force.shape == (1000, 1000)


def test_beyond_stroke_is_nan(paper):
    result = paper.force(0.125, np.array([0.0, paper.geometry.stroke + 1.0]))
    assert np.isfinite(result.force[0]) and np.isnan(result.force[1])
    assert np.isnan(result.cap_force[1]) and np.isnan(result.outer_wall_force[1])


def test_to_frame_has_unit_headers(paper):
    frame = paper.force([0.1, 0.125], 0.0).to_frame()
    assert list(frame.columns[:7]) == [
        "pressure [kPa]",
        "extension [mm]",
        "force [N]",
        "cap_force [N]",
        "outer_wall_force [N]",
        "inner_wall_force [N]",
        "stiffness_force [N]",
    ]
    assert frame["pressure [kPa]"].tolist() == pytest.approx([100.0, 125.0])


def test_virtual_work_area_matches_finite_difference_of_volume(paper):
    # dV/dy is derived analytically in the docstring; a central difference of V must agree.
    y = np.linspace(0.5, 38.0, 40)
    h = 1e-4
    numeric = (lssa.chamber_volume(y + h, paper.geometry) - lssa.chamber_volume(y - h, paper.geometry)) / (
        2 * h
    )
    np.testing.assert_allclose(lssa.virtual_work_area(y, paper.geometry), numeric, rtol=1e-7)


def test_virtual_work_area_hand_computed(simple):
    # At θ = 0: dV/dy = A1 + π S (R2i - R3i) = 225 π + 40 π = 265 π.
    assert float(lssa.virtual_work_area(0.0, simple)) == pytest.approx(265 * math.pi, rel=1e-12)


PAPER = lssa.load_actuator("paper")
EARLIER = earlier_paper()
lengths = st.floats(1.0, 100.0)


@given(r3=lengths, gap=st.floats(0.1, 50), s=st.floats(0.1, 50), theta=st.floats(0, math.pi / 2))
def test_wall_area_difference(r3, gap, s, theta):
    # A2 - A3 = 2π S cos θ (R2i - R3i) for R2i = R3i + gap (issue 2, property).
    r2 = r3 + gap
    difference = outer_wall_area(r2, s, theta) - inner_wall_area(r3, s, theta)
    assert float(difference) == pytest.approx(
        2 * math.pi * s * math.cos(theta) * gap, rel=1e-9, abs=1e-9 * r2 * s
    )


@given(p=st.floats(0, 0.5), y=st.floats(0, 40))
def test_force_is_linear_in_pressure_with_the_hand_area_as_slope(p, y):
    # At a fixed extension Fy(P) = P A(y) - FK(y): the slope (Fy(P) - Fy(0)) / P is the projected
    # area, typed here independently (Eqs 6-8), and Fy(0) = -FK(y) of Eq. 10.
    g, k = EARLIER.geometry, EARLIER.stiffness
    expected = _paper_force_by_hand(p, y)
    assert float(net_force(p, y, g, k)) == pytest.approx(expected, rel=1e-9, abs=1e-9)
    assert float(net_force(0.0, y, g, k)) == pytest.approx(
        -(4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246), rel=1e-9, abs=1e-12
    )


geometries = st.builds(
    lambda r3, gap, cap_gap, s, theta0, n: lssa.SleeveGeometry(
        r3 + gap + cap_gap, r3, r3 + gap, r3, s, theta0, n
    ),
    r3=st.floats(0.5, 60),
    gap=st.floats(0.1, 20),
    cap_gap=st.floats(-0.05, 5),
    s=st.floats(0.5, 20),
    theta0=st.floats(0, 1.4),
    n=st.integers(1, 10),
)


@given(g=geometries, u=st.lists(st.floats(0, 1), min_size=2, max_size=8))
def test_areas_are_not_negative_and_the_projected_area_does_not_grow(g, u):
    # Over the stroke, θ rises from θ0 to 90°: A1 stays, A2 and A3 shrink to 0, A2 - A3 >= 0.
    y = np.sort(np.asarray(u)) * g.stroke
    theta = g.fold_angle_at(y)
    a2 = outer_wall_area(g.outer_wall_radius, g.fold_length, theta)
    a3 = inner_wall_area(g.inner_wall_radius, g.fold_length, theta)
    assert float(cap_area(g.cap_outer_radius, g.cap_inner_radius)) >= 0
    assert (a2 >= -1e-9).all() and (a3 >= -1e-9).all() and (a2 - a3 >= -1e-9).all()
    area = pressure_area(y, g)
    assert (np.diff(area) <= 1e-9 * area[0]).all()
    assert (np.diff(a2) <= 1e-9 * (1 + a2[0])).all() and (np.diff(a3) <= 1e-9 * (1 + a3[0])).all()


@given(g=geometries, u=st.floats(0.02, 0.9))
def test_virtual_work_area_is_the_derivative_of_the_volume(g, u):
    # dV/dy (analytic) against a central difference of V (truncation ~ h² times the third
    # derivative; h = 1e-5 of the stroke keeps it and the rounding below 1e-5 of the area).
    y, h = u * g.stroke, 1e-5 * g.stroke
    numeric = (lssa.chamber_volume(y + h, g) - lssa.chamber_volume(y - h, g)) / (2 * h)
    scale = math.pi * (g.outer_wall_radius**2 - g.inner_wall_radius**2) + math.pi * g.fold_length * (
        g.outer_wall_radius - g.inner_wall_radius
    )
    assert float(lssa.virtual_work_area(y, g)) == pytest.approx(float(numeric), abs=1e-5 * scale)


def test_chamber_volume_hand_computed(simple):
    # V = n S sin θ [π (R2i² - R3i²) + π S cos θ (R2i - R3i)]; y = 20 mm: sin θ = 1/2, cos θ = √3/2:
    # V = 5 · 8 · 0.5 · [225 π + π · 8 · (√3/2) · 5] = 20 π (225 + 20√3); at rest (θ = 0) V = 0.
    assert float(lssa.chamber_volume(20.0, simple)) == pytest.approx(
        20 * math.pi * (225 + 20 * math.sqrt(3)), rel=1e-12
    )
    assert float(lssa.chamber_volume(0.0, simple)) == 0.0
    assert np.isnan(lssa.chamber_volume(40.5, simple))


def test_virtual_work_area_at_the_stroke_is_minus_infinity_without_a_warning(simple):
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        value = float(lssa.virtual_work_area(simple.stroke, simple))
    # cos 90° is 6e-17 in floating point, so the value is huge and negative rather than exactly -inf.
    assert value < -1e15


def test_virtual_work_area_uses_the_chamber_not_the_cap():
    # The chamber between the walls has cross-section π (25² - 20²) = 225 π whatever the cap:
    # with a narrower cap (R1o 24, R1i 21) dV/dy at θ = 0 is still 225 π + π S (R2i - R3i) = 265 π.
    g = lssa.SleeveGeometry(24.0, 21.0, 25.0, 20.0, 8.0, 0.0, 5)
    assert float(lssa.virtual_work_area(0.0, g)) == pytest.approx(265 * math.pi, rel=1e-12)
    assert float(lssa.pressure_area(0.0, g)) == pytest.approx((24**2 - 21**2 + 80) * math.pi, rel=1e-12)


def test_plot_draws_one_line_per_pressure_with_its_data(simple):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    result = lssa.force_response(np.array([[0.2], [0.1]]), np.array([0.0, 20.0]), simple, PAPER_EQ10)
    fig, ax = plt.subplots()
    assert result.plot(ax=ax) is ax
    lines = [line for line in ax.get_lines() if line.get_label() in ("100 kPa", "200 kPa")]
    # sorted by pressure; the data are the force grid (row 1 is 0.1 MPa)
    assert [line.get_label() for line in lines] == ["100 kPa", "200 kPa"]
    np.testing.assert_allclose(lines[0].get_xdata(), [0.0, 20.0])
    np.testing.assert_allclose(lines[0].get_ydata(), result.force[1])
    np.testing.assert_allclose(lines[1].get_ydata(), result.force[0])
    zero = [line for line in ax.get_lines() if line not in lines]
    assert len(zero) == 1 and list(zero[0].get_ydata()) == [0.0, 0.0]
    assert ax.get_xlabel() == "extension y [mm]" and ax.get_ylabel() == "net force $F_y$ [N]"
    assert ax.get_legend().get_title().get_text() == "pressure"
    plt.close(fig)
    new = result.plot()
    assert new.figure is not fig and len(new.get_lines()) == 3
    plt.close(new.figure)


def test_plot_style_and_a_new_figure_size(simple):
    # The figure made when no axes are given is 6 x 4 in; the zero line is grey, 0.8 pt.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = lssa.force_response(0.1, np.array([0.0, 20.0]), simple, PAPER_EQ10).plot()
    assert tuple(ax.figure.get_size_inches()) == (6.0, 4.0)
    zero = [line for line in ax.get_lines() if line.get_label() != "100 kPa"][0]
    assert zero.get_color() == "0.6" and zero.get_linewidth() == 0.8
    plt.close(ax.figure)


def test_to_frame_area_columns_hand_computed(simple):
    # pressure_area at y = 0, 20 mm: 305 π and 225 π + 40√3 π; virtual work: 265 π and
    # 225 π + 40 π · cos 60° / cos 30° (see test_components_hand_computed).
    frame = lssa.force_response([0.1], [0.0, 20.0], simple, PAPER_EQ10).to_frame()
    np.testing.assert_allclose(
        frame["pressure_area [mm^2]"], [305 * math.pi, (225 + 40 * math.sqrt(3)) * math.pi], rtol=1e-12
    )
    np.testing.assert_allclose(
        frame["virtual_work_area [mm^2]"],
        [265 * math.pi, 225 * math.pi + 40 * math.pi / math.sqrt(3)],
        rtol=1e-12,
    )
    assert list(frame.columns[7:]) == ["pressure_area [mm^2]", "virtual_work_area [mm^2]"]


def test_inputs_of_any_real_type_are_read_as_float_arrays(simple):
    from fractions import Fraction

    result = lssa.force_response([Fraction(1, 10)], [Fraction(20)], simple, PAPER_EQ10)
    assert isinstance(result.pressure, np.ndarray) and result.pressure.dtype == float
    assert isinstance(result.extension, np.ndarray) and result.extension.dtype == float
    # Fy = 0.1 (225 + 40√3) π - 49.81788 N
    expected = 0.1 * (225 + 40 * math.sqrt(3)) * math.pi - 49.81788
    force = net_force(0.1, [Fraction(20)], simple, PAPER_EQ10)
    assert force.dtype == float and float(force[0]) == pytest.approx(expected, rel=1e-12)
    assert float(result.force[0]) == pytest.approx(expected, rel=1e-12)


# --- large grids, computed by net_force in blocks of rows (issue 13: the blocks' bounds, the
# rows of each input that vary along the first axis, the shape of the result) ---


def _force_by_hand(p, y, r1o, r1i, r2i, r3i, s, theta0, n):
    """Eqs 6-8, 10, 14 typed again, elementwise with numpy (independent of lssa's code paths):
    sin θ = sin θ0 + y / (n S), A = π (R1o² - R1i²) + 2π S cos θ (R2i - R3i), NaN outside [0, stroke]."""
    sin = np.sin(theta0) + y / (n * s)
    with np.errstate(invalid="ignore"):
        cos = np.where((y >= 0) & (sin <= 1.0), np.sqrt(np.clip(1.0 - sin**2, 0.0, None)), np.nan)
    area = math.pi * (r1o**2 - r1i**2) + 2 * math.pi * s * cos * (r2i - r3i)
    fk = 4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
    return p * area - fk


def _designs(k, seed=1):
    rng = np.random.default_rng(seed)
    r1o, r2i = rng.uniform(22, 28, k), rng.uniform(24, 28, k)
    return dict(
        r1o=r1o,
        r1i=r1o - rng.uniform(2, 6, k),
        r2i=r2i,
        r3i=r2i - rng.uniform(3, 7, k),
        s=rng.uniform(6, 10, k),
        theta0=rng.uniform(0, 0.3, k),
        n=rng.integers(4, 7, k),
    )


@pytest.mark.parametrize("extension_per_design", [False, True])
def test_large_grid_of_designs_by_hand(extension_per_design):
    # 3000 designs x 50 extensions = 150 000 points > 2**16: three blocks of 1310 rows, the last
    # one short (3000 = 2·1310 + 380). Every point against the hand formula above (rtol 1e-12:
    # only rounding separates the two; NaN beyond each design's stroke in both).
    k = 3000
    d = _designs(k)
    g = lssa.SleeveGeometry(*(d[name][:, None] for name in ("r1o", "r1i", "r2i", "r3i", "s", "theta0", "n")))
    rng = np.random.default_rng(2)
    y = rng.uniform(-1, 45, (k, 50)) if extension_per_design else np.linspace(0, 45, 50)  # 1-D: broadcast
    p = rng.uniform(0, 0.2, (k, 1))
    expected = _force_by_hand(
        p, y, *(d[name][:, None] for name in ("r1o", "r1i", "r2i", "r3i", "s", "theta0", "n"))
    )
    f = net_force(p, y, g, PAPER_EQ10)
    assert f.shape == (k, 50) and f.dtype == float
    assert np.isnan(expected).any() and np.isfinite(expected).any()
    np.testing.assert_allclose(f, expected, rtol=1e-12, atol=1e-9, equal_nan=True)


@pytest.mark.parametrize(
    "p_shape, g_shape, y_size",
    [
        # each input supplies an axis the other two do not have; the grid is above 2**16 points
        # whichever two of them alone would give (which is what decides the blocks)
        ((3, 1, 1), (2, 1), 40000),  # pressure adds the first axis: (3, 2, 40000)
        ((2, 1, 1), (40000, 1), 3),  # extension adds the last axis: (2, 40000, 3)
        ((2, 1), (3, 1, 1), 40000),  # the designs add the first axis: (3, 2, 40000)
    ],
)
def test_large_grid_shape_from_every_input_by_hand(p_shape, g_shape, y_size):
    k = math.prod(g_shape)
    d = {name: v.reshape(g_shape) for name, v in _designs(k, seed=3).items()}
    g = lssa.SleeveGeometry(*(d[name] for name in ("r1o", "r1i", "r2i", "r3i", "s", "theta0", "n")))
    p = np.linspace(0.05, 0.2, math.prod(p_shape)).reshape(p_shape)
    y = np.linspace(
        0.0, 15.0, y_size
    )  # inside every stroke: n S (1 - sin θ0) >= 4 · 6 · (1 - sin 0.3) = 16.9 mm
    expected = _force_by_hand(p, y, *(d[name] for name in ("r1o", "r1i", "r2i", "r3i", "s", "theta0", "n")))
    f = net_force(p, y, g, PAPER_EQ10)
    assert f.shape == np.broadcast_shapes(p_shape, g_shape, (y_size,)) == expected.shape
    np.testing.assert_allclose(f, expected, rtol=1e-12, atol=1e-9)


def test_large_grid_of_two_rows_and_a_long_vector_by_hand(simple):
    # Two pressures x 40 000 extensions (80 000 > 2**16 points: one row per block) and one long
    # vector of 70 000 extensions (blocks of 2**16 along its only axis), on the simple sleeve:
    # Fy = P π (225 + 80 cos θ) - FK(y) with sin θ = y / 40.
    y = np.linspace(0.0, 40.0, 40000)
    p = np.array([[0.1], [0.2]])
    cos = np.sqrt(np.clip(1 - (y / 40) ** 2, 0, None))
    fk = 4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
    np.testing.assert_allclose(
        net_force(p, y, simple, PAPER_EQ10), p * math.pi * (225 + 80 * cos) - fk, rtol=1e-12, atol=1e-9
    )
    y = np.linspace(0.0, 40.0, 70000)
    cos = np.sqrt(np.clip(1 - (y / 40) ** 2, 0, None))
    fk = 4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
    f = net_force(0.125, y, simple, PAPER_EQ10)
    assert f.shape == (70000,)
    np.testing.assert_allclose(f, 0.125 * math.pi * (225 + 80 * cos) - fk, rtol=1e-12, atol=1e-9)


def test_an_empty_grid_gives_an_empty_result(simple):
    # No extension asked for: a (2, 0) grid, no error.
    assert net_force(np.array([[0.1], [0.2]]), np.array([]), simple, PAPER_EQ10).shape == (2, 0)
    assert net_force(np.array([]), 10.0, simple, PAPER_EQ10).shape == (0,)


def test_net_force_reads_a_pressure_of_any_real_type_as_float(simple):
    from fractions import Fraction

    # Fy(0.1 MPa, 20 mm) = 0.1 (225 + 40√3) π - 49.81788 N (test_net_force_eq14_hand_computed)
    force = net_force([Fraction(1, 10)], 20.0, simple, PAPER_EQ10)
    assert force.dtype == float
    assert float(force[0]) == pytest.approx(0.1 * (225 + 40 * math.sqrt(3)) * math.pi - 49.81788, rel=1e-12)


def test_frame_of_designs_has_their_fields_with_units(simple):
    # Two designs (S = 7 and 8 mm, θ0 = 0 and 10°) at two extensions: 4 rows, the fields
    # repeated along the extensions, θ0 in degrees, n without a unit.
    g = lssa.SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([[7.0], [8.0]]), np.radians([[0.0], [10.0]]), 5)
    frame = lssa.force_response(0.1, [0.0, 5.0], g, PAPER_EQ10).to_frame()
    assert list(frame.columns[9:]) == [
        "cap_outer_radius [mm]",
        "cap_inner_radius [mm]",
        "outer_wall_radius [mm]",
        "inner_wall_radius [mm]",
        "fold_length [mm]",
        "fold_angle [deg]",
        "fold_walls [-]",
    ]
    assert frame["fold_length [mm]"].tolist() == [7.0, 7.0, 8.0, 8.0]
    assert frame["fold_angle [deg]"].tolist() == pytest.approx([0.0, 0.0, 10.0, 10.0], abs=1e-12)
    assert frame["fold_walls [-]"].tolist() == [5] * 4
    assert (
        frame["cap_outer_radius [mm]"].tolist() == [25.0] * 4
        and frame["inner_wall_radius [mm]"].tolist() == [20.0] * 4
    )
    # y = 0, S = 7, θ0 = 0: A = 225 π + 2π · 7 · 5 = 295 π
    assert frame["pressure_area [mm^2]"][0] == pytest.approx(295 * math.pi, rel=1e-12)
