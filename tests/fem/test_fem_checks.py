"""Stability, penetration, chamber volume and the tie springs, against hand-computed answers."""

import math

import numpy as np
import pytest
import scipy.sparse as sp

from lssa import InputError, load_actuator
from lssa.fem import SectionSettings, build_section
from lssa.fem.checks import penetration, revolved_volume, stability
from lssa.fem.ties import TieSettings, TieSprings, tie_pairs, tie_settings

PAPER = load_actuator("paper")


def _chain(n):
    """A chain of n unit springs fixed at one end, K = tridiag(-1, 2, -1) with the last diagonal 1,
    and its lowest eigenvalue 2 - 2 cos(π / (2n + 1)) (a textbook result)."""
    main = np.full(n, 2.0)
    main[-1] = 1.0
    return sp.diags([main, -np.ones(n - 1), -np.ones(n - 1)], [0, -1, 1], format="csr"), 2 - 2 * math.cos(
        math.pi / (2 * n + 1)
    )


def test_stability_of_a_matrix_with_known_spectrum():
    # a 1-d chain of springs k = 1 fixed at one end: K = tridiag(-1, 2, -1) with the last
    # diagonal 1; its eigenvalues are 2 - 2 cos((2j - 1) π / (2n + 1)) (a textbook result), all
    # positive; the smallest for n = 200 is 2 - 2 cos(π / 401) = 6.14e-5. Shift-invert finds it
    # to 1e-6 relative; a negative shift of the diagonal by 1e-4 makes exactly one eigenvalue
    # negative, and the pivots of the factorization count it.
    n = 200
    K, exact = _chain(n)
    s = stability(K)
    assert s.stable and s.negative == 0
    assert s.min_eigenvalue == pytest.approx(exact, rel=1e-6)
    shifted = stability(K - 1e-4 * sp.identity(n))
    assert not shifted.stable and shifted.negative == 1
    assert shifted.min_eigenvalue == pytest.approx(exact - 1e-4, rel=1e-6)
    # three negative eigenvalues: λ_j < 0.01 for j = 1..3 (6.1e-5, 5.5e-4, 1.5e-3)
    three = stability(K - 0.002 * sp.identity(n))
    assert three.negative == 3 and three.min_eigenvalue == pytest.approx(exact - 0.002, rel=1e-6)


def test_stability_from_the_newton_solves_factorization():
    # A converged point's check reuses the factorization of its last Newton solve when it was of
    # the same matrix (the same sparse entries): the same inertia and lowest eigenvalue as its
    # own factorization of the symmetric part, found with the chain's known spectrum (above).
    from lssa.fem.model import _factorization, _linear_solve

    n = 200
    chain, exact = _chain(n)
    for shift, negative in ((0.0, 0), (0.002, 3)):
        K = (chain - shift * sp.identity(n)).tocsr()
        _linear_solve(K, np.ones(n))
        lu = _factorization(K.copy())
        assert lu is not None
        s = stability(K, lu=lu)
        assert s.negative == negative and s.stable == (negative == 0)
        assert s.min_eigenvalue == pytest.approx(exact - shift, rel=1e-6)
        assert _factorization(2.0 * K) is None  # another matrix: factorized anew
        assert _factorization(K[:-1, :-1]) is None


def test_stability_of_small_and_singular_tangents():
    # 3 x 3 and smaller: a dense eigen solve; eigenvalues of diag(2, 1, 3) are its entries
    s = stability(sp.diags([2.0, 1.0, 3.0]))
    assert (s.stable, s.negative, s.min_eigenvalue) == (True, 0, 1.0)
    s = stability(sp.diags([2.0, -1.0, 3.0]))
    assert (s.stable, s.negative, s.min_eigenvalue) == (False, 1, -1.0)
    # a singular tangent (a zero eigenvalue: a mechanism, or exactly a critical point) is not
    # stable, although nothing is negative: the factorization fails, the eigenvalue decides
    s = stability(sp.diags([0.0, 1.0, 2.0, 3.0, 4.0]))
    assert not s.stable and s.negative == 0 and abs(s.min_eigenvalue) < 1e-12


def test_stability_when_the_eigen_solver_fails(monkeypatch):
    # shift-invert that does not converge hands back what it found (ArpackNoConvergence's
    # eigenvalues), and a singular shift what it can (nothing: 0, so not stable)
    import scipy.sparse.linalg as spla

    K = sp.diags([2.0, 1.0, 3.0, 4.0, 5.0])

    def no_convergence(*args, **kwargs):
        raise spla.ArpackNoConvergence("no convergence", np.array([0.7]), None)

    monkeypatch.setattr(spla, "eigsh", no_convergence)
    s = stability(K)
    assert (s.stable, s.negative, s.min_eigenvalue) == (True, 0, 0.7)

    def singular(*args, **kwargs):
        raise RuntimeError("Factor is exactly singular")

    monkeypatch.setattr(spla, "eigsh", singular)
    s = stability(K)
    assert (s.stable, s.negative, s.min_eigenvalue) == (False, 0, 0.0)


