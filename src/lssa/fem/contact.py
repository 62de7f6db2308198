"""Frictionless penalty contact between the boundaries of a 2-d (axisymmetric) mesh.

Where the sleeve's folds close on each other under pressure, the two legs of a fold touch: an
FE model without contact lets them pass through each other, and past that point it has no
physical state. :class:`PenaltyContact` is a felupe item (like :class:`~lssa.fem.ties.TieSprings`)
that keeps surfaces apart with the energy

.. math:: \\Pi_c = \\sum_i \\tfrac12\\, \\varepsilon\\, w_i\\, \\langle -g_i \\rangle^2

over the boundary nodes ``i`` (node-to-surface, both surfaces taking turns as the slave side):
``g`` is the signed distance of the node from the nearest point of the other surface (negative
inside its material), ``w`` the node's tributary area ``∫ 2π r ds`` in the reference
configuration and ``ε`` the penalty stiffness [N/mm³]. The contact pressure is ``ε |g|``: a
penalty lets the surfaces overlap by ``p / ε``, which the checks measure as penetration and which
stays a small fraction of the wall thickness (:attr:`PenaltyContact.overlap_allowed`).

**The master surface is smooth** (C¹ through the nodes, :func:`segment_curves`): over each
segment a cubic Hermite curve whose tangent at a vertex is the direction from the previous to the
next node, so that ``g`` and its normal change continuously as a node slides from one segment's
curve to the next. On a polyline the nearest segment's line changes there, and the gap with it,
by a jump: where the folds press on each other such jumps (2e-5 mm at a vertex turning by 0.26°)
stopped the paper sleeve's blocked ramp at 187.5 kPa. A straight face, however its nodes are
spaced, is its own polyline. Only a **sharp corner** (a turn of more than :data:`SHARP_TURN` in
the reference configuration: a block's corner) keeps the polyline's corner; there a node may hang
:data:`OVERHANG` of the segment over its end (a rim's node).

Over the nearest point ``s`` the curve is ``c(s) = Σ φ_k(s) x_k`` over the segment's four nodes
``v_{j-1} … v_{j+2}``, with the closest-point condition ``(x - c) · c_s = 0`` (:func:`project`).
The gradient of ``g`` is exact: ``n`` on the node and ``-φ_k n`` on the curve's nodes (the
projection's own variation drops out at the closest point). The tangent is its Gauss–Newton part
``ε w ∇g ∇gᵀ`` or, with ``curvature``, the whole Jacobian ``ε w (∇g ∇gᵀ + g ∇²g)``
(:func:`gap_hessian`).

Which pairs are searched: a node against every segment of the surfaces it is paired with but its
own two, and only where it lies within ``depth`` of the segment's curve (along the curve's
normal). ``depth`` stays under half the thinnest wall: a node deeper than that is nearer the
wall's far face, and would be pushed the wrong way.

Examples
--------
>>> import numpy as np
>>> g, xi = signed_distance(np.array([[0.5, -0.1]]), np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]))
>>> round(float(g[0]), 12), round(float(xi[0]), 12)  # the normal of a→b is (−t_y, t_x): +r here
(-0.1, 0.5)
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "PenaltyContact",
    "gap_hessian",
    "material_on_right",
    "project",
    "segment_curves",
    "signed_distance",
    "tributary_area",
]

#: The candidate search's radius exceeds the largest reach by this times the search depth, so
#: that its pairs serve the next iterations until a node moves a third of that (√2 in a norm). [-]
SEARCH_MARGIN = 0.5

#: A vertex is a sharp corner of the master surface where, in the reference configuration, the
#: surface turns by more than this; through every other vertex the curve is smooth. The sleeve's
#: sections turn by at most 27° at a vertex (the walls' ends), a block's corner by 90°. [rad]
SHARP_TURN = np.pi / 4

#: How far past a sharp corner a node still projects on the segment that ends there, as a fraction
#: of the segment (a node at a rim rests on the rim's face). [-]
OVERHANG = 0.02

# Cubic Hermite bases in powers (1, s, s², s³): h00, h10, h01, h11
_HERMITE = np.array(
    [[1.0, 0.0, -3.0, 2.0], [0.0, 1.0, -2.0, 1.0], [0.0, 0.0, 3.0, -2.0], [0.0, 0.0, -1.0, 1.0]]
)
#: A candidate faces a segment where one of its segments' normals is more than 75° from the chord's
#: normal (this cosine): the contact area asks for 120° from the curve's normal, which turns from
#: the chord's by less than 45° (a sharper vertex keeps its corner). [-]
_FACING = float(np.cos(np.radians(75.0)))
#: A projection's parameter s within round-off of a curve's end belongs to it. [-]
_ENDS = 1e-9
#: Newton iterations, at most, of the closest-point projection on a segment's curve (from the chord's).
_PROJECTION_ITERATIONS = 8


def material_on_right(loop: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """The boundary loop ordered so that the material lies on the right of each edge ``a → b``.

    A counter-clockwise cell has its material on the left of its own edges: if the loop runs
    along a cell's edge in the cell's direction, it is reversed.

    Parameters
    ----------
    loop : numpy.ndarray
        Point ids of a closed boundary loop, in either direction.
    cells : numpy.ndarray
        (ncells, 4) counter-clockwise quads (their corner ids).
    """
    loop = np.asarray(loop, dtype=int)
    a, b = int(loop[0]), int(loop[1])
    edges = np.stack([cells, np.roll(cells, -1, axis=1)], axis=-1).reshape(-1, 2)
    same = np.any((edges[:, 0] == a) & (edges[:, 1] == b))
    return loop[::-1].copy() if same else loop


def signed_distance(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Signed distance of points from segments' lines, and the projection's parameter.

    Parameters
    ----------
    x, a, b : numpy.ndarray
        (k, 2) points and segment ends. [mm]

    Returns
    -------
    g : numpy.ndarray
        ``(x - a) · n`` with ``n`` the unit normal of ``b - a`` turned by +90°. [mm]
    xi : numpy.ndarray
        ``(x - a) · (b - a) / |b - a|²`` (0 at a, 1 at b). [-]
    """
    t = b - a
    length = np.linalg.norm(t, axis=1)
    d = x - a
    return np.sum(d * _normals(a, b), axis=1), np.sum(d * t, axis=1) / length**2


