"""A 3D sector of the sleeve with discrete ties (felupe hexahedra; EXPERIMENTAL).

The axisymmetric model (:mod:`lssa.fem.model`) smears the tie-restraining layers into one ring
spring per fold level. The printed layers are strips (:mod:`lssa.fem.ties`: ``count`` strips of
``width`` around the circumference), so between two strips the walls are free to balloon. This
module models that: the section of :func:`lssa.fem.section.build_section` swept about the axis
over **half a period** ``Δφ = π / count`` of the ties, from the mid-plane of a strip (φ = 0) to
the mid-plane between two strips (φ = Δφ). With evenly spaced strips and an axisymmetric load both
cut faces are mirror planes, so that **symmetry conditions** (no displacement normal to each cut
face) replace the cyclic constraints of a whole period (DESIGN.md, "A 3D sector of the sleeve").

* **Mesh**: the section's quads revolved (:func:`felupe.mesh.revolve`) into
  ``SectorSettings.elements_around`` layers of eight-node hexahedra over Δφ; only
  ``element_order = 1`` sections.
* **Solid**: felupe's :class:`~felupe.SolidBodyNearlyIncompressible` (Q1/P0, the same material,
  bulk ratio and formulation as the axisymmetric model's quads).
* **Pressure**: felupe's follower :class:`~felupe.SolidBodyPressure` on the chamber's faces.
* **Symmetry**: exact, by elimination: at every free node of a cut face the displacement is
  written in the face's two in-plane directions (axial and radial), ``u = T q``; each Newton
  step solves ``Tᵀ K T Δq = −Tᵀ r``. Newton's test, the stability check and the reactions are
  those of the reduced system.
* **Ties** (:class:`SectorSettings.tie_layout`), as the design's ``[ties]`` are:
  **webs** (``representation = "web"``, :mod:`lssa.fem.web`) are swept with the walls, all round
  for ``"ring"`` (the axisymmetric model's rings: the validation), only within the strip for
  ``"discrete"``: a meridian plane at the strip's half width ``width / (2 r̄)`` (r̄ the webs' mean
  radius), the webs' hexahedra beyond it dropped and their own nodes held at rest; the pressure
  pushes the strip's faces, its edge and, beyond it, the walls under its joints.
  **Springs**: ``"discrete"``: the ring stiffness of each fold level of
  :class:`~lssa.fem.ties.TieSettings` split into ``count`` strips, each the ``width`` wide at the
  mean radius of its two ends, half of one in the sector (from φ = 0); ``"ring"``: the same
  stiffness spread evenly over the circumference. Each is a set of axial springs between the same
  chamber-surface nodes as the axisymmetric model's (:func:`~lssa.fem.ties.tie_pairs`), one pair on
  each meridian plane that the strip covers, weighted by the integral of the nodes' hat functions
  over the strip.
* **Forces** are the sector's reactions times ``2π / Δφ``: full-ring forces, as the
  axisymmetric model's.
* **No contact** (the axisymmetric model's penalty contact is 2-D): every point's penetration is
  measured on each meridian plane of nodes (:func:`lssa.fem.checks.penetration` of the plane's
  deformed (z, r) section), and a point where the section passes through itself is not trusted
  (tolerance: round-off, not a contact overlap). Where the axisymmetric model's folds press on
  each other (its blocked ramp past about 100 kPa on the paper design) the sector can only say
  so.
* **No relaxation past snaps** and no branch switching: a substep that fails is halved (up to
  ``max_cutbacks`` times); past that the curve ends, ``complete = False``.

The curves are :class:`~lssa.fem.model.FemCurve` objects with the axisymmetric model's columns;
``deformed`` is the deformed (z, r) section on the tie's mid-plane (φ = 0), the chamber volume the
full ring's, from each meridian plane's revolved volume averaged over φ.

EXPERIMENTAL: validated against the axisymmetric model with the ties as a ring
(``benchmarks/bench_sector.py``, ``docs/fem.md``), not against a measurement.

Examples
--------
>>> from lssa import load_actuator
>>> from lssa.fem.section import SectionSettings
>>> coarse = SectionSettings(wall_thickness=0.5, element_size=0.6, elements_through_wall=2)
>>> mesh = sector_mesh(load_actuator("paper"), coarse, SectorSettings(elements_around=2))
>>> mesh.cells.shape[1], round(math.degrees(mesh.angle), 2)  # hexahedra over half of 360/8 deg
(8, 22.5)
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..felupe_compat import newton_options
from ..units import convert
from .checks import Stability, penetration, revolved_volume, stability
from .model import CASES, PRESSURE_STEPS, FemCurve, _check_pressure, _ramp, default_extension, fem_material
from .section import MeshedSection, SectionSettings, build_section, section_settings
from .ties import NO_TIES, TieSettings, TieSprings, tie_pairs, tie_settings

__all__ = [
    "SECTOR_CUTBACKS",
    "STUDY_ELEMENTS_AROUND",
    "solve_tie_study",
    "study_settings",
    "TIE_LAYOUTS",
    "SectorMesh",
    "SectorModel",
    "SectorSettings",
    "sector_mesh",
    "solve_sector_case",
    "solve_sector_pressure_cases",
]

#: How the ties are laid out around the circumference.
TIE_LAYOUTS = ("discrete", "ring")

#: Halvings of a failing substep before the sector's curve ends (it has no relaxation past a snap:
#: more halvings than the axisymmetric model's 2). [-]
SECTOR_CUTBACKS = 5

#: Newton iterations of one attempt (felupe's default). [-]
MAXITER = 16

#: Added to the norm of the reactions in Newton's test (as :func:`lssa.fem.model.relative_residual`). [N]
REACTION_FLOOR = 1e-3

#: Penetration depths below this are round-off: the sector has no contact. [mm]
PENETRATION_TOLERANCE = 1e-6


@dataclass(frozen=True)
class SectorSettings:
    """The sector's own mesh and tie layout (the section's are :class:`~lssa.fem.section.SectionSettings`).

    Parameters
    ----------
    elements_around : int
        Hexahedra over the half period Δφ = π / count. [-]
    tie_layout : str
        ``"discrete"`` (strips of the ties' width, the printed layers) or ``"ring"`` (the same
        stiffness spread round the circumference, as the axisymmetric model).
    grading : float
        Ratio of the last element's angle (at φ = Δφ, between strips) to the first's (on the
        strip's mid-plane), geometric in between; 1: equal angles. [-]
    check_stability : bool
        Check every converged point's tangent (its inertia and lowest eigenvalue; one more
        factorization a point).
    """

    elements_around: int = 8
    tie_layout: str = "discrete"
    grading: float = 1.0
    check_stability: bool = True

    def __post_init__(self) -> None:
        n = self.elements_around
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise InputError(f"elements_around = {n!r}: must be a whole number >= 1")
        if self.tie_layout not in TIE_LAYOUTS:
            raise InputError(f"tie_layout = {self.tie_layout!r}: must be one of {', '.join(TIE_LAYOUTS)}")
        g = self.grading
        if isinstance(g, bool) or not isinstance(g, (int, float)) or not (math.isfinite(g) and g > 0):
            raise InputError(f"grading = {g!r}: must be a positive number")

    def replace(self, **changes) -> "SectorSettings":
        """A copy with some fields changed."""
        return replace(self, **changes)


@dataclass(frozen=True)
class SectorMesh:
    """The section revolved over the half period.

    Attributes
    ----------
    section : MeshedSection
        The axisymmetric section it is swept from.
    angle : float
        Δφ, the sector's angle (π / count). [rad]
    angles : numpy.ndarray
        φ of each meridian plane of nodes, 0 .. Δφ. [rad]
    points : numpy.ndarray
        (nplanes npoints2d, 3) coordinates (z, r cos φ, r sin φ), plane by plane. [mm]
    cells : numpy.ndarray
        (ncells, 8) hexahedra.
    weights : numpy.ndarray
        ∫ of each plane's hat function over 0 .. Δφ (trapezoidal weights). [rad]
    web_layers : int
        Layers of hexahedra (from φ = 0) that carry the section's webs: all of them for a ring,
        the strip's for discrete strips (its edge is then on plane ``web_layers``). [-]
    orphans : numpy.ndarray
        Point ids in no hexahedron (the webs' own points beyond a strip), held at rest. [-]
    """

    section: MeshedSection = field(repr=False)
    angle: float
    angles: np.ndarray = field(repr=False)
    points: np.ndarray = field(repr=False)
    cells: np.ndarray = field(repr=False)
    weights: np.ndarray = field(repr=False)
    web_layers: int = 0
    orphans: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int), repr=False)

    @property
    def planes(self) -> int:
        """Meridian planes of nodes. [-]"""
        return len(self.angles)

    def ids(self, ids2d: ArrayLike, plane: int | None = None) -> np.ndarray:
        """3-D point ids of 2-D section point ids, on one plane or on all (plane by plane)."""
        ids2d = np.asarray(ids2d, dtype=int)
        n = len(self.section.points)
        planes = range(self.planes) if plane is None else [plane]
        return np.concatenate([ids2d + j * n for j in planes])

    def meridian(self, coordinates: np.ndarray, plane: int) -> np.ndarray:
        """(npoints2d, 2) coordinates (z, r) of one plane's nodes, of (npoints, 3) `coordinates`. [mm]"""
        n = len(self.section.points)
        x = coordinates[plane * n : (plane + 1) * n]
        return np.stack([x[:, 0], np.hypot(x[:, 1], x[:, 2])], axis=1)

    def plane_cells(self, plane: int) -> np.ndarray:
        """The section's cells present on meridian plane `plane` (a strip's webs end at its edge). [-]"""
        s = self.section
        if not s.webs or plane <= self.web_layers:
            return s.cells
        return np.delete(s.cells, _web_cells(s), axis=0)

    def mesh(self):
        """The sector as a :class:`felupe.Mesh` of hexahedra."""
        import felupe as fem

        return fem.Mesh(self.points, self.cells, "hexahedron")


def _hat_integrals(angles: np.ndarray, upto: float) -> np.ndarray:
    """∫₀^upto of each node's piecewise-linear hat function over the planes `angles`. [rad]"""
    out = np.zeros(len(angles))
    for k in range(len(angles) - 1):
        a, b = angles[k], angles[k + 1]
        hi = min(b, upto)
        if hi <= a:
            break
        h = b - a
        # ∫_a^hi (b - φ)/h dφ and ∫_a^hi (φ - a)/h dφ
        out[k] += ((b - a) ** 2 - (b - hi) ** 2) / (2 * h)
        out[k + 1] += (hi - a) ** 2 / (2 * h)
    return out


def sector_mesh(
    actuator_or_section, settings: SectionSettings | None = None, sector: SectorSettings | None = None
):
    """Sweep the section of a design (or a :class:`MeshedSection`) over the ties' half period.

    Parameters
    ----------
    actuator_or_section : Actuator or MeshedSection
    settings : SectionSettings, optional
        The section's settings (with an actuator; default its ``[fem]`` table).
    sector : SectorSettings, optional

    Returns
    -------
    SectorMesh
    """
    sector = sector or SectorSettings()
    if isinstance(actuator_or_section, MeshedSection):
        section, ties = actuator_or_section, NO_TIES
    else:
        a = actuator_or_section
        if settings is None:
            settings = section_settings(a.fem, where=f"{a.name or 'design'}: [fem]")
        ties = tie_settings(getattr(a, "ties", None), where=f"{a.name or 'design'}: [ties]")
        section = build_section(a.geometry, settings, ties)
    return _sweep(section, ties, sector)


def _sweep(section: MeshedSection, ties: TieSettings, sector: SectorSettings) -> SectorMesh:
    import felupe as fem

    if section.settings.element_order != 1:
        raise InputError(
            f"element_order = {section.settings.element_order}: the sector model meshes linear hexahedra only "
            "(element_order = 1 in the design's [fem] table)"
        )
    angle = math.pi / ties.count
    n = sector.elements_around
    strip = section.webs and sector.tie_layout == "discrete"
    if strip:
        # the strips' webs: a plane on each strip's edge, its half width w / (2 r̄) at the webs'
        # mean radius; the strip's layers equal, the gap's graded
        r_mean = float(np.mean(section.points[np.unique(section.cells[_web_cells(section)]), 1]))
        half = 0.5 * ties.width / r_mean
        if half >= angle or n < 2:
            raise InputError(
                f"ties: {ties.count} strips of width {ties.width:g} mm round r = {r_mean:.4g} mm need a half width "
                f"{math.degrees(half):.3g}° below the half period {math.degrees(angle):.3g}° and elements_around >= 2 "
                f"(one in the strip, one between; got {n})"
            )
        inside = min(n - 1, max(1, round(n * half / angle)))
        angles = np.concatenate(
            [
                np.linspace(0.0, half, inside + 1),
                half + _graded(n - inside, sector.grading)[1:] * (angle - half),
            ]
        )
    else:
        inside = n
        angles = _graded(n, sector.grading) * angle
    points, cells, _ = fem.mesh.revolve(section.points, section.cells, "quad", phi=np.degrees(angles), axis=0)
    points, cells = np.asarray(points), np.asarray(cells)
    orphans = np.zeros(0, dtype=int)
    if strip:
        # hexahedra are layer by layer (felupe's revolve): drop the webs' beyond the strip
        layer, cell = np.divmod(np.arange(len(cells)), len(section.cells))
        cells = cells[~(np.isin(cell, _web_cells(section)) & (layer >= inside))]
        orphans = np.setdiff1d(np.arange(len(points)), cells)
    return SectorMesh(
        section,
        angle,
        angles,
        points,
        cells,
        _hat_integrals(angles, angle),
        inside if section.webs else 0,
        orphans,
    )


def _web_cells(section: MeshedSection) -> np.ndarray:
    """The ids of the section's cells that are its webs' (lssa.fem.web). [-]"""
    return np.concatenate([w.cells for w in section.webs]) if section.webs else np.zeros(0, dtype=int)


def _graded(n: int, grading: float) -> np.ndarray:
    """n + 1 angles 0 .. 1, the last step `grading` times the first, geometric in between. [-]"""
    steps = np.full(n, 1.0) if grading == 1.0 else grading ** (np.arange(n) / max(n - 1, 1))
    return np.concatenate([[0.0], np.cumsum(steps)]) / steps.sum()


def tie_springs(mesh: SectorMesh, ties: TieSettings, layout: str, mu0: float):
    """The sector's tie springs: 3-D point pairs and their stiffnesses. [-, N/mm]

    Each fold level's ring stiffness k (:meth:`TieSettings.ring_stiffness`, the axisymmetric
    model's) is the sector's ``k Δφ / 2π``: ``"ring"`` spread evenly over 0 .. Δφ, ``"discrete"``
    over half a strip, 0 .. w / (2 r̄) (r̄ the mean radius of the pair's two ends), each
    meridian plane's pair getting its hat function's share. Forces in the sector are 1 / (2
    count) of the ring's.
    """
    section = mesh.section
    pairs2d, _ = tie_pairs(section, ties)  # none for webs: they are in the mesh
    if not len(pairs2d):
        return np.zeros((0, 2), dtype=int), np.zeros(0)
    X = section.points
    rest = np.linalg.norm(X[pairs2d[:, 1]] - X[pairs2d[:, 0]], axis=1)
    ring = ties.ring_stiffness(rest, mu0)
    pairs, stiffness = [], []
    for (a, b), k in zip(pairs2d, ring):
        if layout == "ring":
            share = mesh.weights / (2 * math.pi)  # of the ring, per plane
        else:
            r_mean = 0.5 * (X[a, 1] + X[b, 1])
            half = 0.5 * ties.width / r_mean  # the strip's half width [rad]
            if half > mesh.angle * (1 + 1e-12):
                raise InputError(
                    f"ties: {ties.count} strips of width {ties.width:g} mm do not fit round r = {r_mean:.4g} mm "
                    f"(each strip's half width {math.degrees(half):.3g}° exceeds the half period {math.degrees(mesh.angle):.3g}°)"
                )
            # the strip's half (k / (2 count)) spread evenly over 0 .. half
            share = _hat_integrals(mesh.angles, half) / half / (2 * ties.count)
        for j in np.flatnonzero(share > 0):
            pairs.append(mesh.ids([a, b], plane=j))
            stiffness.append(k * share[j])
    return np.array(pairs, dtype=int).reshape(-1, 2), np.array(stiffness)


def _reduction(mesh: SectorMesh, dof1: np.ndarray, prescribed: np.ndarray):
    """T (len(dof1), nreduced): the free DOFs from the reduced ones, with the nodes of both cut
    faces moving in their face only (axial and radial in-plane directions)."""
    import scipy.sparse as sp

    npoints = len(mesh.points)
    n2 = len(mesh.section.points)
    position = np.full(3 * npoints, -1)
    position[dof1] = np.arange(len(dof1))
    on_face = np.zeros(npoints, dtype=bool)
    phi = np.zeros(npoints)
    for j in (0, mesh.planes - 1):
        on_face[j * n2 : (j + 1) * n2] = True
        phi[j * n2 : (j + 1) * n2] = mesh.angles[j]
    on_face &= ~prescribed
    rows, cols, vals = [], [], []
    column = 0
    # the other free DOFs: themselves
    free_nodes = np.flatnonzero(~on_face)
    other = np.concatenate([3 * free_nodes[:, None] + np.arange(3)]).ravel()
    other = other[position[other] >= 0]
    rows.append(position[other])
    cols.append(np.arange(len(other)))
    vals.append(np.ones(len(other)))
    column = len(other)
    face = np.flatnonzero(on_face)
    m = len(face)
    c_axial = column + 2 * np.arange(m)
    c_radial = c_axial + 1
    rows += [position[3 * face], position[3 * face + 1], position[3 * face + 2]]
    cols += [c_axial, c_radial, c_radial]
    vals += [np.ones(m), np.cos(phi[face]), np.sin(phi[face])]
    rows, cols, vals = np.concatenate(rows), np.concatenate(cols), np.concatenate(vals)
    if np.any(rows < 0):
        raise AssertionError("a cut-face DOF is prescribed")  # pragma: no cover - excluded above
    return sp.csr_matrix((vals, (rows, cols)), shape=(len(dof1), column + 2 * m))


class SectorModel:
    """The felupe model of the sector: mesh, solid, pressure, ties, boundaries, symmetry.

    Parameters
    ----------
    mesh : SectorMesh
    material : lssa.materials.Material
    ties : TieSettings, optional
    sector : SectorSettings, optional
    """

    def __init__(
        self, mesh: SectorMesh, material, ties: TieSettings = NO_TIES, sector: SectorSettings | None = None
    ):
        import felupe as fem

        from ..materials import as_material

        self.sector = sector or SectorSettings()
        self.mesh = mesh
        section = mesh.section
        self.section = section
        m = mesh.mesh()
        region = fem.RegionHexahedron(m)
        self.displacement = fem.Field(region, dim=3)
        self.field = fem.FieldContainer([self.displacement])
        self.material = as_material(material)
        self.mu0 = self.material.initial_shear_modulus()
        self.solid = fem.SolidBodyNearlyIncompressible(
            self.material.to_felupe(), self.field, bulk=section.settings.bulk_ratio * self.mu0
        )
        npoints = len(mesh.points)
        chamber = np.zeros(npoints, dtype=bool)
        chamber[mesh.ids(section.chamber)] = True
        # the pressure pushes the webs' faces (lssa.fem.web), within the strips, and a strip's
        # edge face; a web's faces on the cut planes are pushed too, normal to the plane, which the
        # symmetry eliminates
        for web in section.webs:
            for j in range(mesh.web_layers + 1):
                chamber[mesh.ids(web.faces.ravel(), plane=j)] = True
        if section.webs and mesh.web_layers < mesh.planes - 1:
            edge = np.unique(section.cells[_web_cells(section)])
            chamber[mesh.ids(edge, plane=mesh.web_layers)] = True
        boundary = fem.RegionHexahedronBoundary(m, mask=chamber)
        self.pressure = fem.SolidBodyPressure(fem.FieldContainer([fem.Field(boundary, dim=3)]), pressure=0.0)
        self.items = [self.pressure]
        self.ties = ties
        pairs, k = tie_springs(mesh, ties, self.sector.tie_layout, self.mu0)
        self.tie_springs = None
        if len(pairs):
            self.tie_springs = TieSprings(self.field, pairs, k)
            self.items.append(self.tie_springs)
        self.items.append(self.solid)
        base = np.zeros(npoints, dtype=bool)
        base[mesh.ids(section.base_bottom)] = True
        cap = np.zeros(npoints, dtype=bool)
        cap[mesh.ids(section.cap_top)] = True
        self.cap = np.flatnonzero(cap)
        held = np.zeros(npoints, dtype=bool)
        held[mesh.orphans] = True
        self.boundaries = {
            "base": fem.Boundary(self.displacement, mask=base | held),
            "cap_transverse": fem.Boundary(self.displacement, mask=cap, skip=(1, 0, 0)),
            "move": fem.Boundary(self.displacement, mask=cap, skip=(0, 1, 1)),
        }
        self.dof0, self.dof1 = fem.dof.partition(self.field, self.boundaries)
        self.T = _reduction(mesh, self.dof1, base | cap | held)
        self.TT = self.T.T.tocsr()
        self.ring = 2 * math.pi / mesh.angle  # sector -> full ring
        self._order = None  # the reduced system's ordering (:meth:`_solver`)
        self._factored = None  # (matrix, SuperLU) of the last Newton solve
        self.integration_points = int(np.prod(self.displacement.extract()[0].shape[-2:]))

    @property
    def dofs(self) -> int:
        """Displacement DOFs of the sector (before the symmetry's elimination). [-]"""
        return int(self.displacement.values.size)

    @property
    def reduced_dofs(self) -> int:
        """Unknowns of each Newton solve (free DOFs with the cut faces' normal components eliminated). [-]"""
        return int(self.T.shape[1])

    @property
    def coordinates(self) -> np.ndarray:
        """(npoints, 3) current coordinates. [mm]"""
        return self.mesh.points + self.displacement.values

    @property
    def deformed(self) -> np.ndarray:
        """Deformed (z, r) of the section on the strip's mid-plane (φ = 0). [mm]"""
        return self.mesh.meridian(self.coordinates, 0)

    def meridian(self, plane: int) -> np.ndarray:
        """Deformed (z, r) of the section's nodes on meridian plane `plane` (0: φ = 0). [mm]"""
        return self.mesh.meridian(self.coordinates, plane)

    def cap_force(self, residual: np.ndarray) -> float:
        """Net axial force of the full ring on the fixture (pushing positive). [N]"""
        return -float(np.sum(residual[3 * self.cap])) * self.ring

    # --- the linear algebra of the reduced system -------------------------------------------------

    def reduced(self, K):
        """Tᵀ K₁₁ T of a full tangent K (the free, symmetry-reduced block)."""
        K = K.tocsr()[self.dof1][:, self.dof1]
        return (self.TT @ K @ self.T).tocsc()

    def _solver(self, A, b):
        """The Newton step on the free DOFs, reduced by the symmetry: ``T (Tᵀ A T)⁻¹ Tᵀ b``.

        SuperLU with diagonal pivots on a reverse Cuthill-McKee ordering of the reduced system,
        made once per model (the sector is a long, thin strip of nodes: measured on the paper
        sleeve, 0.6 mm x 2 section, 8 hexahedra round, 41,900 unknowns: 3.3 s a factorization,
        against 7.2 s with SuperLU's MMD_AT_PLUS_A, which the axisymmetric model uses, and 90 s with
        its default COLAMD; ``benchmarks/bench_sector.py``). The factorization is kept for the
        point's stability check (:meth:`run`).
        """
        import felupe as fem
        from scipy.sparse.csgraph import reverse_cuthill_mckee
        from scipy.sparse.linalg import splu

        if not (np.isfinite(A.data).all() and np.isfinite(b).all()):
            raise fem.NewtonConvergenceError(
                "the linear system is not finite (a trial state past an overshoot)"
            )
        Ar = (self.TT @ A @ self.T).tocsr()
        br = self.TT @ np.asarray(b, dtype=float).ravel()
        if self._order is None or len(self._order) != Ar.shape[0]:
            self._order = reverse_cuthill_mckee(Ar, symmetric_mode=True)
        order = self._order
        Ap = Ar[order][:, order].tocsc()
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                lu = splu(Ap, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
                xp = lu.solve(br[order])
        except RuntimeError as exc:
            raise fem.NewtonConvergenceError(f"the tangent could not be factorized ({exc})") from None
        if not np.isfinite(xp).all():
            raise fem.NewtonConvergenceError("the tangent could not be factorized (singular)")
        self._factored = (Ap, lu)
        x = np.empty_like(xp)
        x[order] = xp
        return self.T @ x

    def _check(self, dx, x, f, xtol, ftol, dof1=None, dof0=None, items=None, **later):
        """Newton's test on the reduced residual: |Tᵀ f₁| / (floor + |f₀|) below the tolerance."""
        f = np.asarray(f).ravel()
        fnorm = float(np.linalg.norm(self.TT @ f[dof1]) / (REACTION_FLOOR + np.linalg.norm(f[dof0])))
        xnorm = float(np.linalg.norm(dx))
        return xnorm, fnorm, bool(fnorm < ftol and xnorm < xtol)

    # --- the checks of a point -------------------------------------------------------------------

    def principal_stretches(self) -> np.ndarray:
        """(npoints, 3) principal stretches at the integration points, ascending. [-]"""
        F = self.displacement.extract()  # (3, 3, q, c)
        F = np.moveaxis(F.reshape(3, 3, -1), -1, 0)
        c = np.linalg.eigvalsh(np.einsum("nki,nkj->nij", F, F))
        return np.sqrt(np.clip(c, 0.0, None))

    def unstable_points(self) -> int:
        """Integration points outside the material's Drucker-stable range now. [-]"""
        return int(np.count_nonzero(~self.material.drucker_stable_at(self.principal_stretches())))

    def chamber_volume(self) -> float:
        """Volume of the full ring's chamber: each meridian plane's revolved volume, averaged over φ. [mm³]"""
        chamber = self.section.chamber
        volumes = np.array([revolved_volume(self.meridian(j)[chamber]) for j in range(self.mesh.planes)])
        return float(np.sum(self.mesh.weights * volumes) / self.mesh.angle)

    def penetration(self) -> float:
        """Deepest self-penetration over the meridian planes of nodes (each a deformed section). [mm]"""
        s = self.section
        return max(
            float(penetration(self.meridian(j), self.mesh.plane_cells(j), [s.surface, s.chamber])[0])
            for j in range(self.mesh.planes)
        )

    def hoop_displacement(self) -> float:
        """Largest displacement out of the meridian planes (0 for an axisymmetric state). [mm]"""
        X = self.mesh.points
        phi = np.arctan2(X[:, 2], X[:, 1])
        u = self.displacement.values
        return float(np.abs(-np.sin(phi) * u[:, 1] + np.cos(phi) * u[:, 2]).max())

    # --- the load steps ---------------------------------------------------------------------------

    def _state(self):
        return self.displacement.values.copy(), self.solid.checkpoint()

    def _restore(self, saved) -> None:
        u, checkpoint = saved
        self.displacement.values[:] = u
        self.solid.restore(checkpoint)

    def _attempt(self, p: float, y: float, tol: float):
        """One Newton solve at pressure p and extension y from the current state."""
        import felupe as fem

        self.pressure.update(p)
        self.boundaries["move"].value = y
        items = self.items if p != 0.0 else [i for i in self.items if i is not self.pressure]
        ext0 = fem.dof.apply(self.field, self.boundaries, self.dof0)
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            res = fem.newtonraphson(
                items=items,
                x0=self.field,
                dof1=self.dof1,
                dof0=self.dof0,
                ext0=ext0,
                tol=tol,
                maxiter=MAXITER,
                verbose=0,
                solver=self._solver,
                check=self._check,
                **newton_options(),
            )
        self.field.link(res.x)
        return res

    def run(
        self,
        targets,
        *,
        max_cutbacks: int = SECTOR_CUTBACKS,
        tol: float = 1e-6,
        progress: Callable[[int], None] | None = None,
    ):
        """Solve the (pressure [MPa], extension [mm]) targets in turn; returns ``(points, complete, message)``.

        Each target is approached from the last converged one in one substep, halved on failure
        (at most `max_cutbacks` halvings below the whole step) and doubled after a success. A
        point is ``(extension, pressure, force, iterations, unstable, stable, min_eigenvalue,
        negative, penetration, volume)``, as :meth:`lssa.fem.model.SleeveModel.run`'s.
        """
        import felupe as fem

        points = []
        p0, y0 = 0.0, 0.0
        for k, (p1, y1) in enumerate(targets):
            lam, h, spent, res = 0.0, 1.0, 0, None
            while True:
                saved = self._state()
                trial = min(1.0, lam + h)
                try:
                    res = self._attempt(p0 + trial * (p1 - p0), y0 + trial * (y1 - y0), tol)
                    spent += res.iterations
                except (fem.NewtonConvergenceError, ArithmeticError, np.linalg.LinAlgError, ValueError):
                    spent += MAXITER
                    self._restore(saved)
                    h *= 0.5
                    if h < 0.5**max_cutbacks * (1 - 1e-12):
                        if progress is not None:
                            progress(len(targets) - k)
                        message = (
                            f"step {k + 1} of {len(targets)}, to y = {y1:.4g} mm at P = {convert(p1, 'pressure', 'kPa'):.4g} kPa, "
                            f"did not converge after {max_cutbacks} cut-backs; the curve ends at the last converged point"
                        )
                        return points, False, message
                    continue
                lam = trial
                if lam >= 1.0:
                    break
                h = min(2 * h, 1.0 - lam)
            p0, y0 = p1, y1
            check = (
                stability(self._factored[0], lu=self._factored[1])  # the last Newton solve's, reduced
                if self.sector.check_stability
                else Stability(True, 0, math.nan)
            )
            points.append(
                (
                    float(y1),
                    float(p1),
                    self.cap_force(np.asarray(res.fun).ravel()),
                    spent,
                    self.unstable_points(),
                    check.stable,
                    check.min_eigenvalue,
                    check.negative,
                    self.penetration(),
                    self.chamber_volume(),
                )
            )
            if progress is not None:
                progress(1)
        return points, True, "converged"


def _setup(actuator, settings, material, ties, sector):
    name = actuator.name or "design"
    if settings is None:
        settings = section_settings(actuator.fem, where=f"{name}: [fem]")
    if ties is None:
        ties = tie_settings(getattr(actuator, "ties", None), where=f"{name}: [ties]")
    sector = sector or SectorSettings()
    material = fem_material(actuator, material)
    section = build_section(actuator.geometry, settings, ties)
    # no contact in the sector: its curves' penetration tolerance is round-off (FemCurve reads it
    # from the section's contact_penalty)
    section = replace(section, settings=settings.replace(contact_penalty=0.0))
    mesh = _sweep(section, ties, sector)
    return SectorModel(mesh, material, ties, sector), section, ties


def _curve(case, points, complete, message, model, start, ties, deformed=None) -> FemCurve:
    a = np.array(points, dtype=float).reshape(-1, 10)
    return FemCurve(
        case=case,
        extension=a[:, 0],
        pressure=a[:, 1],
        force=a[:, 2],
        iterations=a[:, 3].astype(int),
        unstable_points=a[:, 4].astype(int),
        stable=a[:, 5].astype(bool),
        min_eigenvalue=a[:, 6],
        negative_eigenvalues=a[:, 7].astype(int),
        penetration=a[:, 8],
        chamber_volume=a[:, 9],
        integration_points=model.integration_points,
        complete=complete,
        message=message,
        dofs=model.dofs,
        wall_time=time.perf_counter() - start,
        section=model.section,
        deformed=model.deformed if deformed is None else deformed,
        ties=ties,
    )


def solve_sector_case(
    actuator,
    case: str,
    *,
    pressure: float = 0.0,
    extension: ArrayLike | None = None,
    settings: SectionSettings | None = None,
    sector: SectorSettings | None = None,
    material=None,
    ties: TieSettings | None = None,
    pressure_steps: int = PRESSURE_STEPS,
    max_cutbacks: int = SECTOR_CUTBACKS,
    progress: Callable[[int], None] | None = None,
) -> FemCurve:
    """Solve one load case of the sector model (EXPERIMENTAL; see the module).

    Parameters
    ----------
    actuator : Actuator
    case : {"stiffness", "blocked", "extension"}
        As :func:`lssa.fem.model.solve_case`.
    pressure : float
        End pressure (blocked) or held pressure (extension). [MPa]
    extension : array_like, optional
        Extensions (stiffness, extension), increasing, within the stroke (default: the stroke in
        8 steps). [mm]
    settings : SectionSettings, optional
        The section (default: the design's ``[fem]`` table); ``element_order = 1`` only.
    sector : SectorSettings, optional
        Elements around, tie layout (default: :class:`SectorSettings`).
    material, ties, pressure_steps
        As :func:`lssa.fem.model.solve_case`.
    max_cutbacks : int
        Halvings of a failing substep before the curve ends. [-]
    progress : callable, optional
        Called with the number of finished targets.

    Returns
    -------
    FemCurve
        Full-ring forces; ``dofs`` the sector's displacement DOFs.
    """
    if case not in CASES:
        raise InputError(f"case {case!r}: must be one of {', '.join(CASES)}")
    _check_pressure(pressure, case)
    g = actuator.geometry
    y = None
    if case != "blocked":
        y = _ramp(default_extension(g) if extension is None else extension, "extension", "mm", 0.0, g.stroke)
    model, section, ties = _setup(actuator, settings, material, ties, sector)
    start = time.perf_counter()
    pressures = np.linspace(0.0, pressure, pressure_steps + 1)
    if case == "stiffness":
        targets = [(0.0, float(v)) for v in y]
    elif case == "blocked":
        targets = [(float(p), 0.0) for p in pressures]
    else:
        targets = [(float(p), 0.0) for p in pressures] + [(float(pressure), float(v)) for v in y[1:]]
    points, complete, message = model.run(targets, max_cutbacks=max_cutbacks, progress=progress)
    if case == "extension":
        points = points[len(pressures) - 1 :]
    return _curve(case, points, complete, message, model, start, ties)


def solve_sector_pressure_cases(
    actuator,
    pressure: float,
    extension: ArrayLike | None = None,
    *,
    settings: SectionSettings | None = None,
    sector: SectorSettings | None = None,
    material=None,
    ties: TieSettings | None = None,
    pressure_steps: int = PRESSURE_STEPS,
    max_cutbacks: int = SECTOR_CUTBACKS,
    progress: Callable[[int], None] | None = None,
) -> tuple[FemCurve, FemCurve]:
    """The blocked and the extension case of the sector from one run (as
    :func:`lssa.fem.model.solve_pressure_cases`): the pressure ramp at y = 0, then the
    extensions at P (its first point is the ramp's last)."""
    _check_pressure(pressure, "blocked")
    g = actuator.geometry
    y = _ramp(default_extension(g) if extension is None else extension, "extension", "mm", 0.0, g.stroke)[1:]
    model, section, ties = _setup(actuator, settings, material, ties, sector)
    start = time.perf_counter()
    pressures = np.linspace(0.0, pressure, pressure_steps + 1)
    n = len(pressures)
    targets = [(float(p), 0.0) for p in pressures] + [(float(pressure), float(v)) for v in y]
    shape = []

    def step(k: int) -> None:
        if len(shape) == 0 and len(done) + k >= n:
            shape.append(model.deformed.copy())
        done.extend([1] * k)
        if progress is not None:
            progress(k)

    done: list = []
    points, complete, message = model.run(targets, max_cutbacks=max_cutbacks, progress=step)
    ramp_complete = complete or len(points) >= n
    blocked = _curve(
        "blocked",
        points[:n],
        ramp_complete,
        "converged" if ramp_complete else message,
        model,
        start,
        ties,
        deformed=shape[0] if shape and ramp_complete else None,
    )
    extension_curve = _curve(
        "extension", points[n - 1 :] if len(points) >= n else [], complete, message, model, start, ties
    )
    return blocked, extension_curve


#: Hexahedra round the half period in the discrete-tie study of the report (``--fe-sector``): one
#: in the strip, three between (the paper design's 2 mm strips: 2.2° and 3 x 6.8°). [-]
STUDY_ELEMENTS_AROUND = 4


def study_settings(settings: SectionSettings) -> SectionSettings:
    """The section of the discrete-tie study: the design's, at most 2 linear quads through the wall
    and at least 0.6 mm along it. On the paper design its axisymmetric forces at 125 kPa are the
    shipped section's to 0.3 N at y = 0, 1.2-5.6 N at 10-30 mm and 9.5 N at 40 mm, its FK 7-8 %
    softer (docs/fem.md): good for the difference the strips make, not for a prediction."""
    return settings.replace(
        element_order=1,
        elements_through_wall=min(settings.elements_through_wall, 2),
        element_size=max(settings.element_size, 0.6),
    )


def solve_tie_study(actuator, pressure: float, extension: ArrayLike, layout: str):
    """One end of the discrete-tie study: the sector's blocked, extension and stiffness cases
    (``(blocked, extension, stiffness)``), at `pressure` [MPa] and over `extension` [mm], with the
    ties laid out as `layout` (``"ring"`` or ``"discrete"``), on :func:`study_settings` and
    :data:`STUDY_ELEMENTS_AROUND` hexahedra round. The two layouts share the section and the
    hexahedra's count, so that their difference is the strips'; each has its own stiffness force,
    so that its pressure area (F(P) − F(0)) / P is of one model."""
    settings = study_settings(section_settings(actuator.fem, where=f"{actuator.name or 'design'}: [fem]"))
    sector = SectorSettings(STUDY_ELEMENTS_AROUND, tie_layout=layout)
    blocked, extension_curve = solve_sector_pressure_cases(
        actuator, pressure, extension, settings=settings, sector=sector
    )
    stiffness = solve_sector_case(
        actuator, "stiffness", extension=extension, settings=settings, sector=sector
    )
    return blocked, extension_curve, stiffness