def test_lowest_mode_when_the_negative_eigenvalues_are_not_the_nearest_zero():
    # Diagonal matrices: the eigenvalues are the diagonal, the lowest mode a unit vector. The pivots
    # count the negative eigenvalues; the shift-invert finds those nearest 0 first, which need not
    # hold the lowest. Four and five DOFs with two and three negative ones (the lowest -2 and -3);
    # one far negative eigenvalue behind a cluster of small positive ones (-5 behind 0.1, 0.2; and
    # behind 150 distinct eigenvalues of 0.01-0.03 on 160 DOFs, where the shift-invert's few nearest
    # 0 are all positive: the sparse path's fallback): before this test the first gave -1.99.. by
    # chance, the second -2, the third +0.1 and the fourth +0.01 (the wrong sign) where -5 is the
    # answer.
    from lssa.fem.checks import lowest_mode

    cases = [
        [-2.0, -1.0, 3.0, 4.0],
        [-3.0, -2.0, -1.0, 1.0, 2.0],
        [0.1, -5.0, 0.2, 9.0],
        list(np.linspace(0.01, 0.02, 80))
        + [-5.0]
        + list(np.linspace(0.021, 0.03, 70))
        + list(np.linspace(8.0, 9.0, 9)),
    ]
    for diagonal in cases:
        value, vector = lowest_mode(sp.diags(diagonal))
        lowest = int(np.argmin(diagonal))
        assert value == pytest.approx(min(diagonal), rel=1e-9), diagonal[:6]
        expected = np.zeros(len(diagonal))
        expected[lowest] = 1.0
        assert vector == pytest.approx(expected, abs=1e-6)


def test_lowest_mode_of_known_matrices():
    # diag(2, -0.5, 3, 4, 5): the lowest eigenvalue -0.5 with the second unit vector; a 2 x 2
    # [[2, 1], [1, 2]] (dense path): eigenvalues 1 and 3, the lowest with (1, -1)/√2
    from lssa.fem.checks import lowest_mode

    value, vector = lowest_mode(sp.diags([2.0, -0.5, 3.0, 4.0, 5.0]))
    assert value == pytest.approx(-0.5, abs=1e-12)
    assert np.abs(vector) == pytest.approx([0, 1, 0, 0, 0], abs=1e-9)
    value, vector = lowest_mode(sp.csr_matrix([[2.0, 1.0], [1.0, 2.0]]))
    assert value == pytest.approx(1.0, abs=1e-12)
    assert np.abs(vector) == pytest.approx([2**-0.5, 2**-0.5], abs=1e-12) and vector[0] * vector[1] < 0
    # the chain of springs above, shifted by 1e-4: lowest 6.14e-5 - 1e-4, a smooth mode of one sign
    n = 200
    main = np.full(n, 2.0)
    main[-1] = 1.0
    K = sp.diags([main, -np.ones(n - 1), -np.ones(n - 1)], [0, -1, 1], format="csr") - 1e-4 * sp.identity(n)
    value, vector = lowest_mode(K)
    assert value == pytest.approx(2 - 2 * math.cos(math.pi / (2 * n + 1)) - 1e-4, rel=1e-6)
    assert np.linalg.norm(vector) == pytest.approx(1.0) and (np.all(vector > 0) or np.all(vector < 0))


def test_eigen_searches_give_the_same_answer_on_every_run():
    # An eigenvector's sign is arbitrary, and scipy's Lanczos starts from fresh entropy unless
    # told otherwise: a push along the lowest mode (the branch switch past a snap) then went
    # either way from one run to the next. The mode's largest component is positive, and two
    # searches agree to the last bit.
    from lssa.fem.checks import lowest_mode, stability

    value, vector = lowest_mode(sp.diags([2.0, -0.5, 3.0, 4.0, 5.0]))
    assert vector[1] == pytest.approx(1.0, abs=1e-9)
    n = 200
    main = np.full(n, 2.0)
    main[-1] = 1.0
    K = sp.diags([main, -np.ones(n - 1), -np.ones(n - 1)], [0, -1, 1], format="csr") - 1e-4 * sp.identity(n)
    first, again = lowest_mode(K), lowest_mode(K)
    assert np.all(first[1] > 0)
    assert first[0] == again[0] and np.array_equal(first[1], again[1])
    assert stability(K).min_eigenvalue == stability(K).min_eigenvalue
    assert (
        stability(K + 2e-4 * sp.identity(n)).min_eigenvalue
        == stability(K + 2e-4 * sp.identity(n)).min_eigenvalue
    )