def _nothing():
    """No contact: empty arrays of :meth:`PenaltyContact._records` (nodes, curve nodes, weights,
    gaps, normals, areas, the curves' coefficients, the projections' s)."""
    return (
        np.zeros(0, int),
        np.zeros((0, 4), int),
        np.zeros((0, 4)),
        np.zeros(0),
        np.zeros((0, 2)),
        np.zeros(0),
        np.zeros((0, 4, 4)),
        np.zeros(0),
    )


def _normals(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Unit normals of segments a → b, turned +90°."""
    t = b - a
    t = t / np.linalg.norm(t, axis=1)[:, None]
    return np.stack([-t[:, 1], t[:, 0]], axis=1)


def tributary_area(points: np.ndarray, loop: np.ndarray, *, halves: bool = False):
    """Surface area of revolution belonging to each node of a closed boundary loop. [mm²]

    Each node gets the half of its two segments next to it, revolved: ``∫ 2π r ds`` over a half
    segment from a node at ``r_i`` to the midpoint is ``2π (ℓ/2) (3 r_i + r_j)/4`` (r linear along
    the segment), exact for a straight segment.

    Parameters
    ----------
    points : numpy.ndarray
        (npoints, 2) coordinates (z, r). [mm]
    loop : numpy.ndarray
        Point ids in loop order (closed: the last joins the first).
    halves : bool
        Return the two halves apart: ``(ahead, behind)``, node i's part of segment (i, i+1) and
        of segment (i-1, i).

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]])  # z 0..1, r 1..2
    >>> w = tributary_area(square, np.arange(4))
    >>> bool(np.isclose(w.sum(), 2 * np.pi * 1.0 * 1 + 2 * np.pi * 2.0 * 1 + 2 * np.pi * 1.5 * 2))
    True
    """
    p = points[loop]
    q = np.roll(p, -1, axis=0)
    ell = np.linalg.norm(q - p, axis=1)
    r, r_next = p[:, 1], q[:, 1]
    ahead = 2 * np.pi * (ell / 2) * (3 * r + r_next) / 4  # node i's half of segment (i, i+1)
    behind = np.roll(2 * np.pi * (ell / 2) * (3 * r_next + r) / 4, 1)  # node i's half of segment (i-1, i)
    return (ahead, behind) if halves else ahead + behind


def segment_curves(points: np.ndarray, loop: np.ndarray):
    """The master curve of a closed boundary loop: a cubic over each segment, C¹ across vertices.

    Over segment ``j`` (``v_j → v_{j+1}``) the curve is the cubic Hermite interpolation of its
    ends with tangents ``T_j = β (v_{j+1} - v_{j-1})``, ``β = ℓ_j / (ℓ_{j-1} + ℓ_j)`` (the
    reference lengths ℓ, so that the curve is linear in the nodes and a straight face, however
    its nodes are spaced, is its polyline), or, at a sharp corner (a turn of more than
    :data:`SHARP_TURN` here), the segment's own chord: then the segment ends straight there.

    Parameters
    ----------
    points : numpy.ndarray
        (npoints, 2) reference coordinates. [mm]
    loop : numpy.ndarray
        Point ids in order.

    Returns
    -------
    nodes : numpy.ndarray
        (nsegments, 4) point ids ``v_{j-1}, v_j, v_{j+1}, v_{j+2}`` of each segment's curve.
    weights : numpy.ndarray
        (nsegments, 4, 4) ``A``: ``φ_k(s) = Σ_p A[p, k] s^p``, the curve ``c(s) = Σ φ_k(s) x_k``.
    window : numpy.ndarray
        (nsegments, 2) the range of s that is the segment's: ``[0, 1]``, and :data:`OVERHANG`
        past a sharp corner.
    stray : numpy.ndarray
        (nsegments, 2, 4) the coefficients of ``T0 - d`` and ``T1 - d`` (d the chord) over the
        four nodes: the curve strays from its chord by at most ``4/27 (|T0 - d| + |T1 - d|)``.

    Examples
    --------
    >>> import numpy as np
    >>> face = np.array([[0.0, 0.0], [1.0, 0.0], [3.0, 0.0], [3.0, 1.0]])  # a face, nodes unevenly spaced
    >>> nodes, weights, window, stray = segment_curves(face, np.arange(4))
    >>> s = 0.25  # a quarter along segment 1, from (1, 0) to (3, 0): the face is its own curve
    >>> (np.array([1, s, s**2, s**3]) @ weights[1] @ face[nodes[1]]).round(12).tolist()
    [1.5, 0.0]
    >>> window[0].round(6).tolist()  # v_0 is a sharp corner (a turn of 108°): 2 % overhang there
    [-0.02, 1.0]
    """
    loop = np.asarray(loop, dtype=int)
    p = points[loop]
    d = np.roll(p, -1, axis=0) - p  # segment j: v_j → v_{j+1}
    ell = np.linalg.norm(d, axis=1)
    d_in = np.roll(d, 1, axis=0)
    turn = np.arctan2(d_in[:, 0] * d[:, 1] - d_in[:, 1] * d[:, 0], np.sum(d_in * d, axis=1))  # at vertex j
    sharp = np.abs(turn) > SHARP_TURN
    len(loop)
    nodes = np.stack([np.roll(loop, 1), loop, np.roll(loop, -1), np.roll(loop, -2)], axis=1)
    # the tangents' coefficients over (v_{j-1}, v_j, v_{j+1}, v_{j+2})
    chord = np.array([0.0, -1.0, 1.0, 0.0])
    beta0 = ell / (np.roll(ell, 1) + ell)
    beta1 = ell / (ell + np.roll(ell, -1))
    t0 = np.where(sharp[:, None], chord, beta0[:, None] * np.array([-1.0, 0.0, 1.0, 0.0]))
    sharp_end = np.roll(sharp, -1)  # vertex j + 1
    t1 = np.where(sharp_end[:, None], chord, beta1[:, None] * np.array([0.0, -1.0, 0.0, 1.0]))
    h00, h10, h01, h11 = _HERMITE
    weights = (
        h00[None, :, None] * np.array([0.0, 1.0, 0.0, 0.0])
        + h01[None, :, None] * np.array([0.0, 0.0, 1.0, 0.0])
        + h10[None, :, None] * t0[:, None, :]
        + h11[None, :, None] * t1[:, None, :]
    )
    window = np.stack(
        [np.where(sharp, -OVERHANG, -_ENDS), np.where(sharp_end, 1.0 + OVERHANG, 1.0 + _ENDS)], axis=1
    )
    stray = np.stack([t0 - chord, t1 - chord], axis=1)  # T0 - d and T1 - d over the four nodes
    return nodes, weights, window, stray


def _curve(weights, s):
    """φ(s), φ'(s), φ''(s) of curves with the given weights: each (k, 4)."""
    a0, a1, a2, a3 = (weights[:, p] for p in range(4))
    s = s[:, None]
    return a0 + (a1 + (a2 + a3 * s) * s) * s, a1 + (2 * a2 + 3 * a3 * s) * s, 2 * a2 + 6 * a3 * s


