"""lssa.design.spec: reading a design space, sampling it, the designs and their constraints."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

import lssa
from lssa.design import read_spec
from lssa.design.spec import LHS_BLOCK, fold_gap, fold_strain, outer_radius, wall_gap
from lssa.errors import InputError

MINIMAL = """
[space]
base = "paper"
stiffness = "fixed"

[vary]
"geometry.fold_angle" = { min = "15 deg", max = "35 deg" }

[operating]
pressure = "125 kPa"
"""


@pytest.fixture
def write(tmp_path):
    def write(text: str, name: str = "spec.toml"):
        path = tmp_path / name
        path.write_text(textwrap.dedent(text), encoding="utf-8")
        return path

    return write


EXAMPLE = lssa.__file__.rsplit("/src/", 1)[0] + "/examples/design-space.toml"


def test_example_reads_with_its_units():
    space = read_spec(EXAMPLE)
    assert space.names == (
        "geometry.outer_wall_radius",
        "geometry.fold_length",
        "geometry.fold_angle",
        "geometry.fold_walls",
        "fem.wall_thickness",
    )
    low, high = space.bounds
    # "15 deg" .. "40 deg" in rad; "0.3 mm" .. "0.8 mm"; 10 .. 20 fold walls
    assert low[2] == pytest.approx(math.radians(15)) and high[2] == pytest.approx(math.radians(40))
    assert (low[4], high[4]) == (0.3, 0.8) and (low[3], high[3]) == (10, 20)
    assert space.constraints.max_pressure == pytest.approx(0.2)  # "200 kPa" in MPa
    assert space.operating.force == 50.0 and space.operating.extension == 20.0
    assert space.stiffness == "fixed" and space.fixed["geometry.inner_wall_radius"] == 20.0


def test_sobol_rows_are_scipys_sequence_and_chunks_agree():
    from scipy.stats import qmc

    space = read_spec(EXAMPLE)
    whole = space.sample(64, "sobol", seed=3)
    u = qmc.Sobol(5, scramble=True, seed=3).random(64)
    low, high = space.bounds
    # continuous columns: low + u (high - low); the count: low + floor(u (high - low + 1))
    np.testing.assert_allclose(whole[:, 0], low[0] + u[:, 0] * (high[0] - low[0]), rtol=1e-15)
    np.testing.assert_array_equal(whole[:, 3], low[3] + np.floor(u[:, 3] * 11))
    parts = np.vstack([space.sample_rows(64, a, a + 16, method="sobol", seed=3) for a in range(0, 64, 16)])
    np.testing.assert_array_equal(parts, whole)


def test_lhs_stratifies_each_block_and_chunks_agree():
    space = read_spec(EXAMPLE)
    n = LHS_BLOCK + 1000
    whole = space.sample(n, "lhs", seed=2)
    low, high = space.bounds
    # a Latin hypercube: in each block, every continuous column has one point in each of its bins
    for lo, hi in ((0, LHS_BLOCK), (LHS_BLOCK, n)):
        u = (whole[lo:hi, 0] - low[0]) / (high[0] - low[0])
        assert np.array_equal(np.sort(np.floor(u * (hi - lo))), np.arange(hi - lo))
    part = space.sample_rows(n, LHS_BLOCK - 10, LHS_BLOCK + 10, method="lhs", seed=2)
    np.testing.assert_array_equal(part, whole[LHS_BLOCK - 10 : LHS_BLOCK + 10])


def test_grid_is_the_full_factorial(write):
    space = read_spec(
        write(
            """
            [space]
            method = "grid"
            [vary]
            "geometry.fold_angle" = { min = "10 deg", max = "30 deg", levels = 3 }
            "geometry.fold_walls" = { min = 4, max = 6 }
            [operating]
            pressure = "100 kPa"
            """
        )
    )
    x = space.sample()
    assert x.shape == (9, 2) and space.grid_size == 9
    # last parameter fastest: (10°, 4), (10°, 5), (10°, 6), (20°, 4) ...
    np.testing.assert_allclose(np.degrees(x[:4, 0]), [10, 10, 10, 20])
    np.testing.assert_array_equal(x[:4, 1], [4, 5, 6, 4])


def test_designs_take_links_fixed_values_and_the_base(write):
    space = read_spec(EXAMPLE)
    x = np.array([[26.0, 4.0, math.radians(30), 12, 0.5], [27.0, 5.0, math.radians(20), 18, 0.6]])
    d = space.designs(x)
    np.testing.assert_array_equal(d.column("geometry.cap_outer_radius"), [26.0, 27.0])  # linked to R2i
    np.testing.assert_array_equal(
        d.column("geometry.cap_inner_radius"), [20.0, 20.0]
    )  # linked to R3i (fixed)
    assert d.get("fem.fold_fillet") == 0.4  # [fixed] "fem.fold_fillet" = "0.4 mm"
    assert d.get("fem.cap_thickness") == lssa.units.parse(
        lssa.load_actuator("paper").fem["cap_thickness"], "length"
    )
    g = d.geometry()
    assert g.shape == (2,) and g.stroke[0] == pytest.approx(12 * 4.0 * (1 - 0.5))  # n S (1 - sin 30°)
    one = d.actuator(1)
    assert one.geometry.fold_walls == 18 and one.fem["wall_thickness"] == "0.6 mm"
    assert lssa.load_actuator  # the design file round-trips
    from lssa.io.design import design_toml

    path = write(design_toml(one), "one.toml")
    assert lssa.load_actuator(path).geometry == one.geometry


def test_an_invalid_geometry_is_flagged_not_raised(write):
    space = read_spec(
        write(
            """
            [vary]
            "geometry.inner_wall_radius" = { min = "20 mm", max = "30 mm" }
            [operating]
            pressure = "100 kPa"
            """
        )
    )
    # the paper's R2i = 25.35 mm: R3i = 26 mm puts the internal wall outside the external one
    d = space.designs(np.array([[21.0], [26.0]]))
    assert d.valid.tolist() == [True, False]
    f = space.feasible(d)
    assert f.ok.tolist() == [True, False] and np.isnan(f.values["outer_radius"][1])
    assert "1 have no valid geometry" in f.message


def test_constraint_values_by_hand():
    # outer radius: R2i + S cos θ0 = 25 + 4 cos 60° = 27 > R1o = 20; + t/2 = 0.25
    assert float(outer_radius(20.0, 25.0, 4.0, math.pi / 3, 0.5)) == pytest.approx(27.25, abs=1e-12)
    assert float(outer_radius(30.0, 25.0, 4.0, math.pi / 3, 0.5)) == pytest.approx(30.25, abs=1e-12)
    # walls g = 5 mm apart, S = 8, θ = 30°: g cos θ = 4.33 <= 8, parallel legs g sin θ = 2.5 apart
    assert float(wall_gap(25.0, 20.0, 8.0, math.pi / 6, 0.5)) == pytest.approx(2.0, abs=1e-12)
    # the paper design: g = 5.35, S = 4.33, θ0 = 25°: g cos θ0 = 4.849 > S, the apex distance
    # sqrt(4.33² - 2·5.35·4.33·cos 25° + 5.35²) = sqrt(18.7489 - 41.9901 + 28.6225) = sqrt(5.3813) = 2.3198
    assert float(wall_gap(25.35, 20.0, 4.33, math.radians(25))) == pytest.approx(2.3198, abs=1e-4)
    # one wall's parallel legs: S sin 2θ = 4.33 sin 50° = 3.3170; beyond 45°, S
    assert float(fold_gap(4.33, math.radians(25))) == pytest.approx(3.3170, abs=1e-4)
    assert float(fold_gap(4.33, math.radians(60), 0.5)) == pytest.approx(3.83, abs=1e-12)
    # fold strain: half opened (θ0 = 30°, θ = 60°) of t/(2ρ) = 0.5/(2·0.5) = 0.5 -> 0.25
    assert float(fold_strain(0.5, 0.5, math.pi / 6, math.pi / 3)) == pytest.approx(0.25, abs=1e-12)


def _polyline(r0, s, theta, n):
    """The centre line of a folded wall with sharp folds: n legs of length s, alternating out and in."""
    w, h = s * math.cos(theta), s * math.sin(theta)
    r = r0 + w * (np.arange(n + 1) % 2)
    return np.column_stack([r, h * np.arange(n + 1)])


def _distance(a, b):
    """Least distance between two polylines (points of one densely sampled against segments of the other)."""
    t = np.linspace(0.0, 1.0, 201)[:, None]
    dense = np.vstack([a[i] + t * (a[i + 1] - a[i]) for i in range(len(a) - 1)])
    p, q = b[:-1], b[1:]
    d = q - p
    u = np.clip(np.einsum("nmk,mk->nm", dense[:, None] - p[None], d) / np.einsum("mk,mk->m", d, d), 0, 1)
    return np.linalg.norm(dense[:, None] - (p[None] + u[..., None] * d[None]), axis=-1).min()


@pytest.mark.parametrize(
    "r2, r3, s, deg", [(25.35, 20.0, 4.33, 25.0), (25.0, 20.0, 8.068, 10.0), (30.0, 20.0, 4.0, 40.0)]
)
def test_wall_gap_is_the_polylines_distance(r2, r3, s, deg):
    # an independent computation: the two walls drawn as polylines and their distance measured.
    # The sampling of 201 points a leg bounds the error by the spacing (S/200 <= 0.04 mm) at most;
    # in practice the nearest point is a leg end or a foot on a densely sampled leg (1e-3 mm)
    theta = math.radians(deg)
    inner, outer = _polyline(r3, s, theta, 6), _polyline(r2, s, theta, 6)
    expected = min(_distance(inner, outer), _distance(outer, inner))
    assert float(wall_gap(r2, r3, s, theta)) == pytest.approx(expected, abs=2e-3)
    # a wall against itself: legs 0 and 2 are parallel (the gap of fold_gap)
    legs = _polyline(r3, s, theta, 3)
    assert float(fold_gap(s, theta)) == pytest.approx(_distance(legs[:2], legs[2:]), abs=2e-3)


def test_the_gaps_are_least_at_rest():
    # the docs' claim: both gaps grow as the folds open, so the value at rest is the minimum over the stroke
    rng = np.random.default_rng(0)
    r3 = 20.0
    r2 = r3 + rng.uniform(1.0, 8.0, 500)
    s = rng.uniform(2.0, 10.0, 500)
    theta0 = rng.uniform(0.05, 1.4, 500)
    opened = theta0[:, None] + (np.pi / 2 - theta0[:, None]) * np.linspace(0, 1, 200)
    rest = np.minimum(wall_gap(r2, r3, s, theta0), fold_gap(s, theta0))
    along = np.minimum(wall_gap(r2[:, None], r3, s[:, None], opened), fold_gap(s[:, None], opened))
    assert np.all(along.min(axis=1) >= rest - 1e-12)


def test_feasibility_margins_by_hand(write):
    space = read_spec(EXAMPLE)
    # R2i = 26, S = 4, θ0 = 30°, n = 12, t = 0.5 (ρ = 0.4 mm, fixed in the example)
    d = space.designs(np.array([[26.0, 4.0, math.radians(30), 12, 0.5]]))
    f = space.feasible(d)
    # envelope 26 + 4 cos 30° + 0.25 = 29.714 mm, limit 35 mm
    assert f.margins["max_outer_radius"][0] == pytest.approx(35 - (26 + 4 * math.cos(math.pi / 6) + 0.25))
    # g = 6, g cos 30° = 5.196 > S = 4: apex sqrt(16 - 48 cos 30° + 36) = 3.0996; fold legs 4 sin 60° = 3.4641
    assert f.values["wall_gap"][0] == pytest.approx(math.sqrt(52 - 48 * math.cos(math.pi / 6)) - 0.5)
    assert f.margins["min_wall_gap"][0] == pytest.approx(f.values["wall_gap"][0] - 0.2)
    # strain at the geometric stroke (walls straight): t/(2ρ) = 0.5/0.8 = 0.625 <= 0.8
    assert f.values["fold_strain"][0] == pytest.approx(0.625)
    assert f.margins["max_pressure"][0] == pytest.approx(0.2 - 0.125)
    assert f.margins["min_wall_thickness"][0] == pytest.approx(0.1)
    assert f.ok.tolist() == [True]
    # half way through the stroke (sin θ = 0.5 + 12/(12·4)... y = 12 mm: sin θ = 0.5 + 0.25 = 0.75)
    half = space.feasible(d, extension=[12.0])
    expected = 0.625 * (math.asin(0.75) - math.pi / 6) / (math.pi / 2 - math.pi / 6)
    assert half.values["fold_strain"][0] == pytest.approx(expected)
    thin = space.feasible(space.designs(np.array([[26.0, 4.0, math.radians(30), 12, 0.35]])))
    assert thin.ok.tolist() == [False] and "1 fail min_wall_thickness" in thin.message


def test_key_follows_the_spec(write):
    a = read_spec(write(MINIMAL, "a.toml")).key()
    assert a == read_spec(write(MINIMAL, "b.toml")).key()
    assert a != read_spec(write(MINIMAL.replace("35 deg", "36 deg"), "c.toml")).key()


@pytest.mark.parametrize(
    "change, message",
    [
        (("[operating]", "[operatin]"), "unknown table 'operatin'"),
        (('"geometry.fold_angle"', '"geometry.fold_angel"'), "[vary]: unknown key 'geometry.fold_angel'"),
        (('"15 deg"', '"15"'), "[vary] geometry.fold_angle.min: '15' has no unit"),
        (('"15 deg"', '"15 mm"'), "geometry.fold_angle.min: expected a angle"),
        (('"35 deg"', '"10 deg"'), "[vary] geometry.fold_angle: min = '15 deg' is not below max = '10 deg'"),
        (('"35 deg"', '"95 deg"'), "geometry.fold_angle.max: '95 deg': a fold angle must be in [0, 90) deg"),
        (('stiffness = "fixed"', 'stiffness = "fe"'), "[space]: stiffness = 'fe': the only choice is"),
        (('base = "paper"', 'base = "nosuch"'), "nosuch: no such design file"),
        (('pressure = "125 kPa"', 'pressure = "125 mm"'), "[operating] pressure: expected a pressure"),
        (('pressure = "125 kPa"', "points = 50"), "[operating]: missing key 'pressure'"),
    ],
)
def test_bad_specs_name_the_key_and_value(write, change, message):
    path = write(MINIMAL.replace(*change))
    with pytest.raises(InputError) as info:
        read_spec(path)
    assert message in str(info.value) and str(path) in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "extra, message",
    [
        ('[fixed]\n"geometry.fold_angle" = "20 deg"\n', "[fixed] geometry.fold_angle: is both varied"),
        ('[link]\n"geometry.cap_outer_radius" = "geometry.fold_walls"\n', "a count for a length"),
        ('[constraints]\nmax_pressure = "100 kPa"\n', "pressure = 125 kPa: above max_pressure = 100 kPa"),
        ('[constraints]\nmax_strain = "-1"\n', "max_strain: '-1': must be positive"),
        ('[constraints]\nmax_outer_radus = "30 mm"\n', "unknown key 'max_outer_radus'"),
    ],
)
def test_bad_tables_name_the_key_and_value(write, extra, message):
    with pytest.raises(InputError, match=None) as info:
        read_spec(write(MINIMAL + extra))
    assert message in str(info.value)


def test_grid_needs_levels_and_samples_need_their_shape(write):
    with pytest.raises(InputError, match=r"geometry.fold_angle: a grid needs levels"):
        read_spec(write(MINIMAL.replace('stiffness = "fixed"', 'method = "grid"')))
    space = read_spec(write(MINIMAL))
    with pytest.raises(InputError, match=r"expected \(n, 1\)"):
        space.designs(np.zeros((3, 2)))


def test_a_constraint_needs_its_values(write):
    base = write(
        """
        [geometry]
        cap_outer_radius = "25 mm"
        cap_inner_radius = "20 mm"
        outer_wall_radius = "25 mm"
        inner_wall_radius = "20 mm"
        fold_length = "4 mm"
        fold_angle = "25 deg"
        fold_walls = 10
        [stiffness]
        coefficients = [2.0, 0.0]
        """,
        "bare.toml",
    )
    spec = (
        MINIMAL.replace('base = "paper"', f'base = "{base.name}"')
        + '[constraints]\nmin_wall_thickness = "0.4 mm"\n'
    )
    with pytest.raises(InputError, match=r"min_wall_thickness needs fem.wall_thickness"):
        read_spec(write(spec))