def test_penetration_depth_and_count_of_tilted_and_nested_meshes():
    # A 3 x 3 block of unit quads (z 0..3, r 0..3) and a second body, one quad z 1.5..2.5,
    # r -1..0.6, straddling the block's face r = 0; all turned by 30° about the origin (so that
    # no test can lean on axis-aligned edges). Depths are measured in the block's own frame.
    c, s_ = math.cos(math.pi / 6), math.sin(math.pi / 6)
    turn = np.array([[c, -s_], [s_, c]])
    grid = np.array([[z, r] for r in range(4) for z in range(4)], float)  # id = 4 r + z
    cells = [
        [4 * r + z, 4 * r + z + 1, 4 * (r + 1) + z + 1, 4 * (r + 1) + z] for r in range(3) for z in range(3)
    ]
    quad = np.array([[1.5, 0.6], [1.5, -1.0], [2.5, -1.0], [2.5, 0.6]])  # straddles the face r = 0
    pts = np.vstack([grid, quad]) @ turn.T
    cells = np.array(cells + [[16, 17, 18, 19]])
    outer = np.array([0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 4])
    loops = [outer, np.array([16, 17, 18, 19])]
    depth, count = penetration(pts, cells, loops)
    # inside the block: the quad's corners 16 (1.5, 0.6) and 19 (2.5, 0.6), both 0.6 from r = 0;
    # inside the quad: the block's boundary node 2 (2, 0), 0.6 from the quad's face r = 0.6
    assert depth == pytest.approx(0.6, abs=1e-12)
    assert count == 3
    # the quad moved deep inside the block, all four corners in the middle cell (z, r 1..2),
    # which has no boundary edge: the depth is then to the nearest of that cell's own edges,
    # largest for the corner (1.5, 1.5) at 0.5 from all four
    quad2 = np.array([[1.2, 1.5], [1.2, 1.2], [1.5, 1.2], [1.5, 1.5]]) @ turn.T
    pts2 = np.vstack([grid @ turn.T, quad2])
    depth, count = penetration(pts2, cells, loops)
    assert depth == pytest.approx(0.5, abs=1e-12) and count == 4
    # a corner just past the block's corner (3, 3) along the diagonal, inside a cell of the
    # second body that reaches over it:
    quad3 = np.array([[2.8, 2.8], [3.1, 2.8], [3.1, 3.1], [2.8, 3.1]]) @ turn.T
    pts3 = np.vstack([grid @ turn.T, quad3])
    depth, count = penetration(pts3, cells, loops)
    # inside the quad: the block's corner node 15 (3, 3): nearest quad edges z = 3.1 and r = 3.1,
    # 0.1 away; inside the block: the quad's corner (2.8, 2.8), 0.2 from the faces z = 3, r = 3
    assert depth == pytest.approx(0.2, abs=1e-12) and count == 2


def test_revolved_volume_of_a_rectangle_and_a_triangle():
    # rectangle z 0..2, r 1..3: π (3² - 1²) 2 = 16 π; triangle (0,0),(1,0),(0,1) revolved about
    # r = 0 is a cone of radius 1, height 1: π/3. Either orientation.
    rect = np.array([[0, 1], [2, 1], [2, 3], [0, 3]], float)
    assert revolved_volume(rect) == pytest.approx(16 * math.pi, rel=1e-12)
    assert revolved_volume(rect[::-1]) == pytest.approx(16 * math.pi, rel=1e-12)
    cone = np.array([[0, 0], [1, 0], [0, 1]], float)
    assert revolved_volume(cone) == pytest.approx(math.pi / 3, rel=1e-12)


def test_penetration_of_two_strips():
    # two 1 x 0.2 strips (two quads each) side by side, then the second pushed 0.05 mm into the
    # first: its two lower boundary nodes at x = 0.25 and 0.75 ... all lower nodes lie 0.05 mm
    # deep, measured to the first strip's upper face
    def strip(y0):
        x = np.array([0.0, 0.5, 1.0])
        return np.array([[xi, y0] for xi in x] + [[xi, y0 + 0.2] for xi in x])

    def mesh(gap):
        pts = np.concatenate([strip(0.0), strip(0.2 + gap)])
        cells = np.array([[0, 1, 4, 3], [1, 2, 5, 4], [6, 7, 10, 9], [7, 8, 11, 10]])
        loops = [np.array([0, 1, 2, 5, 4, 3]), np.array([6, 7, 8, 11, 10, 9])]
        return pts, cells, loops

    assert penetration(*mesh(0.01)) == (0.0, 0)
    depth, count = penetration(*mesh(-0.05))
    assert depth == pytest.approx(0.05, abs=1e-12)
    assert count >= 2  # the inner strip's bottom nodes (and the first strip's top ones) cross


def test_rest_section_neither_penetrates_nor_is_empty():
    s = build_section(PAPER.geometry, SectionSettings(element_size=1.0))
    assert penetration(s.points, s.cells, [s.surface, s.chamber]) == (0.0, 0)
    # in-phase walls leave a chamber (R2i - R3i - t) wide at every height, at a radius of at least
    # R3i + t/2: at least π ((R2i - t/2)² - (R3i + t/2)²) n S sin θ0 over the folded stack, and
    # less than twice that with the collars
    g, t = PAPER.geometry, s.settings.wall_thickness
    v = revolved_volume(s.points[s.chamber])
    low = math.pi * ((g.outer_wall_radius - t / 2) ** 2 - (g.inner_wall_radius + t / 2) ** 2) * s.top
    assert low < v < low * 2


def test_tie_table_reading_and_errors():
    t = tie_settings({"levels": "outer", "thickness": "0.4 mm", "width": "0.3 cm", "count": 6})
    assert (t.levels, t.thickness, t.width, t.count) == ("outer", 0.4, 3.0, 6)
    # ring stiffness E t w count / ℓ0 with E = 3 μ0: 3 · 7.556 · 0.4 · 3 · 6 / 5 = 32.6 N/mm
    assert t.ring_stiffness(np.array([5.0]), 7.556)[0] == pytest.approx(3 * 7.556 * 0.4 * 3 * 6 / 5)
    assert tie_settings({"stiffness": 40}).ring_stiffness(np.array([5.0]), 7.556)[0] == 40.0
    with pytest.raises(InputError, match=r"\[ties\]: levels = 'some'"):
        tie_settings({"levels": "some"})
    # the ties are springs or meshed webs (fem.web); anything else is refused by name
    assert tie_settings({"representation": "web"}).representation == "web"
    with pytest.raises(InputError, match="representation = 'membrane': must be 'springs' or 'web'"):
        tie_settings({"representation": "membrane"})
    with pytest.raises(InputError, match=r"\[ties\] thickness"):
        tie_settings({"thickness": "3 kPa"})


