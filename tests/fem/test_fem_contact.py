"""Penalty contact (lssa.fem.contact) against problems with known answers."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

fem = pytest.importorskip("felupe")

from lssa.fem.contact import (  # noqa: E402
    PenaltyContact,
    gap_hessian,
    material_on_right,
    project,
    segment_curves,
    signed_distance,
    tributary_area,
)


def _loop(mesh_points, cells):
    """The boundary loop of a structured rectangle mesh, in order (its outer edges chained)."""
    edges = np.stack([cells, np.roll(cells, -1, axis=1)], axis=-1).reshape(-1, 2)
    key = np.sort(edges, axis=1)
    _, inv, count = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    outer = edges[count[inv.ravel()] == 1]
    nxt = dict(zip(outer[:, 0].tolist(), outer[:, 1].tolist()))
    loop = [int(outer[0, 0])]
    while nxt[loop[-1]] != loop[0]:
        loop.append(nxt[loop[-1]])
    return np.array(loop)


def _stack(gap, mu=1.0, penalty=2000.0, n=(5, 5)):
    """Two annular blocks r 1..2 mm, each 1 mm tall, the upper one `gap` above the lower."""
    lower = fem.Rectangle(a=(0.0, 1.0), b=(1.0, 2.0), n=n)
    upper = fem.Rectangle(a=(1.0 + gap, 1.0), b=(2.0 + gap, 2.0), n=n)
    mesh = fem.MeshContainer([lower, upper], merge=False).stack()
    u = fem.FieldAxisymmetric(fem.RegionQuad(mesh), dim=2)
    field = fem.FieldContainer([u])
    solid = fem.SolidBodyNearlyIncompressible(fem.NeoHooke(mu=mu), field, bulk=5000 * mu)
    k = lower.npoints
    loops = [
        material_on_right(_loop(mesh.points, mesh.cells[: lower.ncells]), mesh.cells),
        material_on_right(_loop(mesh.points, mesh.cells[lower.ncells :]), mesh.cells),
    ]
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=penalty * mu, depth=0.4)
    z = mesh.points[:, 0]
    bottom = np.zeros(mesh.npoints, bool)
    bottom[:k] = np.isclose(z[:k], 0.0)
    top = np.zeros(mesh.npoints, bool)
    top[k:] = np.isclose(z[k:], 2.0 + gap)
    boundaries = {
        "bottom": fem.Boundary(u, mask=bottom, skip=(0, 1)),  # z held, r free: frictionless
        "top": fem.Boundary(u, mask=top, skip=(0, 1)),
    }
    return field, solid, contact, boundaries, k


def test_signed_distance_and_projection_by_hand():
    # segment (0,0)→(2,0): its +90° normal is (0, 1); x = (0.5, -0.3) lies 0.3 below, a quarter along
    g, xi = signed_distance(np.array([[0.5, -0.3]]), np.array([[0.0, 0.0]]), np.array([[2.0, 0.0]]))
    assert g[0] == pytest.approx(-0.3, abs=1e-15) and xi[0] == pytest.approx(0.25, abs=1e-15)
    # a tilted segment (1,1)→(1,3) (normal (-1, 0)): x = (0.2, 2.5) is 0.8 on the normal's side
    g, xi = signed_distance(np.array([[0.2, 2.5]]), np.array([[1.0, 1.0]]), np.array([[1.0, 3.0]]))
    assert g[0] == pytest.approx(0.8, abs=1e-15) and xi[0] == pytest.approx(0.75, abs=1e-15)


def test_tributary_areas_sum_to_the_surface_of_revolution():
    # the boundary of the rectangle z 0..1, r 1..2 revolved: two annuli π(2² - 1²) each and two
    # cylinders 2π·1·1 and 2π·2·1; total 6π + 6π = 12π mm²
    pts = np.array([[0.0, 1.0], [0.5, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]])
    assert tributary_area(pts, np.arange(5)).sum() == pytest.approx(12 * math.pi, rel=1e-12)
    # a node at r = 1 in the middle of a 1 mm segment of the inner cylinder: 2π·1·(1/2) from its two halves
    w = tributary_area(pts, np.arange(5))
    assert w[1] == pytest.approx(2 * math.pi * 1.0 * 0.5, rel=1e-12)


def test_material_on_right_reverses_a_loop_that_runs_with_its_cells():
    cells = np.array([[0, 1, 2, 3]])  # counter-clockwise: material left of 0→1
    assert list(material_on_right(np.array([0, 1, 2, 3]), cells)) == [3, 2, 1, 0]
    assert list(material_on_right(np.array([0, 3, 2, 1]), cells)) == [0, 3, 2, 1]
    # two cells side by side (0 1 4 3 and 1 2 5 4): a loop starting on the first cell's last edge
    # 3→0 (its corners d → a) runs with the cell, so it is reversed
    cells = np.array([[0, 1, 4, 3], [1, 2, 5, 4]])
    assert list(material_on_right(np.array([3, 0, 1, 2, 5, 4]), cells)) == [4, 5, 2, 1, 0, 3]


def test_metre_sized_blocks_are_not_taken_for_a_diverged_state():
    # the guard against a blown-up trial state is relative to the mesh's size: blocks of 1000 mm
    # in contact are found like blocks of 1 mm
    field, loops = _two_squares()
    field[0].region.mesh.points *= 1000.0
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=1.0, depth=400.0)
    field[0].values[[4, 7]] = [-100.0, 0.0]
    assert sorted(contact.active()[0].tolist()) == [1, 2, 4, 7]


def _solve(field, items, boundaries, d):
    boundaries["top"].value = -d
    dof0, dof1 = fem.dof.partition(field, boundaries)
    ext0 = fem.dof.apply(field, boundaries, dof0)
    res = fem.newtonraphson(items=items, x0=field, dof1=dof1, dof0=dof0, ext0=ext0, tol=1e-8, verbose=0)
    return res


@pytest.mark.parametrize("d", [0.15, 0.30])
def test_two_blocks_in_frictionless_contact_are_in_homogeneous_uniaxial_compression(d):
    # Two annular neo-Hookean blocks (μ = 1 MPa, r 1..2 mm, 1 mm tall each), the upper one
    # 0.05 mm above the lower; both end faces slide freely in r. Pushing the top down by d
    # closes the gap and compresses the stack homogeneously: the contact transmits a uniform
    # pressure, and each block is in uniaxial compression at λ = (2.05 - d)/2 (the overlap of
    # the penalty, p/(2ε) ≈ 1e-4 mm, shifts λ by 5e-5). Incompressible neo-Hookean: nominal
    # stress μ(λ - λ⁻²) on the reference area A0 = π(2² - 1²) = 3π mm², so
    # F = 3π μ (λ⁻² - λ) (compressive). At d = 0.15: λ = 0.95, F = 3π(1.108033 - 0.95) =
    # 1.48945 N; d = 0.30: λ = 0.875, F = 3π(1.306122 - 0.875) = 4.06327 N. Tolerance 0.2 %:
    # the penalty's overlap (0.01 %) and the bulk modulus K = 5000 μ (0.01 %) are below it, a
    # wrong contact area or a missing 2π r weight is far above it.
    field, solid, contact, boundaries, _ = _stack(0.05)
    items = [solid, contact]
    # steps of 0.025 mm: the first Newton iterate of the step that closes the gap does not see the
    # contact yet and overlaps the blocks by the whole step; from 0.05 mm (a gap's worth) that
    # iterate's penalty force is 1e6 times the reaction, and whether Newton recovers from there
    # depends on the linear solver's round-off (it does with scipy 1.17, not with 1.15)
    for step in np.linspace(0.0, d, round(d / 0.025) + 1)[1:]:
        _solve(field, items, boundaries, step)
    lam = (2.05 - d) / 2
    expected = 3 * math.pi * 1.0 * (lam**-2 - lam)
    r = solid.assemble.vector(field=field).toarray().ravel()
    reaction = -float(
        r[boundaries["top"].dof].sum()
    )  # axial dofs only (skip=(0, 1)): the force holding the top down
    assert reaction == pytest.approx(expected, rel=2e-3)
    # the pressure is uniform over the interface: every one of its 2 x 5 nodes is in contact, each
    # side taking half of the nominal pressure F/A0 as ε |g| (ε = 2000 MPa/mm)
    node, *_, g, _, _ = contact.active()
    assert len(node) == 10
    assert 2 * 2000.0 * np.max(-g) == pytest.approx(expected / (3 * math.pi), rel=0.02)
    assert 2 * 2000.0 * np.min(-g) == pytest.approx(expected / (3 * math.pi), rel=0.02)


def test_an_open_gap_carries_nothing():
    # 0.05 mm gap, top moved 0.03 mm: the upper block only translates, no force, no contact
    field, solid, contact, boundaries, _ = _stack(0.05)
    _solve(field, [solid, contact], boundaries, 0.03)
    r = solid.assemble.vector(field=field).toarray().ravel()
    assert abs(float(r[boundaries["top"].dof].sum())) < 1e-9
    assert len(contact.active()[0]) == 0


def test_the_paper_sleeve_reaches_200_kpa_blocked_with_its_folds_in_contact():
    # The paper's section with the ties as springs (as shipped before the webs: the walls balloon
    # between the linked apexes and the folds close on each other; with the shipped webs they do not
    # touch up to 200 kPa). Without contact this blocked ramp crossed itself from 112.5 kPa (0.24 mm
    # deep) and stopped short of 125 kPa; with node-to-segment contact (a polyline master, its
    # gap jumping where a node changes segment) it stopped at 187.5 kPa. With the smooth master
    # the folds that close touch and the ramp reaches Fig. 6's 200 kPa: every point stable, the
    # deepest overlap the penalty's, a small fraction of the wall (the penetration tolerance is
    # 2 % of it) but not zero, and the blocked force rising with the pressure.
    from lssa import load_actuator
    from lssa.fem import solve_case
    from lssa.fem.ties import tie_settings

    paper = load_actuator("paper")
    springs = tie_settings({**paper.ties, "representation": "springs"})
    curve = solve_case(paper, "blocked", pressure=0.2, pressure_steps=16, ties=springs)
    assert curve.complete, curve.message
    assert curve.pressure[-1] == pytest.approx(0.2)
    assert curve.trusted.all()
    t = curve.section.settings.wall_thickness
    assert curve.penetration_tolerance == pytest.approx(0.02 * t)
    assert 0 < curve.penetration[-1] < 0.01 * t
    assert np.all(np.diff(curve.force) > 0)
    # above the analytical model's pressure area: the walls balloon (Eq. 14 at 200 kPa: 178.8 N;
    # the FE pressure area at rest, 841 mm², times 200 kPa is 168 N)
    assert curve.force[-1] > 0.2 * 894.0


def _arc_and_square(n=10, r_in=4.0, r_out=5.0):
    """A curved block (an annular sector about (0, 10) from 60° to 120°, n cells) and a small square."""
    phi = np.radians(np.linspace(60, 120, n + 1))
    c = np.array([0.0, 10.0])
    ring = [c + r * np.stack([np.cos(phi), np.sin(phi)], axis=1) for r in (r_in, r_out)]
    square = np.array([[0, 0], [0.1, 0], [0.1, 0.1], [0, 0.1]]) + [0.0, 20.0]
    pts = np.concatenate(ring + [square])
    cells = [[k + 1, k, n + 1 + k, n + 2 + k] for k in range(n)] + [
        [2 * n + 2, 2 * n + 3, 2 * n + 4, 2 * n + 5]
    ]
    cells = np.array(cells)
    mesh = fem.Mesh(pts, cells, "quad")
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    loops = [material_on_right(_loop(pts, cells[:n]), cells), material_on_right(_loop(pts, cells[n:]), cells)]
    return field, loops, c, 2 * n + 2


def test_a_node_sliding_along_a_curved_face_keeps_its_gap():
    # A node 0.01 mm inside a circular face (R = 5 mm, one segment each 6°) slides across four of
    # its vertices. On the polyline the gap would follow the chords: the sagitta R (1 - cos 3°) =
    # 0.0069 mm, with a kink at each vertex. On the smooth master (cubics through the vertices)
    # it is -0.01 to the cubics' distance from the circle (1.4e-5 mm here: 2e-5 allowed) and, the
    # curve being C¹, changes by far less than the node moves (a gap that jumped or kinked at a
    # vertex would change by a sizeable fraction of the move).
    field, loops, c, k0 = _arc_and_square()
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.3)
    x0 = field[0].region.mesh.points[k0]
    gaps, where = [], []
    for a in np.radians(np.linspace(80.0, 100.0, 401)):
        target = c + 4.99 * np.array([np.cos(a), np.sin(a)])
        field[0].values[k0:] = target - x0  # the square moved rigidly, its corner k0 at the target
        node, master, phi, g, n, w = contact.active()
        gaps.append(g[list(node).index(k0)])
        where.append(target)
    gaps, where = np.array(gaps), np.array(where)
    assert np.abs(gaps + 0.01).max() < 2e-5
    assert (np.abs(np.diff(gaps)) / np.linalg.norm(np.diff(where, axis=0), axis=1)).max() < 1e-3


def test_the_gaps_gradient_and_hessian_are_its_derivatives():
    # g = (x - c(s*)) · n on the cubic of a segment of a curved, unevenly spaced loop: the
    # gradient (n, -φ_k n) against central differences of g, the Hessian (gap_hessian) against
    # central differences of the gradient, over the node and the curve's four nodes. h = 1e-6 mm:
    # the differences' error is h² times third derivatives of order one here, about 1e-10 of the
    # entries (a missing curvature or sliding term is of order one).
    rng = np.random.default_rng(7)
    for _ in range(25):
        pts = np.array([[-1, 0], [0, 0], [1, 0], [2, 0], [3, 0], [1, -3]], dtype=float) + rng.normal(
            0, 0.15, (6, 2)
        )
        pts[:5, 1] += 0.3 * rng.uniform(-1, 1) * pts[:5, 0] ** 2
        nodes, weights, window, _ = segment_curves(pts, np.arange(6))
        w = weights[1][None]

        def gap_and_gradient(q):
            s, g, n = project(q[None, :2], q[2:].reshape(1, 4, 2), w)
            phi = np.array([1, s[0], s[0] ** 2, s[0] ** 3]) @ weights[1]
            return s[0], g[0], np.concatenate([n[0]] + [-f * n[0] for f in phi])

        at = np.array([1, 0.4, 0.16, 0.064]) @ weights[1] @ pts[nodes[1]]
        q = np.concatenate([at + rng.normal(0, 0.05, 2), pts[nodes[1]].ravel()])
        s, g, grad = gap_and_gradient(q)
        assert np.isfinite(s) and window[1, 0] <= s <= window[1, 1]
        h, eye = 1e-6, np.eye(10)
        dg = np.array(
            [(gap_and_gradient(q + h * e)[1] - gap_and_gradient(q - h * e)[1]) / (2 * h) for e in eye]
        )
        ddg = np.array(
            [(gap_and_gradient(q + h * e)[2] - gap_and_gradient(q - h * e)[2]) / (2 * h) for e in eye]
        )
        hess = gap_hessian(q[None, :2], q[2:].reshape(1, 4, 2), w, np.array([s]))[0]
        assert np.abs(dg - grad).max() < 1e-8
        assert np.abs(ddg - hess).max() < 1e-7 * np.abs(hess).max()
        assert np.allclose(hess, hess.T, atol=1e-12)


def test_contact_off_keeps_round_off_as_the_penetration_tolerance():
    from lssa import load_actuator
    from lssa.fem import SectionSettings, solve_case

    curve = solve_case(
        load_actuator("paper"), "stiffness", extension=[5.0], settings=SectionSettings(contact_penalty=0)
    )
    assert curve.penetration_tolerance == 1e-6
    with pytest.raises(Exception, match="contact_penalty = -1"):
        SectionSettings(contact_penalty=-1)


def _two_squares(shift=(0.0, 0.0)):
    """Square A (z 0..1, r 1..2) and square B (z 1..2, r 1..2) shifted by `shift`, one quad each."""
    pts = np.array([[0, 1], [1, 1], [1, 2], [0, 2], [1, 1], [2, 1], [2, 2], [1, 2]], dtype=float)
    pts[4:] += shift
    cells = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    mesh = fem.Mesh(pts, cells, "quad")
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    loops = [
        material_on_right(np.array([0, 1, 2, 3]), cells),
        material_on_right(np.array([4, 5, 6, 7]), cells),
    ]
    return field, loops


def test_a_face_pushed_into_another_is_found_with_its_gaps_projections_normals_and_areas():
    # B's bottom face (nodes 4 at r = 1 and 7 at r = 2, on z = 1) moved 0.1 into A (z 0..1):
    # both passes find contact, B's nodes inside A and A's top-face nodes 1 and 2 inside B, each
    # with g = -0.1 and the other face's normal (A's +z, B's -z). Areas: the half of a node's
    # segment that faces the other body, 2π (ℓ/2)(3 r_i + r_j)/4 with ℓ = 1: 1.25 π mm² at
    # r = 1 and 1.75 π mm² at r = 2 (the side faces, perpendicular, do not count).
    field, loops = _two_squares()
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[[4, 7]] = [-0.1, 0.0]
    node, master, phi, g, n, w = contact.active()
    assert sorted(node.tolist()) == [1, 2, 4, 7]
    assert np.allclose(g, -0.1, atol=1e-12)
    r = field[0].region.mesh.points[node, 1]
    assert np.allclose(w, np.where(r == 1.0, 1.25, 1.75) * math.pi, rtol=1e-12)
    assert np.allclose(n[:, 1], 0.0, atol=1e-12)
    assert np.allclose(n[:, 0], np.where(node >= 4, 1.0, -1.0))  # B's nodes see A's +z, A's see B's -z
    # each node's force ε w g n, and the same back on the face it projects onto (ξ = 0 or 1 here:
    # straight on its partner node): node 7 feels its own and node 2's, 2 ε (1.75 π)(0.1) along -z
    f = contact.assemble.vector().toarray().ravel()
    assert f[2 * 7] == pytest.approx(-2 * 100.0 * 1.75 * math.pi * 0.1, rel=1e-12)
    assert f[2 * 4] == pytest.approx(-2 * 100.0 * 1.25 * math.pi * 0.1, rel=1e-12)
    assert f[0::2].sum() == pytest.approx(0.0, abs=1e-10) and f[1::2].sum() == pytest.approx(0.0, abs=1e-10)
    assert contact.pressure() == pytest.approx(100.0 * 0.1)
    assert contact.overlap_allowed == pytest.approx(0.01)


def test_the_tangent_is_the_jacobian_of_the_contact_force_with_its_curvature_part():
    # With `curvature` the tangent is ε w (∇g ∇gᵀ + g ∇²g): central differences of the assembled
    # force match it to their own error (h = 1e-6 mm: h² times the force's third derivative,
    # about 1e-9 of the entries here). Without it (the Gauss–Newton part) it leaves out the terms
    # of the master normal turning, of size ε w |g| / ℓ (ℓ the segment length): the difference is
    # found within that, and not below a tenth of it (the part left out is there).
    field, loops = _two_squares()
    eps = 50.0
    field[0].values[[4, 7]] = [-0.1, 0.03]  # B's bottom face 0.1 into A, slid 0.03 along r
    exact = PenaltyContact(field, loops, [(0, 1)], penalty=eps, depth=0.4, curvature=True)
    gauss_newton = PenaltyContact(field, loops, [(0, 1)], penalty=eps, depth=0.4)
    K, K_gn = exact.assemble.matrix().toarray(), gauss_newton.assemble.matrix().toarray()
    flat = field[0].values.reshape(-1)
    h = 1e-6
    fd = np.zeros_like(K)
    for j in range(len(flat)):
        flat[j] += h
        fp = exact.assemble.vector().toarray().ravel()
        flat[j] -= 2 * h
        fm = exact.assemble.vector().toarray().ravel()
        flat[j] += h
        fd[:, j] = (fp - fm) / (2 * h)
    assert np.abs(fd - K).max() <= 1e-6 * np.abs(K).max()
    neglected = eps * 1.75 * math.pi * 0.1 / 1.0
    assert 0.1 * neglected <= np.abs(fd - K_gn).max() <= 1.001 * neglected
    assert np.allclose(K, K.T) and np.allclose(K_gn, K_gn.T)


@pytest.mark.parametrize(
    "move, found",
    [
        ([-0.1, 0.0], True),  # 0.1 inside: contact
        ([-0.5, 0.0], False),  # 0.5 inside: deeper than depth = 0.4, nearer the far face
        ([0.05, 0.0], False),  # 0.05 outside: a gap
        ([-0.1, 0.015], True),  # 1.5 % of the segment past its end (r = 2): still its rim
        ([-0.1, 0.05], False),  # 5 % past it: off the face
    ],
)
@pytest.mark.parametrize("corner, outwards", [(7, 1.0), (4, -1.0)])  # B's corners at r = 2 and r = 1
def test_which_overlaps_are_contact(move, found, corner, outwards):
    field, loops = _two_squares()
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[corner] = [move[0], outwards * move[1]]
    node, master, phi, g, n, w = contact.active()
    assert (corner in set(node.tolist())) is found
    if found:  # on the rim: the nearest point is the corner's foot on the face's line, past its end
        k = list(node).index(corner)
        x = field[0].region.mesh.points + field[0].values
        assert g[k] == pytest.approx(-0.1, abs=1e-12)
        assert phi[k] @ x[master[k]] == pytest.approx(x[corner] - g[k] * n[k], abs=1e-12)


def test_a_loop_touching_itself():
    # A "C" of five squares in (z, r): a back r 1..2 at z 0..1, 1..1.2, 1.2..2.2, and two arms
    # r 2..3 at z 0..1 and z 1.2..2.2, 0.2 mm apart. One boundary loop goes round all of it. At
    # rest nothing is in contact (no node touches the two segments it belongs to, and the arms'
    # faces are 0.2 mm apart). The upper arm's outer corner (z = 1.2, r = 3) pushed 0.3 mm down
    # lies 0.1 mm inside the lower arm, over its top face z = 1: found, g = -0.1, normal +z.
    levels = [0.0, 1.0, 1.2, 2.2]

    def p(iz, ir):
        return iz * 3 + ir

    pts = np.array([[z, 1.0 + ir] for z in levels for ir in range(3)], dtype=float)
    squares = [(0, 0), (1, 0), (2, 0), (0, 1), (2, 1)]
    cells = np.array([[p(iz, ir), p(iz + 1, ir), p(iz + 1, ir + 1), p(iz, ir + 1)] for iz, ir in squares])
    mesh = fem.Mesh(pts, cells, "quad")
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    loop = material_on_right(_loop(pts, cells), cells)
    assert len(loop) == 12
    contact = PenaltyContact(field, [loop], [(0, 0)], penalty=100.0, depth=0.4)
    assert len(contact.active()[0]) == 0
    field[0].values[p(2, 2)] = [-0.3, 0.0]
    node, master, phi, g, n, w = contact.active()
    assert len(node) == len(set(node.tolist()))  # one loop against itself: searched once
    k = list(node).index(p(2, 2))
    assert g[k] == pytest.approx(-0.1, abs=1e-12)
    assert n[k].tolist() == pytest.approx([1.0, 0.0])
    # on the lower arm's top face p(1, 1) → p(1, 2), straight over its outer corner p(1, 2)
    assert master[k][np.abs(phi[k]) > 1e-12].tolist() == [p(1, 2)] and phi[k].max() == pytest.approx(
        1.0, abs=1e-12
    )


def test_no_pairs_no_contact_and_a_diverged_state_is_left_to_the_solver():
    field, loops = _two_squares()
    field[0].values[[4, 7]] = [-0.1, 0.0]
    none = PenaltyContact(field, loops, [], penalty=100.0, depth=0.4)
    assert all(len(v) == 0 for v in none.active())
    assert none.assemble.vector(field=field).nnz == 0 and none.assemble.matrix(field=field).nnz == 0
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[5] = [1e9, 0.0]  # a trial increment that blew up: no contact forces from it
    node, master, phi, g, n, w = contact.active()
    assert (
        node.shape == g.shape == w.shape == (0,) and master.shape == phi.shape == (0, 4) and n.shape == (0, 2)
    )
    assert node.dtype.kind == master.dtype.kind == "i"
    assert contact.pressure() == 0.0


def test_long_segments_are_searched_over_their_whole_length():
    # A's top face is one 4 mm segment (r 1..5): B's node over its middle, 0.1 inside, must be
    # found although it is 2 mm from the segment's ends (the search radius is half the segment
    # plus the depth, about the segment's midpoint)
    pts = np.array([[0, 1], [1, 1], [1, 5], [0, 5], [1, 1.5], [2, 1.5], [2, 2.5], [1, 2.5]], dtype=float)
    cells = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    mesh = fem.Mesh(pts, cells, "quad")
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    loops = [
        material_on_right(np.array([0, 1, 2, 3]), cells),
        material_on_right(np.array([4, 5, 6, 7]), cells),
    ]
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[[4, 7]] = [-0.1, 0.0]
    node, master, phi, g, n, w = contact.active()
    assert {4, 7} <= set(node.tolist())
    k = list(node).index(4)
    # node 4 at r = 1.5, 1.5 mm from the face's midpoint, over A's face from r = 5 to r = 1: the
    # weights of its ends 0.875 (r = 1) and 0.125 (r = 5), the face straight (its ends sharp corners)
    assert sorted(phi[k][np.abs(phi[k]) > 1e-12].tolist()) == pytest.approx([0.125, 0.875], abs=1e-12)
    # the assembled force and tangent read the field they are given
    f = contact.assemble.vector(field=field).toarray().ravel()
    K = contact.assemble.matrix(field=field).toarray()
    assert f[2 * 4] == pytest.approx(100.0 * w[k] * g[k] * n[k, 0], rel=1e-12)
    assert K[2 * 4, 2 * 4] == pytest.approx(100.0 * w[k], rel=1e-12)


def test_the_search_runs_once_a_state_and_again_when_the_state_moves():
    # felupe asks for the residual and then the tangent of one state: the contact search is done
    # once for both; a moved node (even by 1e-12 mm) is a new state and is searched again
    field, loops = _two_squares()
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[[4, 7]] = [-0.1, 0.0]
    calls = []
    search = contact._active
    contact._active = lambda x: calls.append(x.copy()) or search(x)
    first = contact.active()
    contact.assemble.vector()
    contact.assemble.matrix()
    assert len(calls) == 1 and np.array_equal(calls[0], field[0].region.mesh.points + field[0].values)
    field[0].values[4, 0] -= 1e-12
    moved = contact.active()
    assert len(calls) == 2 and moved[3].min() < first[3].min()  # the deeper overlap is seen


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, 2**31 - 1), st.sampled_from([1e-4, 1e-2, 0.05, 0.3])), min_size=1, max_size=8
    )
)
def test_the_kept_candidate_pairs_find_what_a_fresh_search_finds(moves):
    # The candidate pairs of a k-d tree search with a wider radius are kept while no node has
    # moved a third of the margin: after any sequence of small and large moves the active
    # contacts are those a contact item that never searched before finds (exactly: the same
    # formulas on the same pairs). Two stacked blocks of 5 x 5 cells pressed together by 0.05 mm.
    field, _, contact, _, _ = _stack(-0.05, n=(6, 6))
    base = field[0].values.copy()
    assert len(contact.active()[0]) > 0  # pressed together: there is something to find
    for seed, size in moves:
        field[0].values[:] = base + size * np.random.default_rng(seed).uniform(-1.0, 1.0, base.shape)
        fresh = PenaltyContact(
            field, contact.loops, contact.pairs, penalty=contact.penalty, depth=contact.depth
        )
        # a 0.3 mm move may part the blocks (they overlap by 0.05 mm): then neither finds a contact
        kept, new = contact.active(), fresh.active()
        for a, b in zip(kept, new):  # each search's contacts come in node order
            np.testing.assert_array_equal(a, b)


# --- the candidate search (issue 26, item 8) ----------------------------------------------------


def test_each_master_surface_has_its_own_candidate_pairs():
    # Loop A searched against itself and against B (pairs (0, 0) and (0, 1)): B's bottom face
    # 0.1 into A gives the same contacts as with (0, 1) alone (nodes 1, 2 of A and 4, 7 of B,
    # g = -0.1, as in the test above): a square does not touch itself, and the kept candidate
    # pairs of A against itself are not A's against B (their segment indices are another loop's).
    field, loops = _two_squares()
    field[0].values[[4, 7]] = [-0.1, 0.0]
    both = PenaltyContact(field, loops, [(0, 0), (0, 1)], penalty=100.0, depth=0.4)
    for _ in range(2):  # the second search reuses the kept pairs (nothing moved)
        node, master, phi, g, n, w = both.active()
        assert sorted(node.tolist()) == [1, 2, 4, 7] and np.allclose(g, -0.1, atol=1e-12)
        both._last = None  # search again


def test_a_deep_overlap_over_the_vertices_of_a_fine_face():
    # Two blocks of 4 x 4 cells (0.25 mm segments) overlapping by 0.35 mm, within the depth 0.4:
    # every node of the two facing faces (5 + 5) lies straight over a vertex of the other face,
    # 0.35 from it (g = -0.35), and sqrt(0.125² + 0.35²) = 0.37 mm from the midpoints of that
    # vertex's two segments: the k-d tree's radius must reach past that (half a segment plus the
    # depth, and the margin on top), not stop at half a segment plus half the depth (0.325).
    field, _, contact, _, k = _stack(-0.35)
    node, master, phi, g, n, w = contact.active()
    z = (field[0].region.mesh.points + field[0].values)[node, 0]
    faces = np.isclose(z, 1.0) | np.isclose(z, 0.65)
    assert faces.sum() == 10 and np.allclose(g[faces], -0.35, atol=1e-12)


def _long_face(r0):
    """A's top face one 4 mm segment, r r0..r0 + 4 at z = 0 (A: z -1..0), and a unit square B,
    z 0..1, r r0 + 2.8 .. r0 + 3.8 over its end r = r0 + 4, plain 2-d (not axisymmetric)."""
    pts = np.array(
        [
            [0, r0],
            [1, r0],
            [1, r0 + 4],
            [0, r0 + 4],
            [1, r0 + 2.8],
            [2, r0 + 2.8],
            [2, r0 + 3.8],
            [1, r0 + 3.8],
        ],
        dtype=float,
    ) - [1.0, 0.0]
    cells = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    mesh = fem.Mesh(pts, cells, "quad")
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    loops = [
        material_on_right(np.array([0, 1, 2, 3]), cells),
        material_on_right(np.array([4, 5, 6, 7]), cells),
    ]
    return field, loops


@pytest.mark.parametrize("r0", [1.0, -1.0])
def test_a_node_near_the_end_of_a_long_segment_is_found(r0):
    # B's bottom face moved 0.1 into A: its node 7 at r = r0 + 3.8 lies 1.8 mm along the face from
    # the segment's midpoint (r0 + 2), within its reach of half the segment plus the depth (2.4
    # mm) measured as a distance in the plane (not √2 times the r offset, 2.55): found, g = -0.1,
    # its foot 0.05 of the way from the end r = r0 + 4 (weights 0.95 and 0.05). With r0 = -1 the
    # face runs from (0, -1) to (0, 3) (the segment's length is |b - a| = 4, not |b + a| = 2; B's nodes
    # stay at r > 0, where their areas 2π r ds are positive).
    field, loops = _long_face(r0)
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[[4, 7]] = [-0.1, 0.0]
    node, master, phi, g, n, w = contact.active()
    assert 7 in set(node.tolist())
    k = list(node).index(7)
    assert g[k] == pytest.approx(-0.1, abs=1e-12)
    assert sorted(phi[k][np.abs(phi[k]) > 1e-12].tolist()) == pytest.approx([0.05, 0.95], abs=1e-12)


def test_a_large_move_searches_the_candidates_again():
    # B starts 10 mm clear of A (z 11..12): no candidate pairs between them. Moved down 10.1 mm
    # in one step, its bottom face lies 0.1 inside A: the kept pairs are stale (a node moved
    # far more than a third of the margin, SEARCH_MARGIN · depth / (3 √2)), so the search runs
    # again and finds the contacts of the test above, nodes 1, 2, 4 and 7 at g = -0.1. (The
    # depth 1 mm here only widens the margin: 0.5 mm.)
    field, loops = _two_squares(shift=(10.0, 0.0))
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=1.0)
    assert len(contact.active()[0]) == 0
    field[0].values[4:] = [-10.1, 0.0]
    node, master, phi, g, n, w = contact.active()
    assert sorted(node.tolist()) == [1, 2, 4, 7] and np.allclose(g, -0.1, atol=1e-12)


def test_signed_distance_of_several_segments_at_once():
    # each row its own segment: (0,0)→(2,0) with x = (0.5, -0.3) (g = -0.3, ξ = 0.25, as above)
    # and (1,1)→(1,4) with x = (0.2, 2.5): normal (-1, 0), g = 0.8, ξ = 1.5/3 = 0.5
    g, xi = signed_distance(
        np.array([[0.5, -0.3], [0.2, 2.5]]),
        np.array([[0.0, 0.0], [1.0, 1.0]]),
        np.array([[2.0, 0.0], [1.0, 4.0]]),
    )
    assert g == pytest.approx([-0.3, 0.8], abs=1e-15) and xi == pytest.approx([0.25, 0.5], abs=1e-15)


def test_faces_that_only_touch_carry_nothing():
    # the two squares at rest share the face z = 1: every gap there is exactly 0, no overlap, so
    # no contact, no force and no stiffness (inside means g < 0)
    field, loops = _two_squares()
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    assert len(contact.active()[0]) == 0
    assert contact.assemble.vector().nnz == 0 and contact.assemble.matrix().nnz == 0


def test_a_corner_with_one_facing_segment_is_contact():
    # A the block z 0..1, r 0.5..2.5 (its top face one segment), B a trapezoid narrowing
    # upwards, bottom face z = 1 from r = 1 to 2, its sides rising to
    # (1.8, 1.3) and (1.8, 1.7): at each bottom corner one segment faces A's top face (the
    # bottom, normal -z) and one does not (the side's outward normal (0.35, ∓0.94) is 69° from
    # A's +z, less than 75°). Moved 0.1 into A, both corners are contact (g = -0.1), the one
    # whose facing segment comes after it in the loop and the one whose comes before; their
    # areas are the bottom face's halves only, 2π (ℓ/2)(3 r_i + r_j)/4 with ℓ = 1: 1.25 π at
    # r = 1 and 1.75 π at r = 2 (A's corners, at r = 0.5 and 2.5, are clear of B).
    pts = np.array(
        [[0, 0.5], [1, 0.5], [1, 2.5], [0, 2.5], [1, 1], [1.8, 1.3], [1.8, 1.7], [1, 2]], dtype=float
    )
    cells = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    mesh = fem.Mesh(pts, cells, "quad")
    field = fem.FieldContainer([fem.Field(fem.RegionQuad(mesh), dim=2)])
    loops = [
        material_on_right(np.array([0, 1, 2, 3]), cells),
        material_on_right(np.array([4, 5, 6, 7]), cells),
    ]
    contact = PenaltyContact(field, loops, [(0, 1)], penalty=100.0, depth=0.4)
    field[0].values[[4, 7]] = [-0.1, 0.0]
    node, master, phi, g, n, w = contact.active()
    assert sorted(node.tolist()) == [4, 7] and np.allclose(g, -0.1, atol=1e-12)
    r = pts[node, 1]
    assert np.allclose(w, np.where(r == 1.0, 1.25, 1.75) * math.pi, rtol=1e-12)


@pytest.mark.parametrize("s_star", [0.1, 0.3, 0.5, 0.8, 0.97])
@pytest.mark.parametrize("gap", [-0.3, -0.05, 0.0, 0.05, 0.3])
def test_projection_on_a_curved_segment_finds_the_foot_of_a_normal(s_star, gap):
    # A strongly curved loop (nodes on r = z²/2, the turn 27° at v1 and 37° at v2) and its cubic
    # over segment 1, c(s) = Σ s^p A_p x. A point x placed at `gap` along the curve's unit normal
    # at s* (c'(s*) turned +90°) has s* as its closest point while |gap| is below the radius of
    # curvature there (here > 0.8 mm, against |gap| <= 0.3): the projection must return s* and
    # g = gap, the normal n(s*), to the Newton iteration's convergence test (1e-10 relative; 1e-9
    # asserted).
    pts = np.array([[-1.0, 0.5], [0.0, 0.0], [1.0, 0.5], [2.0, 2.0], [3.0, 4.5], [1.0, 6.0]])
    nodes, weights, window, _ = segment_curves(pts, np.arange(6))
    A, X = weights[1], pts[nodes[1]]
    c = np.array([1, s_star, s_star**2, s_star**3]) @ A @ X
    dc = np.array([0, 1, 2 * s_star, 3 * s_star**2]) @ A @ X
    t = dc / np.linalg.norm(dc)
    normal = np.array([-t[1], t[0]])
    ddc = np.array([0, 0, 2, 6 * s_star]) @ A @ X
    curvature = abs(dc[0] * ddc[1] - dc[1] * ddc[0]) / np.linalg.norm(dc) ** 3
    assert 1 / curvature > 0.8  # the radius of curvature, against |gap| <= 0.3
    x = c + gap * normal
    s, g, n = project(x[None], X[None], A[None])
    assert s[0] == pytest.approx(s_star, abs=1e-9)
    assert g[0] == pytest.approx(gap, abs=1e-9)
    assert n[0] == pytest.approx(normal, abs=1e-9)


def test_segment_curves_tangents_and_sharp_corners_by_hand():
    # A loop of six nodes, (0, 1) (1, 0.5) (2, 1) (2, 3) (1, 3.2) (0, 3): its turns are 63°, 53°
    # (the "V" from direction (1, -0.5) to (1, 0.5): atan2(1, 0.75)), 63°, 101°, 23° and 101°,
    # so every vertex but v4 is a sharp corner (> 45°). A segment's window reaches 2 % past a
    # sharp end and 1e-9 past a smooth one; its tangents are the chord at a sharp end and
    # β (v_{j+1} - v_{j-1}) at a smooth one, β = ℓ_j / (ℓ_{j-1} + ℓ_j) at its start and
    # ℓ_j / (ℓ_j + ℓ_{j+1}) at its end (the docstring's rule; the lengths all differ here).
    pts = np.array([[0.0, 1.0], [1.0, 0.5], [2.0, 1.0], [2.0, 3.0], [1.0, 3.2], [0.0, 3.0]])
    nodes, weights, window, _ = segment_curves(pts, np.arange(6))
    sharp = np.array([True, True, True, True, False, True])
    lower = np.where(sharp, -0.02, -1e-9)
    upper = np.where(np.roll(sharp, -1), 1.02, 1 + 1e-9)
    assert window[:, 0] == pytest.approx(lower, abs=1e-15) and window[:, 1] == pytest.approx(upper, abs=1e-15)
    ell = np.linalg.norm(np.roll(pts, -1, axis=0) - pts, axis=1)
    for j in range(6):
        X = pts[nodes[j]]
        start = np.array([0, 1, 0, 0]) @ weights[j] @ X  # c'(0)
        end = np.array([0, 1, 2, 3]) @ weights[j] @ X  # c'(1)
        chord = X[2] - X[1]
        t0 = chord if sharp[j] else ell[j] / (ell[j - 1] + ell[j]) * (X[2] - X[0])
        t1 = chord if sharp[(j + 1) % 6] else ell[j] / (ell[j] + ell[(j + 1) % 6]) * (X[3] - X[1])
        assert start == pytest.approx(t0, abs=1e-12) and end == pytest.approx(t1, abs=1e-12)


def test_the_curvature_part_of_the_tangent_is_finite_and_of_its_size():
    # The tangent with its curvature part is finite everywhere (a stiffness), and differs from
    # the Gauss–Newton part by ε w g ∇²g: of the size ε w |g| / ℓ of the master normal's turning
    # (ℓ = 1 mm), 1.75 π mm² the largest area (as in the Jacobian test above).
    field, loops = _two_squares()
    eps = 50.0
    field[0].values[[4, 7]] = [-0.1, 0.03]
    exact = PenaltyContact(field, loops, [(0, 1)], penalty=eps, depth=0.4, curvature=True)
    gauss_newton = PenaltyContact(field, loops, [(0, 1)], penalty=eps, depth=0.4)
    K, K_gn = exact.assemble.matrix().toarray(), gauss_newton.assemble.matrix().toarray()
    assert np.isfinite(K).all()
    neglected = eps * 1.75 * math.pi * 0.1 / 1.0
    assert 0.1 * neglected <= np.abs(K - K_gn).max() <= 1.001 * neglected