def project(x: np.ndarray, corners: np.ndarray, weights: np.ndarray):
    """Closest-point projection of points on segments' curves (:func:`segment_curves`).

    Newton's method on ``(x - c(s)) · c_s = 0`` from the projection on the chord ``c(0) c(1)``.

    Parameters
    ----------
    x : numpy.ndarray
        (k, 2) points. [mm]
    corners : numpy.ndarray
        (k, 4, 2) the curve's nodes ``v_{j-1} … v_{j+2}``. [mm]
    weights : numpy.ndarray
        (k, 4, 4) its weights.

    Returns
    -------
    s : numpy.ndarray
        (k,) the projection's parameter; NaN where it did not converge to a nearest point.
    g : numpy.ndarray
        (k,) signed distance ``(x - c) · n``, ``n`` the curve's normal ``c_s`` turned by +90°. [mm]
    n : numpy.ndarray
        (k, 2) that unit normal.
    """
    return _project(x, np.einsum("kpj,kjd->kpd", weights, corners))


def _project(x, q):
    """:func:`project` with the curves' polynomial coefficients ``q`` ((k, 4, 2): ``c(s) = Σ q_p s^p``)."""

    def at(s):
        s = s[:, None]
        c = q[:, 0] + (q[:, 1] + (q[:, 2] + q[:, 3] * s) * s) * s
        return x - c, q[:, 1] + (2 * q[:, 2] + 3 * q[:, 3] * s) * s, 2 * q[:, 2] + 6 * q[:, 3] * s

    chord = q[:, 1] + q[:, 2] + q[:, 3]
    s = np.sum((x - q[:, 0]) * chord, axis=1) / np.sum(chord * chord, axis=1)
    todo = np.arange(len(s))  # the projections still moving (a straight segment's is done in one step)
    for _ in range(_PROJECTION_ITERATIONS):
        qt, st = q[todo], s[todo, None]
        r = x[todo] - (qt[:, 0] + (qt[:, 1] + (qt[:, 2] + qt[:, 3] * st) * st) * st)
        cs = qt[:, 1] + (2 * qt[:, 2] + 3 * qt[:, 3] * st) * st
        css = 2 * qt[:, 2] + 6 * qt[:, 3] * st
        speed = np.sum(cs * cs, axis=1)
        slope = np.sum(r * css, axis=1) - speed
        slope = np.where(slope < 0.0, slope, -speed)  # past the centre of curvature: a descent step
        step = np.sum(r * cs, axis=1) / slope
        s[todo] = np.clip(s[todo] - step, -1.0, 2.0)
        todo = todo[
            (np.abs(step) > 1e-13) & (np.abs(s[todo] - 0.5) < 1.0)
        ]  # moving, and not far off the segment
        if not todo.size:
            break
    r, cs, css = at(s)
    scale = np.sum(cs * cs, axis=1)
    nearest = np.sum(r * css, axis=1) < scale  # a minimum of the distance, not a maximum
    converged = np.abs(np.sum(r * cs, axis=1)) <= 1e-10 * scale * (
        1.0 + np.sqrt(np.sum(r * r, axis=1) / scale)
    )
    s = np.where(nearest & converged, s, np.nan)
    t = cs / np.sqrt(scale)[:, None]
    n = np.stack([-t[:, 1], t[:, 0]], axis=1)
    return s, np.sum(r * n, axis=1), n