def test_paper_design_ships_ties_stated_as_assumption():
    assert PAPER.ties is not None and PAPER.ties["levels"] == "all"
    from pathlib import Path

    from lssa.data import __file__ as data

    text = (Path(data).parent / "paper.toml").read_text(encoding="utf-8")
    assert "[ties]" in text and "ASSUMED" in text.split("[ties]")[1]


def test_tie_pairs_link_the_walls_at_each_fold_level():
    s = build_section(PAPER.geometry, SectionSettings(element_size=1.0))
    g = PAPER.geometry
    pairs, levels = tie_pairs(s, TieSettings())
    assert levels.tolist() == list(range(1, g.fold_walls))
    h = g.fold_length * math.sin(g.fold_angle)
    a, b = s.points[pairs[:, 0]], s.points[pairs[:, 1]]
    # same height as the fold level (to the mesh's sampling), across the chamber: internal wall
    # inside, external outside, about R2i - R3i - t apart
    assert np.allclose(a[:, 0], levels * h, atol=0.6) and np.allclose(b[:, 0], levels * h, atol=0.6)
    gap = np.linalg.norm(b - a, axis=1)
    assert (b[:, 1] > a[:, 1]).all()
    assert np.all(np.abs(gap - (g.outer_wall_radius - g.inner_wall_radius - s.settings.wall_thickness)) < 1.0)
    assert len(tie_pairs(s, TieSettings(levels="outer"))[0]) == g.fold_walls // 2


def test_tie_springs_gradient_and_hessian_match_finite_differences():
    import felupe as fem

    mesh = fem.Rectangle(a=(0.0, 1.0), b=(1.0, 2.0), n=(3, 3))
    u = fem.FieldAxisymmetric(fem.RegionQuad(mesh), dim=2)
    field = fem.FieldContainer([u])
    springs = TieSprings(field, np.array([[0, 8], [2, 6]]), np.array([3.0, 5.0]))
    rng = np.random.default_rng(1)
    u.values[:] = 0.1 * rng.standard_normal(u.values.shape)

    def energy():
        n, length = springs._state()
        return 0.5 * np.sum(springs.stiffness * (length - springs.rest) ** 2)

    r = springs.assemble.vector(field).toarray().ravel()
    K = springs.assemble.matrix(field).toarray()
    x0 = u.values.copy().ravel()
    eps = 1e-6
    grad, hess = np.zeros_like(x0), np.zeros((x0.size, x0.size))
    for i in range(x0.size):
        for sign in (1, -1):
            x = x0.copy()
            x[i] += sign * eps
            u.values[:] = x.reshape(u.values.shape)
            grad[i] += sign * energy() / (2 * eps)
            hess[:, i] += sign * springs.assemble.vector(field).toarray().ravel() / (2 * eps)
    u.values[:] = x0.reshape(u.values.shape)
    # central differences: error O(eps²) ≈ 1e-12 relative; 1e-6 covers round-off of the energy
    assert np.allclose(r, grad, atol=1e-6)
    assert np.allclose(K, hess, atol=1e-6)


def test_quadratic_elements_load_the_mid_edge_nodes_of_the_faces():
    # element_order = 2: 9-node quads; each edge of the closed chamber loop gains one mid-edge
    # node on the loaded face (twice the loop's nodes), the clamped base (an open line of k
    # nodes) k - 1; and a quadratic model solves (one coarse stiffness step)
    from lssa.fem.model import _quadratic

    s = build_section(
        PAPER.geometry, SectionSettings(element_size=1.0, elements_through_wall=1, element_order=2)
    )
    mesh = s.mesh()
    chamber = np.zeros(mesh.npoints, bool)
    chamber[s.chamber] = True
    base = np.zeros(mesh.npoints, bool)
    base[s.base_bottom] = True
    quadratic, (b, c) = _quadratic(mesh, s, (base, chamber))
    assert quadratic.cell_type == "quad9" and quadratic.npoints > 2 * mesh.npoints
    assert np.count_nonzero(c) == 2 * len(s.chamber)
    assert np.count_nonzero(b) == 2 * len(s.base_bottom) - 1
    from lssa.fem.model import solve_case

    curve = solve_case(PAPER, "stiffness", extension=[2.0], settings=s.settings)
    assert curve.complete and curve.force[-1] < 0 and curve.trusted.all()


def _diag_with_mean(values, mean, n=40):
    """diag(values) padded with equal entries to n so that the mean |diagonal| is `mean`."""
    rest = (mean * n - np.sum(np.abs(values))) / (n - len(values))
    return sp.diags(np.concatenate([values, np.full(n - len(values), rest)])).tocsr()


