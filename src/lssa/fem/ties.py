"""Tie-restraining layers between the internal and the external folded wall.

§1 of [1]: the LSSA's "internal and external folded walls [are] connected by tie-restraining
layers, which help guide axial deformation and reduce undesired radial expansion during
pressurization". Their shape is not published. ``lssa`` represents them, in the axisymmetric
model, as **springs between paired fold apexes**: at each chosen fold level ``z = k S sin θ0``
(k = 1 .. n-1) the chamber-facing surface node of the internal wall is linked to that of the
external wall at the same height, across the chamber. A link is a geometrically exact axial
spring (force ``k (ℓ - ℓ0)`` along the current link, in tension and compression) whose stiffness
is that of the whole ring of discrete ties at that level:

    k = E · thickness · width · count / ℓ0,      E = 3 μ0

(``count`` strips of ``thickness × width`` around the circumference, ``μ0`` the wall material's
initial shear modulus, ℓ0 the link's rest length), or a given ``stiffness``: discrete strips,
their hoop stiffness left out; the springs are lines in the section, the strips' own pressure area
left out. With ``representation = "web"`` the layers are instead meshed as continuous rings
(:mod:`lssa.fem.web`) and there are no springs. The springs are not a stand-in for the web: as
stiff as its ring they leave FK as it was, where the web stiffens it (docs/fem.md).

The ``[ties]`` table of a design file:

=================  ==========  ===========================================================
key                default     meaning
=================  ==========  ===========================================================
``levels``         ``"all"``   ``"all"``, ``"outer"`` (odd k: the folds' outer apexes),
                               ``"inner"`` (even k), or ``"none"``
``thickness``      0.5 mm      a strip's thickness
``width``          2 mm        a strip's width (along the circumference)
``count``          8           strips around the circumference at each level
``stiffness``      (none)      the ring's stiffness, N/mm (replaces the three above)
``representation`` ``"springs"``  ``"springs"`` (this module) or ``"web"``: a meshed TPU ring of
                               ``thickness`` (axially) between the walls at each level
                               (:mod:`lssa.fem.web`; ``width``, ``count`` and ``stiffness``
                               do not apply)
=================  ==========  ===========================================================

Examples
--------
>>> ties = tie_settings({"levels": "outer", "count": 6})
>>> ties.levels, ties.count, ties.enabled
('outer', 6, True)
>>> tie_settings({"levels": "none"}).enabled
False

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", §1 and §4.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace
from typing import Any

import numpy as np

from ..errors import InputError
from ..units import parse

__all__ = ["TieSettings", "tie_settings", "tie_levels", "tie_pairs", "TieSprings"]

_LEVELS = ("all", "outer", "inner", "none")


@dataclass(frozen=True)
class TieSettings:
    """The tie-restraining layers of a design (see the module's table).

    Parameters
    ----------
    levels : str
        Which fold levels carry ties: ``"all"``, ``"outer"``, ``"inner"`` or ``"none"``.
    thickness, width : float
        A strip's thickness and width. [mm]
    count : int
        Strips around the circumference at a level. [-]
    stiffness : float or None
        The ring's axial stiffness at a level, replacing ``E thickness width count / ℓ0``. [N/mm]
    representation : str
        ``"springs"`` or ``"web"`` (meshed rings, :mod:`lssa.fem.web`).
    """

    levels: str = "all"
    thickness: float = 0.5
    width: float = 2.0
    count: int = 8
    stiffness: float | None = None
    representation: str = "springs"

    def __post_init__(self) -> None:
        if self.levels not in _LEVELS:
            raise InputError(f"levels = {self.levels!r}: must be one of {', '.join(_LEVELS)}")
        if self.representation not in ("springs", "web"):
            raise InputError(f"representation = {self.representation!r}: must be 'springs' or 'web'")
        if self.representation == "web" and self.stiffness is not None:
            raise InputError(
                "stiffness: a web's stiffness is its geometry's (thickness and the walls' gap), not a given number"
            )
        for name in ("thickness", "width"):
            value = getattr(self, name)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not math.isfinite(value)
                or value <= 0
            ):
                raise InputError(f"{name} = {value!r}: must be a positive length")
        if isinstance(self.count, bool) or not isinstance(self.count, (int, np.integer)) or self.count < 1:
            raise InputError(f"count = {self.count!r}: must be a whole number >= 1")
        if self.stiffness is not None and (not math.isfinite(self.stiffness) or self.stiffness < 0):
            raise InputError(f"stiffness = {self.stiffness!r} N/mm: must be a non-negative number")

    @property
    def enabled(self) -> bool:
        """Any ties at all."""
        return self.levels != "none" and self.stiffness != 0

    def replace(self, **changes: Any) -> "TieSettings":
        """A copy with some fields changed."""
        return replace(self, **changes)

    def ring_stiffness(self, rest_length: np.ndarray, mu0: float) -> np.ndarray:
        """Stiffness of the ring of ties at each level. [N/mm]"""
        if self.stiffness is not None:
            return np.full(np.shape(rest_length), float(self.stiffness))
        return 3.0 * mu0 * self.thickness * self.width * self.count / np.asarray(rest_length)


NO_TIES = TieSettings(levels="none")


def tie_settings(table: Mapping[str, Any] | None = None, *, where: str = "[ties]") -> TieSettings:
    """Read a design file's ``[ties]`` table (missing keys: defaults; no table: no ties).

    Parameters
    ----------
    table : mapping or None
        Lengths as strings with units, ``count`` a whole number, ``stiffness`` with a unit
        (``"40 N/mm"``) or a bare number in N/mm. ``None`` (the design has no ``[ties]``): no ties.
    where : str
        Where the table came from, for error messages.

    Examples
    --------
    >>> tie_settings({"stiffness": "40 N/mm"}).stiffness
    40.0
    >>> tie_settings(None).enabled
    False
    >>> tie_settings({"level": "all"})
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: [ties]: unknown key 'level' (expected one of count, levels, representation, stiffness, thickness, width)
    """
    if table is None:
        return NO_TIES
    allowed = {f.name for f in fields(TieSettings)}
    values: dict[str, Any] = {}
    for key, raw in dict(table).items():
        if key not in allowed:
            raise InputError(
                f"unknown key {key!r} (expected one of {', '.join(sorted(allowed))})", where=where
            )
        if key in ("thickness", "width"):
            values[key] = parse(raw, "length", where=f"{where} {key}")
        elif key == "stiffness":
            values[key] = _stiffness(raw, where=f"{where} {key}")
        else:
            values[key] = raw
    try:
        return TieSettings(**values)
    except InputError as exc:
        raise InputError(str(exc), where=where) from None


def _stiffness(raw: Any, *, where: str) -> float:
    if isinstance(raw, bool):
        raise InputError(f"{raw!r}: expected a stiffness in N/mm", where=where)
    if isinstance(raw, (int, float)):
        return float(raw)
    return parse(raw, "stiffness", where=where)


def tie_levels(fold_walls: int, ties: TieSettings) -> np.ndarray:
    """The fold levels k (z = k S sin θ0, 1 <= k <= n - 1) that carry ties. [-]

    Examples
    --------
    >>> tie_levels(6, TieSettings(levels="outer")).tolist(), tie_levels(6, TieSettings(levels="inner")).tolist()
    ([1, 3, 5], [2, 4])
    """
    if not ties.enabled or fold_walls < 2:
        return np.zeros(0, dtype=int)
    k = np.arange(1, fold_walls)
    if ties.levels == "outer":
        k = k[k % 2 == 1]
    elif ties.levels == "inner":
        k = k[k % 2 == 0]
    return k


def tie_pairs(section, ties: TieSettings) -> tuple[np.ndarray, np.ndarray]:
    """Point pairs (internal wall, external wall) linked at the chosen fold levels, and the levels k.

    Parameters
    ----------
    section : MeshedSection
    ties : TieSettings

    Returns
    -------
    pairs : numpy.ndarray
        (nlevels, 2) point ids on the chamber surface; none for webs (they are in the mesh). [-]
    levels : numpy.ndarray
        The fold levels k (z = k S sin θ0). [-]
    """
    g = section.geometry
    k = tie_levels(g.fold_walls, ties)
    if ties.representation == "web" or not len(k):  # webs are in the mesh, not springs
        return np.zeros((0, 2), dtype=int), np.zeros(0, dtype=int)
    h = g.fold_length * math.sin(g.fold_angle)
    offset = np.where(k % 2 == 1, section.fold_reach, 0.0)
    chamber = section.chamber
    xy = section.points[chamber]
    cap_index = int(np.flatnonzero(section.part == 3)[0])  # CAP: the loop's external wall comes first
    before = np.arange(len(chamber)) < cap_index
    pairs = []
    for level, off in zip(k, offset):
        z = level * h
        inner_target = np.array([z, g.inner_wall_radius + off])
        outer_target = np.array([z, g.outer_wall_radius + off])
        d_in = np.linalg.norm(xy - inner_target, axis=1)
        d_out = np.linalg.norm(xy - outer_target, axis=1)
        d_in[before] = np.inf
        d_out[~before] = np.inf
        pairs.append((chamber[np.argmin(d_in)], chamber[np.argmin(d_out)]))
    return np.array(pairs, dtype=int).reshape(-1, 2), k


class TieSprings:
    """A felupe item: axial springs between point pairs of a 2-d (the section) or 3-d (the sector)
    displacement field.

    Energy ``Σ ½ k (ℓ - ℓ0)²`` with ℓ the current distance of a pair; its gradient and
    Hessian are the item's vector and matrix (full-ring forces, as felupe's axisymmetric ones).

    Parameters
    ----------
    field : felupe.FieldContainer
        With one 2-d displacement field (dof ``2 point + component``).
    pairs : numpy.ndarray
        (k, 2) point ids.
    stiffness : numpy.ndarray
        (k,) spring stiffnesses. [N/mm]
    """

    def __init__(self, field, pairs: np.ndarray, stiffness: np.ndarray):
        from felupe.mechanics import Assemble, Results

        self.field = field
        self.pairs = np.asarray(pairs, dtype=int).reshape(-1, 2)
        self.stiffness = np.asarray(stiffness, dtype=float)
        X = field[0].region.mesh.points
        self.rest = np.linalg.norm(X[self.pairs[:, 1]] - X[self.pairs[:, 0]], axis=1)
        self.assemble = Assemble(vector=self._vector, matrix=self._matrix)
        self.results = Results()
        self._ndof = field[0].values.size
        self._dim = field[0].values.shape[1]  # 2 in the section, 3 in the sector (lssa.fem.sector)

    def _state(self):
        X = self.field[0].region.mesh.points
        x = X + self.field[0].values
        d = x[self.pairs[:, 1]] - x[self.pairs[:, 0]]
        length = np.linalg.norm(d, axis=1)
        return d / length[:, None], length

    def _dofs(self):
        a, b, d = self.pairs[:, 0], self.pairs[:, 1], self._dim
        return np.concatenate(
            [d * a[:, None] + np.arange(d), d * b[:, None] + np.arange(d)], axis=1
        )  # (k, 2d)

    def forces(self) -> np.ndarray:
        """Spring forces, tension positive. [N]"""
        _, length = self._state()
        return self.stiffness * (length - self.rest)

    def _vector(self, field=None, parallel=False, **kwargs):
        from scipy.sparse import csr_matrix

        if field is not None:
            self.field = field
        n, length = self._state()
        f = (self.stiffness * (length - self.rest))[:, None] * n  # on b; -f on a
        values = np.concatenate([-f, f], axis=1).ravel()
        rows = self._dofs().ravel()
        self.results.force = csr_matrix((values, (rows, np.zeros_like(rows))), shape=(self._ndof, 1))
        return self.results.force

    def _matrix(self, field=None, parallel=False, **kwargs):
        from scipy.sparse import csr_matrix

        if field is not None:
            self.field = field
        n, length = self._state()
        k = self.stiffness
        nn = np.einsum("ki,kj->kij", n, n)
        block = k[:, None, None] * nn + (k * (length - self.rest) / length)[:, None, None] * (
            np.eye(self._dim) - nn
        )
        full = np.concatenate(
            [np.concatenate([block, -block], axis=2), np.concatenate([-block, block], axis=2)], axis=1
        )
        dofs = self._dofs()
        rows = np.repeat(dofs, 2 * self._dim, axis=1).ravel()
        cols = np.tile(dofs, (1, 2 * self._dim)).ravel()
        self.results.stiffness = csr_matrix((full.ravel(), (rows, cols)), shape=(self._ndof, self._ndof))
        return self.results.stiffness
