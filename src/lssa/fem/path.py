"""Path following through limit points: volume control of a pressurized chamber.

Under pressure control a pressure that passes a limit point (a maximum of the pressure along
the path, as an inflating thin membrane has) cannot be followed: Newton's method has no
neighbouring solution at a higher pressure and the tangent turns singular. A pneumatic chamber is
naturally driven by the air it holds: prescribing the chamber **volume** V and solving for the
pressure p as an unknown follows the path through such a point. The bordered system at each
Newton iteration is

    [ K(u, p)   g(u) ] [Δu]     [ r(u) + p g(u) ]
    [ g(u)ᵀ     0    ] [Δp] = - [ V(u) - V*     ]

on the free degrees of freedom, with ``g = ∂V/∂u`` the pressure's load vector at unit pressure
(for a closed chamber surface the work of the pressure is ``p dV``, so the same vector appears
in both places and the system is symmetric), K the tangent of the solid (and ties) plus ``p``
times that of the follower pressure. It is solved by block elimination with one sparse LU of
``K`` per iteration (two solves). Where K itself is singular (exactly at the limit point) the
LU fails; steps land there with probability zero.

This is a generic felupe-item solver: :func:`follow_volume` takes the solid items, the pressure
item and the chamber's volume function.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..units import convert

__all__ = ["PathPoint", "Relaxation", "follow_volume"]


@dataclass(frozen=True)
class PathPoint:
    """A converged point of a volume-controlled path.

    Attributes
    ----------
    volume : float
        Chamber volume prescribed and reached. [mm³]
    pressure : float
        The chamber pressure that holds it, positive where it inflates the chamber. [MPa]
    iterations : int
        Newton iterations spent on the point, failed attempts included. [-]
    """

    volume: float
    pressure: float
    iterations: int


class Relaxation:
    """A felupe item: a viscous pull ``c (u - u_prev)`` towards the last state (pseudo-time).

    Added to a static problem it makes each solve the minimization of the energy plus
    ``½ c |u - u_prev|²``: with c above the magnitude of the lowest negative eigenvalue the
    tangent is positive definite, and repeated solves (``u_prev`` updated after each) descend
    from an unstable equilibrium to a stable one nearby, where the pull vanishes. Points are
    recorded only after a solve without it (:meth:`SleeveModel._switch_branch`).

    Parameters
    ----------
    field : felupe.FieldContainer
    c : float
        Stiffness of the pull per degree of freedom. [N/mm]
    """

    def __init__(self, field, c: float):
        from felupe.mechanics import Assemble, Results

        self.field = field
        self.c = float(c)
        self.previous = field[0].values.copy()
        self.assemble = Assemble(vector=self._vector, matrix=self._matrix)
        self.results = Results()

    def _vector(self, field=None, parallel=False, **kwargs):
        from scipy.sparse import csr_matrix

        if field is not None:
            self.field = field
        return csr_matrix((self.c * (self.field[0].values - self.previous)).reshape(-1, 1))

    def _matrix(self, field=None, parallel=False, **kwargs):
        from scipy.sparse import identity

        if field is not None:
            self.field = field
        return self.c * identity(self.field[0].values.size, format="csr")


def _assemble(items, field, shape):
    from scipy.sparse import csr_matrix

    r = csr_matrix((shape, 1))
    K = csr_matrix((shape, shape))
    for item in items:
        item.field.link(field)
        v = item.assemble.vector(field=item.field)
        m = item.assemble.matrix(field=item.field)
        r = r + _resize(v, (shape, 1))
        K = K + _resize(m, (shape, shape))
    return np.asarray(r.toarray()).ravel(), K.tocsr()


def _resize(a, shape):
    from scipy.sparse import csr_matrix

    a = csr_matrix(a)
    if a.shape == shape:
        return a
    a = a.tocoo()
    return csr_matrix((a.data, (a.row, a.col)), shape=shape)


def follow_volume(
    field,
    items: Sequence,
    pressure_item,
    boundaries: dict,
    volume: Callable[[], float],
    targets: Sequence[float],
    *,
    pressure0: float = 0.0,
    tol: float = 1e-8,
    maxiter: int = 20,
    max_cutbacks: int = 6,
    record: Callable[[PathPoint, object, np.ndarray], None] | None = None,
) -> tuple[list[PathPoint], bool, str]:
    """Follow a path of prescribed chamber volumes, the pressure an unknown.

    Parameters
    ----------
    field : felupe.FieldContainer
        The global field (one displacement field).
    items : sequence
        Solid items (bodies, ties) without the pressure.
    pressure_item : felupe.SolidBodyPressure
        The chamber's follower pressure; its value is set to the unknown pressure.
    boundaries : dict of felupe.Boundary
        Prescribed displacements (held at their values).
    volume : callable
        The chamber volume of the current field. [mm³]
    targets : sequence of float
        Volumes to reach, in order. [mm³]
    pressure0 : float
        Chamber pressure of the current (converged) state, positive inflating. [MPa]
    tol : float
        Convergence: the residual norm over the norm of the pressure's load, and the volume
        error over the target volume. [-]
    maxiter, max_cutbacks : int
        Newton iterations per attempt; halvings of a failing volume increment.
    record : callable, optional
        ``record(point, tangent_free, free_dofs)`` after each converged target.

    Returns
    -------
    points : list of PathPoint
    complete : bool
    message : str
    """
    import felupe as fem
    from scipy.sparse.linalg import splu

    u = field[0]
    shape = u.values.size
    dof0, dof1 = fem.dof.partition(field, boundaries)
    u0ext = fem.dof.apply(field, boundaries, dof0)
    flat = u.values.reshape(-1)
    flat[dof0] = u0ext
    p = float(pressure0)
    v_now = volume()
    points: list[PathPoint] = []
    spent = 0

    def residual_and_tangent(p):
        r_s, K_s = _assemble(items, field, shape)
        pressure_item.update(1.0)
        g, K_g = _assemble([pressure_item], field, shape)
        pressure_item.update(p)
        return r_s + p * g, (K_s + p * K_g).tocsr(), g

    def attempt(goal):
        """Newton on the bordered system for one volume; True if it converged."""
        nonlocal p, spent, K
        try:
            with warnings.catch_warnings(), np.errstate(all="ignore"):
                warnings.simplefilter("ignore")
                for _ in range(maxiter):
                    spent += 1
                    r, K, g = residual_and_tangent(p)
                    rf, gf = r[dof1], g[dof1]
                    dv = volume() - goal
                    scale = max(np.linalg.norm(gf) * max(abs(p), 1e-6), 1e-300)
                    if np.linalg.norm(rf) / scale < tol and abs(dv) < tol * abs(goal):
                        return True
                    A = K[dof1][:, dof1].tocsc()
                    if not (np.isfinite(A.data).all() and np.isfinite(rf).all()):
                        return False  # a trial state past an overshoot: SuperLU would fail on it, noisily
                    lu = splu(A)
                    a, b = lu.solve(rf), lu.solve(gf)
                    # dV/du = sigma g (felupe's pressure residual is minus its load, sigma = -1,
                    # for a boundary whose normal points out of the chamber)
                    dp = (dv / sigma - gf @ a) / (gf @ b)
                    du = -a - dp * b
                    if not (np.all(np.isfinite(du)) and np.isfinite(dp)):
                        return False
                    flat[dof1] += du
                    p += dp
        except (RuntimeError, np.linalg.LinAlgError, ArithmeticError):
            return False
        return False

    # the sign of the pressure's load against dV/du, from a central difference along it
    _, _, g = residual_and_tangent(p)
    direction = np.zeros(shape)
    direction[dof1] = g[dof1] / max(np.linalg.norm(g[dof1]), 1e-300)
    eps = 1e-6 * max(float(np.abs(field[0].region.mesh.points).max()), 1.0)
    flat += eps * direction
    v_plus = volume()
    flat -= 2 * eps * direction
    v_minus = volume()
    flat += eps * direction
    sigma = 1.0 if v_plus > v_minus else -1.0
    p = -sigma * float(pressure0)  # the item's value: a positive chamber pressure is -sigma p

    K = None
    # the items' internal state (the nearly-incompressible body's cell pressures and volume
    # ratios) goes back with the displacement after a failed attempt
    stateful = [item for item in items if hasattr(item, "checkpoint") and hasattr(item, "restore")]

    def checkpoint():
        return flat.copy(), p, volume(), [item.checkpoint() for item in stateful]

    ok_u, ok_p, ok_v, ok_items = checkpoint()
    for target in targets:
        step = target - ok_v
        cut = 0
        while True:
            goal = target if abs(target - (ok_v + step)) <= 1e-12 * abs(target) else ok_v + step
            if attempt(goal):
                ok_u, ok_p, ok_v, ok_items = checkpoint()
                if goal == target:
                    break
                continue
            flat[:], p = ok_u, ok_p
            for item, saved in zip(stateful, ok_items):
                item.restore(saved)
            cut += 1
            if cut > max_cutbacks:
                return (
                    points,
                    False,
                    (
                        f"the volume step to {target:.6g} mm³ did not converge after {max_cutbacks} cut-backs "
                        f"(the model is left at {ok_v:.6g} mm³ and P = {convert(-sigma * ok_p, 'pressure', 'kPa'):.4g} kPa"
                        + (
                            ", the last recorded point)"
                            if ok_v == (points[-1].volume if points else v_now)
                            else ", where a cut-back on the way to it converged: not a recorded point)"
                        )
                    ),
                )
            step /= 2.0
        point = PathPoint(volume=ok_v, pressure=-sigma * p, iterations=spent)
        spent = 0
        points.append(point)
        if record is not None:
            record(point, K[dof1][:, dof1], dof1)
    return points, True, "converged"