def test_stability_shift_follows_the_scale():
    # the eigen solve looks near -1e-6 scale, scale the mean |diagonal| (1e5 here: -0.1), for the
    # negative + 1 eigenvalues nearest it. Spectrum -0.3, 0.05, 0.2, 0.25 and 36 stiff ones: one
    # negative; the two nearest -0.1 are 0.05 (0.15 away) and -0.3 (0.2 away; 0.2 is 0.3 away),
    # so the lowest eigenvalue is among them. Near 0 or near +0.1 they would be 0.05 and 0.2.
    K = _diag_with_mean([-0.3, 0.05, 0.2, 0.25], 1e5)
    s = stability(K)
    assert (s.stable, s.negative) == (False, 1) and s.min_eigenvalue == pytest.approx(-0.3, rel=1e-9)
    s = stability(K, scale=1e5)
    assert s.min_eigenvalue == pytest.approx(-0.3, rel=1e-9)
    # and lowest_mode: the four nearest -0.1 of -0.33, 0.02, 0.1, 0.15, 0.2 hold -0.33 (0.23 away,
    # 0.2 is 0.3 away); the four nearest 0 or +0.1 leave it out
    from lssa.fem.checks import lowest_mode

    value, vector = lowest_mode(_diag_with_mean([-0.33, 0.02, 0.1, 0.15, 0.2], 1e5))
    assert value == pytest.approx(-0.33, rel=1e-9)
    assert np.abs(vector[:5]) == pytest.approx([1, 0, 0, 0, 0], abs=1e-9)


def test_lowest_mode_and_stability_of_three_and_four_unknowns():
    from lssa.fem.checks import lowest_mode

    # 3 x 3 (dense): diag(5, -3, 0.1), lowest -3 (not the 0.1 nearest zero)
    value, vector = lowest_mode(sp.diags([5.0, -3.0, 0.1]))
    assert value == pytest.approx(-3.0, abs=1e-12) and np.abs(vector) == pytest.approx([0, 1, 0], abs=1e-12)
    # 4 x 4 (sparse, at most n - 2 = 2 eigenvalues): diag(-0.5, 0.1, 3, 4): -0.5 and 0.1 nearest zero
    value, vector = lowest_mode(sp.diags([-0.5, 0.1, 3.0, 4.0]))
    assert value == pytest.approx(-0.5, rel=1e-9) and np.abs(vector) == pytest.approx([1, 0, 0, 0], abs=1e-9)
    s = stability(sp.diags([-0.5, 0.1, 3.0, 4.0]))
    assert (s.stable, s.negative) == (False, 1) and s.min_eigenvalue == pytest.approx(-0.5, rel=1e-9)
    # three negative of four: the pivots count 3; the eigen solve asks at most n - 2 = 2 (ARPACK
    # needs fewer than n), all negative here (-1, -2 nearest zero)
    s = stability(sp.diags([-1.0, -2.0, -3.0, 4.0]))
    assert (s.stable, s.negative) == (False, 3) and s.min_eigenvalue == pytest.approx(-2.0, rel=1e-9)


def test_lowest_mode_eigenvector_is_unit_whatever_the_solver_returns(monkeypatch):
    # eigsh's vectors are unit already; lowest_mode normalises what it gets (a solver handing back
    # a vector of length 3 still gives a unit vector)
    import scipy.sparse.linalg as spla

    from lssa.fem.checks import DENSE_MODES, lowest_mode

    n = DENSE_MODES + 6  # above the dense path's size: the sparse solver's vectors

    def scaled(K, k, **kwargs):
        vectors = np.zeros((n, 2))
        vectors[1, 0] = vectors[2, 1] = 3.0
        return np.array([0.4, 0.2]), vectors

    monkeypatch.setattr(spla, "eigsh", scaled)
    value, vector = lowest_mode(sp.diags([1.0, 0.2, 0.4] + [3.0] * (n - 3)))
    expected = np.zeros(n)
    expected[2] = 1.0
    assert value == 0.2 and vector.tolist() == expected.tolist()


def test_a_zero_pivot_is_never_stable():
    # [[0, 2], [2, 0]] ⊕ diag(1, 3, 4, 5): eigenvalues -2, 2 and 1, 3, 4, 5. Its zero diagonal
    # needs an off-diagonal pivot, so the pivots cannot count the inertia, and the eigenvalue
    # nearest zero (1) is positive: before the fix this indefinite tangent was called stable.
    # A zero pivot on a symmetric ordering means a singular leading minor: not positive definite.
    from lssa.fem.checks import _inertia

    K = sp.block_diag([sp.csr_matrix([[0.0, 2.0], [2.0, 0.0]]), sp.diags([1.0, 3.0, 4.0, 5.0])]).tocsr()
    assert _inertia(K) == -1
    s = stability(K)
    assert not s.stable and s.min_eigenvalue == pytest.approx(1.0, rel=1e-9)
    # [[0, 1], [1, 0]] ⊕ diag(2, 3, 4, 5): eigenvalues -1, 1, 2, ..: the nearest zero below it is
    # -1, found and counted
    K = sp.block_diag([sp.csr_matrix([[0.0, 1.0], [1.0, 0.0]]), sp.diags([2.0, 3.0, 4.0, 5.0])]).tocsr()
    assert _inertia(K) == -1
    s = stability(K)
    assert (s.stable, s.negative) == (False, 1) and s.min_eigenvalue == pytest.approx(-1.0, rel=1e-6)


