"""Tie-restraining layers as meshed geometry: TPU webs joining the two folded walls.

§1 of [1]: the internal and external folded walls are "connected by tie-restraining layers". In
the axisymmetric section a layer at a fold level is a **continuous ring**: an annular plate of
thickness ``t_w`` (axially) spanning the chamber from the internal wall's chamber-facing surface to
the external wall's at ``z = k S sin θ0``, meshed with quads of the walls' material and sharing
the walls' surface nodes (:func:`add_webs`). It carries tension and compression, bending and hoop
stress as the solid gives them (the spring model of :mod:`lssa.fem.ties` has only an axial
force along the link).

Where a web joins a wall, the wall's surface under it is no longer on the chamber's boundary
(felupe's boundary region keeps only faces on the mesh's surface), so the pressure does not push
it; the pressure pushes the web's own two faces instead (:attr:`WebLevel.faces`). The loaded
surface is then the whole boundary of the air, closed, so the pressure's work is P times the change
of the air's volume and the blocked force per unit pressure equals dV/dy (reciprocity, tested).
Left unloaded, the two faces were taken to cancel (at rest their axial forces do: the same area
up and down), but the joints' share was missing: the paper design's blocked force per unit
pressure was then 1.7 % below its dV/dy. The rings would seal the chamber into separate annular
cells; the real layers are printed strips with gaps, so every cell is taken at the same pressure.

**The web's end run.** A web is joined to each wall over the centre-line samples of the fold's
apex arc within ``t_w/2`` of the level (both walls take the same number of samples, at least two):
on average over the two ends the joint is ``t_w`` tall, but at a fold the chamber side of one wall
is the inside of the bend (radius ρ − t/2) and of the other its outside (ρ + t/2), so one end of the
web is thinner and the other thicker than ``t_w``. :class:`WebLevel` records both.

**Axial stiffness in the small-strain limit.** An annulus ``a ≤ r ≤ b`` with free faces whose
edges are moved radially apart by δ (uniformly through the thickness) has the exact Lamé
plane-stress solution ``u = A r + B / r`` (with ``ε_rr + ε_θθ = 2A`` uniform, the through-thickness
strain is uniform and the plane-stress field is also the exact 3D one). With ``u(a) = 0``,
``u(b) = δ`` the edge force is (:func:`annulus_edge_force`)

    F = 2π b t σ_rr(b),  σ_rr = E/(1 − ν²) [(1 + ν) A − (1 − ν) B / b²],  A = δ b / (b² − a²), B = −A a²,

which for a narrow annulus (b − a = ℓ ≪ a) tends to ``E/(1 − ν²) · t 2π r / ℓ · δ``: the strip
formula ``E t 2π r / ℓ`` stiffened by 1/(1 − ν²) = 4/3 (ν = ½) because the ring's hoop strain is
held near zero. The spring model's ``E t w count / ℓ`` is the strip formula (uniaxial strips with
free sides).

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", §1.

Examples
--------
>>> F = annulus_edge_force(20.0, 25.0, 0.5, 1e-3, E=10.0, nu=0.5)
>>> round(F / (4 / 3 * 10.0 * 0.5 * 2 * math.pi * 25.0 / 5.0 * 1e-3), 3)  # the narrow limit at r = b
1.011
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InputError

__all__ = ["WebLevel", "add_webs", "annulus_edge_force", "web_patch"]


@dataclass(frozen=True)
class WebLevel:
    """One meshed web.

    Attributes
    ----------
    level : int
        The fold level k (z = k S sin θ0). [-]
    inner_run, outer_run : numpy.ndarray
        The chamber-surface point ids of the internal and external wall it is joined to, by z. [-]
    cells : numpy.ndarray
        Its cells' ids in the section's mesh. [-]
    span : float
        Mean radial length between its two ends at rest. [mm]
    inner_height, outer_height : float
        Axial extent of its joint with the internal and the external wall. [mm]
    faces : numpy.ndarray
        (2, divisions + 1) point ids of its lower and upper face, each from the internal wall to
        the external: where the pressure pushes it. [-]
    """

    level: int
    inner_run: np.ndarray
    outer_run: np.ndarray
    cells: np.ndarray
    span: float
    inner_height: float
    outer_height: float
    faces: np.ndarray = field(default_factory=lambda: np.zeros((2, 0), dtype=int), repr=False)


def annulus_edge_force(a: float, b: float, t: float, delta: float, *, E: float, nu: float) -> float:
    """Edge force of an annular plate whose outer edge moves out by δ, the inner held (Lamé). [N]

    Parameters
    ----------
    a, b : float
        Inner and outer radius. [mm]
    t : float
        Thickness. [mm]
    delta : float
        Radial displacement of the outer edge (the inner edge's is 0). [mm]
    E, nu : float
        Young's modulus [MPa] and Poisson's ratio [-] (small strain).
    """
    if not 0 < a < b or t <= 0:
        raise InputError(f"annulus a = {a!r}, b = {b!r}, t = {t!r} mm: need 0 < a < b and t > 0")
    A = delta * b / (b**2 - a**2)
    B = -A * a**2
    sigma = E / (1 - nu**2) * ((1 + nu) * A - (1 - nu) * B / b**2)
    return 2 * math.pi * b * t * sigma


def web_patch(
    start: np.ndarray, end: np.ndarray, divisions: int, first_id: int
) -> tuple[np.ndarray, np.ndarray]:
    """A structured quad patch between two runs of existing points (ruled: straight across).

    Parameters
    ----------
    start, end : numpy.ndarray
        (m, 2) coordinates of the two runs (same count, corresponding order). [mm]
    divisions : int
        Elements across, from `start` to `end`. [-]
    first_id : int
        Id of the first new point (the runs' own ids are given as -1 .. -2m placeholders: the
        returned cells use ``-(i + 1)`` for start[i] and ``-(m + i + 1)`` for end[i]). [-]

    Returns
    -------
    points : numpy.ndarray
        ((divisions - 1) m, 2) new interior points. [mm]
    cells : numpy.ndarray
        ((m - 1) divisions, 4) quads (not yet oriented).
    """
    m = len(start)
    s = np.linspace(0.0, 1.0, divisions + 1)[1:-1]
    inner = (1 - s)[:, None, None] * start[None] + s[:, None, None] * end[None]  # (d-1, m, 2)
    ids = np.empty((divisions + 1, m), dtype=int)
    ids[0] = -(np.arange(m) + 1)
    ids[-1] = -(m + np.arange(m) + 1)
    ids[1:-1] = first_id + np.arange((divisions - 1) * m).reshape(divisions - 1, m)
    cells = np.stack([ids[:-1, :-1], ids[1:, :-1], ids[1:, 1:], ids[:-1, 1:]], axis=-1).reshape(-1, 4)
    return inner.reshape(-1, 2), cells


def _apex_run(xs: np.ndarray, candidates: np.ndarray, z: float, half: float) -> np.ndarray:
    """The candidate samples of one wall's apex arc within `half` of z, in index order."""
    d = np.abs(xs[candidates, 0] - z)
    centre = int(np.argmin(d))
    lo = hi = centre
    while lo > 0 and candidates[lo - 1] == candidates[lo] - 1 and d[lo - 1] <= half:
        lo -= 1
    while hi < len(candidates) - 1 and candidates[hi + 1] == candidates[hi] + 1 and d[hi + 1] <= half:
        hi += 1
    return candidates[lo : hi + 1], candidates[centre]


def _centred(candidates: np.ndarray, centre: int, count: int) -> np.ndarray:
    i = int(np.flatnonzero(candidates == centre)[0])
    lo = i - (count - 1) // 2
    return candidates[lo : lo + count]


def add_webs(section, ties):
    """The section with a meshed web at each tie level (``ties.representation == "web"``).

    Parameters
    ----------
    section : lssa.fem.section.MeshedSection
    ties : lssa.fem.ties.TieSettings
        ``thickness`` is the web's axial thickness; ``levels`` which fold levels carry one.

    Returns
    -------
    MeshedSection
        The same section with the webs' points and cells appended and ``webs`` set.
    """
    from .ties import tie_levels

    g = section.geometry
    levels = tie_levels(g.fold_walls, ties)
    if not len(levels):
        return section
    s = section.settings
    h = g.fold_length * math.sin(g.fold_angle)
    xs = section.centre_line
    cap_index = int(np.flatnonzero(section.part == 3)[0])  # lssa.fem.section.CAP (no import: a cycle)
    idx = np.arange(len(xs))
    band = (xs[:, 0] > 0.0) & (xs[:, 0] < section.top)
    outer_c = idx[band & (idx < cap_index)]
    inner_c = idx[band & (idx > cap_index)]
    half = 0.5 * ties.thickness
    points = [section.points]
    cells = [section.cells]
    npts = len(section.points)
    ncells = len(section.cells)
    webs = []
    chamber_side = section.through[:, -1]
    for k in levels:
        z = k * h
        run_o, centre_o = _apex_run(xs, outer_c, z, half)
        run_i, centre_i = _apex_run(xs, inner_c, z, half)
        count = max(2, min(len(run_o), len(run_i)))
        run_o = _centred(outer_c, centre_o, count)
        run_i = _centred(inner_c, centre_i, count)
        a = chamber_side[run_i]
        b = chamber_side[run_o]
        a = a[np.argsort(section.points[a, 0])]
        b = b[np.argsort(section.points[b, 0])]
        pa, pb = section.points[a], section.points[b]
        span = float(np.mean(np.linalg.norm(pb - pa, axis=1)))
        if span <= s.wall_thickness / 2:
            raise InputError(
                f"[ties] web at fold level {k} (z = {z:.4g} mm): the walls are only {span:.4g} mm apart"
            )
        divisions = max(2, int(math.ceil(span / s.element_size)))
        new, c = web_patch(pa, pb, divisions, npts)
        lookup = np.concatenate([a, b])
        neg = c < 0
        c[neg] = lookup[-c[neg] - 1]
        # its lower and upper rows (web_patch's new points: column j, row i at npts + j m + i)
        m = len(a)
        inside = npts + np.arange(divisions - 1)[:, None] * m + np.array([0, m - 1])
        faces = np.stack([np.r_[a[0], inside[:, 0], b[0]], np.r_[a[-1], inside[:, 1], b[-1]]])
        # counter-clockwise in (z, r)
        p = np.concatenate(points + [new])[c]
        signed = 0.5 * np.sum(
            p[..., 0] * np.roll(p[..., 1], -1, axis=1) - np.roll(p[..., 0], -1, axis=1) * p[..., 1], axis=1
        )
        c[signed < 0] = c[signed < 0, ::-1]
        if np.any(np.abs(signed) <= 1e-12):
            raise InputError(f"[ties] web at fold level {k} (z = {z:.4g} mm): degenerate cells")
        points.append(new)
        cells.append(c)
        webs.append(
            WebLevel(
                int(k),
                a,
                b,
                np.arange(ncells, ncells + len(c)),
                span,
                float(np.ptp(pa[:, 0])),
                float(np.ptp(pb[:, 0])),
                faces,
            )
        )
        npts += len(new)
        ncells += len(c)
    return replace(section, points=np.concatenate(points), cells=np.concatenate(cells), webs=tuple(webs))
