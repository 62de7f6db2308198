"""felupe plugins of the sleeve's load steps, each an object with its own state.

felupe's :class:`~felupe.Job` calls, on every plugin it is given, the methods named after its hooks
(``before_substep``, ``before_newton``, ``after_iteration``, ``after_substep``, ...; felupe's
:class:`~felupe.CharacteristicCurvePlugin` is one such object). The plugins here are plain classes
with those methods: felupe's dispatcher looks the hooks up by name, on felupe 11.3 and 12.x alike,
so this module does not import felupe (``import lssa.fem`` stays light); it imports felupe only
to raise its :class:`~felupe.NewtonConvergenceError`.

* :class:`Convergence`: Newton's convergence test (``check``) and the early end of an attempt that
  diverges or converges to a state that passes through itself.
* :class:`Monitor`: the Newton iterations spent (failed attempts included) and the tangent of the
  last converged iteration.
* :class:`LastTangent`: the tangent of the last iteration, converged or not.
* :class:`SecantPredictor`: the start of a substep from the secant of the last two points.
* :class:`Recorder`: a converged substep's checks, recorded as a :class:`FemPoint`.

None is callable: felupe would call a callable plugin in ``after_substep`` instead of its hooks.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = [
    "DIVERGED_RESIDUAL",
    "MAXITER",
    "REACTION_FLOOR",
    "RESIDUAL_FLOOR",
    "Convergence",
    "FemPoint",
    "LastTangent",
    "Monitor",
    "Recorder",
    "SecantPredictor",
    "relative_residual",
]

#: Newton iterations of one attempt (felupe's default). [-]
MAXITER = 16

#: An attempt that ends its :data:`MAXITER` iterations with the residual below this many times the
#: tolerance is accepted: where folds press on each other the contact's kinks stall Newton's
#: convergence near 1e-6 of the reactions (measured on the paper design at 162.5-175 kPa:
#: 1.3e-6 after 16 iterations, where the attempt used to fail and be relaxed for hundreds of
#: iterations). Every other point converges to the tolerance itself. [-]
RESIDUAL_FLOOR = 10.0

#: An attempt of a load step whose residual (over the reactions) passes this has diverged: it
#: ends at once, as if at :data:`MAXITER` (the paper sleeve's first try of 100 kPa: 5e5, 4e8,
#: ... NaN over 10 iterations; a converging attempt's largest is 3e4). [-]
DIVERGED_RESIDUAL = 1e6

#: Added to the norm of the reactions in :func:`relative_residual`, so that a state without
#: reactions (nothing loaded yet) does not divide by zero: felupe 11's constant. [N]
REACTION_FLOOR = 1e-3


def relative_residual(f: np.ndarray, dof1=None, dof0=None) -> float:
    """Newton's convergence measure: the norm of the residual on the free DOFs over that of the
    reactions on the prescribed ones, ``|f1| / (REACTION_FLOOR + |f0|)``. [-]

    lssa's own test, the same on every felupe version: it is felupe 11's, and felupe 12's default
    test (an absolute tolerance from an estimate of round-off, and a reference norm of the forces
    between the items) would change where the sleeve's steps stop iterating.
    """
    f1 = f if dof1 is None else f[dof1]
    f0 = f[:0] if dof0 is None else f[dof0]
    return float(np.linalg.norm(f1) / (REACTION_FLOOR + np.linalg.norm(f0)))


def _newton_error(message: str):
    import felupe as fem

    return fem.NewtonConvergenceError(message)


@dataclass(frozen=True)
class FemPoint:
    """A converged point of an FE load path, with its checks.

    Attributes
    ----------
    extension : float
        y, the cap's prescribed axial displacement. [mm]
    pressure : float
        P, the chamber pressure. [MPa]
    force : float
        Net axial force on the fixture, pushing positive. [N]
    iterations : int
        Newton iterations spent on the point since the one before, failed attempts included. [-]
    unstable_points : int
        Integration points outside the material's Drucker-stable range. [-]
    stable : bool
        The tangent on the free DOFs is positive definite.
    min_eigenvalue : float
        Lowest eigenvalue of that tangent found near zero. [N/mm]
    negative_eigenvalues : int
        Negative eigenvalues of that tangent. [-]
    penetration : float
        Deepest self-penetration of the deformed boundary. [mm]
    chamber_volume : float
        Volume enclosed by the deformed chamber surface. [mm³]
    """

    extension: float
    pressure: float
    force: float
    iterations: int
    unstable_points: int
    stable: bool
    min_eigenvalue: float
    negative_eigenvalues: int
    penetration: float
    chamber_volume: float


class Convergence:
    """Newton's convergence test as a felupe plugin, with its state (the iterations of the attempt).

    :meth:`check` is felupe's test (the norm of the residual on the free DOFs over that of the
    reactions, below the tolerance), or below :data:`RESIDUAL_FLOOR` times it at the attempt's last
    iteration; it is given to felupe as ``check`` and the object as a plugin.

    Parameters
    ----------
    give_up : bool
        An attempt that diverges (:data:`DIVERGED_RESIDUAL`) fails at once, so that the cut-backs
        and the relaxation get to it sooner (for the load steps of
        :meth:`~lssa.fem.model.SleeveModel.run`; a relaxation's own solves run their course).
    refuse : callable, optional
        A converged state for which it returns True fails the attempt at once (a load step whose
        Newton iterates carried a node through a wall, deeper than the contact reaches, converges
        to a state that passes through itself: cut back, the smaller step keeps the contact;
        measured on an eight-fold outside design's 45 → 60 kPa step).

    Notes
    -----
    An attempt that stalls far from equilibrium is left to run: the paper sleeve's extension at
    125 kPa has attempts that converge after the residual has not halved for 4 iterations in a
    row (a fold flipping between contact states), and ending those earlier sent the case into
    relaxations three times as long.
    """

    def __init__(self, give_up: bool = False, refuse: Callable[[], bool] | None = None):
        self.give_up = bool(give_up)
        self.refuse = refuse
        self.count = 0  # Newton iterations of the current attempt (one check each)
        self.refused = False

    def before_newton(self, context, state):
        self.count, self.refused = 0, False

    def check(self, dx, x, f, xtol, ftol, dof1=None, dof0=None, items=None, **later):
        """felupe's ``check``: ``(|dx|, relative residual, converged)``.

        `later`: felupe 12's ``atol`` and ``reference``, which lssa's test does not use
        (:mod:`lssa.felupe_compat`)."""
        xnorm, fnorm = float(np.linalg.norm(dx)), relative_residual(f, dof1, dof0)
        success = bool(fnorm < ftol and xnorm < xtol)
        self.count += 1
        success = success or (self.count >= MAXITER and fnorm < RESIDUAL_FLOOR * ftol)
        self.refused = bool(success and self.refuse is not None and self.refuse())
        return xnorm, fnorm, success and not self.refused

    def after_iteration(self, context, state):  # after the iteration is counted (plugin order)
        if self.refused:
            raise _newton_error("converged to a state that passes through itself")
        if self.give_up and not state.success and not state.fnorm <= DIVERGED_RESIDUAL:  # NaN included
            raise _newton_error(f"diverged (residual {state.fnorm:.3g} of the reactions)")


class Monitor:
    """Counts Newton iterations (every one, failed attempts included) and keeps the tangent and the
    free DOFs of the last converged iteration.

    Attributes
    ----------
    iterations : int
        Iterations since :meth:`take` last emptied the count. [-]
    tangent : scipy sparse matrix or None
        The whole tangent of the last converged iteration.
    free : numpy.ndarray or None
        The free DOFs of that iteration.
    """

    def __init__(self):
        self.iterations = 0
        self.tangent = None
        self.free = None

    def after_iteration(self, context, state):
        self.iterations += 1
        if state.success:
            self.tangent, self.free = state.jac, context.dof1

    def take(self) -> int:
        """The iterations counted so far; the count starts again from zero. [-]"""
        spent, self.iterations = self.iterations, 0
        return spent

    def reduced(self):
        """The last converged tangent on its free DOFs (CSR)."""
        return self.tangent.tocsr()[self.free][:, self.free]


class LastTangent:
    """Keeps the tangent of the last Newton iteration (converged or not) in :attr:`tangent`."""

    def __init__(self):
        self.tangent = None

    def after_iteration(self, context, state):
        self.tangent = state.jac


class SecantPredictor:
    """After the cut-back's checkpoint (the converged point): the model's secant predictor
    (:meth:`~lssa.fem.model.SleeveModel._predict`) of the substep's pressure and extension."""

    def __init__(self, model):
        self.model = model

    def before_substep(self, context, state):
        model = self.model
        model._predict(
            float(state.values.get(model.pressure, 0.0)),
            float(state.values[model.boundaries["move"]]),
        )


class Recorder:
    """Records each converged substep as a :class:`FemPoint`, after its stability check.

    An unstable point is first taken to its stable branch where there is one
    (:meth:`~lssa.fem.model.SleeveModel._switch_branch`).

    Parameters
    ----------
    model : SleeveModel
    monitor : Monitor
        The iterations and the converged tangent of the same job.
    tol : float
        Newton's tolerance (of the branch switch's solves). [-]
    points : list
        Where the points go (appended).
    progress : callable, optional
        Called with 1 for each point recorded.

    Attributes
    ----------
    seeding : bool
        The next substep repeats the last converged point (the first substep of a ramp restarted
        after a snap): it is not recorded, and its iterations count toward the next point.
    """

    def __init__(self, model, monitor: Monitor, tol: float, points: list, progress=None):
        self.model, self.monitor, self.tol = model, monitor, tol
        self.points = points
        self.progress = progress
        self.seeding = False

    def after_substep(self, context, state):
        if self.seeding:  # its iteration counts toward the next point
            self.seeding = False
            return
        model, monitor = self.model, self.monitor
        p, y = state.values.get(model.pressure, 0.0), state.values[model.boundaries["move"]]
        K = monitor.reduced()
        check = model._stability(K)
        force = model.cap_force(context.substep.fun)
        switched = None
        if not check.stable:  # a bifurcation the symmetric start cannot leave: try its stable branch
            switched = model._switch_branch(K, monitor.free, self.tol)
            if switched is not None:
                check, force, spent = switched
                monitor.iterations += spent
        self.points.append(model._point(y, p, force, monitor.take(), check))
        model._keep(p, y, smooth=switched is None)
        if self.progress is not None:
            self.progress(1)
