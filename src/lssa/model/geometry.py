"""Sleeve geometry and fold kinematics of the LSSA (§2.4, Fig. 3 of [1]).

The actuator is an annular chamber closed by a cap. Its external wall (inner radius ``R2i``) and
internal wall (radius ``R3i``) are folded into ``n`` wall segments in series, each of length
``S`` and inclined at the fold angle ``θ`` from the horizontal (radial) direction. Both walls fold
outwards and in phase, so their gap stays ``R2i - R3i``.

Fold kinematics (ours: the paper states it only in words, "the folded walls progressively
unfold"): the segments are inextensible and hinge at the folds, so the stack of ``n`` segments is
``n S sin θ`` tall and an extension ``y`` gives

    sin θ(y) = sin θ0 + y / (n S),

up to the geometric stroke ``n S (1 - sin θ0)``, where the walls stand vertical (θ = 90°) and the
folded walls no longer project any area. Outside ``0 <= y <= stroke`` the geometry does not exist:
the functions here return NaN there (so a grid over a range wider than the stroke still computes
in one call), and the solvers treat NaN as out of range.

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", §2.4, Eqs 6-8 and Fig. 3.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError

__all__ = ["SleeveGeometry", "fold_angle_at", "fold_cosine", "stroke"]


def stroke(fold_angle: ArrayLike, fold_length: ArrayLike, fold_walls: ArrayLike) -> np.ndarray:
    """Geometric stroke: the extension at which the folded walls stand vertical. [mm]

    Parameters
    ----------
    fold_angle : array_like
        θ0, fold angle at rest from the horizontal. [rad]
    fold_length : array_like
        S, length of one fold wall segment. [mm]
    fold_walls : array_like
        n, number of fold wall segments in series. [-]

    Returns
    -------
    numpy.ndarray
        ``n S (1 - sin θ0)``. [mm]

    Examples
    --------
    >>> float(stroke(0.0, 10.0, 4))  # flat folds open by the whole wall length
    40.0
    """
    return np.asarray(fold_walls) * np.asarray(fold_length) * (1.0 - np.sin(fold_angle))


def fold_angle_at(
    extension: ArrayLike, fold_angle: ArrayLike, fold_length: ArrayLike, fold_walls: ArrayLike
) -> np.ndarray:
    """Fold angle θ(y) at an extension, for inextensible fold walls. [rad]

    ``sin θ(y) = sin θ0 + y / (n S)``; NaN outside ``0 <= y <= n S (1 - sin θ0)``. All arguments
    broadcast (designs as arrays).

    Parameters
    ----------
    extension : array_like
        y, axial extension from rest. [mm]
    fold_angle : array_like
        θ0, fold angle at rest from the horizontal. [rad]
    fold_length : array_like
        S, length of one fold wall segment. [mm]
    fold_walls : array_like
        n, number of fold wall segments in series. [-]

    Returns
    -------
    numpy.ndarray
        θ(y). [rad]

    Examples
    --------
    >>> float(np.degrees(fold_angle_at(20.0, 0.0, 10.0, 4)))  # half the stroke: sin θ = 0.5
    30.000000000000004
    >>> float(fold_angle_at(41.0, 0.0, 10.0, 4))  # beyond the stroke
    nan
    """
    y = np.asarray(extension, dtype=float)
    sine = np.sin(fold_angle) + y / (np.asarray(fold_walls) * np.asarray(fold_length))
    # y < 0 would fold the walls tighter than at rest, which the printed part cannot do.
    inside = (y >= 0.0) & (sine <= 1.0 + _STROKE_ROUNDING)  # the stroke itself, despite rounding
    with np.errstate(invalid="ignore"):
        return np.where(inside, np.arcsin(np.minimum(sine, 1.0)), np.nan)


def fold_cosine(
    extension: ArrayLike, fold_angle: ArrayLike, fold_length: ArrayLike, fold_walls: ArrayLike
) -> np.ndarray:
    """cos θ(y) of the fold angle, without computing θ itself. [-]

    ``cos θ = sqrt(1 - sin² θ)`` with ``sin θ = sin θ0 + y / (n S)`` (0 <= θ <= 90°, so the root
    is the positive one); NaN outside the stroke, as :func:`fold_angle_at`. This is what the
    projected areas (Eqs 7-8) need, and it spares the arcsin/cos pair on large design grids.

    Parameters
    ----------
    extension : array_like
        y, axial extension from rest. [mm]
    fold_angle : array_like
        θ0, fold angle at rest from the horizontal. [rad]
    fold_length : array_like
        S, length of one fold wall segment. [mm]
    fold_walls : array_like
        n, number of fold wall segments in series. [-]

    Returns
    -------
    numpy.ndarray
        cos θ(y). [-]

    Examples
    --------
    >>> float(fold_cosine(20.0, 0.0, 10.0, 4)) ** 2  # sin θ = 0.5: cos² θ = 0.75
    0.75
    >>> float(fold_cosine(-1.0, 0.0, 10.0, 4)), float(fold_cosine(40.0, 0.0, 10.0, 4))
    (nan, 0.0)
    """
    y = np.asarray(extension, dtype=float)
    if y.ndim == 0:
        y = np.float64(y) if y >= 0 else np.float64(np.nan)
    else:
        y = np.where(y >= 0.0, y, np.nan)  # on the (usually small) extension array only
    sine = y / (np.asarray(fold_walls) * np.asarray(fold_length))
    sine += np.sin(fold_angle)
    c = np.multiply(sine, sine, out=sine if isinstance(sine, np.ndarray) else None)
    c = np.subtract(1.0, c, out=c if isinstance(c, np.ndarray) else None)
    # 1 - sin² θ down to 1 - (1 + 1e-12)² is the stroke itself reached through rounding (as in
    # fold_angle_at); below that NaN
    if isinstance(c, np.ndarray):
        np.copyto(c, np.nan, where=c < _COS2_FLOOR)
        np.maximum(c, 0.0, out=c)
        return np.sqrt(c, out=c)
    return np.float64(np.nan) if c < _COS2_FLOOR else np.sqrt(max(c, 0.0))


_STROKE_ROUNDING = 1e-12
_COS2_FLOOR = 1.0 - (1.0 + _STROKE_ROUNDING) ** 2
_LENGTHS = ("cap_outer_radius", "cap_inner_radius", "outer_wall_radius", "inner_wall_radius", "fold_length")


@dataclass(frozen=True, eq=False)
class SleeveGeometry:
    """Geometry of a linear soft sleeve actuator (Fig. 3 of [1]); a design, or an array of designs.

    Every field is *numeric* (as pvlib's): a number, or an array of numbers that broadcast against
    each other and, in the area functions, the force model and the solvers, against the pressure
    and the extension. Give the design axes first and leave room for the extension axis: fields
    of shape ``(10**6, 1)`` with an extension array of shape ``(50,)`` give a ``(10**6, 50)``
    force grid in one call.

    Parameters
    ----------
    cap_outer_radius : float or array_like
        R1o, outer radius of the annular cap. [mm]
    cap_inner_radius : float or array_like
        R1i, inner radius of the annular cap. [mm]
    outer_wall_radius : float or array_like
        R2i, inner radius of the external (outer) folded wall. [mm]
    inner_wall_radius : float or array_like
        R3i, radius of the internal (inner) folded wall. [mm]
    fold_length : float or array_like
        S, length of one fold wall segment. [mm]
    fold_angle : float or array_like
        θ0, fold angle at rest, from the horizontal. [rad], ``0 <= θ0 < π/2``
    fold_walls : int or array_like of int
        n, number of fold wall segments in series. [-]

    Notes
    -----
    A scalar field is kept as a Python ``float`` (``int`` for `fold_walls`), an array field as a
    read-only float array (int for `fold_walls`). Equality compares the values; a geometry is
    hashable (arrays are hashed by their values), so an :class:`~lssa.model.actuator.Actuator` holding
    it can be a dictionary key.

    Examples
    --------
    >>> g = SleeveGeometry(25.0, 20.0, 25.0, 20.0, 8.0, 0.0, 5)
    >>> g.stroke
    40.0
    >>> SleeveGeometry(25.0, 30.0, 25.0, 20.0, 8.0, 0.0, 5)
    Traceback (most recent call last):
    ...
    lssa.errors.InputError: cap_inner_radius = 30 mm: must be smaller than cap_outer_radius = 25 mm
    >>> designs = SleeveGeometry(25.0, 20.0, 25.0, 20.0, np.array([[7.0], [8.0]]), 0.0, 5)
    >>> designs.shape, designs.stroke.ravel().tolist()
    ((2, 1), [35.0, 40.0])
    >>> designs[1, 0] == g  # the second design, as one SleeveGeometry
    True
    """

    cap_outer_radius: float
    cap_inner_radius: float
    outer_wall_radius: float
    inner_wall_radius: float
    fold_length: float
    fold_angle: float
    fold_walls: int

    def __post_init__(self) -> None:
        values = {}
        for name in _FIELDS:
            value = getattr(self, name)
            values[name] = (
                _scalar(name, value)
                if type(value) in _SCALARS
                else _numeric(name, value, whole=name == "fold_walls")
            )
        v = values
        if all(type(x) in (float, int) for x in v.values()):
            return self._check_scalar(v)
        try:
            np.broadcast_shapes(*(np.shape(x) for x in v.values()))
        except ValueError:
            shapes = ", ".join(f"{k} {np.shape(x)}" for k, x in v.items() if np.ndim(x))
            raise InputError(f"the geometry's arrays do not broadcast together: {shapes}") from None
        for name in ("cap_outer_radius", "outer_wall_radius", "inner_wall_radius", "fold_length"):
            _require(v, name, v[name] > 0, lambda x, n=name: f"{n} = {_mm(x)}: must be positive")
        _require(
            v,
            "cap_inner_radius",
            v["cap_inner_radius"] >= 0,
            lambda x: f"cap_inner_radius = {_mm(x)}: must not be negative",
        )
        _require_pair(
            v,
            "cap_inner_radius",
            "cap_outer_radius",
            v["cap_inner_radius"] < v["cap_outer_radius"],
            lambda a, b: f"cap_inner_radius = {_mm(a)}: must be smaller than cap_outer_radius = {_mm(b)}",
        )
        _require_pair(
            v,
            "inner_wall_radius",
            "outer_wall_radius",
            v["inner_wall_radius"] < v["outer_wall_radius"],
            lambda a, b: (
                f"inner_wall_radius = {_mm(a)}: must be smaller than outer_wall_radius = {_mm(b)} "
                "(the internal wall lies inside the external one)"
            ),
        )
        theta = v["fold_angle"]
        _require(
            v,
            "fold_angle",
            (theta >= 0.0) & (theta < math.pi / 2),
            lambda x: f"fold_angle = {math.degrees(x):.6g} deg: must be in [0, 90) deg",
        )
        _require(
            v,
            "fold_walls",
            v["fold_walls"] >= 1,
            lambda x: f"fold_walls = {x!r}: must be a whole number >= 1",
        )
        for name, value in v.items():
            object.__setattr__(self, name, value)

    def _check_scalar(self, v) -> None:
        """The checks of __post_init__ for one design, with plain comparisons (fast)."""
        for name in ("cap_outer_radius", "outer_wall_radius", "inner_wall_radius", "fold_length"):
            if not v[name] > 0:
                raise InputError(f"{name} = {_mm(v[name])}: must be positive")
        if v["cap_inner_radius"] < 0:
            raise InputError(f"cap_inner_radius = {_mm(v['cap_inner_radius'])}: must not be negative")
        if not v["cap_inner_radius"] < v["cap_outer_radius"]:
            raise InputError(
                f"cap_inner_radius = {_mm(v['cap_inner_radius'])}: must be smaller than "
                f"cap_outer_radius = {_mm(v['cap_outer_radius'])}"
            )
        if not v["inner_wall_radius"] < v["outer_wall_radius"]:
            raise InputError(
                f"inner_wall_radius = {_mm(v['inner_wall_radius'])}: must be smaller than "
                f"outer_wall_radius = {_mm(v['outer_wall_radius'])} (the internal wall lies inside the external one)"
            )
        if not 0.0 <= v["fold_angle"] < math.pi / 2:
            raise InputError(f"fold_angle = {math.degrees(v['fold_angle']):.6g} deg: must be in [0, 90) deg")
        if v["fold_walls"] < 1:
            raise InputError(f"fold_walls = {v['fold_walls']!r}: must be a whole number >= 1")
        for name, value in v.items():
            object.__setattr__(self, name, value)

    # -- designs as arrays ------------------------------------------------------------------------

    @property
    def shape(self) -> tuple[int, ...]:
        """The broadcast shape of the fields: ``()`` for one design."""
        return np.broadcast_shapes(*(np.shape(getattr(self, f.name)) for f in fields(self)))

    @property
    def size(self) -> int:
        """Number of designs (1 for one design)."""
        return math.prod(self.shape)

    def __getitem__(self, index) -> "SleeveGeometry":
        """The design(s) at `index` of the broadcast design array."""
        shape = self.shape
        if not shape:
            raise TypeError("a single SleeveGeometry cannot be indexed")
        return SleeveGeometry(
            **{f.name: _item(np.broadcast_to(getattr(self, f.name), shape)[index]) for f in fields(self)}
        )

    def expand_dims(self, axis: int = -1) -> "SleeveGeometry":
        """The same designs with a new axis on every field (e.g. to broadcast against a grid)."""
        return SleeveGeometry(**{f.name: np.expand_dims(getattr(self, f.name), axis) for f in fields(self)})

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SleeveGeometry):
            return NotImplemented
        return all(np.array_equal(getattr(self, f.name), getattr(other, f.name)) for f in fields(self))

    def __hash__(self) -> int:
        return hash(tuple(_hashable(getattr(self, f.name)) for f in fields(self)))

    # -- derived values ---------------------------------------------------------------------------

    @property
    def stroke(self):
        """Geometric stroke ``n S (1 - sin θ0)``. [mm] (a float for one design, else an array)"""
        return _item(stroke(self.fold_angle, self.fold_length, self.fold_walls))

    @property
    def inner_fold_reach(self):
        """Radius the internal wall's folds reach at rest, ``R3i + S cos θ0``; past ``R2i`` the two
        walls nest. [mm] (a float for one design, else an array)"""
        return _item(
            np.asarray(self.inner_wall_radius) + np.asarray(self.fold_length) * np.cos(self.fold_angle)
        )

    def fold_angle_at(self, extension: ArrayLike) -> np.ndarray:
        """Fold angle θ(y) at `extension` [mm], NaN outside the stroke. [rad]"""
        return fold_angle_at(extension, self.fold_angle, self.fold_length, self.fold_walls)

    def fold_cosine(self, extension: ArrayLike) -> np.ndarray:
        """cos θ(y) at `extension` [mm], NaN outside the stroke (:func:`fold_cosine`). [-]"""
        return fold_cosine(extension, self.fold_angle, self.fold_length, self.fold_walls)


_SCALARS = (int, float, np.float64, np.int64, np.float32, np.int32)


def _scalar(name: str, value):
    """A plain number field (the common case), checked as _numeric does."""
    if not math.isfinite(value):
        raise InputError(f"{name} = {float(value)}: must be finite")
    if name == "fold_walls":
        if value != int(value):
            raise InputError(f"fold_walls = {value!r}: must be a whole number >= 1")
        return int(value)
    return float(value)


def _numeric(name: str, value, *, whole: bool):
    """A field as float/int (scalar) or a read-only float/int array; InputError naming the field."""
    if isinstance(value, bool) or isinstance(value, str):
        raise InputError(f"{name} = {value!r}: must be a number")
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r}: must be a number") from None
    raw = np.asarray(value)
    if (
        raw.dtype.kind in "USVmM"  # text read as numbers ('8' -> 8.0), bytes, records, dates
        or (raw.dtype.kind == "O" and not all(_real(x) for x in raw.flat))  # None would read as NaN
        or (np.ndim(value) == 0 and not isinstance(value, (int, float, np.integer, np.floating)))
    ):
        raise InputError(f"{name} = {value!r}: must be a number")
    if raw.dtype == bool:
        raise InputError(f"{name} = {value!r}: must be a number, not a boolean")
    bad = ~np.isfinite(array)
    if bad.any():
        raise InputError(f"{name} = {_item(array[bad].flat[0])}: must be finite")  # the first bad one
    if whole:
        fractional = array != np.round(array)
        if fractional.any():
            raise InputError(f"{name} = {_item(array[fractional].flat[0])!r}: must be a whole number >= 1")
        array = array.astype(np.int64)
    if array.ndim == 0:
        return int(array) if whole else float(array)
    array.setflags(write=False)
    return array


def _real(x) -> bool:
    """True for a real number that is not a boolean (an element of an object array)."""
    return isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_))


def _first(mask: np.ndarray, *arrays):
    """The values of `arrays` at the first place where `mask` is False.

    `mask` is computed from `arrays`, so it has their broadcast shape.
    """
    shape = np.shape(mask)
    index = np.unravel_index(int(np.argmin(mask)), shape)
    return [_item(np.broadcast_to(a, shape)[index]) for a in arrays]


def _require(values, name, ok, message) -> None:
    if not np.all(ok):
        (x,) = _first(ok, values[name])
        raise InputError(message(x))


def _require_pair(values, a, b, ok, message) -> None:
    if not np.all(ok):
        raise InputError(message(*_first(ok, values[a], values[b])))


def _item(x):
    """A 0-d array or numpy scalar as a Python number; arrays as they are."""
    if np.ndim(x) == 0:
        x = np.asarray(x)
        return int(x) if np.issubdtype(x.dtype, np.integer) else float(x)
    return x


def _hashable(x):
    """Shape and bytes of a field; + 0 makes -0.0 into 0.0, which compares equal to it."""
    return (np.shape(x), (np.asarray(x) + 0).tobytes())


def _mm(value: float) -> str:
    return f"{value:.6g} mm"


_FIELDS = tuple(f.name for f in fields(SleeveGeometry))