def gap_hessian(x: np.ndarray, corners: np.ndarray, weights: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Second derivatives of the gap ``g = (x - c(s*)) · n`` over the node and the curve's nodes.

    With ``A`` the derivative of ``x - c`` at fixed s over ``(x, v_{j-1}, …, v_{j+2})``,
    ``c_s = ∂c/∂s``, ``τ = c_s/|c_s|``, ``u = (0, φ'_k n …)``, ``v = Aᵀ τ``,
    ``κ = n · c_ss`` and ``μ = |c_s|² - g κ`` (from the closest-point condition's variation,
    ``∂s = (|c_s| v + g u)/μ``, and the normal's turning, ``∂n = -τ (n · ∂c_s)/|c_s|``):

    ``∇²g = -(|c_s|/μ)(u vᵀ + v uᵀ) - (g/μ) u uᵀ - (κ/μ) v vᵀ``.

    On a straight segment (``κ = 0``, ``c_s = b - a``) this is the segment line's Hessian: the
    normal turning with the segment and the projection sliding along it.

    Parameters
    ----------
    x : numpy.ndarray
        (k, 2) nodes. [mm]
    corners, weights : numpy.ndarray
        (k, 4, 2) and (k, 4, 4): the curves' nodes and weights (:func:`segment_curves`).
    s : numpy.ndarray
        (k,) the projections' parameters (:func:`project`).

    Returns
    -------
    numpy.ndarray
        (k, 10, 10), rows and columns ``(x, v_{j-1}, v_j, v_{j+1}, v_{j+2})``, z then r of each. [1/mm]
    """
    phi, dphi, ddphi = _curve(weights, s)
    cs = np.einsum("kj,kjd->kd", dphi, corners)
    css = np.einsum("kj,kjd->kd", ddphi, corners)
    length = np.sqrt(np.sum(cs * cs, axis=1))
    tau = cs / length[:, None]
    n = np.stack([-tau[:, 1], tau[:, 0]], axis=1)
    r = x - np.einsum("kj,kjd->kd", phi, corners)
    g = np.sum(r * n, axis=1)
    kappa = np.sum(n * css, axis=1)
    mu = length**2 - g * kappa
    coef_a = np.concatenate([np.ones((len(s), 1)), -phi], axis=1)  # (k, 5): A = coef ⊗ I
    coef_u = np.concatenate([np.zeros((len(s), 1)), dphi], axis=1)
    u = (coef_u[:, :, None] * n[:, None, :]).reshape(len(s), -1)
    v = (coef_a[:, :, None] * tau[:, None, :]).reshape(len(s), -1)
    uv = u[:, :, None] * v[:, None, :]
    return (
        -(length / mu)[:, None, None] * (uv + np.swapaxes(uv, 1, 2))
        - (g / mu)[:, None, None] * u[:, :, None] * u[:, None, :]
        - (kappa / mu)[:, None, None] * v[:, :, None] * v[:, None, :]
    )


class PenaltyContact:
    """A felupe item: frictionless node-to-surface penalty contact between boundary loops.

    Parameters
    ----------
    field : felupe.FieldContainer
        With one 2-d displacement field (dof ``2 point + component``).
    loops : sequence of numpy.ndarray
        Closed boundary loops (point ids in order, all the same orientation: material on the
        right of ``a → b``, so that ``n`` points out of the material).
    pairs : sequence of (int, int)
        Which loops can touch which: ``(k, k)`` is self-contact of loop k, ``(k, m)`` contact of
        loop k's nodes with loop m's surface and the other way round.
    penalty : float
        ε, contact pressure per overlap. [N/mm³]
    depth : float
        Deepest overlap that is still contact (less than half the thinnest wall). [mm]
    curvature : bool
        The tangent with its curvature part ``ε w g ∇²g`` (the Jacobian of the contact force),
        or only its Gauss–Newton part ``ε w ∇g ∇gᵀ`` (positive semi-definite); the attribute of
        the same name can be switched between solves.
    """

    def __init__(self, field, loops, pairs, *, penalty: float, depth: float, curvature: bool = False):
        from felupe.mechanics import Assemble, Results

        self.field = field
        X = field[0].region.mesh.points
        self.loops = [np.asarray(loop, dtype=int) for loop in loops]
        self.pairs = [(int(k), int(m)) for k, m in pairs]
        self.penalty = float(penalty)
        self.depth = float(depth)
        self.curvature = bool(curvature)
        self.halves = [tributary_area(X, loop, halves=True) for loop in self.loops]
        self.curves = [segment_curves(X, loop) for loop in self.loops]
        self.assemble = Assemble(vector=self._vector, matrix=self._matrix)
        self.results = Results()
        self._ndof = field[0].values.size
        self._last = None  # (x, contacts) of the last search
        self._cached = {}  # (slave, master) -> candidate pairs, the positions and the radius they were found at
        self._scale = float(np.ptp(X, axis=0).max())  # the section's size [mm]

    @property
    def overlap_allowed(self) -> float:
        """The overlap a contact pressure of 1 MPa costs, ``1 / ε`` (both sides counted). [mm]"""
        return 1.0 / self.penalty

    def _x(self) -> np.ndarray:
        return self.field[0].region.mesh.points + self.field[0].values

    def active(self):
        """Active contacts now: node ids, the (k, 4) master nodes ``v_{j-1} … v_{j+2}`` of the
        segment's curve and their weights φ (the nearest point is ``Σ φ_k x_k``), g, normal,
        area. [mm, mm²]"""
        return self._records()[:6]

    def _records(self):
        """:meth:`active`'s arrays, and the curves' weights and the projections' s."""
        x = self._x()
        if self._last is not None and np.array_equal(
            self._last[0], x
        ):  # the residual's state, again for the tangent
            return self._last[1]
        self._last = (x.copy(), self._active(x))
        return self._last[1]

    def _active(self, x):
        found = []
        if not np.all(np.abs(x) < 1e6 * self._scale):  # a diverged trial increment: its residual fails anyway
            return _nothing()
        for k, m in self.pairs:
            for slave, master in ((k, m), (m, k)) if k != m else ((k, k),):
                found.append(self._search(x, slave, master))
        if not found:
            return _nothing()
        return tuple(np.concatenate(parts) for parts in zip(*found))

    def _candidates(self, x, slave: int, master: int, mid, reach):
        """(segment, slave position) pairs whose node lies within the segment's reach of its midpoint.

        From a k-d tree search with a radius :data:`SEARCH_MARGIN` times the depth wider, kept
        while no node has moved a third of that margin since: within it every pair that is
        within reach now was within the wider radius then (a node and a midpoint each move at
        most that far, and the reach by half of it).
        """
        from scipy.spatial import cKDTree

        nodes = self.loops[slave]
        cached = self._cached.get((slave, master))
        if cached is not None:
            pairs, x0, radius = cached
            moved = float(np.abs(x - x0).max())  # the max norm bounds each point's move by √2 of it
            if float(reach.max()) + 3.0 * np.sqrt(2.0) * moved > radius:
                cached = None
        if cached is None:
            radius = float(reach.max()) + SEARCH_MARGIN * self.depth
            found = cKDTree(mid).sparse_distance_matrix(cKDTree(x[nodes]), radius, output_type="ndarray")
            pairs = np.stack([found["i"], found["j"]]).astype(int)
            self._cached[(slave, master)] = (pairs, x.copy(), radius)
        seg, i = pairs
        d = mid[seg] - x[nodes[i]]
        inside = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2) <= reach[seg]
        return seg[inside], i[inside]

    def _search(self, x, slave: int, master: int):
        nodes, ends = self.loops[slave], self.loops[master]
        a, b = x[ends], x[np.roll(ends, -1)]
        length = np.linalg.norm(b - a, axis=1)
        # candidate pairs: the nodes within half a segment (plus the search depth) of its midpoint
        seg, i = self._candidates(x, slave, master, 0.5 * (a + b), 0.5 * length + self.depth)
        corners, weights, window, stray = self.curves[master]
        node = nodes[i]
        # near the segment's chord (the curve strays from it by h10 (T0 - d) + h11 (T1 - d), at
        # most 4/27 (|T0 - d| + |T1 - d|)), facing it (one of the node's two segments' normals
        # more than 75° from the chord's: the area below asks for 120° from the curve's, which
        # turns from the chord's by less than 45°), and not one of the node's own two segments; a
        # node may shape, through a tangent, the curve of the segment beyond its neighbour's (at a
        # fold's tip on a coarse mesh the other leg is that near): its two parts of ∇g add up
        xc = x[corners]  # each segment's curve: its coefficients and how far it strays from its chord
        q = np.einsum("spj,sjd->spd", weights, xc)
        far = np.linalg.norm(np.einsum("sek,skd->sed", stray, xc), axis=2).sum(axis=1) * (4 / 27)
        n_slave = _normals(x[nodes], x[np.roll(nodes, -1)])  # each slave segment's (i → i + 1)
        n_behind = np.roll(n_slave, 1, axis=0)  # the one before it (i - 1 → i)
        across, along = signed_distance(x[node], a[seg], b[seg])
        chord = _normals(a, b)[seg]
        facing = (np.sum(n_slave[i] * chord, axis=1) < _FACING) | (
            np.sum(n_behind[i] * chord, axis=1) < _FACING
        )
        keep = (np.abs(along - 0.5) <= 1.5) & (np.abs(across) <= self.depth + far[seg]) & facing
        keep &= (corners[seg, 1] != node) & (corners[seg, 2] != node)  # the node's own segments: no contact
        seg, i, node = seg[keep], i[keep], node[keep]
        s, g, n = _project(x[node], q[seg])
        # the node's area: the halves of its two segments that face the master surface (their
        # normals within 60° of opposite; a rim's side face is not its contact face)
        ahead, behind = self.halves[slave]
        w = ahead[i] * (np.sum(n_slave[i] * n, axis=1) < -0.5) + behind[i] * (
            np.sum(n_behind[i] * n, axis=1) < -0.5
        )
        lo, hi = window[seg].T
        ok = (s >= lo) & (s <= hi) & (np.abs(g) < self.depth) & (w > 0.0)  # s is NaN where no nearest point
        seg, node, s, g, n, w = seg[ok], node[ok], s[ok], g[ok], n[ok], w[ok]
        # each node: the nearest surface decides (inside only if that one says so); a tie (a node
        # at a vertex, seen from both its segments) to the first segment
        order = np.lexsort((seg, np.abs(g), node))
        first = np.ones(len(order), dtype=bool)
        first[1:] = node[order][1:] != node[order][:-1]
        pick = order[first]
        pick = pick[g[pick] < 0.0]
        seg = seg[pick]
        phi = _curve(weights[seg], s[pick])[0]
        return node[pick], corners[seg], phi, g[pick], n[pick], w[pick], weights[seg], s[pick]

    def pressure(self) -> float:
        """Largest contact pressure now, ε |g|. [MPa]"""
        g = self.active()[3]
        return float(self.penalty * np.max(-g)) if len(g) else 0.0

    def _blocks(self):
        node, master, phi, g, n, w, _, _ = self._records()
        coef = np.concatenate([np.ones((len(node), 1)), -phi], axis=1)
        grad = (coef[:, :, None] * n[:, None, :]).reshape(-1, 10)  # ∂g/∂(x, v_{j-1}, …, v_{j+2})
        points = np.concatenate([node[:, None], master], axis=1)
        dofs = np.stack([2 * points, 2 * points + 1], axis=2).reshape(-1, 10)
        return dofs, grad, self.penalty * w, g

    def _vector(self, field=None, parallel=False, **kwargs):
        from scipy.sparse import csr_matrix

        if field is not None:
            self.field = field
        dofs, grad, k, g = self._blocks()
        values = ((k * g)[:, None] * grad).ravel()
        rows = dofs.ravel()
        self.results.force = csr_matrix((values, (rows, np.zeros_like(rows))), shape=(self._ndof, 1))
        return self.results.force

    def _matrix(self, field=None, parallel=False, **kwargs):
        from scipy.sparse import csr_matrix

        if field is not None:
            self.field = field
        dofs, grad, k, g = self._blocks()
        full = k[:, None, None] * grad[:, :, None] * grad[:, None, :]
        if self.curvature and len(g):
            node, master, _, _, _, _, weights, s = self._records()
            x = self._x()
            full += (k * g)[:, None, None] * gap_hessian(x[node], x[master], weights, s)
        rows = np.repeat(dofs, 10, axis=1).ravel()
        cols = np.tile(dofs, (1, 10)).ravel()
        self.results.stiffness = csr_matrix((full.ravel(), (rows, cols)), shape=(self._ndof, self._ndof))
        return self.results.stiffness
