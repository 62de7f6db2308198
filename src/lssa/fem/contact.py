"""Frictionless penalty contact between boundary polylines of a 2-d (axisymmetric) mesh.

Where the sleeve's folds close on each other under pressure, the two legs of a fold touch: an
FE model without contact lets them pass through each other, and past that point it has no
physical state. :class:`PenaltyContact` is a felupe item (like :class:`~lssa.fem.ties.TieSprings`)
that keeps surfaces apart with the energy

.. math:: \\Pi_c = \\sum_i \\tfrac12\\, \\varepsilon\\, w_i\\, \\langle -g_i \\rangle^2

over the boundary nodes ``i`` (node-to-segment, both surfaces taking turns as the slave side): ``g``
is the signed distance of the node from the nearest segment of the other surface (negative inside
its material), ``w`` the node's tributary area ``∫ 2π r ds`` in the reference configuration and
``ε`` the penalty stiffness [N/mm³]. The contact pressure is ``ε |g|``: a penalty lets the
surfaces overlap by ``p / ε``, which the checks measure as penetration and which stays a small
fraction of the wall thickness (:attr:`PenaltyContact.overlap_allowed`). The gradient of ``g``
with respect to the node and the segment's ends ``a, b`` is exact (``n``, ``-(1-ξ) n``,
``-ξ n`` with ``ξ`` the projection's parameter on the segment); the tangent keeps its
Gauss–Newton part ``ε w ∇g ∇gᵀ`` (the curvature terms scale with ``g`` and vanish at contact).

Which pairs are searched: a node against every segment of the surfaces it is paired with, except
the two segments it belongs to, and only where it lies within ``depth`` of the segment's line over
the segment (``0 ≤ ξ ≤ 1``). ``depth`` stays under half the thinnest wall: a node deeper than
that is nearer the wall's far face, and would be pushed the wrong way.

Examples
--------
>>> import numpy as np
>>> g, xi = signed_distance(np.array([[0.5, -0.1]]), np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]]))
>>> round(float(g[0]), 12), round(float(xi[0]), 12)  # the normal of a→b is (−t_y, t_x): +r here
(-0.1, 0.5)
"""

from __future__ import annotations

import numpy as np

__all__ = ["PenaltyContact", "material_on_right", "signed_distance", "tributary_area"]

#: The candidate search's radius exceeds the largest reach by this times the search depth, so
#: that its pairs serve the next iterations until a node moves a third of that (√2 in a norm). [-]
SEARCH_MARGIN = 0.5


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
    """No contact: empty node, segment-end, ξ, g, normal and area arrays."""
    return (np.zeros(0, int),) * 3 + (np.zeros(0),) * 2 + (np.zeros((0, 2)), np.zeros(0))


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


class PenaltyContact:
    """A felupe item: frictionless node-to-segment penalty contact between boundary loops.

    Parameters
    ----------
    field : felupe.FieldContainer
        With one 2-d displacement field (dof ``2 point + component``).
    loops : sequence of numpy.ndarray
        Closed boundary loops (point ids in order, all the same orientation: material on the
        right of ``a → b``, so that ``n`` points out of the material).
    pairs : sequence of (int, int)
        Which loops can touch which: ``(k, k)`` is self-contact of loop k, ``(k, m)`` contact of
        loop k's nodes with loop m's segments and the other way round.
    penalty : float
        ε, contact pressure per overlap. [N/mm³]
    depth : float
        Deepest overlap that is still contact (less than half the thinnest wall). [mm]
    """

    def __init__(self, field, loops, pairs, *, penalty: float, depth: float):
        from felupe.mechanics._helpers import Assemble, Results

        self.field = field
        X = field[0].region.mesh.points
        self.loops = [np.asarray(loop, dtype=int) for loop in loops]
        self.pairs = [(int(k), int(m)) for k, m in pairs]
        self.penalty = float(penalty)
        self.depth = float(depth)
        self.halves = [tributary_area(X, loop, halves=True) for loop in self.loops]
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
        """Active contacts now: node ids, segment ends (a, b), ξ, g, normal, area. [mm, mm²]"""
        x = self._x()
        if self._last is not None and np.array_equal(self._last[0], x):  # the residual's state, again for the tangent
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
        return tuple(np.concatenate(parts) for parts in zip(*found)) if found else _nothing()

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
        a_id, b_id = ends, np.roll(ends, -1)
        a, b = x[a_id], x[b_id]
        t = b - a
        length = np.linalg.norm(t, axis=1)
        normal = _normals(a, b)
        # candidate pairs: the nodes within half a segment (plus the search depth) of its midpoint
        seg, i = self._candidates(x, slave, master, 0.5 * (a + b), 0.5 * length + self.depth)
        node = nodes[i]
        keep = (node != a_id[seg]) & (node != b_id[seg])
        i, seg, node = i[keep], seg[keep], node[keep]
        d = x[node] - a[seg]  # signed_distance, with each segment's normal and length formed once
        g, xi = np.sum(d * normal[seg], axis=1), np.sum(d * t[seg], axis=1) / length[seg] ** 2
        # the node's area: the halves of its two segments that face the master segment (their
        # normals within 60° of opposite; a rim's side face is not its contact face)
        n_slave = normal if slave == master else _normals(x[nodes], x[np.roll(nodes, -1)])
        n_master = normal[seg]
        ahead, behind = self.halves[slave]
        w = ahead[i] * (np.sum(n_slave[i] * n_master, axis=1) < -0.5) + behind[i] * (
            np.sum(np.roll(n_slave, 1, axis=0)[i] * n_master, axis=1) < -0.5
        )
        # a node over a segment's end belongs to both neighbours, and a node at a rim to the
        # rim's segment though it may hang over its end by a little: 2 % of the segment
        ok = (xi >= -0.02) & (xi <= 1.02) & (np.abs(g) < self.depth) & (w > 0.0)
        i, seg, node, g, xi, w = i[ok], seg[ok], node[ok], g[ok], np.clip(xi[ok], 0.0, 1.0), w[ok]
        # each node: the nearest surface decides (inside only if that one says so)
        order = np.lexsort((np.abs(g), node))
        first = np.ones(len(order), dtype=bool)
        first[1:] = node[order][1:] != node[order][:-1]
        pick = order[first]
        pick = pick[g[pick] < 0.0]
        n = normal[seg[pick]]
        return node[pick], a_id[seg[pick]], b_id[seg[pick]], xi[pick], g[pick], n, w[pick]

    def pressure(self) -> float:
        """Largest contact pressure now, ε |g|. [MPa]"""
        _, _, _, _, g, _, _ = self.active()
        return float(self.penalty * np.max(-g)) if len(g) else 0.0

    def _blocks(self):
        node, a, b, xi, g, n, w = self.active()
        grad = np.concatenate([n, -(1 - xi)[:, None] * n, -xi[:, None] * n], axis=1)  # (k, 6): ∂g/∂(x, a, b)
        dofs = np.stack([2 * node, 2 * node + 1, 2 * a, 2 * a + 1, 2 * b, 2 * b + 1], axis=1)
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
        dofs, grad, k, _ = self._blocks()
        full = k[:, None, None] * grad[:, :, None] * grad[:, None, :]
        rows = np.repeat(dofs, 6, axis=1).ravel()
        cols = np.tile(dofs, (1, 6)).ravel()
        self.results.stiffness = csr_matrix((full.ravel(), (rows, cols)), shape=(self._ndof, self._ndof))
        return self.results.stiffness
