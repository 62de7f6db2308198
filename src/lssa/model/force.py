"""Projected areas and the force balance of the LSSA (Eqs 2-8, 13-14 of [1]).

The net axial force is the pressure on the cap and the folded walls minus the stiffness force
(Eq. 2, a plain sum despite the paper's Σ):

    Fy = F1 + F2y - F3y - FK = P (A1 + A2 - A3) - FK(y)          (Eqs 2-5, 13, 14)

with the projected areas of the cap (Eq. 6), the external wall (Eq. 7) and the internal wall
(Eq. 8). The fold angle θ follows the extension (:mod:`lssa.model.geometry`), so A2 and A3 shrink as
the walls unfold. Everything broadcasts: ``pressure[:, None]`` against ``extension[None, :]``
gives a pressure × extension grid in one call.

A second, energy-consistent measure of the pressure area is :func:`virtual_work_area`,
``dV/dy`` of the chamber volume: the paper's projected-area sum is compared with it so that the
user sees how far the projected-area assumption is from virtual work.

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", §2.4.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from .geometry import SleeveGeometry, fold_cosine
from .stiffness import StiffnessPolynomial

__all__ = [
    "cap_area",
    "outer_wall_area",
    "inner_wall_area",
    "pressure_area",
    "chamber_volume",
    "virtual_work_area",
    "net_force",
    "ForceResult",
    "force_response",
]


def cap_area(cap_outer_radius: ArrayLike, cap_inner_radius: ArrayLike) -> np.ndarray:
    """Projected area of the annular cap, A1 = π (R1o² - R1i²) (Eq. 6). [mm²]

    Parameters
    ----------
    cap_outer_radius : array_like
        R1o. [mm]
    cap_inner_radius : array_like
        R1i. [mm]

    Examples
    --------
    >>> round(float(cap_area(2.0, 1.0)), 6)  # π (4 - 1)
    9.424778
    """
    return np.pi * (np.square(cap_outer_radius) - np.square(cap_inner_radius))


def outer_wall_area(
    outer_wall_radius: ArrayLike, fold_length: ArrayLike, fold_angle: ArrayLike
) -> np.ndarray:
    """Projected area of the external folded wall, A2 = π (R2i + S cos θ)² - π R2i² (Eq. 7). [mm²]

    Parameters
    ----------
    outer_wall_radius : array_like
        R2i, inner radius of the external wall. [mm]
    fold_length : array_like
        S. [mm]
    fold_angle : array_like
        θ, from the horizontal. [rad]

    Examples
    --------
    >>> round(float(outer_wall_area(10.0, 2.0, 0.0)), 6)  # π (12² - 10²) = 44 π
    138.230077
    """
    r = np.asarray(outer_wall_radius)
    return np.pi * (np.square(r + fold_length * np.cos(fold_angle)) - np.square(r))


def inner_wall_area(
    inner_wall_radius: ArrayLike, fold_length: ArrayLike, fold_angle: ArrayLike
) -> np.ndarray:
    """Projected area of the internal folded wall, A3 = π (R3i + S cos θ)² - π R3i² (Eq. 8). [mm²]

    Parameters
    ----------
    inner_wall_radius : array_like
        R3i. [mm]
    fold_length : array_like
        S. [mm]
    fold_angle : array_like
        θ, from the horizontal. [rad]

    Examples
    --------
    >>> round(float(inner_wall_area(5.0, 2.0, np.pi / 3)), 6)  # π (6² - 5²) = 11 π
    34.557519
    """
    return outer_wall_area(inner_wall_radius, fold_length, fold_angle)


def pressure_area(extension: ArrayLike, geometry: SleeveGeometry) -> np.ndarray:
    """Net projected pressure area A1 + A2 - A3 at an extension (Eqs 6-8, 14). [mm²]

    Since A2 - A3 = 2π S cos θ (R2i - R3i), this is ``A1 + 2π S cos θ(y) (R2i - R3i)``; NaN
    outside the stroke. Broadcasts the geometry's arrays (designs) against `extension`.

    Parameters
    ----------
    extension : array_like
        y. [mm]
    geometry : SleeveGeometry
        One design, or an array of designs.

    Examples
    --------
    >>> g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)
    >>> round(float(pressure_area(0.0, g)), 4)  # π (25² - 20²) + 2π·8·5
    958.1858
    """
    g = geometry
    area = g.fold_cosine(extension)
    ring = 2.0 * np.pi * np.asarray(g.fold_length) * (np.asarray(g.outer_wall_radius) - g.inner_wall_radius)
    cap = cap_area(g.cap_outer_radius, g.cap_inner_radius)
    return _inplace(_inplace(area, np.multiply, ring), np.add, cap)


def _inplace(a, ufunc, b):
    """``ufunc(a, b)``, into `a` when `a` is an array that already has the result's shape."""
    if (
        isinstance(a, np.ndarray)
        and a.shape == np.broadcast_shapes(a.shape, np.shape(b))
        and a.dtype == float
    ):
        return ufunc(a, b, out=a)
    return ufunc(a, b)


