"""The tie-restraining layers: settings and their errors, the linked pairs, the springs, by hand."""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from lssa import InputError, SleeveGeometry
from lssa.fem.ties import NO_TIES, TieSettings, TieSprings, tie_pairs, tie_settings

# --- settings ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "changes, message",
    [
        ({"levels": "some"}, "levels = 'some': must be one of all, outer, inner, none"),
        ({"representation": "webs"}, "representation = 'webs': must be 'springs' or 'web'"),
        ({"thickness": 0.0}, "thickness = 0.0: must be a positive length"),
        ({"thickness": -0.5}, "thickness = -0.5: must be a positive length"),
        ({"width": math.inf}, "width = inf: must be a positive length"),
        ({"width": math.nan}, "width = nan: must be a positive length"),
        ({"width": True}, "width = True: must be a positive length"),
        ({"thickness": "0.5 mm"}, "thickness = '0.5 mm': must be a positive length"),
        ({"count": 0}, "count = 0: must be a whole number >= 1"),
        ({"count": 2.0}, "count = 2.0: must be a whole number >= 1"),
        ({"count": True}, "count = True: must be a whole number >= 1"),
        ({"stiffness": -1.0}, "stiffness = -1.0 N/mm: must be a non-negative number"),
        ({"stiffness": math.inf}, "stiffness = inf N/mm: must be a non-negative number"),
        ({"stiffness": math.nan}, "stiffness = nan N/mm: must be a non-negative number"),
    ],
)
def test_tie_settings_refuse_bad_values_by_name(changes, message):
    with pytest.raises(InputError) as err:
        TieSettings(**changes)
    assert str(err.value) == message


def test_tie_settings_accept_the_edges_of_their_ranges():
    # the smallest values allowed: a count of 1 (also numpy's integers), a stiffness of 0 (no
    # ties), integer lengths
    t = TieSettings(count=1, thickness=1, width=2)
    assert (t.count, t.thickness, t.width) == (1, 1, 2)
    assert TieSettings(count=np.int64(3)).count == 3
    assert TieSettings(stiffness=0.0).stiffness == 0.0
    for levels in ("all", "outer", "inner", "none"):
        assert TieSettings(levels=levels).levels == levels


def test_enabled_and_replace():
    assert TieSettings().enabled and TieSettings(stiffness=5.0).enabled
    assert not TieSettings(levels="none").enabled and not NO_TIES.enabled
    assert not TieSettings(stiffness=0.0).enabled  # a ring of no stiffness is no ties
    t = TieSettings().replace(levels="inner", count=4)
    assert (t.levels, t.count, t.thickness) == ("inner", 4, 0.5)
    with pytest.raises(InputError, match="levels = 'x'"):
        TieSettings().replace(levels="x")


def test_ring_stiffness_is_e_t_w_count_over_length():
    # E = 3 μ0 (incompressible): 3 · 2 · 0.5 · 2 · 8 / ℓ0 = 48/ℓ0 N/mm for the defaults and μ0 = 2
    k = TieSettings().ring_stiffness(np.array([4.0, 6.0, 12.0]), 2.0)
    assert k == pytest.approx([12.0, 8.0, 4.0], rel=1e-12)
    assert TieSettings().ring_stiffness([4.0, 8.0], 2.0) == pytest.approx([12.0, 6.0], rel=1e-12)  # a list
    # a given ring stiffness replaces it, at every level, whatever the length and μ0
    k = TieSettings(stiffness=7).ring_stiffness(np.array([1.0, 2.0]), 5.0)
    assert k.tolist() == [7.0, 7.0] and k.dtype == float
    assert TieSettings(stiffness=0.0).ring_stiffness(np.array([3.0]), 5.0).tolist() == [0.0]


def test_tie_table_reading():
    assert tie_settings(None) is NO_TIES
    assert tie_settings({}) == TieSettings()  # a table with no keys: the defaults, ties on
    t = tie_settings(
        {
            "levels": "inner",
            "thickness": "0.04 cm",
            "width": "1.5 mm",
            "count": 5,
            "representation": "springs",
        }
    )
    assert (t.levels, t.thickness, t.width, t.count) == ("inner", pytest.approx(0.4), 1.5, 5)
    assert tie_settings({"stiffness": "4 kN/m"}).stiffness == pytest.approx(4.0)  # 4 N/mm
    s = tie_settings({"stiffness": 40}).stiffness
    assert s == 40.0 and isinstance(s, float)
    assert tie_settings({"stiffness": 2.5}).stiffness == 2.5