def test_the_pivots_count_outranks_the_eigen_solver(monkeypatch):
    # where the pivots count the inertia (0 for diag(2, 1, 3, 4, 5)), a doubtful eigenvalue does
    # not change the count; it still makes the point not stable
    import scipy.sparse.linalg as spla

    monkeypatch.setattr(spla, "eigsh", lambda *a, **k: np.array([-0.2]))
    s = stability(sp.diags([2.0, 1.0, 3.0, 4.0, 5.0]))
    assert (s.stable, s.negative, s.min_eigenvalue) == (False, 0, -0.2)


@pytest.mark.parametrize(
    "found, expected", [(np.zeros(0), (False, 0, 0.0)), (np.array([0.9, 0.7]), (True, 0, 0.7))]
)
def test_stability_when_arpack_hands_back_none_or_several(monkeypatch, found, expected):
    # ArpackNoConvergence carries the converged eigenvalues as an array: empty when none
    # converged (nothing found: 0, not stable) or several (the lowest of them). Before the fix,
    # `array or [0.0]` raised ValueError for any but one.
    import scipy.sparse.linalg as spla

    def no_convergence(*args, **kwargs):
        raise spla.ArpackNoConvergence("no convergence", found, None)

    monkeypatch.setattr(spla, "eigsh", no_convergence)
    s = stability(sp.diags([2.0, 1.0, 3.0, 4.0, 5.0]))
    assert (s.stable, s.negative, s.min_eigenvalue) == expected


def test_stability_of_a_two_dimensional_laplacian():
    # the 5-point Laplacian on a 30 x 30 grid (Dirichlet): eigenvalues 4 - 2 cos(iπ/31) - 2 cos(jπ/31),
    # the lowest (i = j = 1) 4 - 4 cos(π/31) = 0.0205, the next two equal (1, 2 and 2, 1). Shifted
    # by 0.06 (between λ(1,2) = 0.0512 and λ(2,2) = 0.0820): three negative; the lowest found to
    # 1e-9 relative (shift-invert with tol 1e-8 on the shifted inverse: far better on the
    # eigenvalue itself; 1e-9 keeps clear of rounding)
    m = 30
    T = sp.diags([np.full(m, 2.0), -np.ones(m - 1), -np.ones(m - 1)], [0, -1, 1])
    K = (sp.kron(sp.identity(m), T) + sp.kron(T, sp.identity(m))).tocsr()
    low = 4 - 4 * math.cos(math.pi / (m + 1))
    s = stability(K)
    assert (s.stable, s.negative) == (True, 0) and s.min_eigenvalue == pytest.approx(low, rel=1e-9)
    s = stability(K - 0.06 * sp.identity(m * m))
    assert (s.stable, s.negative) == (False, 3) and s.min_eigenvalue == pytest.approx(low - 0.06, rel=1e-9)


def test_penetration_of_clockwise_cells_and_the_block_faces():
    # the 3 x 3 block of the test above, turned by 30°. (a) A quad z -0.5..0.3, r 0.5..1.5
    # straddles the block's face z = 0: its corners (0.3, 0.5) and (0.3, 1.5) lie 0.3 inside the
    # block's cells of the first column, whose face z = 0 is their last edge (d -> a); the block's
    # boundary node (0, 1) lies inside the quad, 0.3 from its face z = 0.3. (b) A quad z 0.3..1.5,
    # r 1.2..1.5: two corners in the column's cell (0.3 from z = 0), two in the middle cell, which
    # has no boundary edge: (1.5, 1.2) is 0.2, (1.5, 1.5) 0.5 from that cell's own edges.
    # Cells listed clockwise must give the same as counter-clockwise ones.
    c, s_ = math.cos(math.pi / 6), math.sin(math.pi / 6)
    turn = np.array([[c, -s_], [s_, c]])
    grid = np.array([[z, r] for r in range(4) for z in range(4)], float)
    cells = np.array(
        [[4 * r + z, 4 * r + z + 1, 4 * (r + 1) + z + 1, 4 * (r + 1) + z] for r in range(3) for z in range(3)]
        + [[16, 17, 18, 19]]
    )
    outer = np.array([0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 4])
    loops = [outer, np.array([16, 17, 18, 19])]
    quad_a = np.array([[0.3, 0.5], [0.3, 1.5], [-0.5, 1.5], [-0.5, 0.5]])
    quad_b = np.array([[0.3, 1.5], [0.3, 1.2], [1.5, 1.2], [1.5, 1.5]])
    for quad, expected in ((quad_a, (0.3, 3)), (quad_b, (0.5, 4))):
        pts = np.vstack([grid, quad]) @ turn.T
        for order in (cells, cells[:, ::-1]):
            depth, count = penetration(pts, order, loops)
            assert depth == pytest.approx(expected[0], abs=1e-12) and count == expected[1]


