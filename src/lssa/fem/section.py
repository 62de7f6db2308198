"""Axisymmetric cross-section of the sleeve and its structured quad mesh.

The section is one closed strip in the (z, r) half-plane (z axial, r radial; felupe's
:class:`~felupe.FieldAxisymmetric` takes x as the axial and y as the radial coordinate): the
closed base, a short collar up to the external folded wall, the external wall's ``n`` fold
segments up to the top, a collar up to the cap, the cap across the chamber, a collar down to the
internal wall, its ``n`` fold segments down, and a collar back to the base. The chamber is the
inside of the loop. Both walls fold outwards and in phase, as in :mod:`lssa.model.geometry`, with the
fold pitch ``S sin θ0`` of the analytical model, so the stack is ``n S sin θ0`` tall.

Every corner of the centre line is rounded with a circular fillet (``fold_fillet`` at the folds,
``junction_fillet`` where a collar meets the cap or the base). A fillet of radius ρ on a fold
turning by φ replaces ``2 ρ tan(φ/2)`` of straight wall by an arc ``ρ φ``: drawn on the
analytical corners (reach ``S cos θ0``) the walls would come out shorter than ``n S`` and go
straight long before the geometric stroke. So the corners' radial reach ``w`` is solved for
(:func:`_fold_reach`) to keep each wall's centre line ``n S`` long between the base's and the
cap's planes: the walls stand straight at ``y = n S (1 - sin θ0)``, as the hinged folds of the
analytical model do, and the rounded folds reach about as far as ``S cos θ0``. The mesh offsets
the centre line by ``± t/2`` along its normal, with ``elements_through_wall`` quads through the
thickness ``t``: ``wall_thickness`` along the folded walls, ``cap_thickness`` on the cap,
``base_thickness`` on the base, blended linearly along the collars.

The walls lie where §2.4 of [1] puts them: R2i is the *inner* radius of the external wall and R3i
the corresponding (chamber-facing) radius of the internal wall, so the chamber-facing surfaces are
at R2i and R3i and the centre lines at ``R2i + t/2`` and ``R3i - t/2`` (:func:`wall_centres`). The
cap spans the chamber between the walls' upper ends, ``R3i .. R2i`` for an even ``n``;
:attr:`MeshedSection.cap_area` is measured on the mesh (where its chamber surface crosses the
walls' top plane), so it is what the FE's pressure loads, and it is the analytical
``A1 = π (R1o² - R1i²)`` only where the design has ``R1o = R2i`` and ``R1i = R3i`` (the paper
design does). Elsewhere the FE cannot follow R1o, R1i: its cap is where its walls end.

None of the section's sizes beyond :class:`~lssa.model.geometry.SleeveGeometry` is in the paper: the
defaults of :class:`SectionSettings` (and the paper design's ``[fem]`` table) are assumptions,
stated there.

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", §2.4, Eqs 6-8.

Examples
--------
>>> from lssa import load_actuator
>>> section = build_section(load_actuator("paper").geometry, SectionSettings())
>>> section.cells.shape[1], section.settings.elements_through_wall
(4, 4)
>>> bool(section.points[:, 1].min() > 0)  # all of it off the axis
True
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np

from ..errors import InputError
from ..model.geometry import SleeveGeometry
from ..units import parse

__all__ = ["SectionSettings", "MeshedSection", "build_section", "section_settings", "wall_centres"]

# part labels of the centre-line samples
BASE, COLLAR, OUTER_WALL, CAP, INNER_WALL, FILLET = range(6)
_PART_NAMES = ("base", "collar", "outer wall", "cap", "inner wall", "fillet")


@dataclass(frozen=True)
class SectionSettings:
    """Sizes of the FE section and its mesh that the analytical geometry does not have.

    The defaults are assumptions for a printed TPU sleeve (the paper gives none of them).

    Parameters
    ----------
    wall_thickness : float
        t, thickness of the folded walls. [mm]
    cap_thickness : float
        Thickness of the cap plate. [mm]
    base_thickness : float
        Thickness of the closed base plate. [mm]
    collar_height : float
        Height of the vertical collars between a wall's end and the centre line of the cap or of
        the base. [mm]
    fold_fillet : float
        Centre-line radius of the fillet at each fold and where a wall meets its collar; more
        than ``t/2``. [mm]
    junction_fillet : float
        Centre-line radius of the fillets where a collar meets the cap or the base; more than
        half the plate's thickness. [mm]
    elements_through_wall : int
        Quad elements through the thickness. [-]
    element_size : float
        Target element length along the centre line. [mm]
    element_order : int
        1: bilinear quads (Q1/P0); 2: biquadratic quads (Q2/P0, 9 nodes), far better in the
        folds' bending at one or two elements through the wall. [-]
    bulk_ratio : float
        Bulk modulus over the initial shear modulus μ0 of the nearly-incompressible
        formulation; at least 1000. [-]
    contact_penalty : float
        Frictionless self-contact of the section's surfaces (:mod:`lssa.fem.contact`): the
        penalty stiffness in units of μ0 / t, ε = ``contact_penalty`` μ0 / t; 0 turns contact
        off. [-]
    """

    wall_thickness: float = 0.5
    cap_thickness: float = 1.0
    base_thickness: float = 1.0
    collar_height: float = 2.0
    fold_fillet: float = 0.4
    junction_fillet: float = 0.8
    elements_through_wall: int = 4
    element_size: float = 0.25
    bulk_ratio: float = 5000.0
    element_order: int = 1
    contact_penalty: float = 30.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
                raise InputError(f"{f.name} = {value!r}: must be a number")
            if not math.isfinite(value) or value < 0 or (value == 0 and f.name != "contact_penalty"):
                raise InputError(
                    f"{f.name} = {value!r}: must be positive and finite"
                    + (" (0: no contact)" if f.name == "contact_penalty" else "")
                )
        if self.element_order not in (1, 2):
            raise InputError(f"element_order = {self.element_order!r}: must be 1 or 2")
        object.__setattr__(self, "element_order", int(self.element_order))
        if self.elements_through_wall != int(self.elements_through_wall):
            raise InputError(
                f"elements_through_wall = {self.elements_through_wall!r}: must be a whole number >= 1"
            )
        object.__setattr__(self, "elements_through_wall", int(self.elements_through_wall))
        if self.bulk_ratio < 1000:
            raise InputError(
                f"bulk_ratio = {self.bulk_ratio:g}: must be at least 1000 (bulk modulus / μ0 of a nearly-incompressible TPU)"
            )

    def replace(self, **changes: Any) -> "SectionSettings":
        """A copy with some fields changed."""
        from dataclasses import replace

        return replace(self, **changes)


_LENGTHS = (
    "wall_thickness",
    "cap_thickness",
    "base_thickness",
    "collar_height",
    "fold_fillet",
    "junction_fillet",
    "element_size",
)


def section_settings(table: Mapping[str, Any] | None = None, *, where: str = "[fem]") -> SectionSettings:
    """Read a design file's ``[fem]`` table into :class:`SectionSettings` (missing keys: defaults).

    Parameters
    ----------
    table : mapping, optional
        Lengths as strings with units (``wall_thickness = "0.5 mm"``), ``elements_through_wall``
        a whole number, ``bulk_ratio`` and ``contact_penalty`` numbers.
    where : str
        Where the table came from, for error messages.

    Examples
    --------
    >>> section_settings({"wall_thickness": "0.6 mm", "elements_through_wall": 3}).wall_thickness
    0.6
    >>> section_settings({"wall": "1 mm"})
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: [fem]: unknown key 'wall' (expected one of base_thickness, bulk_ratio, cap_thickness, collar_height, contact_penalty, element_order, element_size, elements_through_wall, fold_fillet, junction_fillet, wall_thickness)
    """
    table = dict(table or {})
    allowed = {f.name for f in fields(SectionSettings)}
    values: dict[str, Any] = {}
    for key, raw in table.items():
        if key not in allowed:
            raise InputError(
                f"unknown key {key!r} (expected one of {', '.join(sorted(allowed))})", where=where
            )
        if key in _LENGTHS:
            values[key] = parse(raw, "length", where=f"{where} {key}")
        elif key in ("elements_through_wall", "element_order"):
            if isinstance(raw, bool) or not isinstance(raw, int) or raw < 1:
                raise InputError(f"{key} = {raw!r}: must be a whole number >= 1", where=where)
            values[key] = raw
        else:  # bulk_ratio, contact_penalty
            if isinstance(raw, bool) or not isinstance(raw, (int, float)):
                raise InputError(f"{key} = {raw!r}: must be a number", where=where)
            values[key] = float(raw)
    try:
        return SectionSettings(**values)
    except InputError as exc:
        raise InputError(str(exc), where=where) from None


@dataclass(frozen=True)
class MeshedSection:
    """A meshed axisymmetric section of the sleeve.

    Attributes
    ----------
    geometry : SleeveGeometry
    settings : SectionSettings
    points : numpy.ndarray
        (npoints, 2) coordinates (z, r). [mm]
    cells : numpy.ndarray
        (ncells, 4) counter-clockwise quads.
    chamber : numpy.ndarray
        Point ids on the chamber surface (where the pressure acts).
    cap_top, base_bottom : numpy.ndarray
        Point ids on the cap's outer face (loaded) and on the base's outer face (clamped).
    centre_line : numpy.ndarray
        (nsamples, 2) centre-line samples (z, r), closed loop. [mm]
    part : numpy.ndarray
        Part label of each centre-line sample (see ``part_name``).
    surface : numpy.ndarray
        Point ids of the outer surface, in loop order (``chamber`` is the chamber's, in the same order).
    through : numpy.ndarray
        (nsamples, m + 1) point ids through the thickness at each centre-line sample.
    fold_reach : float
        Radial reach of the folds' corner polyline, solved so that each wall keeps its length n S. [mm]
    clearance : float
        Least distance between the two walls' centre lines at rest. [mm]
    webs : tuple of lssa.fem.web.WebLevel
        The meshed tie-restraining webs (their points and cells follow the walls'); empty without.
    """

    geometry: SleeveGeometry = field(repr=False)
    settings: SectionSettings
    points: np.ndarray = field(repr=False)
    cells: np.ndarray = field(repr=False)
    chamber: np.ndarray = field(repr=False)
    cap_top: np.ndarray = field(repr=False)
    base_bottom: np.ndarray = field(repr=False)
    centre_line: np.ndarray = field(repr=False)
    part: np.ndarray = field(repr=False)
    surface: np.ndarray = field(repr=False)
    through: np.ndarray = field(repr=False)
    fold_reach: float = 0.0
    clearance: float = 0.0
    webs: tuple = ()

    @property
    def top(self) -> float:
        """z of the top of the folded walls, n S sin θ0 (the base's plane is z = 0). [mm]"""
        g = self.geometry
        return g.fold_walls * g.fold_length * math.sin(g.fold_angle)

    @property
    def nested(self) -> bool:
        """The internal wall's folds reach past the external wall's inner radius R2i (walls nest).

        On the chamber-facing surfaces: R3i + w > R2i (w the folds' reach).
        """
        return self.geometry.inner_wall_radius + self.fold_reach > self.geometry.outer_wall_radius

    def wall_lengths(self, points: np.ndarray | None = None) -> tuple[float, float]:
        """Centre-line lengths of the external and internal walls between the base's and the cap's planes. [mm]

        From the mesh: the centre line is the mean of the two surfaces. With deformed `points`
        the planes move with the cap (its axial displacement).
        """
        xy = self.points if points is None else points
        centre = 0.5 * (xy[self.through[:, 0]] + xy[self.through[:, -1]])
        cap_index = int(np.flatnonzero(self.part == CAP)[0])
        outer, inner = _wall_runs(centre, cap_index)
        lift = (
            0.0 if points is None else float(np.mean(points[self.cap_top, 0] - self.points[self.cap_top, 0]))
        )
        return clipped_length(outer, 0.0, self.top + lift), clipped_length(inner, 0.0, self.top + lift)

    @property
    def cap_radii(self) -> tuple[float, float]:
        """Radii (inner, outer) of the chamber's top edge, as meshed. [mm]

        Measured on the mesh, not taken from the design: where the chamber surface (linearly
        between its nodes) crosses the plane ``z0`` at which the two collars above the walls turn
        straight (past the fold fillets of the walls' top corners). ``R3i, R2i`` for an even
        number of fold walls, ``R3i + w, R2i + w`` for an odd one (w the folds' reach), less the
        collars' thickening towards the cap at ``z0`` (a few hundredths of a mm by default).
        """
        return self._cap_cut()[:2]

    def _cap_cut(self) -> tuple[float, float, float]:
        z = self.centre_line[:, 0]
        collar = np.flatnonzero((self.part == COLLAR) & (z > self.top))
        r = self.centre_line[collar, 1]
        mid = 0.5 * (r.min() + r.max())
        z0 = max(z[collar[r > mid]].min(), z[collar[r <= mid]].min())
        xy = self.points[self.chamber]
        a, b = xy, np.roll(xy, -1, axis=0)
        za, zb = a[:, 0] - z0, b[:, 0] - z0
        hit = np.flatnonzero((za * zb <= 0) & (za != zb))
        f = za[hit] / (za[hit] - zb[hit])
        rr = a[hit, 1] + f * (b[hit, 1] - a[hit, 1])
        return float(rr.min()), float(rr.max()), float(z0)

    @property
    def cap_area(self) -> float:
        """What the FE's pressure pushes the cap with, per unit pressure: the chamber's top edge as meshed. [mm²]

        ``π (r_out² - r_in²)`` with the :attr:`cap_radii` measured on the mesh: the pressure on the
        chamber surface above the plane where the collars turn straight (collars, fillets and cap)
        sums axially to ``P`` times this (the projection of a surface between two circles of that
        plane), whatever the plates' thickness and fillets.
        """
        ri, ro = self.cap_radii
        return math.pi * (ro**2 - ri**2)

    @property
    def height(self) -> float:
        """Height of the section, base bottom to cap top. [mm]"""
        return float(self.points[:, 0].max() - self.points[:, 0].min())

    def part_name(self, label: int) -> str:
        """Name of a part label."""
        return _PART_NAMES[label]

    def mesh(self):
        """The section as a :class:`felupe.Mesh` (x axial, y radial)."""
        import felupe as fem

        return fem.Mesh(self.points, self.cells, "quad")

    def plot(self, ax=None, *, points: np.ndarray | None = None, **kwargs):
        """Draw the mesh (or the same cells on deformed `points`) in the (r, z) plane. Returns the axes."""
        import matplotlib.pyplot as plt
        from matplotlib.collections import PolyCollection

        if ax is None:
            _, ax = plt.subplots(figsize=(4, 6))
        xy = self.points if points is None else points
        polys = xy[self.cells][:, :, ::-1]  # draw r horizontally, z vertically
        style = {"facecolor": "0.85", "edgecolor": "0.3", "linewidth": 0.3} | kwargs
        ax.add_collection(PolyCollection(polys, **style))
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.set_xlabel("radius r [mm]")
        ax.set_ylabel("axial position z [mm]")
        return ax


def wall_centres(g: SleeveGeometry, s: SectionSettings) -> tuple[float, float]:
    """Radii (internal, external) of the folded walls' centre lines at their straight, unfolded ends. [mm]

    §2.4 of [1] defines R2i as the *inner* radius of the external wall (Eq. 7: its projected
    area grows outwards from R2i with the folds) and R3i as the corresponding radius of the
    internal wall (Eq. 8), the chamber lying between them (the cap, Eq. 6, spans R1i .. R1o). So
    the chamber-facing surfaces are at R2i and R3i, and the centre lines half a wall thickness
    away from the chamber: ``R3i - t/2`` and ``R2i + t/2``. (Before lssa 0.x the centre lines were
    at R3i and R2i, and the FE chamber one wall thickness narrower than the design's.)

    Examples
    --------
    >>> from lssa import load_actuator
    >>> g = load_actuator("paper").geometry
    >>> r_in, r_out = wall_centres(g, SectionSettings(wall_thickness=0.6))
    >>> round(g.inner_wall_radius - r_in, 12), round(r_out - g.outer_wall_radius, 12)
    (0.3, 0.3)
    """
    half = 0.5 * s.wall_thickness
    return g.inner_wall_radius - half, g.outer_wall_radius + half


def _corners(g: SleeveGeometry, s: SectionSettings, w: float):
    """Corners (z, r) of the centre line, their fillet radii and the part of the segment after each.

    ``w`` is the radial reach of the corner polyline's folds (more than ``S cos θ0`` so that the
    filleted fold walls keep their length, see :func:`_fold_reach`). The walls' centre lines lie
    half a wall thickness off their chamber-facing surfaces (:func:`wall_centres`).
    """
    h = g.fold_length * math.sin(g.fold_angle)
    n = g.fold_walls
    r_in, r_out = wall_centres(g, s)
    top = n * h
    offset = [w if k % 2 else 0.0 for k in range(n + 1)]
    c = s.collar_height
    pts, radii, parts = [], [], []

    def add(z, r, radius, part):
        pts.append((z, r))
        radii.append(radius)
        parts.append(part)

    add(-c, r_in, s.junction_fillet, BASE)
    add(-c, r_out, s.junction_fillet, COLLAR)
    add(0.0, r_out, s.fold_fillet, OUTER_WALL)
    for k in range(1, n):
        add(k * h, r_out + offset[k], s.fold_fillet, OUTER_WALL)
    add(top, r_out + offset[n], s.fold_fillet, COLLAR)
    add(top + c, r_out + offset[n], s.junction_fillet, CAP)
    add(top + c, r_in + offset[n], s.junction_fillet, COLLAR)
    add(top, r_in + offset[n], s.fold_fillet, INNER_WALL)
    for k in range(n - 1, 0, -1):
        add(k * h, r_in + offset[k], s.fold_fillet, INNER_WALL)
    add(0.0, r_in, s.fold_fillet, COLLAR)
    return np.array(pts), np.array(radii), np.array(parts)


def _centre_line(corners, radii, parts, size, arc_step=math.pi / 12):
    """Sample the filleted closed polyline: points, unit tangents, part labels.

    Straight parts get samples at most ``size`` apart, arcs at most ``size`` and ``arc_step``
    [rad] apart.
    """
    m = len(corners)
    seg = np.roll(corners, -1, axis=0) - corners  # segment k from corner k to k+1
    length = np.linalg.norm(seg, axis=1)
    unit = seg / length[:, None]
    # fillet at corner k: between segment k-1 (incoming) and k (outgoing)
    incoming = np.roll(unit, 1, axis=0)
    cos_turn = np.clip(np.sum(incoming * unit, axis=1), -1.0, 1.0)
    turn = np.arccos(cos_turn)
    tangent_length = radii * np.tan(turn / 2)
    for k in range(m):
        need = tangent_length[k] + tangent_length[(k + 1) % m]
        if need > length[k] * (1 - 1e-9):
            name = _PART_NAMES[parts[k]]
            raise InputError(
                f"the {name} segment at z = {corners[k, 0]:.4g} mm, r = {corners[k, 1]:.4g} mm is {length[k]:.4g} mm long, "
                f"too short for its fillets (they need {need:.4g} mm): reduce fold_fillet or junction_fillet"
            )
    return _sample(corners, radii, parts, size, arc_step, unit, incoming, turn, tangent_length)


def _sample(corners, radii, parts, size, arc_step, unit, incoming, turn, tangent_length):
    m = len(corners)
    xs, ts, ps = [], [], []
    for k in range(m):
        # arc at corner k
        if turn[k] > 1e-12:
            cross = np.sign(incoming[k, 0] * unit[k, 1] - incoming[k, 1] * unit[k, 0])
            left = np.array([-incoming[k, 1], incoming[k, 0]]) * cross
            centre = corners[k] - incoming[k] * tangent_length[k] + left * radii[k]
            narc = max(int(math.ceil(radii[k] * turn[k] / size)), int(math.ceil(turn[k] / arc_step)), 1)
            a = np.linspace(0.0, turn[k], narc, endpoint=False)[:, None]
            direction = np.cos(a) * incoming[k] + np.sin(a) * left
            normal_in = np.stack([-direction[:, 1], direction[:, 0]], axis=1) * cross
            xs.append(centre - normal_in * radii[k])
            ts.append(direction)
            ps.append(np.full(narc, FILLET))
        # straight part of segment k
        a0 = corners[k] + unit[k] * tangent_length[k]
        a1 = corners[(k + 1) % m] - unit[k] * tangent_length[(k + 1) % m]
        nseg = max(int(math.ceil(float(np.linalg.norm(a1 - a0)) / size)), 1)
        f = np.linspace(0.0, 1.0, nseg, endpoint=False)[:, None]
        xs.append(a0 + f * (a1 - a0))
        ts.append(np.broadcast_to(unit[k], (nseg, 2)))
        ps.append(np.full(nseg, parts[k]))
    return np.concatenate(xs), np.concatenate(ts), np.concatenate(ps)


def clipped_length(line: np.ndarray, low: float, high: float) -> float:
    """Length of an open polyline (k, 2) in (z, r) between the planes z = low and z = high. [mm]"""
    a, b = line[:-1], line[1:]
    dz = b[:, 0] - a[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = np.where(dz != 0, (low - a[:, 0]) / dz, -np.inf)
        t1 = np.where(dz != 0, (high - a[:, 0]) / dz, np.inf)
    lo = np.clip(np.minimum(t0, t1), 0.0, 1.0)
    hi = np.clip(np.maximum(t0, t1), 0.0, 1.0)
    flat = dz == 0  # a horizontal piece counts where it lies inside the band
    inside = (a[:, 0] >= low) & (a[:, 0] <= high)
    frac = np.where(flat, inside.astype(float), np.maximum(hi - lo, 0.0))
    return float(np.sum(frac * np.linalg.norm(b - a, axis=1)))


def _wall_runs(xs: np.ndarray, cap_index: int) -> tuple[np.ndarray, np.ndarray]:
    """The centre-line samples of the external wall (before the cap) and the internal wall (after)."""
    closed = np.concatenate([xs, xs[:1]])
    return closed[: cap_index + 1], closed[cap_index:]


def _wall_lengths(g: SleeveGeometry, s: SectionSettings, w: float) -> tuple[float, float]:
    """Centre-line lengths of the external and internal folded walls between z = 0 and the top. [mm]

    Straight parts are exact whatever the sampling; the arcs are sampled every 2° (chord error
    5e-5 of an arc's length).
    """
    corners, radii, parts = _corners(g, s, w)
    xs, _, ps = _centre_line(corners, radii, parts, 1e3, math.pi / 90)
    top = g.fold_walls * g.fold_length * math.sin(g.fold_angle)
    cap_index = int(np.flatnonzero(ps == CAP)[0])
    outer, inner = _wall_runs(xs, cap_index)
    return clipped_length(outer, 0.0, top), clipped_length(inner, 0.0, top)


def _fold_reach(g: SleeveGeometry, s: SectionSettings) -> float:
    """Radial reach w of the corner polyline's folds so that each filleted wall is n S long. [mm]

    A fillet of radius ρ on a fold replaces ``2 ρ tan(φ/2)`` of the two legs by an arc
    ``ρ φ`` (φ the turn, 160° at θ0 = 10°): walls drawn on the analytical reach ``S cos θ0``
    come out short (3.4 mm a fold at ρ = 0.4 mm, θ0 = 10°). The fold pitch ``S sin θ0`` is
    kept and the reach solved for, so that the centre line of each wall between the base's and
    the cap's planes is ``n S`` long (to 1e-6 mm): the length the folds unfold to, so that the
    walls stand straight at the geometric stroke ``n S (1 - sin θ0)``.
    """
    from scipy.optimize import brentq

    target = g.fold_walls * g.fold_length

    def excess(w: float) -> float:
        try:
            return _wall_lengths(g, s, w)[0] - target
        except InputError:  # the fillets do not fit this reach
            return math.nan

    w = g.fold_length * math.cos(g.fold_angle)
    low = w if math.isfinite(excess(w)) else None
    for _ in range(30):
        w *= 1.2
        value = excess(w)
        if math.isfinite(value):
            if low is None:
                low = w / 1.2 if excess(w / 1.2) < 0 else w
            if value > 0:
                break
    else:
        try:  # a collar too short for its fillets fails at any reach: say so, not the folds
            _wall_lengths(g, s, g.fold_length * math.cos(g.fold_angle))
        except InputError as exc:
            if " wall segment " not in str(exc):
                raise
        raise InputError(
            f"fold_fillet = {s.fold_fillet:.4g} mm does not fit the fold pitch S sin θ0 = "
            f"{g.fold_length * math.sin(g.fold_angle):.4g} mm: no rounded fold keeps the wall length n S = {target:.4g} mm "
            "(a fold's arc rises 2 ρ cos θ, more than the pitch): a smaller fold_fillet or a larger fold_angle"
        )
    if not excess(low) < 0:
        low = w / 1.2
    return float(brentq(excess, low, w, xtol=1e-7))


def _thickness(xs, ps, g: SleeveGeometry, s: SectionSettings) -> np.ndarray:
    """Thickness at each centre-line sample: plates, walls, and a linear blend along the collars."""
    z = xs[:, 0]
    top = g.fold_walls * g.fold_length * math.sin(g.fold_angle)
    c = s.collar_height
    t = np.full(len(xs), s.wall_thickness)
    below = z < 0.0
    above = z > top
    t[below] = s.wall_thickness + (s.base_thickness - s.wall_thickness) * np.clip(-z[below] / c, 0, 1)
    t[above] = s.wall_thickness + (s.cap_thickness - s.wall_thickness) * np.clip((z[above] - top) / c, 0, 1)
    return t


def _segments_cross(a0, a1, b0, b1) -> np.ndarray:
    """Pairwise proper intersection of segments a (n) and b (m) -> (n, m) bool.

    Only pairs whose midpoints are within the sum of the longest half-lengths can meet: a k-d
    tree finds them, and the orientation test decides each.
    """
    from scipy.spatial import cKDTree

    def orient(p, q, r):
        return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (
            r[..., 0] - p[..., 0]
        )

    reach = 0.5 * (
        np.linalg.norm(a1 - a0, axis=1).max(initial=0.0) + np.linalg.norm(b1 - b0, axis=1).max(initial=0.0)
    )
    near = cKDTree(0.5 * (a0 + a1)).sparse_distance_matrix(
        cKDTree(0.5 * (b0 + b1)), reach, output_type="ndarray"
    )
    i, j = near["i"].astype(int), near["j"].astype(int)
    A0, A1, B0, B1 = a0[i], a1[i], b0[j], b1[j]
    hit = (orient(A0, A1, B0) * orient(A0, A1, B1) < 0) & (orient(B0, B1, A0) * orient(B0, B1, A1) < 0)
    out = np.zeros((len(a0), len(b0)), dtype=bool)
    out[i[hit], j[hit]] = True
    return out


def _point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(n, m) distances of points p (n, 2) to segments a-b (m, 2)."""
    ab = b - a
    t = np.einsum("nmk,mk->nm", p[:, None, :] - a[None], ab) / np.maximum(
        np.einsum("mk,mk->m", ab, ab), 1e-300
    )
    t = np.clip(t, 0.0, 1.0)
    nearest = a[None] + t[..., None] * ab[None]
    return np.linalg.norm(p[:, None, :] - nearest, axis=-1)


def _check_plates(s: SectionSettings) -> None:
    """The named errors of fillets and plates, before anything is drawn."""
    t = s.wall_thickness
    if s.fold_fillet <= t / 2:
        raise InputError(
            f"fold_fillet = {s.fold_fillet:.4g} mm: must exceed half the wall thickness ({t / 2:.4g} mm)"
        )
    plate = max(s.cap_thickness, s.base_thickness)
    if s.junction_fillet <= plate / 2:
        raise InputError(
            f"junction_fillet = {s.junction_fillet:.4g} mm: must exceed half the cap and base thickness ({plate / 2:.4g} mm)"
        )
    if plate / 2 >= s.collar_height:
        raise InputError(
            f"collar_height = {s.collar_height:.4g} mm: must exceed half the cap and base thickness "
            f"({plate / 2:.4g} mm), or the plates reach into the folds"
        )


def _check_layout(
    g: SleeveGeometry, s: SectionSettings, reach: float, xs: np.ndarray, ps: np.ndarray
) -> float:
    """The clear, named errors for sections that cannot exist; returns the walls' clearance. [mm]"""
    t = s.wall_thickness
    h = g.fold_length * math.sin(g.fold_angle)
    leg = math.atan2(h, reach)  # the legs' angle from the horizontal, below θ0 by the fillets
    spacing = 2 * h * math.cos(leg)  # normal distance of parallel legs of one wall
    if t >= spacing:
        raise InputError(
            f"wall_thickness = {t:.4g} mm is not less than the fold spacing 2 S sin θ0 cos θ' = {spacing:.4g} mm "
            f"(θ' = {math.degrees(leg):.3g}°, the legs' angle between the rounded folds): the folds of a wall would overlap"
        )
    # the two walls' centre lines must stay more than a wall thickness apart. The loop is split at
    # the middles of the base and of the cap (not at its first sample, which lies on the fillet
    # between the internal collar and the base, up to junction_fillet above the base's plane):
    # each run then holds one wall with its own collars and fillets only
    base = np.flatnonzero(ps == BASE)
    start = int(base[len(base) // 2])
    cap = np.flatnonzero(ps == CAP) - start
    loop = np.roll(xs, -start, axis=0)
    outer, inner = _wall_runs(loop, int(cap[len(cap) // 2]))
    top = g.fold_walls * h

    def band(line):
        return line[(line[:, 0] >= -s.collar_height / 2) & (line[:, 0] <= top + s.collar_height / 2)]

    a, b = band(outer), band(inner)
    clearance = float(_point_segment_distance(b, a[:-1], a[1:]).min())
    if clearance <= t:
        kind = (
            " (nested walls: the internal wall's folds reach past R2i)"
            if g.inner_wall_radius + reach > g.outer_wall_radius
            else ""
        )
        raise InputError(
            f"wall_thickness = {t:.4g} mm is not less than the {clearance:.4g} mm between the two walls' centre lines{kind}: "
            "the internal and external walls would cross"
        )
    return clearance


def build_section(
    geometry: SleeveGeometry, settings: SectionSettings | None = None, ties=None
) -> MeshedSection:
    """Build and mesh the axisymmetric section of a sleeve.

    Parameters
    ----------
    geometry : SleeveGeometry
        The analytical geometry (R2i, R3i, S, θ0, n; the cap spans the chamber between the walls).
    settings : SectionSettings, optional
        Thicknesses, fillets and mesh sizes (defaults: :class:`SectionSettings`).
    ties : lssa.fem.ties.TieSettings, optional
        With ``representation = "web"``: the tie-restraining layers meshed as webs between the
        walls (:func:`lssa.fem.web.add_webs`); springs or none: the walls alone.

    Returns
    -------
    MeshedSection

    Raises
    ------
    InputError
        For walls that cross, folds too short for their fillets, a thickness not less than the
        fold spacing, or a surface that intersects itself.

    Examples
    --------
    >>> from lssa import SleeveGeometry
    >>> g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, math.radians(10), 6)  # nested walls
    >>> build_section(g, SectionSettings(wall_thickness=0.6))
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: wall_thickness = 0.6 mm is not less than the 0.573 mm between the two walls' centre lines (nested walls: the internal wall's folds reach past R2i): the internal and external walls would cross
    """
    s = settings or SectionSettings()
    g = geometry
    _check_plates(s)
    reach = _fold_reach(g, s)
    corners, radii, parts = _corners(g, s, reach)
    xs, ts, ps = _centre_line(corners, radii, parts, s.element_size)
    clearance = _check_layout(g, s, reach, xs, ps)
    thickness = _thickness(xs, ps, g, s)
    # inward normal: the loop runs counter-clockwise in (z, r) iff its signed area is positive
    area = 0.5 * np.sum(xs[:, 0] * np.roll(xs[:, 1], -1) - np.roll(xs[:, 0], -1) * xs[:, 1])
    left = np.stack([-ts[:, 1], ts[:, 0]], axis=1)
    inward = left if area > 0 else -left
    m = s.elements_through_wall
    eta = np.linspace(-0.5, 0.5, m + 1)  # -0.5: outer surface, +0.5: chamber surface
    npts = len(xs)
    points = (xs[:, None, :] + eta[None, :, None] * thickness[:, None, None] * inward[:, None, :]).reshape(
        -1, 2
    )
    ids = np.arange(npts * (m + 1)).reshape(npts, m + 1)
    nxt = np.roll(ids, -1, axis=0)
    cells = np.stack([ids[:, :-1], nxt[:, :-1], nxt[:, 1:], ids[:, 1:]], axis=-1).reshape(-1, 4)
    # orient the quads counter-clockwise in (x = z, y = r)
    p = points[cells]
    signed = 0.5 * np.sum(
        p[:, :, 0] * np.roll(p[:, :, 1], -1, axis=1) - np.roll(p[:, :, 0], -1, axis=1) * p[:, :, 1], axis=1
    )
    if np.any(signed <= 0):
        cells = cells[:, ::-1]
        p = points[cells]
        signed = 0.5 * np.sum(
            p[:, :, 0] * np.roll(p[:, :, 1], -1, axis=1) - np.roll(p[:, :, 0], -1, axis=1) * p[:, :, 1],
            axis=1,
        )
    if np.any(signed <= 0):
        bad = int(np.argmin(signed))
        raise InputError(
            f"the mesh folds over itself near z = {p[bad, :, 0].mean():.4g} mm, r = {p[bad, :, 1].mean():.4g} mm"
        )
    # self-intersection of the two surfaces (catch-all for any other impossible section)
    inner, outer = points[ids[:, -1]], points[ids[:, 0]]
    surface = np.concatenate([inner, outer])
    starts = np.concatenate([inner, outer])
    ends = np.concatenate([np.roll(inner, -1, axis=0), np.roll(outer, -1, axis=0)])
    crossing = _segments_cross(starts, ends, starts, ends)
    if crossing.any():
        i, _ = np.argwhere(crossing)[0]
        raise InputError(
            f"the section's surface crosses itself near z = {surface[i, 0]:.4g} mm, r = {surface[i, 1]:.4g} mm: "
            "thinner walls, smaller fillets or a wider chamber"
        )
    if points[:, 1].min() <= 0:
        raise InputError(
            "the section reaches the axis (r <= 0): the walls' radii are too small for their thickness"
        )
    cap_top = ids[ps == CAP, 0]
    base_bottom = ids[ps == BASE, 0]
    section = MeshedSection(
        g,
        s,
        points,
        cells,
        ids[:, -1].copy(),
        cap_top,
        base_bottom,
        xs,
        ps,
        ids[:, 0].copy(),
        ids,
        reach,
        clearance,
    )
    if ties is not None and ties.enabled and ties.representation == "web":
        from .web import add_webs

        section = add_webs(section, ties)
    return section