def test_tie_table_errors_say_where():
    with pytest.raises(InputError) as err:
        tie_settings({"level": "all"}, where="d.toml: [ties]")
    assert str(err.value) == (
        "d.toml: [ties]: unknown key 'level' (expected one of count, levels, representation, stiffness, thickness, width)"
    )
    with pytest.raises(InputError) as err:
        tie_settings({"stiffness": True}, where="d.toml: [ties]")
    assert str(err.value) == "d.toml: [ties] stiffness: True: expected a stiffness in N/mm"
    with pytest.raises(InputError) as err:
        tie_settings({"stiffness": "3 kPa"})
    assert str(err.value).startswith("[ties] stiffness: expected a stiffness")
    with pytest.raises(InputError) as err:
        tie_settings({"width": "3 kPa"}, where="d.toml: [ties]")
    assert str(err.value).startswith("d.toml: [ties] width: expected a length")
    with pytest.raises(InputError) as err:
        tie_settings({"count": 0}, where="d.toml: [ties]")
    assert str(err.value) == "d.toml: [ties]: count = 0: must be a whole number >= 1"


# --- pairs -------------------------------------------------------------------------------------


def _section(n=4, levels_reach=2.0):
    """A hand-drawn stand-in for a MeshedSection: pitch h = S sin θ0 = 2 · 0.5 = 1, R3 10, R2 15,
    reach 2. Chamber samples (z, r), the external wall's first (before the cap at sample 5):

    0 (0, 15)  1 (1, 17.1)  2 (2, 15.2)  3 (3, 16.8)  4 (1, 12)  | cap 5 (4, 15)  6 (4, 10)
    7 (3, 12.1)  8 (2, 9.8)  9 (1, 17)  10 (1, 11.9)

    Targets at level k: (k, R + w) for odd k, (k, R) for even k. Sample 4 of the external run
    sits on the internal wall's level-1 target, sample 9 of the internal run on the external
    wall's: each wall's run must be searched alone. The run of the internal wall starts at the
    first cap sample. Chamber point ids are 100 + sample.
    """
    geometry = SleeveGeometry(15.0, 10.0, 15.0, 10.0, 2.0, math.radians(30), n)
    xy = np.array(
        [
            (0, 15),
            (1, 17.1),
            (2, 15.2),
            (3, 16.8),
            (1, 12),
            (4, 15),
            (4, 10),
            (3, 12.1),
            (2, 9.8),
            (1, 17),
            (1, 11.9),
        ],
        float,
    )
    points = np.zeros((111, 2))
    points[100:] = xy
    part = np.array([1, 2, 2, 2, 2, 3, 3, 4, 4, 4, 4])  # 3 = CAP from sample 5 on
    return SimpleNamespace(
        geometry=geometry, fold_reach=levels_reach, chamber=np.arange(100, 111), points=points, part=part
    )


def test_tie_pairs_of_a_hand_drawn_section():
    # level 1: internal 10 (0.1 from (1, 12); 4 is nearer but on the external run), external 1
    # (0.1 from (1, 17); 9 is on it but on the internal run); level 2: 8 and 2; level 3: 7 and 3
    pairs, levels = tie_pairs(_section(), TieSettings())
    assert levels.tolist() == [1, 2, 3]
    assert pairs.tolist() == [[110, 101], [108, 102], [107, 103]]
    pairs, levels = tie_pairs(_section(), TieSettings(levels="outer"))  # odd k
    assert levels.tolist() == [1, 3] and pairs.tolist() == [[110, 101], [107, 103]]
    pairs, levels = tie_pairs(_section(), TieSettings(levels="inner"))  # even k
    assert levels.tolist() == [2] and pairs.tolist() == [[108, 102]]