def test_penetration_depth_is_to_the_edge_segments_not_their_lines():
    # A strip of three sheared cells (parallelograms): bottom (0..3, 0), top (2..5, 1); the middle
    # cell (1, 0) (2, 0) (4, 1) (3, 1) has only its bottom and top edges on the boundary. A small
    # square (2.45..2.55) x (0.45..0.55) inside it: the bottom and top edges' lines are 0.45 from
    # its nearest corners, but their segments end at (2, 0) and (3, 1): the corners (2.45, 0.55)
    # and (2.55, 0.45) lie √(0.45² + 0.55²) = √0.505 from them, the deepest. Both orientations
    # of the cells (projections past either end of an edge).
    pts = np.array(
        [
            [0, 0],
            [1, 0],
            [2, 0],
            [3, 0],
            [2, 1],
            [3, 1],
            [4, 1],
            [5, 1],
            [2.45, 0.45],
            [2.55, 0.45],
            [2.55, 0.55],
            [2.45, 0.55],
        ],
        float,
    )
    strip = np.array([[0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6]])
    loops = [np.array([0, 1, 2, 3, 7, 6, 5, 4]), np.array([8, 9, 10, 11])]
    for cells in (strip, strip[:, ::-1]):
        depth, count = penetration(pts, np.vstack([cells, [[8, 9, 10, 11]]]), loops)
        assert depth == pytest.approx(math.sqrt(0.505), abs=1e-12) and count == 4


def test_penetration_of_nodes_on_interior_edges():
    # the 3 x 3 block unturned, and a thin quad z 1..2, r 1.5..1.6 whose corners lie exactly on
    # the block's interior edges z = 1 and z = 2: each is inside two cells, the middle one (no
    # boundary edge: its own edge, 0 away) and a cell of the first or last column, whose face
    # z = 0 or z = 3 lies 1 mm away. The depth is the larger: 1 mm, all four corners.
    grid = np.array([[z, r] for r in range(4) for z in range(4)], float)
    quad = np.array([[1.0, 1.5], [2.0, 1.5], [2.0, 1.6], [1.0, 1.6]])
    cells = np.array(
        [[4 * r + z, 4 * r + z + 1, 4 * (r + 1) + z + 1, 4 * (r + 1) + z] for r in range(3) for z in range(3)]
        + [[16, 17, 18, 19]]
    )
    loops = [np.array([0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 4]), np.array([16, 17, 18, 19])]
    depth, count = penetration(np.vstack([grid, quad]), cells, loops)
    assert depth == pytest.approx(1.0, abs=1e-12) and count == 4


def test_the_lanczos_vectors_of_the_stability_check():
    # 2k + 1 vectors for the k eigenvalues nearest the shift, at least 8 (ARPACK's default is 20:
    # 21 solves where 9 give the sleeve's lowest eigenvalue to 10 digits), at most the dimension
    from lssa.fem.checks import _lanczos_vectors

    assert [_lanczos_vectors(k, 1000) for k in (1, 3, 4, 5, 10)] == [8, 8, 9, 11, 21]
    assert _lanczos_vectors(3, 5) == 5 and _lanczos_vectors(1, 4) == 4


# --- the eigen searches' limits, on spectra known by construction (issue 26, item 8) ------------


def test_lowest_mode_with_four_negative_eigenvalues():
    # diag(-1, -2, -3, -4, 0.5, 0.6, 5, 6): the lowest eigenvalue of a diagonal matrix is its
    # least entry, -4, with the fourth unit vector. The pivots count 4 negative; the search at 0
    # asks for 4 + 2 = 6 = n - 2 eigenvalues, which hold all four (|-4| < 5): it must stop there.
    # The search near -1e-6 scale (4 eigenvalues) would give 0.5, 0.6, -1, -2 and so -2, and five
    # eigenvalues at 0 (one fewer) miss -4 too. Tolerance: ARPACK's 1e-8 on an exact spectrum.
    from lssa.fem.checks import lowest_mode

    value, vector = lowest_mode(sp.diags([-1.0, -2.0, -3.0, -4.0, 0.5, 0.6, 5.0, 6.0]))
    assert value == pytest.approx(-4.0, rel=1e-8)
    assert np.abs(vector) == pytest.approx([0, 0, 0, 1, 0, 0, 0, 0], abs=1e-8)


def test_lowest_mode_of_singular_tangents_searches_four_near_the_shift():
    # An exact zero pivot: no factorization (splu: "exactly singular"), so the search is near
    # -1e-6 scale, for min(4, n - 2) eigenvalues. diag(0, 1, 2, -3, 5, 6): the four nearest the
    # shift are 0, 1, 2, -3, so the lowest, -3 (the least entry), is among them (three would not
    # hold it). diag(0, 1, 2, 3) (n = 4): two of them (ARPACK needs fewer than n), lowest 0.
    from lssa.fem.checks import lowest_mode

    value, vector = lowest_mode(sp.diags([0.0, 1.0, 2.0, -3.0, 5.0, 6.0]))
    assert value == pytest.approx(-3.0, rel=1e-8)
    assert np.abs(vector) == pytest.approx([0, 0, 0, 1, 0, 0], abs=1e-8)
    value, vector = lowest_mode(sp.diags([0.0, 1.0, 2.0, 3.0]))
    assert value == pytest.approx(0.0, abs=1e-8)
    assert np.abs(vector) == pytest.approx([1, 0, 0, 0], abs=1e-8)