def chamber_volume(extension: ArrayLike, geometry: SleeveGeometry) -> np.ndarray:
    """Volume of the folded part of the chamber, relative to the folds closed flat. [mm³]

    The model behind :func:`virtual_work_area`. The chamber lies between the internal wall
    (radius R3i) and the external wall (R2i); both fold outwards, in phase, in ``n`` segments of
    height ``h = S sin θ`` and radial reach ``w = S cos θ``. Each segment encloses the core
    annulus ``π (R2i² - R3i²) h`` plus the ring swept by the external wall's fold minus that of
    the internal wall's. A wall segment from radius ``r`` to ``r + w`` over height ``h`` sweeps
    ``π h (r w + w²/3)`` beyond the cylinder at ``r``; the ``w²/3`` terms of the two walls cancel:

        V(θ) = n S sin θ [π (R2i² - R3i²) + π S cos θ (R2i - R3i)].

    Parameters
    ----------
    extension : array_like
        y. [mm]
    geometry : SleeveGeometry

    Returns
    -------
    numpy.ndarray
        V. [mm³], NaN outside the stroke.
    """
    g = geometry
    theta = g.fold_angle_at(extension)
    gap = g.outer_wall_radius - g.inner_wall_radius
    core = cap_area(g.outer_wall_radius, g.inner_wall_radius)
    return g.fold_walls * g.fold_length * np.sin(theta) * (core + np.pi * g.fold_length * np.cos(theta) * gap)


def virtual_work_area(extension: ArrayLike, geometry: SleeveGeometry) -> np.ndarray:
    """Energy-consistent pressure area dV/dy of the chamber (virtual work). [mm²]

    A pressure P does work ``P dV`` when the actuator extends by ``dy``; with no other energy
    stored in the folds, the axial pressure force is ``P dV/dy``. With the volume of
    :func:`chamber_volume` and ``dy/dθ = n S cos θ`` (inextensible folds)::

        dV/dθ = n S [π (R2i² - R3i²) cos θ + π S (R2i - R3i) (cos²θ - sin²θ)]
        dV/dy = π (R2i² - R3i²) + π S (R2i - R3i) cos 2θ / cos θ
              = π (R2i² - R3i²) + 2π S (R2i - R3i) cos θ - π S (R2i - R3i) / cos θ.

    Beside the paper's projected area A1 + A2 - A3 = A1 + 2π S (R2i - R3i) cos θ, two terms
    differ: the chamber's own cross-section π (R2i² - R3i²) stands where the paper has the cap's
    A1 (they agree when the cap spans the chamber, R1o = R2i and R1i = R3i), and virtual work takes
    off ``π S (R2i - R3i) / cos θ``, which grows without bound as the walls straighten (θ → 90°):
    near the end of the stroke the pressure pulls the folds shut rather than open. At θ = 90°
    itself the value is -inf.

    Parameters
    ----------
    extension : array_like
        y. [mm]
    geometry : SleeveGeometry

    Returns
    -------
    numpy.ndarray
        dV/dy. [mm²], NaN outside the stroke.

    Examples
    --------
    >>> g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)  # the cap spans the chamber
    >>> round(float(pressure_area(0.0, g) - virtual_work_area(0.0, g)), 4)  # π S (R2i - R3i) at θ = 0
    125.6637
    """
    g = geometry
    theta = g.fold_angle_at(extension)
    gap = g.outer_wall_radius - g.inner_wall_radius
    core = cap_area(g.outer_wall_radius, g.inner_wall_radius)
    with np.errstate(divide="ignore"):
        return core + np.pi * g.fold_length * gap * np.cos(2 * theta) / np.cos(theta)