def test_tie_pairs_search_the_internal_wall_from_the_first_cap_sample():
    # the cap's first sample (5) moved onto the internal wall's level-3 target (3, 12): it is
    # searched with the internal wall and, 0.05 away, nearer than sample 7 (0.1)
    section = _section()
    section.points[105] = [3.0, 12.05]
    pairs, _ = tie_pairs(section, TieSettings(levels="outer"))
    assert pairs.tolist() == [[110, 101], [105, 103]]


def test_even_levels_have_no_reach_offset():
    # level 2 (even: an inner apex) targets (2, R2i) = (2, 15) exactly: sample 2 (2, 15.2) is 0.2
    # away; sample 4 moved to (2, 15.9) would be the nearest to any target offset outwards
    section = _section()
    section.points[104] = [2.0, 15.9]
    pairs, _ = tie_pairs(section, TieSettings(levels="inner"))
    assert pairs.tolist() == [[108, 102]]


def test_no_tie_pairs_without_ties_or_folds():
    for ties, n in ((TieSettings(levels="none"), 4), (TieSettings(stiffness=0.0), 4), (TieSettings(), 1)):
        pairs, levels = tie_pairs(_section(n=n), ties)
        assert pairs.shape == (0, 2) and levels.shape == (0,)
        assert pairs.dtype.kind == "i" and levels.dtype.kind == "i"
    # two fold walls: one level, k = 1
    pairs, levels = tie_pairs(_section(n=2), TieSettings())
    assert levels.tolist() == [1] and pairs.tolist() == [[110, 101]]
    # "inner" with n = 2: no even k < 2, an empty (0, 2) table
    pairs, levels = tie_pairs(_section(n=2), TieSettings(levels="inner"))
    assert pairs.shape == (0, 2) and pairs.dtype.kind == "i" and levels.tolist() == []


# --- springs -----------------------------------------------------------------------------------


def _field():
    import felupe as fem

    mesh = fem.Rectangle(a=(0.0, 1.0), b=(1.0, 2.0), n=(3, 3))  # ids: x fastest, 0 (0, 1), 2 (1, 1), 8 (1, 2)
    u = fem.FieldAxisymmetric(fem.RegionQuad(mesh), dim=2)
    return fem.FieldContainer([u]), u


def test_tie_spring_forces_vector_and_matrix_by_hand():
    # one spring k = 4 from point 0 (0, 1) to point 2 (1, 1): ℓ0 = 1. Point 2 moved by +0.5 along
    # the link: ℓ = 1.5, tension 4 · 0.5 = 2 N, on point 2 along +x, the opposite on point 0.
    # Tangent of the pair: block B = k n nᵀ + k (ℓ - ℓ0)/ℓ (I - n nᵀ) = diag(4, 4/3) with n = x,
    # [[B, -B], [-B, B]] on the dofs (0, 1, 4, 5).
    field, u = _field()
    springs = TieSprings(field, [0, 2], [4])  # one pair as a flat list, an integer stiffness
    assert springs.pairs.tolist() == [[0, 2]] and springs.rest.tolist() == [1.0]
    u.values[2] = [0.5, 0.0]
    assert springs.forces() == pytest.approx([2.0], rel=1e-12)
    r = springs.assemble.vector(field).toarray().ravel()
    expected = np.zeros(18)
    expected[[0, 4]] = [-2.0, 2.0]
    assert r == pytest.approx(expected, abs=1e-12)
    K = springs.assemble.matrix(field).toarray()
    B = np.diag([4.0, 4.0 / 3.0])
    expected = np.zeros((18, 18))
    dofs = [0, 1, 4, 5]
    expected[np.ix_(dofs, dofs)] = np.block([[B, -B], [-B, B]])
    assert K == pytest.approx(expected, abs=1e-12)
    assert springs.results.force.shape == (18, 1) and springs.results.stiffness.shape == (18, 18)