def test_eigen_searches_converge_on_a_clustered_spectrum():
    # diag(1 + 1e-4 j), j = 0 .. 1999: the lowest eigenvalue is 1 (the least entry), the next
    # 1e-4 above it, so the inverse's spectrum is clustered and Lanczos needs its restarts to
    # tell them apart. The check asks ARPACK for 1e-8 relative: that is the tolerance here (a
    # loose one stops with a Ritz value 3e-3 too high).
    from lssa.fem.checks import lowest_mode

    K = sp.diags(1.0 + 1e-4 * np.arange(2000))
    assert stability(K).min_eigenvalue == pytest.approx(1.0, rel=1e-8)
    assert lowest_mode(K)[0] == pytest.approx(1.0, rel=1e-8)


def test_the_lanczos_start_is_not_orthogonal_to_a_mode_by_symmetry():
    # [[2, 1.5], [1.5, 2]] ⊕ diag(1, 2, .., 8): eigenvalues 2 ± 1.5 of the block and 1 .. 8, so
    # the lowest is 0.5, with mode (1, -1, 0, ..)/√2, orthogonal to a start vector of ones (which
    # would find 1 instead): the start is pseudo-random, not ones (checks._start).
    K = sp.block_diag([sp.csr_matrix([[2.0, 1.5], [1.5, 2.0]]), sp.diags(np.arange(1.0, 9.0))]).tocsr()
    assert stability(K).min_eigenvalue == pytest.approx(0.5, rel=1e-8)


def test_the_shifted_search_gives_the_same_answer_on_every_run():
    # [[0, 1], [1, 0]] ⊕ the chain of 200 springs: a zero diagonal entry needs an off-diagonal
    # pivot, so both searches go near -1e-6 scale; the nearest there is the chain's lowest,
    # 2 - 2 cos(π/401) (textbook, as above; 1e-9 relative: ARPACK's 1e-8 reached with a margin,
    # measured 1e-12). With a fixed start the same bits on every run (scipy's default start
    # draws fresh entropy: the last digits, and the mode, moved from run to run).
    from lssa.fem.checks import lowest_mode

    chain, exact = _chain(200)
    K = sp.block_diag([sp.csr_matrix([[0.0, 1.0], [1.0, 0.0]]), chain]).tocsr()
    values = [stability(K).min_eigenvalue for _ in range(4)]
    assert values[0] == pytest.approx(exact, rel=1e-9) and len(set(values)) == 1
    modes = [lowest_mode(K) for _ in range(4)]
    assert modes[0][0] == pytest.approx(exact, rel=1e-9)
    assert all(m[0] == modes[0][0] and np.array_equal(m[1], modes[0][1]) for m in modes)


def test_penetration_of_a_cell_around_the_origin():
    # A unit square centred on (0, 0) and a small quad z -0.2..0.3, r -0.1..0.1 pushed wholly
    # into it: its nodes' depths are their distances to the square's nearest face, 0.5 - 0.3 =
    # 0.2 for (0.3, ±0.1) and 0.5 - 0.2 = 0.3 for (-0.2, ±0.1) (the faces r = ±0.5 are 0.4
    # away): depth 0.3 mm, four nodes. The cells' broad-phase circles are centred on their boxes,
    # radius half the box's diagonal (√2/2 for the square), not half of |hi + lo| (0 for the
    # square, 0.05 for the quad: both near the origin).
    pts = np.array(
        [
            [-0.5, -0.5],
            [0.5, -0.5],
            [0.5, 0.5],
            [-0.5, 0.5],
            [-0.2, -0.1],
            [0.3, -0.1],
            [0.3, 0.1],
            [-0.2, 0.1],
        ]
    )
    cells = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    depth, count = penetration(pts, cells, [np.arange(4), np.arange(4, 8)])
    assert depth == pytest.approx(0.3, abs=1e-12) and count == 4


def test_penetration_of_a_node_on_an_interior_vertex():
    # A 3 x 3 block of 2 mm quads (z 0..6, r 0..6) and a foreign sliver, smaller than a quad
    # (half its box's diagonal 1.27 mm, the quads' √8/2 = 1.41 mm), whose first
    # node lies exactly on the block's interior vertex (2, 2), its other three beyond the face
    # z = 0 (its edges cross that face between r = 2.82 and 3.0, clear of the block's nodes
    # there). That node is a corner of four quads, on the circles that bound them in the broad
    # phase (the largest quads': its radius must not lose it to rounding); of those quads the
    # corner one z 0..2, r 0..2 has the faces z = 0 and r = 0 as its boundary edges, 2 mm away:
    # depth 2 mm, one node.
    grid = np.array([[z, r] for r in range(0, 8, 2) for z in range(0, 8, 2)], float)
    sliver = np.array([[2.0, 2.0], [-0.2, 2.9], [-0.3, 3.0], [-0.2, 3.1]])
    cells = np.array(
        [[4 * r + z, 4 * r + z + 1, 4 * (r + 1) + z + 1, 4 * (r + 1) + z] for r in range(3) for z in range(3)]
        + [[16, 17, 18, 19]]
    )
    loops = [np.array([0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 4]), np.array([16, 17, 18, 19])]
    depth, count = penetration(np.vstack([grid, sliver]), cells, loops)
    assert depth == pytest.approx(2.0, abs=1e-12) and count == 1