def net_force(
    pressure: ArrayLike, extension: ArrayLike, geometry: SleeveGeometry, stiffness: StiffnessPolynomial
) -> np.ndarray:
    """Net axial force Fy = P (A1 + A2 - A3) - FK(y) (Eq. 14). [N]

    Parameters
    ----------
    pressure : array_like
        P, gauge pressure inside the chamber. [MPa]
    extension : array_like
        y. [mm]
    geometry : SleeveGeometry
    stiffness : StiffnessPolynomial
        FK(y) (Eq. 9; Eq. 10 for the paper's actuator).

    Returns
    -------
    numpy.ndarray
        Fy, broadcast over `pressure` and `extension`. [N], NaN outside the stroke.

    Examples
    --------
    >>> from lssa.model.stiffness import PAPER_EQ10
    >>> g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)
    >>> p = np.array([0.0, 0.125])[:, None]
    >>> net_force(p, np.array([0.0, 10.0, 20.0]), g, PAPER_EQ10).shape
    (2, 3)
    """
    y = np.asarray(extension, dtype=float)
    p = np.asarray(pressure, dtype=float)
    fk = np.asarray(stiffness.force(y))
    shape = np.broadcast_shapes(p.shape, y.shape, geometry.shape)
    size = math.prod(shape)
    if size <= _BLOCK or len(shape) == 0 or shape[0] == 1:
        return _inplace(_inplace(pressure_area(y, geometry), np.multiply, p), np.subtract, fk)
    # A large grid is computed in blocks of rows (the first axis), so that the temporaries of
    # each block stay in cache: the same operations, one pass over memory for the result.
    out = np.empty(shape)
    columns = [np.asarray(getattr(geometry, name)) for name in _FIELDS]
    step = max(1, _BLOCK // math.prod(shape[1:]))
    for start in range(0, shape[0], step):
        rows = slice(start, min(shape[0], start + step))
        r1o, r1i, r2i, r3i, s, theta0, n = (_rows(a, shape, rows) for a in columns)
        block = fold_cosine(_rows(y, shape, rows), theta0, s, n)
        block = _inplace(block, np.multiply, 2.0 * np.pi * s * (r2i - r3i))
        block = _inplace(block, np.add, cap_area(r1o, r1i))
        block = _inplace(block, np.multiply, _rows(p, shape, rows))
        np.subtract(block, _rows(fk, shape, rows), out=out[rows])
    return out


#: Elements per block of a large force grid (512 kB of float64 per temporary).
_BLOCK = 1 << 16
_FIELDS = tuple(f.name for f in fields(SleeveGeometry))


def _rows(a: np.ndarray, shape: tuple[int, ...], rows: slice) -> np.ndarray:
    """The rows of `a` (broadcast against `shape`) in `rows` of the first axis; a as is if it
    does not vary along that axis."""
    a = np.asarray(a)
    if a.ndim < len(shape):
        a = a.reshape((1,) * (len(shape) - a.ndim) + a.shape)
    return a[rows] if a.shape[0] > 1 else a


@dataclass(frozen=True)
class ForceResult:
    """Net force and its components over a pressure × extension grid (Eqs 2-5, 14).

    ``force`` is computed on construction; the components are computed on first access.

    Attributes
    ----------
    pressure, extension : numpy.ndarray
        P [MPa] and y [mm], as given (they broadcast against each other).
    force : numpy.ndarray
        Fy. [N]
    """

    pressure: np.ndarray
    extension: np.ndarray
    geometry: SleeveGeometry = field(repr=False)
    stiffness: StiffnessPolynomial = field(repr=False)
    force: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "pressure", np.asarray(self.pressure, dtype=float))
        object.__setattr__(self, "extension", np.asarray(self.extension, dtype=float))
        object.__setattr__(
            self, "force", net_force(self.pressure, self.extension, self.geometry, self.stiffness)
        )

    @cached_property
    def fold_angle(self) -> np.ndarray:
        """θ(y). [rad]"""
        return self.geometry.fold_angle_at(self.extension)

    @cached_property
    def cap_force(self) -> np.ndarray:
        """F1 = P A1 (Eq. 3), on the same grid as `force`. [N]"""
        g = self.geometry
        area = (
            cap_area(g.cap_outer_radius, g.cap_inner_radius) + 0.0 * self.fold_angle
        )  # NaN outside the stroke
        return np.broadcast_to(self.pressure * area, self.force.shape)

    @cached_property
    def outer_wall_force(self) -> np.ndarray:
        """F2y = P A2 (Eq. 4). [N]"""
        g = self.geometry
        return np.broadcast_to(
            self.pressure * outer_wall_area(g.outer_wall_radius, g.fold_length, self.fold_angle),
            self.force.shape,
        )

    @cached_property
    def inner_wall_force(self) -> np.ndarray:
        """F3y = P A3 (Eq. 5); it acts against the extension. [N]"""
        g = self.geometry
        return np.broadcast_to(
            self.pressure * inner_wall_area(g.inner_wall_radius, g.fold_length, self.fold_angle),
            self.force.shape,
        )

    @cached_property
    def stiffness_force(self) -> np.ndarray:
        """FK(y) (Eq. 10). [N]"""
        return np.broadcast_to(self.stiffness.force(self.extension), self.force.shape)

    @cached_property
    def pressure_area(self) -> np.ndarray:
        """A1 + A2 - A3 at each extension. [mm²]"""
        return pressure_area(self.extension, self.geometry)

    @cached_property
    def virtual_work_area(self) -> np.ndarray:
        """dV/dy at each extension. [mm²]"""
        return virtual_work_area(self.extension, self.geometry)

    def to_frame(self):
        """One row per point of the grid, columns with units, as a pandas DataFrame.

        For an array of designs the geometry's fields are columns too (``fold_length [mm]`` ...).
        """
        import pandas as pd

        from ..units import convert

        shape = self.force.shape
        p, y = np.broadcast_to(self.pressure, shape), np.broadcast_to(self.extension, shape)
        columns = {
            "pressure [kPa]": convert(p, "pressure", "kPa"),
            "extension [mm]": y,
            "force [N]": self.force,
            "cap_force [N]": self.cap_force,
            "outer_wall_force [N]": self.outer_wall_force,
            "inner_wall_force [N]": self.inner_wall_force,
            "stiffness_force [N]": self.stiffness_force,
            "pressure_area [mm^2]": np.broadcast_to(self.pressure_area, shape),
            "virtual_work_area [mm^2]": np.broadcast_to(self.virtual_work_area, shape),
        }
        if self.geometry.shape:
            for f in fields(SleeveGeometry):
                value = getattr(self.geometry, f.name)
                unit = "deg" if f.name == "fold_angle" else "-" if f.name == "fold_walls" else "mm"
                columns[f"{f.name} [{unit}]"] = np.broadcast_to(
                    np.degrees(value) if unit == "deg" else value, shape
                )
        return pd.DataFrame({k: np.ravel(v) for k, v in columns.items()})

    def plot(self, ax=None):
        """Force against extension, one line per pressure. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        frame = self.to_frame()
        for pressure, group in frame.groupby("pressure [kPa]", sort=True):
            ax.plot(group["extension [mm]"], group["force [N]"], label=f"{pressure:g} kPa")
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("net force $F_y$ [N]")
        ax.legend(title="pressure")
        return ax


def force_response(
    pressure: ArrayLike, extension: ArrayLike, geometry: SleeveGeometry, stiffness: StiffnessPolynomial
) -> ForceResult:
    """Net force with its components (Eqs 2-5, 14) as a :class:`ForceResult`.

    Parameters are those of :func:`net_force`.
    """
    return ForceResult(pressure, extension, geometry, stiffness)