def test_tie_springs_in_compression_and_across():
    # two springs, k = 3 from 0 (0, 1) to 8 (1, 2) (ℓ0 = √2) and k = 5 from 2 (1, 1) to 6 (0, 2)
    # (ℓ0 = √2); point 8 moved to (0.5, 1.5): ℓ = √0.5, compression 3 (√0.5 - √2); point 6
    # moved by (-0.1, -0.1), across its link (-1, 1)/√2: ℓ = |(-1.1, 0.9)| = √2.02, tension
    # 5 (√2.02 - √2)
    field, u = _field()
    springs = TieSprings(field, np.array([[0, 8], [2, 6]]), np.array([3.0, 5.0]))
    assert springs.rest == pytest.approx([math.sqrt(2), math.sqrt(2)], rel=1e-12)
    u.values[8] = [-0.5, -0.5]
    u.values[6] = [-0.1, -0.1]
    f = springs.forces()
    assert f == pytest.approx(
        [3 * (math.sqrt(0.5) - math.sqrt(2)), 5 * (math.sqrt(2 + 0.02) - math.sqrt(2))], rel=1e-12
    )
    # the gradient on b = 8 is f n, on a = 0 it is -f n, n = (b - a)/ℓ = (1, 1)/√2
    r = springs.assemble.vector(field).toarray().ravel()
    assert r[[16, 17]] == pytest.approx(f[0] * np.array([1, 1]) / math.sqrt(2), rel=1e-12)
    assert r[[0, 1]] == pytest.approx(-f[0] * np.array([1, 1]) / math.sqrt(2), rel=1e-12)
    # 2 -> 6: from (1, 1) to (-0.1, 1.9): n = (-1.1, 0.9)/√2.02
    n = np.array([-1.1, 0.9]) / math.sqrt(2.02)
    assert r[[12, 13]] == pytest.approx(f[1] * n, rel=1e-12) and r[[4, 5]] == pytest.approx(
        -f[1] * n, rel=1e-12
    )
    # the tangent is symmetric, its rows sum to zero (a rigid translation of a pair costs nothing)
    K = springs.assemble.matrix(field).toarray()
    assert np.allclose(K, K.T, atol=1e-12) and np.allclose(K.sum(axis=1), 0.0, atol=1e-12)


def test_tie_springs_follow_the_field_they_are_given():
    # felupe hands the item the field to evaluate: a second container's displacements are used
    field, _ = _field()
    other, v = _field()
    springs = TieSprings(field, np.array([[0, 2]]), np.array([4.0]))
    v.values[2] = [1.0, 0.0]  # ℓ = 2: 4 N
    assert springs.assemble.vector(other).toarray().ravel()[4] == pytest.approx(4.0, rel=1e-12)
    assert springs.forces() == pytest.approx([4.0], rel=1e-12)  # it now holds the other field
    field2, w = _field()
    w.values[2] = [-0.5, 0.0]  # ℓ = 0.5: -2 N; the matrix as well takes the field given
    K = springs.assemble.matrix(field2).toarray()
    assert K[4, 4] == pytest.approx(4.0, rel=1e-12) and K[5, 5] == pytest.approx(
        4.0 * (0.5 - 1) / 0.5, rel=1e-12
    )


# --- webs and levels (issue 26, item 8) ---------------------------------------------------------


def test_a_web_has_no_given_stiffness_and_no_springs():
    # a web is meshed (lssa.fem.web): its stiffness is its geometry's, so a given one is refused
    # by name, and tie_pairs links no point pairs for it even where the levels are there (k = 1,
    # 2, 3 on the four-wall stand-in, as for springs above)
    with pytest.raises(InputError) as err:
        TieSettings(representation="web", stiffness=5.0)
    assert str(err.value) == (
        "stiffness: a web's stiffness is its geometry's (thickness and the walls' gap), not a given number"
    )
    web = TieSettings(representation="web")
    assert web.stiffness is None and web.enabled
    pairs, levels = tie_pairs(_section(), web)
    assert pairs.shape == (0, 2) and pairs.dtype.kind == "i"
    assert levels.shape == (0,) and levels.dtype.kind == "i"


def test_tie_levels_are_whole_numbers_even_when_there_are_none():
    # the levels k are fold indices (z = k S sin θ0): integers, also the empty array of no ties
    # or of a single fold wall (no k with 1 <= k <= n - 1)
    from lssa.fem.ties import tie_levels

    assert tie_levels(4, TieSettings()).tolist() == [1, 2, 3]
    for n, ties in ((4, NO_TIES), (1, TieSettings()), (4, TieSettings(stiffness=0.0))):
        k = tie_levels(n, ties)
        assert k.shape == (0,) and k.dtype.kind == "i"
