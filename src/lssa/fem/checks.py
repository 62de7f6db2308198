"""What every converged FE point is checked for: stability, self-penetration, chamber volume.

* **Stability**: the tangent stiffness on the free degrees of freedom must be positive definite.
  Its inertia (the number of negative eigenvalues) comes from one sparse LDLᵀ-type factorization
  (SuperLU with diagonal pivots on a symmetric ordering: by Sylvester's law of inertia the signs
  of the pivots are those of the eigenvalues), and the eigenvalue nearest zero from a sparse
  shift-invert Lanczos (:func:`scipy.sparse.linalg.eigsh` at ``sigma = 0``, its inverse the solves
  with that same factorization). No dense eigen solve: a point of the sleeve costs one sparse
  factorization of a few thousand unknowns and its solves (about 10 ms).
* **Penetration**: a boundary node of the deformed section that lies inside a cell it does not
  belong to has passed through the material; its depth is its distance to the nearest boundary
  edge that is not its own. The measure is the largest depth [mm], 0 when nothing crosses.
* **Chamber volume**: of the solid of revolution enclosed by the chamber surface (Pappus). [mm³]

Examples
--------
>>> import numpy as np
>>> square = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 2.0], [0.0, 2.0]])  # z 0..1, r 1..2
>>> round(float(revolved_volume(square)), 6) == round(np.pi * (4 - 1), 6)  # π (r2² - r1²) h
True
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Stability", "lowest_mode", "stability", "penetration", "revolved_volume"]


@dataclass(frozen=True)
class Stability:
    """Inertia and lowest eigenvalue of a tangent on the free degrees of freedom.

    Attributes
    ----------
    stable : bool
        No negative eigenvalue, and the factorization met no zero pivot (a tangent that needs one,
        singular or calling for an off-diagonal pivot, is not positive definite).
    negative : int
        Number of negative eigenvalues; where the pivots cannot count them (a zero pivot), the
        number among the eigenvalues found near zero. [-]
    min_eigenvalue : float
        The lowest eigenvalue found near zero. [N/mm]
    """

    stable: bool
    negative: int
    min_eigenvalue: float


def _symmetric_lu(K):
    """SuperLU of a sparse symmetric matrix with diagonal pivots on a symmetric ordering (an LDLᵀ in effect)."""
    from scipy.sparse.linalg import splu

    return splu(K.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})


def _negative_pivots(lu) -> int:
    """Negative eigenvalues from the pivots of a symmetric LU (-1 if it pivoted off the diagonal)."""
    if not np.array_equal(lu.perm_r, lu.perm_c):  # off-diagonal pivots: not an LDLᵀ, no inertia
        return -1
    return int(np.count_nonzero(lu.U.diagonal() < 0))


def _inertia(K) -> int:
    """Negative eigenvalues of a sparse symmetric matrix from the pivots of one factorization."""
    return _negative_pivots(_symmetric_lu(K))


def _lanczos_vectors(k: int, n: int) -> int:
    """Lanczos vectors of a shift-invert :func:`~scipy.sparse.linalg.eigsh` for the k eigenvalues
    nearest the shift: 2k + 1, at least 8 (ARPACK's default, 20, costs 21 solves where 9 give the
    sleeve's lowest eigenvalue to the same 10 digits). [-]"""
    return min(n, max(2 * k + 1, 8))


#: Restarts of the stability check's ARPACK at most (its default, 10 n, let a tangent of a material
#: with a negative shear modulus run for many minutes; a tangent of the sleeve needs a few). [-]
LANCZOS_RESTARTS = 1000
#: Tangents up to this size are solved dense (``numpy.linalg.eigh``) by :func:`lowest_mode`: a
#: shift-invert finds only k < n - 1 eigenpairs, which for a few DOFs need not hold the lowest. [-]
DENSE_MODES = 64


def _start(n: int) -> np.ndarray:
    """The Lanczos start vector of every eigen search: fixed pseudo-random (seed 0).

    scipy's default draws it from fresh entropy, so that round-off in the eigenvalues, the sign
    of an eigenvector and hence a branch switch past a snap changed from one run to the next
    (measured: the paper sleeve's shipped section landed on 122.4 N at 125 kPa in some runs and
    on 118.4 N, after which the extension case failed, in others). A random vector (not ones) so
    that it is not orthogonal to a mode by symmetry.
    """
    return np.random.default_rng(0).uniform(-1.0, 1.0, n)


def _symmetric_part(K):
    """½ (K + Kᵀ) as a float CSR matrix."""
    import scipy.sparse as sp

    K = sp.csr_matrix(K, dtype=float)
    return 0.5 * (K + K.T)


def _factorized(K):
    """``(lu, negative)``: the symmetric LU and the negative eigenvalues its pivots count (-1 if
    they cannot); ``(None, -1)`` where K is exactly singular."""
    try:
        lu = _symmetric_lu(K)
    except RuntimeError:
        return None, -1
    return lu, _negative_pivots(lu)


def _near_zero(K, lu, negative: int, k: int, *, below: int, scale: float, vectors: bool):
    """eigsh's k eigenvalues (and vectors) nearest 0, by shift-invert with the factorization `lu`
    where its pivots count the `negative` eigenvalues and that many negative ones are among them;
    else the `below` nearest ``-1e-6 scale`` (a negative one lies further out, or no inertia)."""
    from scipy.sparse.linalg import LinearOperator, eigsh

    n = K.shape[0]
    options = {"which": "LM", "tol": 1e-8, "maxiter": LANCZOS_RESTARTS, "return_eigenvectors": vectors}
    if negative >= 0:
        inverse = LinearOperator(K.shape, matvec=lu.solve, dtype=float)
        found = eigsh(K, k=k, sigma=0.0, OPinv=inverse, ncv=_lanczos_vectors(k, n), v0=_start(n), **options)
        if np.count_nonzero((found[0] if vectors else found) < 0) >= negative:
            return found
    return eigsh(K, k=below, sigma=-1e-6 * scale, ncv=_lanczos_vectors(below, n), v0=_start(n), **options)


def stability(K, *, scale: float | None = None, lu=None) -> Stability:
    """Check a tangent stiffness on the free degrees of freedom.

    Parameters
    ----------
    K : scipy sparse matrix
        (n, n) tangent on the free DOFs; its symmetric part is checked (a closed chamber's
        follower pressure is conservative: its stiffness is symmetric up to round-off). [N/mm]
    scale : float, optional
        A typical diagonal entry. The eigen solve looks near 0 with the factorization's solves;
        where the pivots cannot count the inertia, or it finds fewer negative eigenvalues than
        they count, it looks near ``-1e-6 scale`` (default: the mean absolute diagonal). [N/mm]
    lu : scipy.sparse.linalg.SuperLU, optional
        A factorization of K itself on a symmetric ordering with diagonal pivots, made already
        (the Newton solve's of the same tangent): used instead of factorizing the symmetric part
        (K symmetric to round-off, 1e-16 of its largest entry on the sleeve).

    Returns
    -------
    Stability

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> stability(sp.diags([2.0, 1.0, 3.0])).min_eigenvalue
    1.0
    >>> s = stability(sp.diags([2.0, -0.5, 3.0, 4.0]))
    >>> s.stable, s.negative, s.min_eigenvalue
    (False, 1, -0.5)
    """
    from scipy.sparse.linalg import ArpackNoConvergence

    if lu is None:
        K = _symmetric_part(K)
        lu, negative = _factorized(K)
    else:
        negative = _negative_pivots(lu)
    diag = np.abs(K.diagonal())
    if scale is None:
        scale = float(diag.mean()) if diag.size else 1.0
    # a zero pivot on a symmetric ordering: some leading minor is singular, so K is not positive
    # definite whatever the eigenvalues found near zero say
    counted = negative >= 0
    n = K.shape[0]
    if n <= 3:
        values = np.linalg.eigvalsh(K.toarray())
    else:
        k = min(max(negative, 0) + 1, n - 2)
        try:  # shift-invert at 0 with the factorization the inertia came from (fast)
            values = _near_zero(K, lu, negative, k, below=k, scale=scale, vectors=False)
        except (ArpackNoConvergence, RuntimeError) as exc:  # a singular shift: the tangent is singular there
            # what converged (an array, possibly empty), else nothing found: 0
            found = np.ravel(np.asarray(getattr(exc, "eigenvalues", ()), dtype=float))
            values = found if found.size else np.zeros(1)
    low = float(np.min(values))
    if not counted:  # no inertia from the pivots: the eigenvalues found decide the count
        negative = int(np.count_nonzero(values < 0))
    return Stability(
        stable=bool(counted and negative == 0 and low > 0), negative=negative, min_eigenvalue=low
    )


def lowest_mode(K) -> tuple[float, np.ndarray]:
    """The lowest eigenvalue of a sparse symmetric tangent and its unit eigenvector (shift-invert).

    Parameters
    ----------
    K : scipy sparse matrix
        (n, n) tangent on the free DOFs. [N/mm]

    Returns
    -------
    value : float
        [N/mm]
    vector : numpy.ndarray
        (n,) unit eigenvector.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> value, vector = lowest_mode(sp.diags([2.0, -0.5, 3.0, 4.0, 5.0]))
    >>> round(value, 12), [round(abs(float(v)), 12) for v in vector]
    (-0.5, [0.0, 1.0, 0.0, 0.0, 0.0])
    """
    from scipy.sparse.linalg import eigsh

    K = _symmetric_part(K)
    scale = float(np.abs(K.diagonal()).mean()) or 1.0
    n = K.shape[0]
    if n <= DENSE_MODES:
        values, vectors = np.linalg.eigh(K.toarray())
    else:
        # shift-invert at 0 with the symmetric factorization: the pivots count the negative
        # eigenvalues, so the lowest is found once that many negative ones are among those nearest
        # 0 (the sleeve's at a bifurcation: 0.01 s against 0.6 s at the shift below). Else the
        # few nearest a small negative shift, which hold it for a tangent near stability (a shift
        # below the spectrum's lower end would need its bound).
        lu, negative = _factorized(K)
        values, vectors = _near_zero(
            K, lu, negative, min(negative + 2, n - 2), below=min(4, n - 2), scale=scale, vectors=True
        )
        if np.count_nonzero(values < 0) < negative:
            # a negative eigenvalue lies further from 0 than those found (behind a cluster of small
            # ones): Lanczos on the smallest algebraic end itself, slower but sure to reach it
            values, vectors = eigsh(K, k=1, which="SA", tol=1e-10, maxiter=LANCZOS_RESTARTS * n, v0=_start(n))
    i = int(np.argmin(values))
    vector = vectors[:, i] / np.linalg.norm(vectors[:, i])
    # an eigenvector's sign is arbitrary: its largest component positive, so that a push along it
    # goes the same way on every run
    return float(values[i]), vector * np.sign(vector[np.argmax(np.abs(vector))])


def revolved_volume(loop: np.ndarray) -> float:
    """Volume of the solid of revolution of a closed polygon in the (z, r) half-plane. [mm³]

    ``V = 2π ∬ r dz dr`` by Green's theorem over the polygon's edges (either orientation).

    Parameters
    ----------
    loop : numpy.ndarray
        (k, 2) vertices (z, r) of the closed polygon, r >= 0. [mm]
    """
    z, r = loop[:, 0], loop[:, 1]
    z1, r1 = np.roll(z, -1), np.roll(r, -1)
    # ∬ r dA = (1/6) Σ (z_i r_{i+1} - z_{i+1} r_i)(r_i + r_{i+1})
    return float(abs(np.pi / 3 * np.sum((z * r1 - z1 * r) * (r + r1))))


def penetration(points: np.ndarray, cells: np.ndarray, loops: list[np.ndarray]) -> tuple[float, int]:
    """Self-penetration of a deformed 2-d mesh: the deepest boundary node inside foreign cells.

    Parameters
    ----------
    points : numpy.ndarray
        (npoints, 2) deformed coordinates. [mm]
    cells : numpy.ndarray
        (ncells, 4) quads.
    loops : list of numpy.ndarray
        The boundary loops (point ids in order).

    Returns
    -------
    depth : float
        Largest distance of a penetrating node to the nearest boundary edge not its own. [mm]
    count : int
        Number of penetrating boundary nodes. [-]

    Examples
    --------
    >>> import numpy as np
    >>> pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.4], [2, 0.4], [2, 0.6], [0.5, 0.6]], float)
    >>> cells = np.array([[0, 1, 2, 3], [4, 5, 6, 7]])
    >>> depth, count = penetration(pts, cells, [np.array([0, 1, 2, 3]), np.array([4, 5, 6, 7])])
    >>> round(depth, 3), count  # nodes 4 and 7 lie 0.4 mm inside the first square
    (0.4, 2)
    """
    nodes = np.unique(np.concatenate(loops))
    p = points[nodes]
    q = points[cells]  # (ncells, 4, 2)
    lo, hi = q.min(axis=1), q.max(axis=1)
    tol = 1e-9 * float(np.ptp(points, axis=0).max() or 1.0)
    # candidates: the nodes within a cell's circumscribed circle (a k-d tree), then its bounding box
    from scipy.spatial import cKDTree

    centre = 0.5 * (lo + hi)
    radius = 0.5 * np.linalg.norm(hi - lo, axis=1) + tol
    pairs = cKDTree(centre).sparse_distance_matrix(cKDTree(p), float(radius.max()), output_type="ndarray")
    c, i = pairs["i"].astype(int), pairs["j"].astype(int)
    inbox = np.all((p[i] >= lo[c] - tol) & (p[i] <= hi[c] + tol), axis=-1)
    i, c = i[inbox], c[inbox]
    if i.size:
        own = np.any(cells[c] == nodes[i, None], axis=1)
        i, c = i[~own], c[~own]
    if i.size:
        a = q[c]
        b = np.roll(a, -1, axis=1)
        cross = (b[..., 0] - a[..., 0]) * (p[i, None, 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (
            p[i, None, 0] - a[..., 0]
        )
        scale = tol * np.linalg.norm(b - a, axis=-1)
        inside = np.all(cross >= -scale, axis=1) | np.all(cross <= scale, axis=1)  # on an edge counts
        i, c = i[inside], c[inside]
    if not i.size:
        return 0.0, 0
    # depth: distance to the penetrated cell's boundary edges (the surface passed through)
    boundary = set()
    for loop in loops:
        nxt = np.roll(loop, -1)
        boundary.update(zip(np.minimum(loop, nxt).tolist(), np.maximum(loop, nxt).tolist()))
    ia, ib = cells[c], np.roll(cells[c], -1, axis=1)  # (k, 4) edges of each penetrated cell
    is_boundary = np.array(
        [[(min(x, y), max(x, y)) in boundary for x, y in zip(ra, rb)] for ra, rb in zip(ia, ib)]
    )
    is_boundary[~is_boundary.any(axis=1)] = True  # no boundary edge: the nearest of the cell's edges
    a, b = points[ia], points[ib]
    x = p[i][:, None, :]
    ab = b - a
    t = np.clip(np.sum((x - a) * ab, axis=-1) / np.maximum(np.sum(ab * ab, axis=-1), 1e-300), 0, 1)
    d = np.linalg.norm(x - (a + t[..., None] * ab), axis=-1)
    d[~is_boundary] = np.inf
    depth = np.zeros(len(nodes))
    np.maximum.at(depth, i, d.min(axis=1))
    return float(depth.max()), int(np.count_nonzero(depth > 0))
