"""A design space as data: the TOML spec of what to vary, what to hold, and what a design must meet.

A spec names a *base* design (a design file or a shipped design), the design-file values to vary
with their ranges (``[vary]``), values to hold other than the base's (``[fixed]``), values that
follow another (``[link]``), the constraints a design must meet (``[constraints]``) and the
operating point the outputs are computed at (``[operating]``). Keys are the design file's own,
``table.key``: ``geometry.fold_angle``, ``fem.wall_thickness``, ``ties.count``, and
``stiffness.scale`` (a factor on FK(y)). Values carry units (parsed by :mod:`lssa.units` only);
inside, everything is in mm, N, MPa and rad. The format is documented in ``docs/design.md``;
``examples/design-space.toml`` is one.

.. code-block:: python

    space = read_spec("examples/design-space.toml")
    x = space.sample(1024, "sobol")  # (1024, d) parameter values [internal units]
    designs = space.designs(x)  # array designs the force model takes
    ok = space.feasible(designs).ok  # valid geometry, every constraint met

Constraints, each a closed form on one design (margins >= 0 where met):

* ``max_outer_radius``: the sleeve's envelope ``max(R1o, R2i + S cos θ0) + t/2`` (the external
  wall's folds reach furthest at rest and only draw in as they open; ``t`` the wall thickness,
  centred on the wall's centre line as in :mod:`lssa.fem.section`; 0 when no thickness is known).
* ``min_wall_thickness``: ``fem.wall_thickness`` at least a printable minimum.
* ``min_wall_gap``: the walls' surfaces apart by at least this much (default 0: they must not
  interpenetrate). Two gaps, each the centre lines' distance less ``t``: between the two walls
  (the internal wall is the external one shifted in by ``g = R2i - R3i``: parallel legs ``g sin θ``
  apart where ``g cos θ <= S``, else the fold apex's distance ``sqrt(S² - 2 g S cos θ + g²)``),
  and between a wall's own parallel legs (``S sin 2θ`` for ``θ <= 45°``, else ``S``). Both grow
  as the folds open from θ0 to 90° (their derivatives are positive, and ``S sin 2θ0 < S``), so the
  value at rest is the minimum over the stroke. Sharp folds: the FE's rounded folds differ.
* ``max_pressure``: the pressure the design needs (the operating pressure, or the pressure for
  the required force at the required extension) at most this.
* ``max_strain``: a bending estimate of the surface strain at a fold, ``t/(2ρ) (θ - θ0)/(90° - θ0)``:
  a fold of centre-line radius ρ (``fem.fold_fillet``) and inextensible centre line opens by
  ``θ - θ0`` of its ``90° - θ0`` (half-angle); straightening it fully (``θ = 90°``) is the textbook
  ``t/(2ρ)``. Membrane strain from the pressure is not in it (the FE has it).
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..model.actuator import Actuator
from ..model.geometry import SleeveGeometry
from ..units import convert, parse

__all__ = [
    "KEYS",
    "METHODS",
    "Parameter",
    "Constraints",
    "Operating",
    "DesignSpace",
    "Designs",
    "Feasibility",
    "read_spec",
    "outer_radius",
    "wall_gap",
    "fold_gap",
    "fold_strain",
]

_GEOMETRY = tuple(f.name for f in fields(SleeveGeometry))

#: Every design-file value a spec may vary, fix or link: ``table.key`` -> kind of quantity.
KEYS: Mapping[str, str] = MappingProxyType(
    {f"geometry.{name}": "length" for name in _GEOMETRY}
    | {"geometry.fold_angle": "angle", "geometry.fold_walls": "count", "stiffness.scale": "dimensionless"}
    | {
        f"fem.{name}": "length"
        for name in (
            "wall_thickness",
            "fold_fillet",
            "cap_thickness",
            "base_thickness",
            "collar_height",
            "junction_fillet",
        )
    }
    | {"ties.thickness": "length", "ties.width": "length", "ties.count": "count"}
)

#: Sampling methods: a full factorial grid, Latin hypercube, scrambled Sobol (scipy.stats.qmc).
METHODS = ("grid", "lhs", "sobol")

#: The unit each kind is shown in (column names, messages).
_SHOWN = {"length": "mm", "angle": "deg", "count": "-", "dimensionless": "-"}

#: Rows of one Latin hypercube block: an LHS of n > LHS_BLOCK designs is made of independent Latin
#: hypercubes of this many rows (each stratifies every dimension into LHS_BLOCK bins), so that a
#: block of rows can be drawn without the permutations of all n (10⁷ designs never sit in memory).
LHS_BLOCK = 1 << 16

_TABLES = ("space", "vary", "fixed", "link", "constraints", "operating")
_CONSTRAINTS = {
    "max_outer_radius": "length",
    "min_wall_thickness": "length",
    "min_wall_gap": "length",
    "max_pressure": "pressure",
    "max_strain": "dimensionless",
}
_OPERATING = {"pressure": "pressure", "extension": "length", "force": "force", "points": "count"}
_SPACE = ("base", "method", "samples", "seed", "stiffness", "surrogate")


def _shown(kind: str, value):
    """A value of `kind` in its shown unit (deg for angles)."""
    return np.degrees(value) if kind == "angle" else value


@dataclass(frozen=True)
class Parameter:
    """One varied value of a design space.

    Parameters
    ----------
    key : str
        The design-file value, ``table.key`` (a key of :data:`KEYS`).
    kind : str
        ``"length"`` [mm], ``"angle"`` [rad], ``"count"`` (a whole number) or ``"dimensionless"``.
    low, high : float
        The range, in the internal unit of `kind` (mm, rad); both ends included for a count.
    levels : int or None
        Values of a grid over the range (a count's default: every whole number in it).
    """

    key: str
    kind: str
    low: float
    high: float
    levels: int | None = None

    @property
    def integer(self) -> bool:
        """True for a whole-number parameter (fold_walls, ties.count)."""
        return self.kind == "count"

    @property
    def unit(self) -> str:
        """The unit it is shown in (``deg`` for an angle, ``-`` for a number)."""
        return _SHOWN[self.kind]

    @property
    def column(self) -> str:
        """Its column name, with the unit: ``geometry.fold_angle [deg]``."""
        return f"{self.key} [{self.unit}]"

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Values for points `u` of [0, 1) (a whole number: ``low + floor(u (high - low + 1))``)."""
        if self.integer:
            return np.minimum(self.low + np.floor(u * (self.high - self.low + 1)), self.high)
        return self.low + u * (self.high - self.low)

    def grid(self) -> np.ndarray:
        """The grid's values over the range."""
        if self.integer:
            values = np.arange(self.low, self.high + 1.0)
            if self.levels is not None and self.levels < values.size:
                values = np.unique(np.round(np.linspace(self.low, self.high, self.levels)))
            return values
        return np.linspace(self.low, self.high, self.levels)


@dataclass(frozen=True)
class Constraints:
    """What a design must meet; None where the spec sets no such limit.

    Parameters
    ----------
    max_outer_radius : float or None
        Largest envelope radius. [mm]
    min_wall_thickness : float or None
        Thinnest printable wall. [mm]
    min_wall_gap : float
        Least distance between wall surfaces at rest and over the stroke (0: they must not
        interpenetrate). [mm]
    max_pressure : float or None
        Highest pressure a design may need. [MPa]
    max_strain : float or None
        Largest fold bending strain (:func:`fold_strain`). [-]
    """

    max_outer_radius: float | None = None
    min_wall_thickness: float | None = None
    min_wall_gap: float = 0.0
    max_pressure: float | None = None
    max_strain: float | None = None


@dataclass(frozen=True)
class Operating:
    """Where the outputs of a design are computed.

    Parameters
    ----------
    pressure : float
        P, the operating gauge pressure. [MPa]
    extension : float or None
        A required extension: the force there, and the pressure for `force` there. [mm]
    force : float or None
        A required force at `extension`. [N]
    points : int
        Extensions sampled over each design's stroke (to bracket the extension limit).
    """

    pressure: float
    extension: float | None = None
    force: float | None = None
    points: int = 50


@dataclass(frozen=True, eq=False)
class Designs:
    """An array of designs drawn from a :class:`DesignSpace`.

    Attributes
    ----------
    values : mapping
        ``table.key`` -> its value for every design: an array of shape ``(n,)`` where it varies
        (or is linked to one that does), a float where it is the same for all. Internal units.
    valid : numpy.ndarray of bool
        Where the geometry exists (the checks of :class:`~lssa.model.geometry.SleeveGeometry`,
        elementwise); the outputs of an invalid design are NaN.
    space : DesignSpace
    """

    values: Mapping[str, Any]
    valid: np.ndarray
    space: "DesignSpace" = field(repr=False)

    def __len__(self) -> int:
        return int(self.valid.shape[0])

    def column(self, key: str) -> np.ndarray:
        """The value of `key` for every design, as an array of shape ``(n,)``."""
        return np.broadcast_to(np.asarray(self.values[key], dtype=float), self.valid.shape)

    def get(self, key: str, default=None):
        """The value of `key` (array or float), or `default` where the spec and base hold none."""
        return self.values.get(key, default)

    def geometry(self) -> SleeveGeometry:
        """The valid designs as one :class:`SleeveGeometry` (fields of shape ``(m,)``, m valid)."""
        rows = self.valid
        return SleeveGeometry(
            **{
                name: (value[rows] if np.ndim(value) else value)
                for name in _GEOMETRY
                for value in (self.values[f"geometry.{name}"],)
            }
        )

    def actuator(self, index: int) -> Actuator:
        """Design `index` as an :class:`Actuator` (the base's, with every spec value in it), ready
        for :func:`lssa.io.design.design_toml`, ``lssa report`` and ``lssa fem``.

        Raises
        ------
        InputError
            Where the design's geometry does not exist.
        """
        index = int(index)
        if not -len(self) <= index < len(self):
            raise InputError(f"design {index}: out of range (0 .. {len(self) - 1})")
        one = {k: (_python(v[index]) if np.ndim(v) else v) for k, v in self.values.items()}
        return self.space.actuator(one)


@dataclass(frozen=True, eq=False)
class Feasibility:
    """Which designs meet the spec's constraints, and by how much.

    Attributes
    ----------
    ok : numpy.ndarray of bool
        Valid and every constraint met.
    valid : numpy.ndarray of bool
        The geometry exists.
    margins : mapping
        Constraint name (a key of :class:`Constraints`) -> margin, in its unit ([mm], [MPa], [-]):
        >= 0 where met, NaN for an invalid design. Only the constraints the spec sets.
    values : mapping
        ``outer_radius`` [mm], ``wall_gap`` [mm] (the smaller of the two gaps), ``fold_strain`` [-]:
        what the constraints judged (NaN where the spec holds no value they need).
    """

    ok: np.ndarray
    valid: np.ndarray
    margins: Mapping[str, np.ndarray]
    values: Mapping[str, np.ndarray]

    @property
    def message(self) -> str:
        """One line: how many are feasible, and how many each constraint excluded."""
        n = self.ok.size
        parts = [f"{int(self.ok.sum())} of {n} designs feasible"]
        if (~self.valid).any():
            parts.append(f"{int((~self.valid).sum())} have no valid geometry")
        for name, margin in self.margins.items():
            failed = int(np.sum(self.valid & ~(margin >= 0)))
            if failed:
                parts.append(f"{failed} fail {name}")
        return "; ".join(parts)


def outer_radius(
    cap_outer_radius: ArrayLike,
    outer_wall_radius: ArrayLike,
    fold_length: ArrayLike,
    fold_angle: ArrayLike,
    wall_thickness: ArrayLike = 0.0,
) -> np.ndarray:
    """Envelope radius of the sleeve, ``max(R1o, R2i + S cos θ0) + t/2``. [mm]

    Parameters
    ----------
    cap_outer_radius, outer_wall_radius, fold_length : array_like
        R1o, R2i, S. [mm]
    fold_angle : array_like
        θ0 (at rest, where the folds reach furthest). [rad]
    wall_thickness : array_like
        t, centred on the walls' centre lines. [mm]

    Examples
    --------
    >>> float(outer_radius(20.0, 25.0, 4.0, np.pi / 3, 0.5))  # 25 + 4 cos 60° + 0.25
    27.25
    """
    reach = np.asarray(outer_wall_radius) + np.asarray(fold_length) * np.cos(fold_angle)
    return np.maximum(cap_outer_radius, reach) + 0.5 * np.asarray(wall_thickness)


def wall_gap(
    outer_wall_radius: ArrayLike,
    inner_wall_radius: ArrayLike,
    fold_length: ArrayLike,
    fold_angle: ArrayLike,
    wall_thickness: ArrayLike = 0.0,
) -> np.ndarray:
    """Gap between the surfaces of the internal and the external wall at fold angle θ (sharp folds). [mm]

    The centre lines' distance: ``g sin θ`` where ``g cos θ <= S`` (parallel legs, ``g = R2i - R3i``),
    else ``sqrt(S² - 2 g S cos θ + g²)`` (a fold apex to the other wall's leg end); less `t`.
    Negative: the walls interpenetrate.

    Parameters
    ----------
    outer_wall_radius, inner_wall_radius, fold_length : array_like
        R2i, R3i, S. [mm]
    fold_angle : array_like
        θ. [rad]
    wall_thickness : array_like
        t. [mm]

    Examples
    --------
    >>> round(float(wall_gap(25.0, 20.0, 8.0, np.pi / 6)), 12)  # 5 cos 30° <= 8: 5 sin 30°
    2.5
    >>> float(wall_gap(25.0, 20.0, 3.0, 0.0))  # flat folds, 3 mm long, 5 mm apart: 5 - 3
    2.0
    """
    g = np.asarray(outer_wall_radius) - np.asarray(inner_wall_radius)
    s = np.asarray(fold_length)
    c = np.cos(fold_angle)
    legs = g * np.sin(fold_angle)
    apex = np.sqrt(np.maximum(s * s - 2.0 * g * s * c + g * g, 0.0))
    return np.where(g * c <= s, legs, apex) - np.asarray(wall_thickness)


def fold_gap(fold_length: ArrayLike, fold_angle: ArrayLike, wall_thickness: ArrayLike = 0.0) -> np.ndarray:
    """Gap between the surfaces of one wall's parallel legs (sharp folds): ``S sin 2θ`` (θ <= 45°,
    else ``S``), less `t`. [mm]

    Parameters
    ----------
    fold_length : array_like
        S. [mm]
    fold_angle : array_like
        θ. [rad]
    wall_thickness : array_like
        t. [mm]

    Examples
    --------
    >>> round(float(fold_gap(4.0, np.pi / 12, 0.5)), 12)  # 4 sin 30° - 0.5
    1.5
    """
    theta = np.asarray(fold_angle)
    s = np.asarray(fold_length)
    return np.where(theta <= np.pi / 4, s * np.sin(2.0 * theta), s) - np.asarray(wall_thickness)


def fold_strain(
    wall_thickness: ArrayLike, fold_fillet: ArrayLike, fold_angle: ArrayLike, opened_angle: ArrayLike
) -> np.ndarray:
    """Bending estimate of the surface strain at a fold opened from θ0 to θ. [-]

    ``t/(2ρ) (θ - θ0)/(π/2 - θ0)``: the fold's centre-line arc ``ρ (π - 2θ0)`` keeps its length and
    its curvature falls by ``2 (θ - θ0)`` over that length; the surface strain is ``t/2`` times it.

    Parameters
    ----------
    wall_thickness : array_like
        t. [mm]
    fold_fillet : array_like
        ρ, the fold's centre-line radius at rest. [mm]
    fold_angle : array_like
        θ0 at rest. [rad]
    opened_angle : array_like
        θ, at the extension considered. [rad]

    Examples
    --------
    >>> float(fold_strain(0.5, 1.0, 0.3, np.pi / 2))  # straightened: t / (2 ρ)
    0.25
    """
    theta0 = np.asarray(fold_angle)
    return (
        np.asarray(wall_thickness)
        / (2.0 * np.asarray(fold_fillet))
        * (np.asarray(opened_angle) - theta0)
        / (np.pi / 2 - theta0)
    )


@dataclass(frozen=True, eq=False)
class DesignSpace:
    """A design space read from a spec (:func:`read_spec`).

    Attributes
    ----------
    base : Actuator
        The design every value not in the spec comes from (its FK(y), material, [fem], [ties]).
    parameters : tuple of Parameter
        What varies, in the spec's order (the columns of a sample).
    fixed : mapping
        ``table.key`` -> value held (internal units), over the base's.
    links : mapping
        ``table.key`` -> the key whose value it takes (``geometry.cap_outer_radius`` ->
        ``geometry.outer_wall_radius``).
    constraints : Constraints
    operating : Operating
    method : str
        The spec's sampling method (:data:`METHODS`).
    samples : int
        The spec's number of samples (a grid: the product of the levels).
    seed : int
        Seed of the LHS and the Sobol scrambling.
    stiffness : str or None
        ``"fixed"``: FK(y) of the base design held for every design (as the spec asks);
        ``"surrogate"``: each design's FK(y) from the model file :attr:`surrogate`
        (:mod:`lssa.design.surrogate`); None: the spec does not say, and nothing that needs FK(y)
        of another design runs.
    source : str
        Where the spec was read from.
    surrogate : str or None
        The stiffness surrogate's model file (``[space] surrogate``, relative to the spec's folder).
    """

    base: Actuator
    parameters: tuple[Parameter, ...]
    fixed: Mapping[str, float] = field(default_factory=dict)
    links: Mapping[str, str] = field(default_factory=dict)
    constraints: Constraints = field(default_factory=Constraints)
    operating: Operating = field(default_factory=lambda: Operating(0.125))
    method: str = "sobol"
    samples: int = 1024
    seed: int = 0
    stiffness: str | None = None
    source: str = ""
    surrogate: str | None = None

    def __post_init__(self) -> None:
        if not self.parameters:
            raise InputError("a design space needs at least one parameter in [vary]", where=self.source)
        if self.method not in METHODS:
            raise InputError(
                f"method = {self.method!r}: expected one of {', '.join(METHODS)}", where=self.source
            )

    # -- the parameters -------------------------------------------------------------------------

    @property
    def names(self) -> tuple[str, ...]:
        """The varied keys, in column order."""
        return tuple(p.key for p in self.parameters)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """``(low, high)`` of the parameters (internal units): pymoo's ``xl``, ``xu``."""
        return (np.array([p.low for p in self.parameters]), np.array([p.high for p in self.parameters]))

    @property
    def grid_size(self) -> int:
        """Designs in the full grid (the product of the parameters' levels)."""
        return math.prod(p.grid().size for p in self.parameters)

    def base_value(self, key: str):
        """The value of `key` before any varying: fixed, else the base design's; None if neither."""
        if key in self.fixed:
            return self.fixed[key]
        return _base_value(self.base, key, self.source)

    # -- sampling -------------------------------------------------------------------------------

    def sample(self, n: int | None = None, method: str | None = None, seed: int | None = None) -> np.ndarray:
        """Parameter values of `n` designs, shape ``(n, d)``, internal units.

        Parameters
        ----------
        n : int, optional
            How many (default: the spec's ``samples``; a grid: the whole grid, whatever `n`).
        method : str, optional
            ``"grid"``, ``"lhs"`` or ``"sobol"`` (default: the spec's).
        seed : int, optional
            Default: the spec's.

        Notes
        -----
        The same rows as :meth:`sample_rows` over ``[0, n)``: a sample is one sequence, whichever
        part of it is drawn.
        """
        method = method or self.method
        n = self.grid_size if method == "grid" else (self.samples if n is None else n)
        return self.sample_rows(n, 0, n, method=method, seed=seed)

    def sample_rows(
        self, n: int, start: int, stop: int, *, method: str | None = None, seed: int | None = None
    ) -> np.ndarray:
        """Rows ``start:stop`` of the `n`-design sample, shape ``(stop - start, d)``.

        Sobol: the scrambled sequence fast-forwarded to `start`; grid: the rows of the full
        factorial grid, last parameter fastest; LHS: blocks of :data:`LHS_BLOCK` rows, each its own
        Latin hypercube seeded by ``(seed, block)``.
        """
        method = method or self.method
        seed = self.seed if seed is None else seed
        if method not in METHODS:
            raise InputError(f"method = {method!r}: expected one of {', '.join(METHODS)}")
        if isinstance(n, bool) or int(n) != n or n < 1:
            raise InputError(f"samples = {n!r}: must be a whole number >= 1")
        if not 0 <= start <= stop <= n:
            raise InputError(f"rows {start} .. {stop}: outside the sample of {n}")
        d = len(self.parameters)
        if method == "grid":
            axes = [p.grid() for p in self.parameters]
            index = np.unravel_index(np.arange(start, stop), tuple(a.size for a in axes))
            return np.column_stack([a[i] for a, i in zip(axes, index, strict=True)]).reshape(-1, d)
        from scipy.stats import qmc

        if method == "sobol":
            engine = qmc.Sobol(d, scramble=True, seed=seed)
            if start:
                engine.fast_forward(start)
            with warnings.catch_warnings():  # the balance warning for n not a power of 2 (documented)
                warnings.simplefilter("ignore", UserWarning)
                u = engine.random(stop - start)
        else:
            blocks = []
            for b in range(start // LHS_BLOCK, (stop - 1) // LHS_BLOCK + 1 if stop > start else 0):
                lo, hi = b * LHS_BLOCK, min(n, (b + 1) * LHS_BLOCK)
                cube = qmc.LatinHypercube(d, seed=np.random.default_rng([seed, b])).random(hi - lo)
                blocks.append(cube[max(start, lo) - lo : min(stop, hi) - lo])
            u = np.concatenate(blocks) if blocks else np.empty((0, d))
        return np.column_stack([p.from_unit(u[:, j]) for j, p in enumerate(self.parameters)]).reshape(-1, d)

    # -- designs --------------------------------------------------------------------------------

    def designs(self, samples: ArrayLike) -> Designs:
        """The array designs of parameter values `samples` (``(n, d)``, internal units).

        Raises
        ------
        InputError
            For an array of the wrong shape, a non-finite value, or a fractional whole number.
        """
        x = np.asarray(samples, dtype=float)
        if x.ndim == 1 and len(self.parameters) == 1:
            x = x[:, None]
        if x.ndim != 2 or x.shape[1] != len(self.parameters):
            raise InputError(
                f"samples of shape {x.shape}: expected (n, {len(self.parameters)}), one column each of "
                + ", ".join(self.names)
            )
        values: dict[str, Any] = {}
        for key in KEYS:
            value = self.base_value(key)
            if value is not None:
                values[key] = value
        for j, p in enumerate(self.parameters):
            column = x[:, j]
            if not np.all(np.isfinite(column)):
                raise InputError(f"{p.key}: a sample is not finite")
            if p.integer and np.any(column != np.round(column)):
                raise InputError(f"{p.key}: a sample is not a whole number")
            values[p.key] = column
        for target, origin in self.links.items():
            values[target] = values[origin]
        return Designs(MappingProxyType(values), _valid(values, x.shape[0]), self)

    def actuator(self, values: Mapping[str, Any]) -> Actuator:
        """One design as an :class:`Actuator`: the base with `values` (``table.key`` -> value,
        internal units) in it; its [fem] and [ties] values are written back with units."""
        geometry = {}
        for name in _GEOMETRY:
            value = values.get(f"geometry.{name}", getattr(self.base.geometry, name))
            geometry[name] = int(value) if name == "fold_walls" else float(value)
        fem = dict(self.base.fem)
        ties = dict(self.base.ties) if self.base.ties is not None else None
        for key, value in values.items():
            table, name = key.split(".", 1)
            if table == "fem":
                fem[name] = f"{float(value):.10g} mm"
            elif table == "ties":
                ties = {} if ties is None else ties
                ties[name] = int(value) if KEYS[key] == "count" else f"{float(value):.10g} mm"
        stiffness = self.base.stiffness
        scale = float(values.get("stiffness.scale", 1.0))
        if scale != 1.0:
            from ..model.stiffness import StiffnessPolynomial

            stiffness = StiffnessPolynomial(
                tuple(c * scale for c in stiffness.coefficients),
                source=f"{scale:g} x ({stiffness.source or 'the base design'})",
            )
        try:
            g = SleeveGeometry(**geometry)
        except InputError as exc:
            raise InputError(f"no valid geometry: {exc}", where=self.source) from None
        metadata = dict(self.base.metadata)
        metadata["design_space"] = self.source
        return Actuator(
            g,
            stiffness,
            self.base.material,
            self.base.name,
            MappingProxyType(metadata),
            MappingProxyType(fem),
            MappingProxyType(ties) if ties is not None else None,
            self.base.pneumatics,
        )

    # -- feasibility ----------------------------------------------------------------------------

    def feasible(
        self,
        designs: Designs,
        *,
        extension: ArrayLike | None = None,
        pressure: ArrayLike | None = None,
    ) -> Feasibility:
        """Judge `designs` against the spec's constraints.

        Parameters
        ----------
        designs : Designs
        extension : array_like, optional
            Extension of each design at which the fold strain is judged (default: its geometric
            stroke, the walls straight: the largest strain). [mm]
        pressure : array_like, optional
            The pressure each design needs (default: the operating pressure). [MPa]

        Returns
        -------
        Feasibility
        """
        c = self.constraints
        valid = designs.valid
        col = designs.column
        r1o, r2i, r3i, s, theta0, n = (
            col(f"geometry.{k}")
            for k in (
                "cap_outer_radius",
                "outer_wall_radius",
                "inner_wall_radius",
                "fold_length",
                "fold_angle",
                "fold_walls",
            )
        )
        t = (
            col("fem.wall_thickness")
            if designs.get("fem.wall_thickness") is not None
            else np.zeros(len(valid))
        )
        nan = np.where(valid, 0.0, np.nan)
        with np.errstate(invalid="ignore", divide="ignore"):
            radius = outer_radius(r1o, r2i, s, theta0, t) + nan
            gap = np.minimum(wall_gap(r2i, r3i, s, theta0, t), fold_gap(s, theta0, t)) + nan
            if designs.get("fem.wall_thickness") is not None and designs.get("fem.fold_fillet") is not None:
                if extension is None:
                    theta = np.full(len(valid), np.pi / 2)
                else:
                    y = np.broadcast_to(np.asarray(extension, dtype=float), valid.shape)
                    sine = np.sin(theta0) + y / (n * s)
                    theta = np.arcsin(np.clip(sine, 0.0, 1.0))
                strain = fold_strain(t, col("fem.fold_fillet"), theta0, theta) + nan
            else:
                strain = np.full(len(valid), np.nan)
        margins: dict[str, np.ndarray] = {}
        if c.max_outer_radius is not None:
            margins["max_outer_radius"] = c.max_outer_radius - radius
        if c.min_wall_thickness is not None:
            margins["min_wall_thickness"] = t - c.min_wall_thickness + nan
        margins["min_wall_gap"] = gap - c.min_wall_gap
        if c.max_pressure is not None:
            needed = self.operating.pressure if pressure is None else np.asarray(pressure, dtype=float)
            margins["max_pressure"] = c.max_pressure - np.broadcast_to(needed, valid.shape) + nan
        if c.max_strain is not None:
            margins["max_strain"] = c.max_strain - strain
        ok = valid.copy()
        for margin in margins.values():
            ok &= margin >= 0
        values = {"outer_radius": radius, "wall_gap": gap, "fold_strain": strain}
        return Feasibility(ok, valid, MappingProxyType(margins), MappingProxyType(values))

    # -- identity -------------------------------------------------------------------------------

    def key(self) -> str:
        """A hash of everything that decides the designs and their outputs (sha256, hex).

        The base design's file text, the parameters, fixed values, links, constraints, operating
        point, method, samples, seed and stiffness mode: two specs with one key give the same rows.
        """
        from ..io.design import design_toml

        data = {
            "base": design_toml(self.base),
            "parameters": [[p.key, p.kind, p.low, p.high, p.levels] for p in self.parameters],
            "fixed": sorted(self.fixed.items()),
            "links": sorted(self.links.items()),
            "constraints": [getattr(self.constraints, f.name) for f in fields(Constraints)],
            "operating": [getattr(self.operating, f.name) for f in fields(Operating)],
            "method": self.method,
            "samples": self.samples,
            "seed": self.seed,
            "stiffness": self.stiffness,
        }
        if self.surrogate is not None:  # the model's bytes decide the outputs, not its path
            data["surrogate"] = hashlib.sha256(Path(self.surrogate).read_bytes()).hexdigest()
        return hashlib.sha256(json.dumps(data, sort_keys=True, default=repr).encode()).hexdigest()


# -- reading a spec ------------------------------------------------------------------------------


def read_spec(path: str | os.PathLike) -> DesignSpace:
    """Read a design-space spec (TOML) into a :class:`DesignSpace`.

    Parameters
    ----------
    path : str or path-like
        The spec file. Its ``[space] base`` is a design file (relative to the spec's folder) or a
        shipped design's name.

    Raises
    ------
    InputError
        One line naming the file, the key and the value: an unknown table or key, a value without
        its unit or of the wrong kind, an empty or reversed range, a key both varied and fixed, a
        link to an unknown key, an operating pressure above ``max_pressure``.
    """
    from ..io.design import load_actuator

    path = Path(path)
    where = str(path)
    if not path.is_file():
        raise InputError("no such spec file" if not path.exists() else "not a file", where=where)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8-sig"))
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read spec file ({exc})", where=where) from None
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"not valid TOML ({exc})", where=where) from None
    _check(data, _TABLES, where, "table")
    for table in _TABLES:
        if table in data and not isinstance(data[table], dict):
            raise InputError(f"[{table}] must be a table", where=where)
    space = data.get("space", {})
    _check(space, _SPACE, f"{where}: [space]", "key")

    base_name = space.get("base", "paper")
    if not isinstance(base_name, str):
        raise InputError(
            f"base = {base_name!r}: must be a design file or a shipped design's name",
            where=f"{where}: [space]",
        )
    candidate = path.parent / base_name
    try:
        base = load_actuator(candidate if candidate.is_file() else base_name)
    except InputError as exc:
        raise InputError(f"base = {base_name!r}: {exc}", where=f"{where}: [space]") from None

    method = space.get("method", "sobol")
    if method not in METHODS:
        raise InputError(
            f"method = {method!r}: expected one of {', '.join(METHODS)}", where=f"{where}: [space]"
        )
    samples = _whole(space.get("samples", 1024), f"{where}: [space] samples", minimum=1)
    seed = _whole(space.get("seed", 0), f"{where}: [space] seed", minimum=0)
    stiffness = space.get("stiffness")
    if stiffness is not None and stiffness not in ("fixed", "surrogate"):
        raise InputError(
            f'stiffness = {stiffness!r}: the only choice is "fixed" (FK(y) of the base design held for every design) '
            'or "surrogate" (a model of lssa surrogate, its file given as surrogate = "PATH")',
            where=f"{where}: [space]",
        )
    surrogate = space.get("surrogate")
    if (stiffness == "surrogate") != (surrogate is not None) or (
        surrogate is not None and not isinstance(surrogate, str)
    ):
        raise InputError(
            'stiffness = "surrogate" and surrogate = "PATH" (the model file of lssa surrogate) go together',
            where=f"{where}: [space]",
        )
    if surrogate is not None:
        surrogate = str(path.parent / surrogate)
        if not Path(surrogate).is_file():
            raise InputError(
                f"surrogate = {space['surrogate']!r}: no such model file", where=f"{where}: [space]"
            )

    vary = _flatten(
        data.get("vary", {}), f"{where}: [vary]", leaf=lambda v: isinstance(v, dict) and "min" in v
    )
    parameters = []
    for key, spec in vary.items():
        at = f"{where}: [vary] {key}"
        parameters.append(_parameter(key, spec, at, method))
    fixed = {}
    for key, raw in _flatten(data.get("fixed", {}), f"{where}: [fixed]").items():
        at = f"{where}: [fixed] {key}"
        if key in vary:
            raise InputError("is both varied ([vary]) and fixed ([fixed]): give it once", where=at)
        fixed[key] = _value(key, raw, at)
    links = {}
    linked = _flatten(data.get("link", {}), f"{where}: [link]")
    for key, origin in linked.items():
        at = f"{where}: [link] {key}"
        if not isinstance(origin, str) or origin not in KEYS:
            raise InputError(f"= {origin!r}: must name another key (one of {', '.join(KEYS)})", where=at)
        if key in vary or key in fixed:
            raise InputError("is varied or fixed already: a linked value follows another one only", where=at)
        if origin in linked or origin == key:
            raise InputError(f"= {origin!r}: links to a linked value (link to the one it follows)", where=at)
        if KEYS[origin] != KEYS[key]:
            raise InputError(f"= {origin!r}: a {KEYS[origin]} for a {KEYS[key]}", where=at)
        links[key] = origin

    constraints = _constraints(data.get("constraints", {}), f"{where}: [constraints]")
    operating = _operating(data.get("operating", {}), f"{where}: [operating]")
    if constraints.max_pressure is not None and operating.pressure > constraints.max_pressure:
        raise InputError(
            f"pressure = {convert(operating.pressure, 'pressure', 'kPa'):g} kPa: above max_pressure = "
            f"{convert(constraints.max_pressure, 'pressure', 'kPa'):g} kPa of [constraints]",
            where=f"{where}: [operating]",
        )
    result = DesignSpace(
        base,
        tuple(parameters),
        MappingProxyType(fixed),
        MappingProxyType(links),
        constraints,
        operating,
        method,
        samples,
        seed,
        stiffness,
        where,
        surrogate,
    )
    # every value a constraint needs must be known
    needs = {
        "min_wall_thickness": ("fem.wall_thickness",),
        "max_strain": ("fem.wall_thickness", "fem.fold_fillet"),
    }
    for name, keys in needs.items():
        if getattr(constraints, name) is None:
            continue
        for key in keys:
            if key not in vary and key not in links and result.base_value(key) is None:
                raise InputError(
                    f"{name} needs {key}: vary it, fix it, or give it in the base design's [{key.split('.')[0]}]",
                    where=f"{where}: [constraints]",
                )
    for key in links.values():
        if key not in vary and result.base_value(key) is None:
            raise InputError(
                f"links to {key}, which neither the spec nor the base design gives", where=f"{where}: [link]"
            )
    return result


def _check(table: Mapping, allowed, where: str, what: str) -> None:
    for key in table:
        if key not in allowed:
            raise InputError(f"unknown {what} {key!r} (expected one of {', '.join(allowed)})", where=where)


def _flatten(table: Mapping, where: str, *, leaf=None, prefix: str = "") -> dict[str, Any]:
    """``{"geometry": {"fold_angle": v}}`` (TOML's dotted keys, sub-tables) -> ``{"geometry.fold_angle": v}``."""
    out: dict[str, Any] = {}
    for key, value in table.items():
        full = f"{prefix}{key}"
        if isinstance(value, dict) and not (leaf and leaf(value)) and full not in KEYS:
            out |= _flatten(value, where, leaf=leaf, prefix=f"{full}.")
        else:
            if full not in KEYS:
                raise InputError(f"unknown key {full!r} (expected one of {', '.join(KEYS)})", where=where)
            out[full] = value
    return out


def _whole(raw, where: str, *, minimum: int) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or raw < minimum:
        raise InputError(f"{raw!r}: must be a whole number >= {minimum}", where=where)
    return raw


def _value(key: str, raw, where: str) -> float:
    """A value of `key` in the internal unit of its kind, checked for its range."""
    kind = KEYS[key]
    if kind == "count":
        if isinstance(raw, bool) or not isinstance(raw, int) or raw < 1:
            raise InputError(f"{raw!r}: must be a whole number >= 1", where=where)
        return float(raw)
    if isinstance(raw, bool) or not isinstance(raw, (str, int, float)):
        raise InputError(f"{raw!r}: must be a quantity with its unit, e.g. '{_example(kind)}'", where=where)
    value = parse(raw, kind, where=where)
    if not math.isfinite(value):
        raise InputError(f"{raw!r}: must be finite", where=where)
    if kind == "angle" and not 0.0 <= value < math.pi / 2:
        raise InputError(f"{raw!r}: a fold angle must be in [0, 90) deg", where=where)
    if kind == "length" and not value > 0 and key != "geometry.cap_inner_radius":
        raise InputError(f"{raw!r}: must be positive", where=where)
    if kind == "length" and value < 0:
        raise InputError(f"{raw!r}: must not be negative", where=where)
    if kind == "dimensionless" and not value > 0:
        raise InputError(f"{raw!r}: must be positive", where=where)
    return value


def _example(kind: str) -> str:
    return {"length": "4 mm", "angle": "25 deg", "dimensionless": "1.1"}.get(kind, "1")


def _parameter(key: str, spec, where: str, method: str) -> Parameter:
    if not isinstance(spec, dict):
        raise InputError(f"= {spec!r}: must be a table {{ min = ..., max = ... }}", where=where)
    _check(spec, ("min", "max", "levels"), where, "key")
    for end in ("min", "max"):
        if end not in spec:
            raise InputError(f"missing {end!r} (a range is {{ min = ..., max = ... }})", where=where)
    low = _value(key, spec["min"], f"{where}.min")
    high = _value(key, spec["max"], f"{where}.max")
    if not low < high:
        raise InputError(
            f"min = {spec['min']!r} is not below max = {spec['max']!r} (a value held the same goes in [fixed])",
            where=where,
        )
    levels = spec.get("levels")
    if levels is not None:
        levels = _whole(levels, f"{where}.levels", minimum=2)
    elif method == "grid" and KEYS[key] != "count":
        raise InputError("a grid needs levels = N (values over the range) for each varied value", where=where)
    return Parameter(key, KEYS[key], low, high, levels)


def _constraints(table: Mapping, where: str) -> Constraints:
    _check(table, tuple(_CONSTRAINTS), where, "key")
    values = {}
    for key, kind in _CONSTRAINTS.items():
        if key not in table:
            continue
        raw = table[key]
        at = f"{where} {key}"
        if isinstance(raw, bool) or not isinstance(raw, (str, int, float)):
            raise InputError(f"{raw!r}: must be a quantity with its unit", where=at)
        value = parse(raw, kind, where=at)
        if not math.isfinite(value) or value < 0 or (value == 0 and key != "min_wall_gap"):
            raise InputError(
                f"{raw!r}: must be {'non-negative' if key == 'min_wall_gap' else 'positive'}", where=at
            )
        values[key] = value
    return Constraints(**values)


def _operating(table: Mapping, where: str) -> Operating:
    _check(table, tuple(_OPERATING), where, "key")
    if "pressure" not in table:
        raise InputError("missing key 'pressure' (the operating pressure, e.g. \"125 kPa\")", where=where)
    values: dict[str, Any] = {}
    for key, kind in _OPERATING.items():
        if key not in table:
            continue
        raw = table[key]
        at = f"{where} {key}"
        if kind == "count":
            values[key] = _whole(raw, at, minimum=2)
            continue
        if isinstance(raw, bool) or not isinstance(raw, (str, int, float)):
            raise InputError(f"{raw!r}: must be a quantity with its unit", where=at)
        value = parse(raw, kind, where=at)
        if not math.isfinite(value) or (value < 0 and key != "force") or (key == "pressure" and value == 0):
            raise InputError(
                f"{raw!r}: must be {'positive' if key == 'pressure' else 'non-negative'}", where=at
            )
        values[key] = value
    if "force" in values and "extension" not in values:
        raise InputError("force needs extension: the required force is at a required extension", where=where)
    return Operating(**values)


def _base_value(base: Actuator, key: str, where: str):
    """The base design's value of `key` (internal units), or None where it holds none."""
    table, name = key.split(".", 1)
    if table == "geometry":
        return float(getattr(base.geometry, name))
    if table == "stiffness":
        return 1.0
    source = base.fem if table == "fem" else base.ties
    if source is None or name not in source:
        return None
    raw = source[name]
    if KEYS[key] == "count":
        return float(raw) if isinstance(raw, int) and not isinstance(raw, bool) else None
    return parse(raw, KEYS[key], where=f"{where}: the base design's [{table}] {name}")


def _valid(values: Mapping[str, Any], n: int) -> np.ndarray:
    """Where the geometry exists: :class:`SleeveGeometry`'s checks, elementwise."""
    v = {name: np.asarray(values[f"geometry.{name}"], dtype=float) for name in _GEOMETRY}
    ok = (
        (v["cap_outer_radius"] > 0)
        & (v["outer_wall_radius"] > 0)
        & (v["inner_wall_radius"] > 0)
        & (v["fold_length"] > 0)
        & (v["cap_inner_radius"] >= 0)
        & (v["cap_inner_radius"] < v["cap_outer_radius"])
        & (v["inner_wall_radius"] < v["outer_wall_radius"])
        & (v["fold_angle"] >= 0)
        & (v["fold_angle"] < np.pi / 2)
        & (v["fold_walls"] >= 1)
    )
    return np.broadcast_to(ok, (n,)).copy()


def _python(x):
    x = np.asarray(x)
    return int(x) if x.dtype.kind in "iu" else float(x)
