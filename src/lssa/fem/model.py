"""The three FE load cases of the sleeve, solved incrementally with felupe.

* ``"stiffness"``: prescribed extension at zero pressure -> the stiffness force FK(y) (the
  stiffness test of Fig. 4 in [1]_).
* ``"blocked"``: pressure 0 -> P with the cap held at y = 0 -> the blocked force (Fig. 6, no load).
* ``"extension"``: pressure 0 -> P blocked, then at P a prescribed extension -> F(y) (Fig. 5).

The base's outer face is clamped; the cap's outer face is held radially and moved axially. The
pressure acts on the chamber faces and follows the deformed surface
(:class:`~felupe.SolidBodyPressure`). Reaction forces of felupe's axisymmetric model are full-ring
forces (its integrals carry the 2π r): they are the actuator's forces with no factor.

The force of a curve is the net axial force the actuator exerts on the fixture at its cap, positive
when it pushes (the sign of Fy in Eq. 14): at zero pressure it is ``-FK(y)``.

Each target value is a felupe substep; a :class:`~felupe.CutbackPlugin` halves a failing increment
down to ``2**-max_cutbacks`` of it (default 2 halvings). A substep that still fails is a snap (a fold
closing, a limit point): the state is relaxed in pseudo-time to the next equilibrium at that target
(:meth:`SleeveModel._relaxed`). If that fails too, the curve ends there: the result is
``complete = False`` with a message naming the value that failed, and holds only the converged
points (never an extrapolated one). A converged point that is not a result (unstable after the
branch switch, or passing through itself) also ends the curve: it is kept, flagged, and nothing
past it is reported.

The default ramp is adaptive (:func:`solve_case` without ``pressure_steps``): where its points do
not all converge to results, the case is solved again from rest with every step split in 2, then
in 4 substeps (:data:`REFINEMENTS`), and the run that got furthest is reported at the same points.

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", Figs 4-6.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..felupe_compat import newton_options
from ..materials import TPU85A, as_material
from ..units import convert
from .checks import penetration, revolved_volume, stability
from .contact import PenaltyContact, material_on_right
from .plugins import (
    DIVERGED_RESIDUAL,
    MAXITER,
    REACTION_FLOOR,
    RESIDUAL_FLOOR,
    Convergence,
    FemPoint,
    LastTangent,
    Monitor,
    Recorder,
    SecantPredictor,
    relative_residual,
)
from .pressure import AxisymmetricPressure
from .section import MeshedSection, SectionSettings, build_section, section_settings
from .solid import AxisymmetricSolid
from .ties import NO_TIES, TieSettings, TieSprings, tie_pairs, tie_settings

__all__ = [
    "CASES",
    "DIVERGED_RESIDUAL",
    "MAXITER",
    "REACTION_FLOOR",
    "RESIDUAL_FLOOR",
    "FemCurve",
    "FemPoint",
    "SleeveModel",
    "default_extension",
    "fem_material",
    "solve_case",
    "relative_residual",
    "solve_pressure_cases",
]

CASES = ("stiffness", "blocked", "extension")


#: Penetration depths below this are round-off, not a crossing (a model without contact). [mm]
PENETRATION_TOLERANCE = 1e-6

#: With contact, the penalty's overlap is part of the model: depths up to this fraction of the
#: wall thickness are contact, not a crossing (measured on the paper design: at most 0.3 % to
#: 175 kPa with the default penalty). [-]
CONTACT_OVERLAP = 0.02

#: Pull of the pseudo-time relaxation past a snap (:meth:`SleeveModel._relaxed`): above the
#: magnitude of the negative eigenvalues the sleeve's tangents show (0.03-0.04 N/mm). [N/mm]
RELAXATION_STIFFNESS = 0.1

#: Move of a pseudo-time step of the relaxation (:meth:`SleeveModel._pseudo_time`) as a fraction
#: of the wall thickness: the pull adapts to it. The paper sleeve's snap from 112.5 to 125 kPa
#: (wall 0.5 mm) lands on the same equilibrium, 121.672 N, for moves of 0.1-0.5 t, in 102-26 steps;
#: at 0.8 t the state wanders off. [-]
RELAXATION_MOVE = 0.4

#: A pseudo-time step that would move more than this many times the target is undone and
#: retried with a pull four times as stiff: near rest, where the pull has eased off, an
#: indefinite tangent can throw the state millimetres away. [-]
RELAXATION_REJECT = 3.0

#: Undone pseudo-time steps in a row before the pseudo-time gives up. [-]
RELAXATION_RETRIES = 6

#: The pull's floor, as a fraction of its start: near rest the steps are Newton's own. [-]
RELAXATION_FLOOR = 1e-4

#: Pseudo-time steps (one Newton iteration each) before the relaxation turns to converged
#: pulls instead (about twice what the paper sleeve's snap takes). [-]
RELAXATION_STEPS = 60

#: Newton iterations of one relaxation by converged pulls before it gives up (the paper sleeve's
#: snaps took up to 240: 175 kPa with converged pulls alone). [-]
PULL_ITERATIONS = 400

#: Shorter extensions (each a quarter of the jump that failed), at most this many for one target,
#: relaxed on the way to an extension target that neither the cut-backs nor the relaxation reach: from a fold pattern that snaps under a small
#: extension (the paper sleeve after 25 kPa pressure steps: at 1 mm) the relaxation of a 10 mm
#: jump fails, that of 2.5 mm succeeds. [-]
RELAXATION_RUNGS = 2

#: Substeps of a pressure ramp (12.5 kPa each to 125 kPa): past 100 kPa the folds close and the
#: path snaps; from 25 kPa steps the relaxation may land on another fold pattern or not at all
#: (the paper design on the default mesh: 25 kPa steps reach 125 kPa on another fold pattern,
#: 118.4 N, and the extension case then fails at 10 mm; 12.5 kPa steps give 122.4 N and the whole
#: extension case). [-]
PRESSURE_STEPS = 10

#: Halvings of a failing substep before it is relaxed past the snap instead (more only spend
#: failed Newton attempts where the path snaps). [-]
MAX_CUTBACKS = 2


@dataclass(frozen=True)
class FemCurve:
    """A force curve of the FE model, with the checks of every converged point.

    Attributes
    ----------
    case : str
        ``"stiffness"``, ``"blocked"`` or ``"extension"``.
    extension : numpy.ndarray
        y of each converged point. [mm]
    pressure : numpy.ndarray
        P of each converged point. [MPa]
    force : numpy.ndarray
        Net axial force on the fixture, pushing positive. [N]
    iterations : numpy.ndarray
        Newton iterations spent on each point since the one before, failed and cut-back
        attempts included. [-]
    unstable_points : numpy.ndarray
        Integration points outside the material's Drucker-stable range, at each point. [-]
    stable : numpy.ndarray
        The tangent on the free DOFs is positive definite (no negative pivot). [bool]
    min_eigenvalue : numpy.ndarray
        Lowest eigenvalue of that tangent found near zero (sparse shift-invert). [N/mm]
    negative_eigenvalues : numpy.ndarray
        Negative eigenvalues of the tangent (its inertia). [-]
    penetration : numpy.ndarray
        Deepest boundary node inside a cell not its own (0: no self-penetration; with contact,
        the penalty's overlap where surfaces touch). [mm]
    chamber_volume : numpy.ndarray
        Volume enclosed by the deformed chamber surface. [mm³]
    integration_points : int
        Integration points of the mesh. [-]
    complete : bool
        False if a step did not converge and the curve ends early.
    message : str
        What happened (which step failed, or "converged").
    dofs : int
        Displacement degrees of freedom. [-]
    wall_time : float
        Solve time (shared runs: the whole run's). [s]
    section : MeshedSection
        The meshed section.
    deformed : numpy.ndarray
        Deformed point coordinates (z, r) at the last converged point. [mm]
    ties : TieSettings
        The tie-restraining layers of the model.
    """

    case: str
    extension: np.ndarray
    pressure: np.ndarray
    force: np.ndarray
    iterations: np.ndarray
    unstable_points: np.ndarray
    stable: np.ndarray
    min_eigenvalue: np.ndarray
    negative_eigenvalues: np.ndarray
    penetration: np.ndarray
    chamber_volume: np.ndarray
    integration_points: int
    complete: bool
    message: str
    dofs: int
    wall_time: float
    section: MeshedSection = field(repr=False)
    deformed: np.ndarray = field(repr=False)
    ties: TieSettings = field(default=NO_TIES, repr=False)

    @property
    def trusted(self) -> np.ndarray:
        """Points that are a result: stable and not self-penetrating. [bool]"""
        return self.stable & (self.penetration <= self.penetration_tolerance)

    @property
    def penetration_tolerance(self) -> float:
        """The deepest penetration that is not a crossing: the contact penalty's allowed overlap
        (:data:`CONTACT_OVERLAP` of the wall thickness) with contact, round-off without. [mm]"""
        s = self.section.settings
        return CONTACT_OVERLAP * s.wall_thickness if s.contact_penalty > 0 else PENETRATION_TOLERANCE

    @property
    def newton_iterations(self) -> int:
        """All Newton iterations of the curve, failed attempts included. [-]"""
        return int(self.iterations.sum())

    def to_frame(self):
        """One row per converged point, units in the column names (pandas DataFrame); ``trusted``
        is False where the point is not a result (unstable, or the section passes through itself)."""
        import pandas as pd

        return pd.DataFrame(
            {
                "extension [mm]": self.extension,
                "pressure [kPa]": convert(self.pressure, "pressure", "kPa"),
                "force [N]": self.force + 0.0,  # no -0
                "trusted": self.trusted,
                "stable": self.stable,
                "min eigenvalue [N/mm]": self.min_eigenvalue,
                "negative eigenvalues [-]": self.negative_eigenvalues,
                "penetration [mm]": self.penetration,
                "chamber volume [mm^3]": self.chamber_volume,
                "Newton iterations [-]": self.iterations,
                "Drucker-unstable points [-]": self.unstable_points,
            }
        )

    def plot(self, ax=None, **kwargs):
        """Force against extension (blocked case: against pressure). Returns the axes.

        Trusted points are filled circles; unstable or self-penetrating points are red crosses
        (labelled), never drawn as results.
        """
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        x = convert(self.pressure, "pressure", "kPa") if self.case == "blocked" else self.extension
        ok = self.trusted
        line = ax.plot(x, np.where(ok, self.force, np.nan), marker="o", **({"label": "FE"} | kwargs))[0]
        if (~ok).any():
            ax.plot(x, self.force, ":", color=line.get_color(), linewidth=0.8)
            ax.plot(
                x[~ok],
                self.force[~ok],
                "x",
                color="tab:red",
                label="FE: unstable or penetrating (not a result)",
            )
        ax.set_xlabel("pressure P [kPa]" if self.case == "blocked" else "extension y [mm]")
        ax.set_ylabel("net force $F_y$ [N]")
        if not self.complete:
            ax.set_title(f"FE curve ends early: {self.message}", fontsize=8)
        return ax

    def plot_shape(self, ax=None):
        """The undeformed (outline) and deformed section at the last converged point. Returns the axes."""
        ax = self.section.plot(ax, facecolor="none", edgecolor="0.7")
        return self.section.plot(ax, points=self.deformed, facecolor="tab:blue", edgecolor="0.2", alpha=0.6)


def _residual(model):
    """The assembled residual of the model's items at the current state (for reaction forces)."""
    from scipy.sparse import csr_matrix

    n = model.displacement.values.size
    r = csr_matrix((n, 1))
    for item in model.items:
        item.field.link(model.field)
        v = csr_matrix(item.assemble.vector(field=item.field))
        if v.shape != (n, 1):
            v = v.tocoo()
            v = csr_matrix((v.data, (v.row, v.col)), shape=(n, 1))
        r = r + v
    return r.toarray().ravel()


def _quadratic(mesh, section, masks):
    """The section's mesh as 9-node quads, and the point masks extended to the new nodes.

    A new mid-edge node belongs to a face if both ends of its edge do (felupe's ``convert``
    keeps the corner points first and appends the mid-edge and mid-face points).
    """
    import felupe as fem

    points, cells, _ = fem.mesh.convert(
        mesh.points, mesh.cells, "quad", order=2, calc_points=True, calc_midfaces=True
    )
    quadratic = fem.Mesh(points, cells, "quad9")
    n = len(mesh.points)
    edges = np.stack([mesh.cells, np.roll(mesh.cells, -1, axis=1)], axis=-1).reshape(-1, 2)  # corner pairs
    mid = np.asarray(cells)[:, 4:8].reshape(-1)  # quad9 mid-edge nodes follow the corner order
    out = []
    for m in masks:
        ext = np.zeros(len(points), dtype=bool)
        ext[:n] = m
        on = m[edges[:, 0]] & m[edges[:, 1]]
        ext[mid[on]] = True
        out.append(ext)
    return quadratic, out


def _gave_up(message: str, iterations: int):
    """felupe's NewtonConvergenceError for a relaxation that gave up, with the iterations it ran."""
    import felupe as fem

    exc = fem.NewtonConvergenceError(message)
    exc.iterations = iterations
    return exc


def _convergence(give_up: bool = False, refuse: Callable[[], bool] | None = None) -> Convergence:
    """Newton's convergence test and plugin of a load step (`give_up`) or a relaxation's solve
    (:class:`~lssa.fem.plugins.Convergence`)."""
    return Convergence(give_up=give_up, refuse=refuse)


_FACTORED: list = []  # [matrix (CSC), its SuperLU] of the last Newton solve, for the point's stability check


def _factorization(K):
    """The last Newton solve's factorization if it was of K (the same sparse matrix), else None."""
    if not _FACTORED:
        return None
    A, lu = _FACTORED
    K = K.tocsc()
    same = (
        K.shape == A.shape
        and K.nnz == A.nnz
        and all(np.array_equal(getattr(K, k), getattr(A, k)) for k in ("indptr", "indices", "data"))
    )
    return lu if same else None


def _stability(K):
    """:func:`~lssa.fem.checks.stability` of K, with the last Newton solve's factorization where
    it was of K."""
    return stability(K, lu=_factorization(K))


def _linear_solve(A, b):
    """The sparse solve of a Newton iteration; a non-finite or singular system fails that attempt.

    A trial state past an overshoot (inverted cells give NaN stresses) or a singular tangent ends
    the Newton attempt as felupe's NewtonConvergenceError, which the cut-backs and the relaxation
    handle, instead of SuperLU's RuntimeError (and its messages on the terminal).
    """
    import felupe as fem
    from scipy.sparse.linalg import splu

    if not (np.isfinite(A.data).all() and np.isfinite(b).all()):
        raise fem.NewtonConvergenceError("the linear system is not finite (a trial state past an overshoot)")
    try:
        # the tangent is symmetric up to the follower pressure's round-off: a symmetric ordering with
        # diagonal pivots halves SuperLU's time against spsolve's default (COLAMD, partial pivoting).
        # Diagonal pivots always (threshold 0): in a trial state far from equilibrium (an overshoot
        # past a snap, thousands of negative pivots) a threshold of 0.1 pivoted off the diagonal
        # and tripled the fill (80 against 22 ms on the default mesh); where the tangent is
        # positive definite the two are the same factorization. One step of iterative refinement
        # makes up for a poor pivot.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            A = A.tocsc()
            b = np.asarray(b, dtype=float)
            lu = splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
            _FACTORED[:] = [A, lu]
            x = lu.solve(b)
            r = b - A @ x
            if np.linalg.norm(r) > 1e-10 * np.linalg.norm(b):
                x = x + lu.solve(r)
    except RuntimeError as exc:  # SuperLU: "Factor is exactly singular", "failed to factorize matrix"
        raise fem.NewtonConvergenceError(f"the tangent could not be factorized ({exc})") from None
    if not np.isfinite(x).all():
        raise fem.NewtonConvergenceError("the tangent could not be factorized (singular)")
    return x


class SleeveModel:
    """The felupe model of a sleeve section: fields, material, pressure, ties, boundaries.

    Parameters
    ----------
    section : MeshedSection
    material : lssa.materials.Material
        The wall material (a ``(name, constants)`` pair is converted).
    ties : TieSettings, optional
        The tie-restraining layers (default: none).
    """

    def __init__(self, section: MeshedSection, material, ties: TieSettings = NO_TIES):
        import felupe as fem

        self.section = section
        mesh = section.mesh()
        base = np.zeros(mesh.npoints, dtype=bool)
        base[section.base_bottom] = True
        cap = np.zeros(mesh.npoints, dtype=bool)
        cap[section.cap_top] = True
        chamber = np.zeros(mesh.npoints, dtype=bool)
        chamber[section.chamber] = True
        for web in section.webs:  # the pressure pushes a web's faces too (lssa.fem.web)
            chamber[web.faces.ravel()] = True
        if section.settings.element_order == 2:
            mesh, (base, cap, chamber) = _quadratic(mesh, section, (base, cap, chamber))
            region = fem.RegionBiQuadraticQuad(mesh)
            boundary = fem.RegionBiQuadraticQuadBoundary(mesh, mask=chamber, ensure_3d=True)
        else:
            region = fem.RegionQuad(mesh)
            boundary = fem.RegionQuadBoundary(mesh, mask=chamber, ensure_3d=True)
        self.displacement = fem.FieldAxisymmetric(region, dim=2)
        self.field = fem.FieldContainer([self.displacement])
        self.material = as_material(material)
        self.umat = self.material.to_felupe()
        self.mu0 = self.material.initial_shear_modulus()
        # felupe's nearly-incompressible solid, assembled on the five components of an axisymmetric F
        self.solid = AxisymmetricSolid(self.umat, self.field, bulk=section.settings.bulk_ratio * self.mu0)
        # felupe's follower pressure, assembled on the five components of an axisymmetric F
        self.pressure = AxisymmetricPressure(fem.FieldContainer([fem.FieldAxisymmetric(boundary, dim=2)]))
        # the solid last: felupe sums the items' sparse matrices in their order, and the small ones
        # first cost one copy of the solid's (3 of 16 ms an iteration with the solid first; the job is
        # given the field, which felupe otherwise takes from the first item)
        self.items = [self.pressure]
        self.ties = ties
        pairs, self.tie_levels = tie_pairs(section, ties)
        self.tie_springs = None
        if len(pairs):
            rest = np.linalg.norm(section.points[pairs[:, 1]] - section.points[pairs[:, 0]], axis=1)
            self.tie_springs = TieSprings(self.field, pairs, ties.ring_stiffness(rest, self.mu0))
            self.items.append(self.tie_springs)
        self.contact = None
        if section.settings.contact_penalty > 0:
            t = section.settings.wall_thickness
            loops = [
                material_on_right(section.surface, section.cells),
                material_on_right(section.chamber, section.cells),
            ]
            # each surface against itself: a fold's legs, or the two walls across the chamber
            self.contact = PenaltyContact(
                self.field,
                loops,
                [(0, 0), (1, 1)],
                penalty=section.settings.contact_penalty * self.mu0 / t,
                depth=0.45 * t,
            )
            self.items.append(self.contact)
        self.items.append(self.solid)
        self.boundaries = {
            "base": fem.Boundary(self.displacement, mask=base),
            "cap_radial": fem.Boundary(self.displacement, mask=cap, skip=(1, 0)),
            "move": fem.Boundary(self.displacement, mask=cap, skip=(0, 1)),
        }
        self.integration_points = int(np.prod(self.displacement.extract()[0].shape[-2:]))
        self._penetrated = None  # (displacement, depth) of the last penetration check

    @property
    def dofs(self) -> int:
        return int(self.displacement.values.size)

    @property
    def deformed(self) -> np.ndarray:
        """Current coordinates (z, r) of the section's (corner) points. [mm]"""
        return self.section.points + self.displacement.values[: len(self.section.points)]

    def cap_force(self, residual) -> float:
        """Net axial force on the fixture (pushing positive) from the residual vector. [N]"""
        import felupe as fem

        return -float(fem.tools.force(self.field, residual, self.boundaries["move"])[0])

    def principal_stretches(self) -> np.ndarray:
        """(npoints, 3) principal stretches at the integration points, ascending. [-]

        Of C = FᵀF in closed form: an axisymmetric F is block-diagonal, so the hoop stretch is one
        and the in-plane 2×2 block of C gives the other two.
        """
        F = self.displacement.extract()  # (3, 3, nqp, ncells)
        c00, c01, c11 = (
            F[0, 0] ** 2 + F[1, 0] ** 2,
            F[0, 0] * F[0, 1] + F[1, 0] * F[1, 1],
            F[0, 1] ** 2 + F[1, 1] ** 2,
        )
        mean, d = 0.5 * (c00 + c11), np.hypot(0.5 * (c00 - c11), c01)
        c = np.stack([mean - d, mean + d, F[2, 2] ** 2], axis=-1).reshape(-1, 3)
        return np.sqrt(np.clip(np.sort(c, axis=1), 0.0, None))

    def unstable_points(self) -> int:
        """Integration points outside the Drucker-stable range now. [-]"""
        return int(np.count_nonzero(~self.material.drucker_stable_at(self.principal_stretches())))

    def chamber_volume(self) -> float:
        """Volume enclosed by the deformed chamber surface. [mm³]"""
        return revolved_volume(self.deformed[self.section.chamber])

    def penetration(self) -> float:
        """Deepest self-penetration of the deformed boundary. [mm]

        Kept for the state it was measured at: a load step's converged state is measured for
        :meth:`_crossing` and again for its recorded point.
        """
        u = self.displacement.values
        if self._penetrated is None or not np.array_equal(self._penetrated[0], u):
            depth = penetration(
                self.deformed, self.section.cells, [self.section.surface, self.section.chamber]
            )[0]
            self._penetrated = (u.copy(), depth)
        return self._penetrated[1]

    def _crossing(self) -> bool:
        """Whether the section passes through itself now, deeper than the contact's overlap
        (:data:`CONTACT_OVERLAP` of the wall)."""
        return self.penetration() > CONTACT_OVERLAP * self.section.settings.wall_thickness

    def run(
        self,
        ramps: Sequence[tuple[np.ndarray, np.ndarray]],
        *,
        max_cutbacks: int = MAX_CUTBACKS,
        tol: float = 1e-6,
        progress: Callable[[int], None] | None = None,
        predict: bool = True,
    ):
        """Solve steps given as (pressure [MPa], extension [mm]) arrays of equal length.

        On an extension ramp at zero pressure each substep starts from the secant predictor of
        the last two converged points (:meth:`_predict`; `predict` False: from the last point); a
        cut-back starts from the last converged point itself. Newton's test is felupe's, with
        the :data:`RESIDUAL_FLOOR` at an attempt's last iteration.

        Returns ``(points, complete, message)`` with points a list of
        :class:`~lssa.fem.plugins.FemPoint`.
        The stability check uses the tangent of the last Newton iteration of each converged
        point (on the free DOFs; within the tolerance of the converged state).
        """
        import felupe as fem

        points: list[FemPoint] = []
        monitor = Monitor()  # one for the run: its count goes on across the restarted jobs
        predictor = SecantPredictor(self)
        recorder = Recorder(self, monitor, tol, points, progress)

        targets = [(float(pp), float(yy)) for p, y in ramps for pp, yy in zip(p, y)]
        # per target: shorter extensions tried, and the last recorded point before the first of them
        first, snapped, shortened, anchor = 0, [], {}, {}
        while first < len(targets):
            # a ramp restarted after a snap begins with its last converged point: felupe's cut-backs
            # interpolate from the previous substep's values, which a new job's first substep has
            # not, so that the step after a snap could not be cut back at all
            recorder.seeding = first > 0
            p, y = np.array(([self._converged[2:]] if recorder.seeding else []) + targets[first:]).T
            # at zero pressure all along, the pressure's item is left out (its assembly is 7 % of an iteration)
            loaded = bool(np.any(p != 0.0)) or self.pressure.results.pressure != 0.0
            items = self.items if loaded else [i for i in self.items if i is not self.pressure]
            ramp = {self.pressure: p, self.boundaries["move"]: y} if loaded else {self.boundaries["move"]: y}
            step = fem.Step(items=items, ramp=ramp, boundaries=self.boundaries)
            convergence = _convergence(
                give_up=True, refuse=self._crossing if self.contact is not None else None
            )
            job = fem.Job(
                [step],
                plugins=[
                    fem.CutbackPlugin(max_cutbacks=max_cutbacks),
                    *([predictor] if predict else []),
                    monitor,
                    convergence,
                    recorder,
                ],
            )
            try:
                # A trial increment that overshoots (J <= 0, a singular tangent) warns before the
                # cut-back retries it; the outcome is reported through `complete` and `message`.
                with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                    warnings.simplefilter("ignore", RuntimeWarning)
                    warnings.filterwarnings("ignore", message="Matrix is exactly singular")
                    job.evaluate(
                        x0=self.field,
                        verbose=0,
                        tol=tol,
                        solver=_linear_solve,
                        check=convergence.check,
                        maxiter=MAXITER,
                        **newton_options(),
                    )
                break
            except (fem.NewtonConvergenceError, ArithmeticError, np.linalg.LinAlgError) as exc:
                failed = exc
            # a snap (a fold closing, a limit point): relax to the next equilibrium at this
            # target, then on under pressure control
            k = len(points)
            spent_on_failure = monitor.take()
            _, y_from = self._back()
            p, y = targets[k]
            self.pressure.update(p)
            toward, spent = y, 0
            rungs = shortened.get(k, 0)
            while True:
                self.boundaries["move"].value = toward
                try:
                    fun, check, more = self._relaxed(RELAXATION_STIFFNESS, tol)
                    spent += more
                    break
                except (
                    fem.NewtonConvergenceError,
                    ArithmeticError,
                    np.linalg.LinAlgError,
                    ValueError,
                ) as exc:
                    spent += getattr(exc, "iterations", 0)
                    self._back()
                    if toward != y_from and rungs < RELAXATION_RUNGS:
                        # a jump of the extension too far to relax: relax a quarter of it first
                        toward, rungs = y_from + 0.25 * (toward - y_from), rungs + 1
                        shortened[k] = rungs
                        continue
                    if k in anchor:  # the curve's shape is its last recorded point, not a step on the way
                        self._converged = anchor[k]
                        self._back()
                    message = (
                        f"step {k + 1} of {len(targets)}, to y = {y:.4g} mm at P = {convert(p, 'pressure', 'kPa'):.4g} kPa, did not converge "
                        f"after {max_cutbacks} cut-backs ({type(failed).__name__}, {spent_on_failure} Newton iterations) nor by relaxation "
                        f"({type(exc).__name__}{f', also from {rungs} shorter extensions' if rungs else ''}); the curve ends at the last converged point"
                    )
                    if progress is not None:
                        progress(len(targets) - len(points))
                    return points, False, message
            if toward != y:  # a step on the way: kept, not recorded; from it on to the target under control
                snapped.append(k + 1)
                anchor.setdefault(k, self._converged)
                self._keep(p, toward, smooth=False)
                monitor.iterations = spent_on_failure + spent
                first = k
                continue
            points.append(self._point(y, p, self.cap_force(fun), spent_on_failure + spent, check))
            snapped.append(k + 1)
            self._keep(p, y, smooth=False)
            if progress is not None:
                progress(1)
            first = k + 1
        if snapped:
            snapped = sorted(set(snapped))
            return (
                points,
                True,
                f"converged (step{'s' if len(snapped) > 1 else ''} {', '.join(map(str, snapped))} by relaxation: the path snaps there)",
            )
        return points, True, "converged"

    def _point(self, y, p, force, iterations, check, *, volume=None) -> FemPoint:
        """The current state as a recorded point at pressure p [MPa] and extension y [mm], with
        its `check` (:class:`~lssa.fem.checks.Stability`)."""
        return FemPoint(
            extension=float(y),
            pressure=float(p),
            force=force,
            iterations=iterations,
            unstable_points=self.unstable_points(),
            stable=check.stable,
            min_eigenvalue=check.min_eigenvalue,
            negative_eigenvalues=check.negative,
            penetration=self.penetration(),
            chamber_volume=self.chamber_volume() if volume is None else volume,
        )

    @staticmethod
    def _stability(K):
        """:func:`~lssa.fem.checks.stability` of a tangent on the free DOFs, with the last Newton
        solve's factorization where it was of K."""
        return _stability(K)

    def _keep(self, p: float, y: float, *, smooth: bool = True) -> None:
        """Keep the current state as the last converged point (at pressure p, extension y).

        `smooth`: the point was reached by a plain Newton solve from the one before (not a snap),
        so that the two may be extrapolated (:meth:`_predict`).
        """
        last = getattr(self, "_converged", None)
        self._previous = (last[0], last[2], last[3]) if last is not None and smooth else None
        self._converged = (self.displacement.values.copy(), self.solid.checkpoint(), float(p), float(y))

    def _predict(self, p: float, y: float) -> None:
        """Move the state from the last converged point towards the extension y by the secant of
        the last two points (a linear predictor of the path), on a ramp of extension at zero
        pressure whose new step continues the last one (at most twice as long).

        Only there: felupe's nearly-incompressible body linearizes its condensed volume ratio and
        pressure about its last evaluated state, and under a chamber pressure a predicted start
        costs more Newton iterations than it saves (measured on the paper design: 12-16 instead
        of 4 for a 25 kPa step, 19 instead of 5 from 20 to 30 mm at 125 kPa); at zero pressure it
        saves about one iteration a step.
        """
        previous = getattr(self, "_previous", None)
        if previous is None:
            return
        u1, _, p1, y1 = self._converged
        u0, p0, y0 = previous
        if p != 0.0 or p1 != 0.0 or p0 != 0.0 or y1 == y0:
            return
        ratio = (y - y1) / (y1 - y0)
        if not 0.0 < ratio <= 2.0:
            return
        self.displacement.values[:] = u1 + ratio * (u1 - u0)
        # the solid linearizes about its last state: start it there at the predicted displacement
        self.solid.results.state.u[:] = self.displacement.values

    def _back(self) -> tuple[float, float]:
        """Go back to the last converged point; returns its (pressure, extension)."""
        u, checkpoint, p, y = self._converged
        self.displacement.values[:] = u
        self.solid.restore(checkpoint)
        return p, y

    def _relaxed(self, c: float, tol: float, push=None, *, hold: bool = False):
        """Relax the current state at the current load to an equilibrium nearby.

        First in pseudo-time (:meth:`_pseudo_time`, one Newton iteration a step); where that
        does not come to rest, from the same start by converged pulls (:meth:`_pulled`), which is
        slower and surer. Returns ``(residual, stability, iterations)``, the iterations of both;
        felupe's NewtonConvergenceError if both fail, its ``iterations`` those of both.
        """
        import felupe as fem

        u0, saved = self.displacement.values.copy(), self.solid.checkpoint()
        try:
            return self._pseudo_time(c, tol, push, hold=hold)
        except fem.NewtonConvergenceError as exc:
            spent = exc.iterations
        self.displacement.values[:] = u0
        self.solid.restore(saved)
        if (
            self.contact is not None
        ):  # the pulls' Newton solves with the contact's whole Jacobian (see _pulled)
            self.contact.curvature = True
        try:
            fun, check, more = self._pulled(c, tol, push)
        except fem.NewtonConvergenceError as exc:
            exc.iterations = spent + getattr(exc, "iterations", 0)
            raise
        finally:
            if self.contact is not None:
                self.contact.curvature = False
        return fun, check, spent + more

    def _pseudo_time(self, c: float, tol: float, push=None, *, hold: bool = False):
        """Relax the current state at the current load in pseudo-time to an equilibrium.

        Each step is one Newton iteration on the energy plus ``½ c |u - u_prev|²``, u_prev the
        step's start (a :class:`~lssa.fem.path.Relaxation` pull; so the residual is the model's
        own): ``(K + c I) du = -r`` on the free DOFs. After each step ``c ← c · max(move / target,
        ¼)``, the target :data:`RELAXATION_MOVE` of the wall thickness, at least
        :data:`RELAXATION_FLOOR` times the first c: the pull holds the steps to the target while
        the state travels and eases off near rest, where the steps become Newton's own. A step
        that fails (a non-finite or singular system) or would move more than
        :data:`RELAXATION_REJECT` times the target is undone and tried again with c four times as
        stiff. Done when the residual is within Newton's tolerance: an equilibrium of the model
        itself. Unlike converged pulls (:meth:`_pulled`: 3-12 iterations each), every iteration
        moves the state. `push` (a displacement vector on the free DOFs) is added first. `hold`:
        the pull never eases below c, so that with c above the magnitude of the tangent's negative
        eigenvalues each step descends and a saddle repels the state (eased to Newton's own steps,
        the state may come to rest on a saddle).

        Not for a change of the prescribed displacements (a new extension): its first step would
        throw the cells next to the cap far from equilibrium. Returns ``(residual, stability,
        iterations)``; raises felupe's NewtonConvergenceError (with the ``iterations`` spent)
        for a new extension, after :data:`RELAXATION_STEPS` steps, or after more than
        :data:`RELAXATION_RETRIES` undone steps in a row.
        """
        import felupe as fem

        from .path import Relaxation

        dof0, dof1 = fem.dof.partition(self.field, self.boundaries)
        ext0 = fem.dof.apply(self.field, self.boundaries, dof0)
        if not np.array_equal(self.displacement.values.ravel()[dof0], ext0):
            # a new extension: one step would drag the cells next to the cap far from equilibrium
            raise _gave_up("the prescribed displacements change: no pseudo-time", 0)
        target = RELAXATION_MOVE * self.section.settings.wall_thickness
        pull = Relaxation(self.field, c)
        floor = c if hold else RELAXATION_FLOOR * c
        items = [*self.items, pull]
        failed = 0
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            if push is not None:
                self.displacement.values.reshape(-1)[dof1] += push
            for spent in range(RELAXATION_STEPS + 1):
                pull.previous = self.displacement.values.copy()
                saved = self.solid.checkpoint()
                fun = fem.tools.fun(items, self.field)
                fnorm = relative_residual(fun, dof1, dof0)
                if fnorm < tol:
                    for item in self.items:  # accept the items' trial state (as felupe's Newton does)
                        item.results.update_statevars()
                    K = fem.tools.jac(
                        self.items, self.field
                    ).tocsr()  # the model's own tangent, without the pull
                    return fun, stability(K[dof1][:, dof1]), spent + 1
                if spent == RELAXATION_STEPS:
                    break
                try:
                    if not np.isfinite(fnorm):
                        raise fem.NewtonConvergenceError("the residual is not finite (an overshoot)")
                    system = fem.solve.partition(
                        self.field, fem.tools.jac(items, self.field), dof1, dof0, fun
                    )
                    du = fem.solve.solve(*system, ext0, solver=_linear_solve)
                    move = float(np.abs(du[dof1]).max())
                    if not move <= RELAXATION_REJECT * target:  # NaN included
                        raise fem.NewtonConvergenceError(f"a pseudo-time step of {move:.3g} mm")
                    self.field += du
                except fem.NewtonConvergenceError:
                    failed += 1
                    if failed > RELAXATION_RETRIES:
                        raise _gave_up(f"{failed} pseudo-time steps in a row failed", spent + 1) from None
                    self.displacement.values[:] = pull.previous
                    self.solid.restore(saved)
                    pull.c *= 4.0
                    continue
                failed = 0
                pull.c = max(pull.c * max(move / target, 0.25), floor)
        raise _gave_up(f"not at rest after {RELAXATION_STEPS} pseudo-time steps", RELAXATION_STEPS)

    def _pulled(self, c: float, tol: float, push=None):
        """Relax the current state at the current load by converged pulls, then solve it plainly.

        Solves with a :class:`~lssa.fem.path.Relaxation` pull of stiffness `c` [N/mm] (its
        reference updated after each solve) until the state moves less than a thousandth of the
        wall thickness, then without the pull: the result is an equilibrium of the model itself.
        `push` (a displacement vector on the free DOFs) is added first. Returns ``(residual,
        stability, iterations)``; raises felupe's NewtonConvergenceError if a solve fails.

        :meth:`_relaxed` gives these solves the contact's whole Jacobian (its curvature part
        with it): with the Gauss–Newton tangent alone, about 10 % off along the pulls' moves, they
        crept at µm moves (the paper sleeve at 187.5 kPa blocked: no rest within
        :data:`PULL_ITERATIONS`; with it 180 iterations and on to 200 kPa). The ramp's own Newton
        steps and the pseudo-time keep the Gauss–Newton tangent, which is positive semi-definite:
        with the whole one there the paper sleeve's ramp lands on another fold pattern at 125 kPa
        (118.4 N), and a ten-fold design's step to 100 kPa takes 638 iterations instead of 23.
        """
        import felupe as fem

        from .path import Relaxation

        dof0, dof1 = fem.dof.partition(self.field, self.boundaries)
        ext0 = fem.dof.apply(self.field, self.boundaries, dof0)
        t = self.section.settings.wall_thickness
        pull = Relaxation(self.field, c)
        last, spent = LastTangent(), 0
        convergence = _convergence()

        def solve(items):
            nonlocal spent
            try:
                res = fem.newtonraphson(
                    items=items,
                    x0=self.field,
                    dof1=dof1,
                    dof0=dof0,
                    ext0=ext0,
                    tol=tol,
                    maxiter=MAXITER,
                    verbose=0,
                    plugins=[last, convergence],
                    solver=_linear_solve,
                    check=convergence.check,
                    **newton_options(),
                )
            except fem.NewtonConvergenceError as exc:
                spent += convergence.count
                exc.iterations = spent  # all of this relaxation's, for the point it leads to
                raise
            spent += res.iterations
            self.field.link(res.x)
            if spent > PULL_ITERATIONS:  # creeping, not settling
                raise _gave_up(f"no rest after {spent} iterations of pulls", spent)
            return res

        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            if push is not None:
                self.displacement.values.reshape(-1)[dof1] += push
            stiffer, plain, least, easy, tried = 0, None, 1e-3 * c, 0, np.inf
            for _ in range(120):
                pull.previous = self.displacement.values.copy()
                saved = self.solid.checkpoint()
                try:
                    res = solve(self.items + [pull])
                except (
                    fem.NewtonConvergenceError
                ):  # too far for one pull: pull harder (4 x, at most 4 times in a row)
                    stiffer += 1
                    if stiffer > 4:
                        raise
                    self.displacement.values[:] = pull.previous
                    self.solid.restore(saved)
                    least = max(
                        least, 2.0 * pull.c
                    )  # easing does not go straight back to where a pull failed
                    pull.c *= 4.0
                    easy = 0
                    continue
                stiffer = 0
                move = float(np.abs(self.displacement.values - pull.previous).max())
                if move < 1e-3 * t:
                    break
                # near rest the plain solve converges from here, or the pull goes on (and the plain
                # solve is tried again only once the pull moves half as far as when it last failed)
                if move < min(2e-2 * t, 0.5 * tried):
                    near, saved = self.displacement.values.copy(), self.solid.checkpoint()
                    try:
                        plain = solve(self.items)
                        break
                    except fem.NewtonConvergenceError:
                        self.displacement.values[:] = near
                        self.solid.restore(saved)
                        tried = move
                if res.iterations <= 4:  # an easy pull: let the next one move further
                    easy += 1
                    if easy >= 3:  # easy three times in a row at the floor: lower the floor
                        least, easy = max(least / 4.0, 1e-3 * c), 0
                    pull.c = max(pull.c / 4.0, least)
                else:
                    easy = 0
            res = plain if plain is not None else solve(self.items)
        return res.fun, _stability(last.tangent.tocsr()[dof1][:, dof1]), spent

    def _switch_branch(self, K, free, tol):
        """From an unstable converged point, descend to a stable one at the same load.

        At a bifurcation the mirror-symmetric section stays on the symmetric branch, which turns
        unstable (Newton's method converges to saddles as readily as to minima). The state is
        pushed along the eigenvector of the lowest eigenvalue (a fifth of the wall thickness,
        both ways) and relaxed (:meth:`_relaxed`, c twice the negative eigenvalue's magnitude);
        where both come to rest on saddles, both ways again with the pull held at c (``hold``).
        Returns ``(check, force, iterations)`` of the stable point found, or None (the state is
        then the unstable point again).
        """
        import felupe as fem

        from .checks import lowest_mode

        try:
            value, mode = lowest_mode(K)
        except RuntimeError:  # ARPACK did not converge (ArpackNoConvergence is one): no mode to push along
            return None
        u0 = self.displacement.values.copy()
        saved = self.solid.checkpoint()
        push = 0.2 * self.section.settings.wall_thickness / max(float(np.abs(mode).max()), 1e-300) * mode
        spent = 0
        # both ways with the pull eased off near rest (Newton's own steps), then both ways with the
        # pull held, which a saddle cannot hold: the paper sleeve's bifurcation at 112.5 kPa comes to
        # rest on a stable point the first way; a ten-fold design at 4.3 mm extension and 125 kPa
        # only with the pull held
        for hold, sign in ((False, 1.0), (False, -1.0), (True, 1.0), (True, -1.0)):
            try:
                fun, found, n = self._relaxed(2.0 * abs(value), tol, push=sign * push, hold=hold)
                spent += n
                if found.stable:
                    return found, self.cap_force(fun), spent
            except (fem.NewtonConvergenceError, ArithmeticError, np.linalg.LinAlgError, ValueError) as exc:
                spent += getattr(exc, "iterations", 16)
            self.displacement.values[:] = u0
            self.solid.restore(saved)
        return None

    def follow(
        self,
        pressure: float,
        *,
        steps: int = 30,
        max_cutbacks: int = 6,
        progress: Callable[[int], None] | None = None,
    ):
        """Continue from the last converged point of :meth:`run` under volume control (the
        chamber's volume prescribed, the pressure an unknown) until the pressure reaches
        `pressure` again or `steps` volume steps are spent: through a limit point of the
        pressure ramp. The cap stays where the last point held it.

        Returns ``(points, complete, message)`` as :meth:`run` (pressures along the path need not
        increase; the stability check is that of pressure control).
        """
        from .path import follow_volume

        if getattr(self, "_converged", None) is None:
            return [], False, "nothing converged to continue from"
        p0, y0 = self._back()
        self.pressure.update(p0)
        points = []
        model = self
        items = [i for i in self.items if i is not self.pressure]
        v0 = self.chamber_volume()
        step = getattr(self, "_volume_step", None) or 0.02 * v0
        state = {"p": p0, "done": False}

        def record(point, K, dof1):
            check = stability(K)
            force = model.cap_force(_residual(model))
            points.append(
                model._point(y0, point.pressure, force, point.iterations, check, volume=point.volume)
            )
            state["p"] = point.pressure
            if progress is not None:
                progress(1)

        v = v0
        for _ in range(steps):
            v += step
            got, complete, message = follow_volume(
                self.field,
                items,
                self.pressure,
                self.boundaries,
                self.chamber_volume,
                [v],
                pressure0=state["p"],
                max_cutbacks=max_cutbacks,
                record=record,
            )
            if not complete:
                return points, False, f"volume control: {message}"
            if state["p"] >= pressure:
                return (
                    points,
                    True,
                    f"passed the limit point under volume control; P = {convert(state['p'], 'pressure', 'kPa'):.4g} kPa reached again",
                )
        return (
            points,
            False,
            (
                f"volume control: after {steps} volume steps of {step:.4g} mm³ the pressure is {convert(state['p'], 'pressure', 'kPa'):.4g} kPa, "
                f"below {convert(pressure, 'pressure', 'kPa'):.4g} kPa"
            ),
        )


def _ramp(values: ArrayLike, name: str, kind: str, low: float = 0.0, high: float | None = None) -> np.ndarray:
    a = np.atleast_1d(np.asarray(values, dtype=float))
    if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
        raise InputError(f"{name} = {values!r}: must be a non-empty 1-d sequence of finite numbers")
    if np.any(a < low) or (high is not None and np.any(a > high * (1 + 1e-12))):
        top = f" and {high:g}" if high is not None else ""
        raise InputError(
            f"{name}: values {a.min():g}..{a.max():g} {kind} out of range (between {low:g}{top})"
        )
    if np.any(np.diff(a) <= 0):
        raise InputError(f"{name}: values must increase")
    return np.concatenate([[0.0], a]) if a[0] > 0 else a  # start at rest, so a first step can be cut back


def default_extension(geometry, steps: int = 8) -> np.ndarray:
    """The default extensions of a design: its geometric stroke in `steps` equal steps. [mm]

    Examples
    --------
    >>> from lssa import load_actuator
    >>> g = load_actuator("paper").geometry
    >>> bool(np.isclose(default_extension(g)[-1], g.stroke))
    True
    """
    return np.linspace(0.0, geometry.stroke, steps + 1)[1:]


def _inputs(actuator, settings, material, ties):
    if settings is None:
        settings = section_settings(actuator.fem, where=f"{actuator.name or 'design'}: [fem]")
    if ties is None:
        ties = tie_settings(getattr(actuator, "ties", None), where=f"{actuator.name or 'design'}: [ties]")
    return settings, fem_material(actuator, material), ties


def fem_material(actuator, material=None):
    """The wall material of the FE model: `material`, else the design's, else Table 1's MR5.

    Raises
    ------
    InputError
        Its initial shear modulus is not positive (the model's bulk modulus and contact penalty
        scale with it, and such a material is unstable at small strain).
    """
    given = material is not None or actuator.material is not None
    material = as_material(
        material if material is not None else actuator.material if actuator.material is not None else TPU85A
    )
    mu0 = material.initial_shear_modulus()
    if not (np.isfinite(mu0) and mu0 > 0):
        where = f"{actuator.name or 'design'}: [material]" if given else None
        raise InputError(
            f"{material.model} with initial shear modulus {mu0:g} MPa: the FE model needs a positive one "
            "(a material stable at small strain)",
            where=where,
        )
    return material


def _check_pressure(pressure: float, case: str) -> None:
    if not np.isfinite(pressure) or pressure < 0 or pressure > 1.0:
        raise InputError(
            f"pressure = {convert(pressure, 'pressure', 'kPa'):g} kPa: must be between 0 and 1000 kPa"
        )
    if case != "stiffness" and pressure <= 0:
        raise InputError(
            f"pressure = {convert(pressure, 'pressure', 'kPa'):g} kPa: the {case} case needs a positive pressure"
        )


def _curve(case, points: Sequence[FemPoint], complete, message, model, section, start, ties) -> FemCurve:
    def column(name, kind=float):
        return np.array([getattr(point, name) for point in points], dtype=kind)

    return FemCurve(
        case=case,
        extension=column("extension"),
        pressure=column("pressure"),
        force=column("force"),
        iterations=column("iterations", int),
        unstable_points=column("unstable_points", int),
        stable=column("stable", bool),
        min_eigenvalue=column("min_eigenvalue"),
        negative_eigenvalues=column("negative_eigenvalues", int),
        penetration=column("penetration"),
        chamber_volume=column("chamber_volume"),
        integration_points=model.integration_points,
        complete=complete,
        message=message,
        dofs=model.dofs,
        wall_time=time.perf_counter() - start,
        section=section,
        deformed=model.deformed,
        ties=ties,
    )


#: Refinements of the default ramp at most: where its points do not all converge to results
#: (a step that fails after its cut-backs and the relaxation, or a point that is unstable or
#: passes through itself), the case is solved again from rest with every step halved, pressure and
#: extension alike (20 -> 10 -> 5 kPa on a 200 kPa ramp). From rest, because the fold pattern a
#: sleeve lands on past a snap depends on the steps that led there (the paper design's blocked ramp
#: in 20 kPa steps ends at 180 kPa; in 12.5 kPa steps it reaches 200 kPa). [-]
REFINEMENTS = 2


def _refined(p: np.ndarray, y: np.ndarray, times: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The path through the targets ``(p[i], y[i])`` with ``2**times - 1`` equally spaced targets
    inserted between each pair of neighbours that differ, and which targets are the given ones
    (bool mask)."""
    if times == 0 or p.size < 2:
        return p, y, np.ones(p.size, dtype=bool)
    k = 2**times
    ps, ys, keep = [p[:1]], [y[:1]], [np.ones(1, dtype=bool)]
    for i in range(1, p.size):
        m = k if (p[i], y[i]) != (p[i - 1], y[i - 1]) else 1
        t = np.arange(1, m + 1) / m
        ps.append(p[i - 1] + t * (p[i] - p[i - 1]))
        ys.append(y[i - 1] + t * (y[i] - y[i - 1]))
        keep.append(np.arange(1, m + 1) == m)
    return np.concatenate(ps), np.concatenate(ys), np.concatenate(keep)


def _reported(points: Sequence[FemPoint], keep: np.ndarray) -> list[FemPoint]:
    """The points of the given targets (`keep`; one point a target, in order); the Newton
    iterations of the substeps between them count toward the next one."""
    out, spent = [], 0
    for point, kept in zip(points, keep):
        spent += point.iterations
        if kept:
            out.append(replace(point, iterations=spent))
            spent = 0
    return out


def _first_untrusted(points: Sequence[FemPoint], section: MeshedSection) -> int | None:
    """Index of the first point that is not a result (unstable or passing through itself, as
    :attr:`FemCurve.trusted`), or None."""
    s = section.settings
    tolerance = CONTACT_OVERLAP * s.wall_thickness if s.contact_penalty > 0 else PENETRATION_TOLERANCE
    for i, point in enumerate(points):
        if not (point.stable and point.penetration <= tolerance):
            return i
    return None


@dataclass(frozen=True)
class _Attempt:
    """One solve of a ramp: its model, the reported points and how far they are results."""

    model: SleeveModel
    points: list
    complete: bool
    message: str
    trusted: int  # leading reported points that are results
    substeps: int  # substeps a step of the given ramp [-]
    cut: bool = False  # ended at a point that is not a result (the model's state may be past it)


def _solve_ramps(
    section, material, ties, ramps, *, refine: int, max_cutbacks, progress, on_model=None
) -> _Attempt:
    """Solve `ramps` (pressure [MPa], extension [mm] arrays) on a new model of `section`, each
    step split into ``2**refine`` substeps; only the given targets are reported. A run that
    ends early or whose points stop being results is cut after the first point that is not one
    (kept, so that the curve shows where): nothing past an instability is reported."""
    p = np.concatenate([np.asarray(r[0], dtype=float) for r in ramps])
    y = np.concatenate([np.asarray(r[1], dtype=float) for r in ramps])
    p, y, keep = _refined(p, y, refine)
    model = SleeveModel(section, material, ties)
    if on_model is not None:
        on_model(model)
    points, complete, message = model.run([(p, y)], max_cutbacks=max_cutbacks, progress=progress)
    bad = _first_untrusted(points, section)  # of every substep, the given targets' or not
    if bad is not None:
        q = points[bad]
        why = "unstable" if not q.stable else f"passes through itself ({q.penetration:.3g} mm)"
        where = f"y = {q.extension:.4g} mm at P = {convert(q.pressure, 'pressure', 'kPa'):.4g} kPa"
        message = f"the point at {where} is {why}: the path past it is not a result, the curve ends there"
        points, keep, complete = points[: bad + 1], keep.copy(), False
        keep[bad] = True  # reported, flagged, so that the curve shows where it ends
    points = _reported(points, keep)
    return _Attempt(
        model, points, complete, message, len(points) - (bad is not None), 2**refine, bad is not None
    )


def _adaptive(solve, pressure_steps: int | None, adaptive: bool | None = None) -> tuple[_Attempt, str]:
    """The default ramp (`adaptive`, by default where `pressure_steps` is None): ``solve(steps,
    refine)`` with :data:`PRESSURE_STEPS` steps (or the given ones), refined up to
    :data:`REFINEMENTS` times until every reported point is a result; the attempt that got furthest
    (the finest of equals), and a note of the refinements. Not adaptive: solved once as given."""
    if adaptive is None:
        adaptive = pressure_steps is None
    if pressure_steps is None:
        pressure_steps = PRESSURE_STEPS
    if not adaptive:
        return solve(pressure_steps, 0), ""
    tries = []
    for refine in range(REFINEMENTS + 1):
        attempt = solve(pressure_steps, refine)
        tries.append(attempt)
        if attempt.complete:
            break
    best = max(tries, key=lambda t: t.trusted)
    best = max((t for t in tries if t.trusted == best.trusted), key=lambda t: t.substeps)
    if len(tries) == 1:
        return best, ""
    ends = "; ".join(f"{t.substeps} substep{'s' if t.substeps > 1 else ''}: {t.message}" for t in tries[:-1])
    note = (
        f"the default ramp refined to {best.substeps} substeps a step (in {ends})"
        if best.complete
        else f"no refinement of the default ramp reached the end (in {ends})"
    )
    return best, note


def _noted(message: str, note: str) -> str:
    return f"{message}; {note}" if note else message


def solve_pressure_cases(
    actuator,
    pressure: float,
    extension: ArrayLike | None = None,
    *,
    settings: SectionSettings | None = None,
    material=None,
    ties: TieSettings | None = None,
    pressure_steps: int | None = None,
    max_cutbacks: int = MAX_CUTBACKS,
    progress: Callable[[int], None] | None = None,
    adaptive: bool | None = None,
) -> tuple[FemCurve, FemCurve]:
    """The blocked and the extension case from one run: one pressure ramp, then the extension.

    Parameters
    ----------
    actuator : Actuator
    pressure : float
        P, the blocked case's end pressure and the extension case's held pressure. [MPa]
    extension : array_like, optional
        Extensions of the extension case, increasing, within the stroke (default: the stroke
        in 8 equal steps). [mm]
    settings, material, ties, pressure_steps, max_cutbacks, progress, adaptive
        As for :func:`solve_case`.

    Returns
    -------
    blocked, extension : FemCurve
        The pressure ramp at y = 0, and the points at P from y = 0 on (its first point is the
        blocked case's last). If the ramp ends early, the extension curve is empty, with the
        ramp's message.
    """
    _check_pressure(pressure, "blocked")
    settings, material, ties = _inputs(actuator, settings, material, ties)
    g = actuator.geometry
    y = _ramp(default_extension(g) if extension is None else extension, "extension", "mm", 0.0, g.stroke)
    section = build_section(g, settings, ties)
    start = time.perf_counter()
    y = y[1:]  # the ramp's last point is y = 0 at P
    ramp_shape = []

    def solve(steps: int, refine: int) -> _Attempt:
        pressures = np.linspace(0.0, pressure, steps + 1)
        ramps = [(pressures, np.zeros_like(pressures))] + ([(np.full_like(y, pressure), y)] if y.size else [])
        ramp_shape.clear()
        fine_ramp = (len(pressures) - 1) * 2**refine + 1
        done, model = 0, []

        def step(k: int) -> None:  # the deformed section at the end of the ramp, for the blocked curve
            nonlocal done
            done += k
            if done >= fine_ramp and not ramp_shape:
                ramp_shape.append(model[0].deformed.copy())
            if progress is not None:
                progress(k)

        return _solve_ramps(
            section,
            material,
            ties,
            ramps,
            refine=refine,
            max_cutbacks=max_cutbacks,
            progress=step,
            on_model=model.append,
        )

    attempt, note = _adaptive(solve, pressure_steps, adaptive)
    n = (pressure_steps or PRESSURE_STEPS) + 1
    points, complete, message, model = attempt.points, attempt.complete, attempt.message, attempt.model
    ramp_complete = len(points) >= n and (complete or _first_untrusted(points[:n], section) is None)
    blocked = _curve(
        "blocked",
        points[:n],
        ramp_complete,
        _noted("converged", note) if ramp_complete else _noted(message, note),
        model,
        section,
        start,
        ties,
    )
    if ramp_complete and ramp_shape:
        blocked = replace(blocked, deformed=ramp_shape[0])
    extension_curve = _curve(
        "extension",
        points[n - 1 :] if len(points) >= n else [],
        complete,
        _noted(message, note),
        model,
        section,
        start,
        ties,
    )
    return blocked, extension_curve


def solve_case(
    actuator,
    case: str,
    *,
    pressure: float = 0.0,
    extension: ArrayLike | None = None,
    settings: SectionSettings | None = None,
    material=None,
    ties: TieSettings | None = None,
    pressure_steps: int | None = None,
    max_cutbacks: int = MAX_CUTBACKS,
    progress: Callable[[int], None] | None = None,
    follow: bool = False,
    adaptive: bool | None = None,
) -> FemCurve:
    """Solve one load case of the FE model of an actuator.

    Parameters
    ----------
    actuator : Actuator
        Geometry, material (Table 1's MR5 if none), ``[fem]`` table (section settings) and
        ``[ties]`` table (tie-restraining layers; none if the design has no table).
    case : {"stiffness", "blocked", "extension"}
    pressure : float
        P: the end pressure of ``"blocked"``, the held pressure of ``"extension"``. [MPa]
    extension : array_like, optional
        Extensions of ``"stiffness"`` and ``"extension"``, increasing, within the stroke
        (default: the stroke in 8 equal steps); not used by ``"blocked"``. [mm]
    settings : SectionSettings, optional
        Overrides the design's ``[fem]`` table.
    material : lssa.materials.Material, optional
        Overrides the design's material (a ``(name, constants)`` pair is converted).
    ties : TieSettings, optional
        Overrides the design's ``[ties]`` table (``TieSettings(levels="none")``: no ties).
    pressure_steps : int, optional
        Steps of the pressure ramp, solved as given. Default: the adaptive ramp,
        :data:`PRESSURE_STEPS` steps, each split into 2 and then 4 substeps (pressure and
        extension alike, :data:`REFINEMENTS`) where the points of the coarser ramp do not all
        converge to results; the points reported are those of the :data:`PRESSURE_STEPS` steps
        and the given extensions either way. [-]
    max_cutbacks : int
        Halvings of a failing substep (felupe's :class:`~felupe.CutbackPlugin`, which lets the
        increment grow back by 2 after each converged one) before it is relaxed past a snap. [-]
    progress : callable, optional
        Called with the number of finished substeps (for a progress bar).
    follow : bool
        Blocked case: where the pressure ramp fails (a limit point), go on from its last
        converged point under volume control (:meth:`SleeveModel.follow`) until P is reached.
    adaptive : bool, optional
        Refine the ramp where its points do not all converge to results (see `pressure_steps`).
        Default: where `pressure_steps` is not given. False: the steps (the given extensions,
        and the pressure steps) are solved once, as given.

    Returns
    -------
    FemCurve
        Its points are converged; a point that is not a result (unstable, or passing through
        itself) ends the curve (``complete = False``): nothing past it is reported.

    Raises
    ------
    InputError
        Unknown case, pressure or extension out of range, invalid section or material.
    """
    if case not in CASES:
        raise InputError(f"case {case!r}: must be one of {', '.join(CASES)}")
    _check_pressure(pressure, case)
    g = actuator.geometry
    if case == "blocked":
        extension = None
    elif extension is None:
        extension = default_extension(g)
    settings, material, ties = _inputs(actuator, settings, material, ties)
    if case != "blocked":
        y = _ramp(extension, "extension", "mm", 0.0, g.stroke)
    section = build_section(g, settings, ties)
    start = time.perf_counter()

    def solve(steps: int, refine: int) -> _Attempt:
        pressures = np.linspace(0.0, pressure, steps + 1)
        if case == "stiffness":
            ramps = [(np.zeros_like(y), y)]
        elif case == "blocked":
            ramps = [(pressures, np.zeros_like(pressures))]
        else:
            ramps = [(pressures, np.zeros_like(pressures)), (np.full(y.size, pressure), y)]
        attempt = _solve_ramps(
            section, material, ties, ramps, refine=refine, max_cutbacks=max_cutbacks, progress=progress
        )
        if case == "extension":  # the pressure ramp is only the way there
            attempt = replace(attempt, points=attempt.points[len(pressures) :])
        return attempt

    attempt, note = _adaptive(solve, pressure_steps, adaptive)
    points, complete, message, model = attempt.points, attempt.complete, attempt.message, attempt.model
    if case == "blocked" and not complete and follow and not attempt.cut:
        points, complete, message = _continue(model, points, pressure, message, progress)
    return _curve(case, points, complete, _noted(message, note), model, section, start, ties)


def _continue(model, points, pressure, message, progress):
    """After a failed pressure ramp: on under volume control from its last converged point."""
    if len(points) >= 2:
        model._volume_step = 0.5 * (points[-1].chamber_volume - points[-2].chamber_volume)
    more, complete, follow_message = model.follow(pressure, progress=progress)
    return points + more, complete, f"pressure control: {message}; then {follow_message}"
