"""What a user asks of the force model (Eq. 14): blocked force, extension limit, the pressure
for a force, and the equilibrium under an external axial load.

All are vectorised over pressure, load and designs (a :class:`~lssa.model.geometry.SleeveGeometry`
whose fields are arrays): the result has the broadcast shape of the three. Roots are found by
bracketing: the extension range ``[0, stroke]`` of each design is sampled, the first sign change of
``Fy(P, y) - W`` is bracketed and refined with :func:`lssa.model.roots.find_root` (the call, result and status codes of
scipy's elementwise ``find_root``, in numpy alone so that a command starts without scipy), whose
status is kept. Where there is no root in range the result says why
(:attr:`Equilibrium.limited_by`) instead of failing silently.

Every result here carries ``success`` (bool array), ``status`` (int array, scipy's codes: 0
converged or exact, negative a failure) and ``message`` (one line), like scipy's
``OptimizeResult``; a value whose solve failed is NaN, never quoted as a result. Each has
``.to_frame()`` and ``.plot(ax=None)``, which returns the Axes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from .force import cap_area, net_force, pressure_area
from .geometry import SleeveGeometry, fold_cosine
from .limits import check_pressure

if TYPE_CHECKING:  # pragma: no cover
    from .actuator import Actuator

__all__ = [
    "SolverResult",
    "BlockedForce",
    "blocked_force",
    "Equilibrium",
    "equilibrium_extension",
    "extension_limit",
    "PressureForForce",
    "pressure_for_force",
]

#: Why an equilibrium is where it is.
BALANCE, REST, STROKE, FAILED = "balance", "rest", "stroke", "failed"

#: Status codes (scipy.optimize.elementwise.find_root's, plus the exact solves').
_STATUS_TEXT = {
    -1: "the initial bracket was invalid",
    -2: "the maximum number of iterations was reached",
    -3: "a non-finite value was encountered",
    -4: "stopped by a callback",
}

#: Elements of the sampled residual evaluated at once (bounds the memory of a large design array).
_CHUNK = 1 << 22


def _message(status: np.ndarray, what: str) -> str:
    bad = status != 0
    if not bad.any():
        return f"{what}: all {status.size} converged" if status.size != 1 else f"{what}: converged"
    codes = ", ".join(
        f"{int((status == c).sum())} {_STATUS_TEXT.get(int(c), f'status {int(c)}')}"
        for c in np.unique(status[bad])
    )
    return f"{what}: {int(bad.sum())} of {status.size} did not converge ({codes}); their values are NaN"


@dataclass(frozen=True)
class SolverResult:
    """What every solver result carries (the fields of scipy's ``OptimizeResult`` that apply).

    Attributes
    ----------
    success : numpy.ndarray of bool
        True where the value was found (converged, or exact).
    status : numpy.ndarray of int
        0 where found; scipy's negative codes where not (:mod:`scipy.optimize.elementwise`).
    message : str
        One line: how many converged, and why the others did not.
    """

    success: np.ndarray = field(repr=False, kw_only=True)
    status: np.ndarray = field(repr=False, kw_only=True)
    message: str = field(kw_only=True)

    #: The attribute that is "the answer" (``force`` of a blocked force, ``pressure`` of a pressure
    #: for a force): ``numpy.asarray(result)`` and ``float(result)`` give it, as python-control's
    #: response objects still unpack into the arrays its functions once returned.
    _value: ClassVar[str] = ""

    @property
    def converged(self) -> bool:
        """True when every element succeeded."""
        return bool(np.all(self.success))

    def __array__(self, dtype=None, copy=None):
        if not self._value:
            raise TypeError(f"{type(self).__name__} has no single value; use its attributes")
        return np.asarray(getattr(self, self._value), dtype=dtype)

    def __float__(self) -> float:
        return float(self.__array__())

    def __getitem__(self, index):
        """The result at `index` (of the broadcast shape), of the same class."""
        values = {}
        for f in fields(self):
            value = getattr(self, f.name)
            values[f.name] = (
                value if isinstance(value, str) or np.ndim(value) == 0 else np.asarray(value)[index]
            )
        return type(self)(**values)


@dataclass(frozen=True)
class BlockedForce(SolverResult):
    """Force with the cap held at rest, Fy(P, 0) (Eq. 14).

    Attributes
    ----------
    pressure : numpy.ndarray
        P. [MPa]
    extension : numpy.ndarray
        y = 0, for the same columns as :class:`Equilibrium`. [mm]
    force : numpy.ndarray
        Fy(P, 0). [N]
    success, status, message
        See :class:`SolverResult` (an exact evaluation: status 0 where the force is finite).
    """

    pressure: np.ndarray
    extension: np.ndarray
    force: np.ndarray
    _value = "force"

    def to_frame(self):
        """One row per point, as a pandas DataFrame."""
        import pandas as pd

        from ..units import convert

        p, y, f, ok = np.broadcast_arrays(self.pressure, self.extension, self.force, self.success)
        return pd.DataFrame(
            {
                "pressure [kPa]": convert(np.ravel(p), "pressure", "kPa"),
                "extension [mm]": np.ravel(y),
                "force [N]": np.ravel(f),
                "success": np.ravel(ok),
            }
        )

    def plot(self, ax=None):
        """Blocked force against pressure. Returns the axes."""
        ax = _axes(ax)
        frame = self.to_frame()
        ax.plot(frame["pressure [kPa]"], frame["force [N]"], "o-", label="blocked force (Eq. 14, y = 0)")
        ax.set_xlabel("pressure P [kPa]")
        ax.set_ylabel("blocked force [N]")
        ax.legend()
        return ax


def blocked_force(pressure: ArrayLike, actuator: "Actuator") -> BlockedForce:
    """Force with the cap held at rest, Fy(P, y = 0) (Eq. 14), as a :class:`BlockedForce`.

    Parameters
    ----------
    pressure : array_like
        P. [MPa]
    actuator : Actuator
        One design, or an array of designs (broadcast against `pressure`).

    Examples
    --------
    >>> from lssa import load_actuator
    >>> result = blocked_force(0.125, load_actuator("paper"))
    >>> round(float(result.force), 1), result.converged  # Fig. 5 measured ≈ 112 N at 125 kPa
    (100.1, True)
    """
    p = check_pressure(pressure)
    force = np.asarray(net_force(p, 0.0, actuator.geometry, actuator.stiffness))
    p = np.broadcast_to(p, force.shape)
    ok = np.isfinite(force)
    status = np.where(ok, 0, -3)
    return BlockedForce(
        p, np.zeros(force.shape), force, success=ok, status=status, message=_message(status, "blocked force")
    )


@dataclass(frozen=True)
class Equilibrium(SolverResult):
    """Where the actuator comes to rest: Fy(P, y) = W.

    Attributes
    ----------
    pressure : numpy.ndarray
        P. [MPa]
    load : numpy.ndarray
        W, the external axial load opposing extension. [N]
    extension : numpy.ndarray
        y at equilibrium. [mm]; NaN where the root finder failed.
    limited_by : numpy.ndarray of str
        ``"balance"``: Fy = W inside the stroke; ``"rest"``: Fy(P, 0) <= W, the actuator does not
        move (y = 0, the load or the stiffness holds it); ``"stroke"``: Fy > W over the whole stroke,
        the folds open fully (y = stroke) and the geometry stops it; ``"failed"``: the root finder
        did not converge (see `status`, `message`).
    success, status, message
        See :class:`SolverResult`.
    """

    pressure: np.ndarray
    load: np.ndarray
    extension: np.ndarray
    limited_by: np.ndarray

    def to_frame(self):
        """One row per point, as a pandas DataFrame."""
        import pandas as pd

        from ..units import convert

        p, w, y, why, ok = np.broadcast_arrays(
            self.pressure, self.load, self.extension, self.limited_by, self.success
        )
        return pd.DataFrame(
            {
                "pressure [kPa]": convert(np.ravel(p), "pressure", "kPa"),
                "load [N]": np.ravel(w),
                "extension [mm]": np.ravel(y),
                "limited by": np.ravel(why),
                "success": np.ravel(ok),
            }
        )

    def plot(self, ax=None):
        """Equilibrium extension against pressure, one line per load. Returns the axes."""
        ax = _axes(ax)
        frame = self.to_frame()
        for load, group in frame.groupby("load [N]", sort=True):
            ax.plot(group["pressure [kPa]"], group["extension [mm]"], "o-", label=f"{load:g} N")
        ax.set_xlabel("pressure P [kPa]")
        ax.set_ylabel("equilibrium extension y [mm]")
        ax.legend(title="load")
        return ax


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6, 4))
    return ax


_GEOMETRY = tuple(f.name for f in fields(SleeveGeometry))


def _net_raw(y, p, w, coefficients, r1o, r1i, r2i, r3i, s, theta0, n):
    """Fy(P, y) - W from raw arrays (no validation: inside the root finder)."""
    cos = fold_cosine(y, theta0, s, n)
    return p * (cap_area(r1o, r1i) + 2.0 * np.pi * s * cos * (r2i - r3i)) - np.polyval(coefficients, y) - w


def equilibrium_extension(
    pressure: ArrayLike, load: ArrayLike, actuator: "Actuator", *, samples: int = 257
) -> Equilibrium:
    """Extension at which the net force balances an external axial load, Fy(P, y) = W.

    The actuator starts at rest and extends while Fy > W; it stops at the first root of
    ``Fy(P, y) - W`` in ``[0, stroke]``.

    Parameters
    ----------
    pressure : array_like
        P. [MPa]
    load : array_like
        W, opposing extension (a hung mass m weighs m g). [N]
    actuator : Actuator
        One design, or an array of designs; pressure, load and designs broadcast.
    samples : int
        Points sampled on ``[0, stroke]`` to bracket the first root.

    Returns
    -------
    Equilibrium

    Examples
    --------
    >>> from lssa import load_actuator
    >>> eq = equilibrium_extension([0.05, 0.2], 34.3, load_actuator("paper"))
    >>> eq.limited_by.tolist(), eq.converged
    (['balance', 'balance'], True)
    """
    from ..errors import InputError
    from .roots import find_root  # scipy.optimize.elementwise.find_root's call and result, numpy alone

    g, k = actuator.geometry, actuator.stiffness
    p0, w0 = np.asarray(pressure, dtype=float), np.asarray(load, dtype=float)
    check_pressure(p0)
    for name, values in (("pressure", p0), ("load", w0)):
        if not np.all(np.isfinite(values)):
            raise InputError(
                f"{name} = {values[~np.isfinite(values)].flat[0] if values.ndim else values}: must be a finite number"
            )
    if isinstance(samples, bool) or int(samples) != samples or samples < 2:
        raise InputError(f"samples = {samples!r}: must be a whole number >= 2")
    shape = np.broadcast_shapes(p0.shape, w0.shape, g.shape)
    p = np.broadcast_to(p0, shape).ravel()
    w = np.broadcast_to(w0, shape).ravel()
    geo = [np.broadcast_to(np.asarray(getattr(g, name), dtype=float), shape).ravel() for name in _GEOMETRY]
    stroke = np.broadcast_to(np.asarray(g.stroke, dtype=float), shape).ravel()
    coefficients = np.asarray(k.coefficients)
    t = np.linspace(0.0, 1.0, int(samples))

    size = p.size
    extension = np.empty(size)
    limited_by = np.empty(size, dtype=object)
    status = np.zeros(size, dtype=np.int64)
    step = max(1, _CHUNK // t.size)
    for start in range(0, size, step):
        block = slice(start, min(size, start + step))
        y = stroke[block, None] * t
        columns = [a[block, None] for a in geo]
        residual = _net_raw(y, p[block, None], w[block, None], coefficients, *columns)
        positive = residual > 0.0
        moves = positive[:, 0]
        first = np.argmin(positive, axis=-1)  # the first sample where the residual is no longer positive
        crosses = moves & ~positive.all(axis=-1)
        ext = np.where(moves, stroke[block], 0.0)
        why = np.where(crosses, BALANCE, np.where(moves, STROKE, REST)).astype(object)
        st_ = np.zeros(ext.shape, dtype=np.int64)
        if np.any(crosses):
            rows = np.flatnonzero(crosses)
            lo = y[rows, np.maximum(first[rows] - 1, 0)]
            hi = y[rows, first[rows]]
            args = (p[block][rows], w[block][rows], *(a[block][rows] for a in geo))
            root = find_root(
                lambda x, p_, w_, *g_: _net_raw(x, p_, w_, coefficients, *g_), (lo, hi), args=args
            )
            root_status = np.asarray(root.status, dtype=np.int64)
            ext[rows] = np.where(root_status == 0, root.x, np.nan)
            st_[rows] = root_status
            why[rows[root_status != 0]] = FAILED
        extension[block], limited_by[block], status[block] = ext, why, st_
    limited_by = limited_by.astype(str)
    result = (p, w, extension, limited_by, status)
    p, w, extension, limited_by, status = (a.reshape(shape) for a in result)
    return Equilibrium(
        p,
        w,
        extension,
        limited_by,
        success=status == 0,
        status=status,
        message=_message(status, "equilibrium extension"),
    )


def extension_limit(pressure: ArrayLike, actuator: "Actuator", *, samples: int = 257) -> Equilibrium:
    """Effective extension limit y*(P): where the free actuator's net force falls to zero.

    :func:`equilibrium_extension` with no load; see there. Note that Eq. 10's FK(0) = -0.2246 N
    (the fit's offset) gives Fy(0, 0) = +0.22 N, so even at zero pressure the paper's model moves
    to the root of FK, 0.11 mm ("balance"), and its blocked force at zero pressure is 0.22 N.

    Parameters
    ----------
    pressure : array_like
        P. [MPa]
    actuator : Actuator
        One design, or an array of designs.
    samples : int
        Points sampled on ``[0, stroke]`` to bracket the first root.

    Returns
    -------
    Equilibrium

    Examples
    --------
    >>> from lssa import load_actuator
    >>> limit = extension_limit(0.125, load_actuator("paper"))
    >>> round(float(limit.extension), 1), str(limit.limited_by), limit.converged
    (32.8, 'balance', True)
    """
    return equilibrium_extension(pressure, 0.0, actuator, samples=samples)


@dataclass(frozen=True)
class PressureForForce(SolverResult):
    """Pressure needed for a net force at an extension (Eq. 14 solved for P).

    Attributes
    ----------
    force : numpy.ndarray
        Fy wanted. [N]
    extension : numpy.ndarray
        y. [mm]
    pressure : numpy.ndarray
        P = (Fy + FK(y)) / (A1 + A2 - A3). [MPa]; NaN outside the stroke. A negative value means
        the stiffness alone pushes with that force there (the actuator would have to be pulled
        back): it is kept, with ``success`` True, since it is the exact solution of Eq. 14.
    success, status, message
        See :class:`SolverResult`: status -3 where y lies outside the stroke.
    """

    force: np.ndarray
    extension: np.ndarray
    pressure: np.ndarray
    _value = "pressure"

    def to_frame(self):
        """One row per point, as a pandas DataFrame."""
        import pandas as pd

        from ..units import convert

        f, y, p, ok = np.broadcast_arrays(self.force, self.extension, self.pressure, self.success)
        return pd.DataFrame(
            {
                "force [N]": np.ravel(f),
                "extension [mm]": np.ravel(y),
                "pressure [kPa]": convert(np.ravel(p), "pressure", "kPa"),
                "success": np.ravel(ok),
            }
        )

    def plot(self, ax=None):
        """Pressure needed against extension, one line per force. Returns the axes."""
        ax = _axes(ax)
        frame = self.to_frame()
        for force, group in frame.groupby("force [N]", sort=True):
            ax.plot(group["extension [mm]"], group["pressure [kPa]"], "o-", label=f"{force:g} N")
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("pressure needed P [kPa]")
        ax.legend(title="force")
        return ax


def pressure_for_force(force: ArrayLike, extension: ArrayLike, actuator: "Actuator") -> PressureForForce:
    """Pressure needed for a net force at an extension, P = (Fy + FK(y)) / (A1 + A2 - A3).

    Eq. 14 solved for P (it is linear in P). NaN outside the stroke, with ``success`` False there.

    Parameters
    ----------
    force : array_like
        Fy wanted. [N]
    extension : array_like
        y. [mm]
    actuator : Actuator
        One design, or an array of designs.

    Returns
    -------
    PressureForForce

    Examples
    --------
    >>> from lssa import load_actuator
    >>> from lssa.units import convert
    >>> result = pressure_for_force(160.0, 0.0, load_actuator("paper"))
    >>> round(float(convert(result.pressure, "pressure", "kPa")), 1), result.converged  # Fig. 6: 160 N at 200 kPa
    (200.0, True)
    """
    y = np.asarray(extension, dtype=float)
    f = np.asarray(force, dtype=float)
    p = np.asarray((f + actuator.stiffness.force(y)) / pressure_area(y, actuator.geometry))
    f, y = np.broadcast_to(f, p.shape), np.broadcast_to(y, p.shape)
    ok = np.isfinite(p)
    status = np.where(ok, 0, -3)
    message = _message(status, "pressure for force")
    if not ok.all():
        message += " (the extension lies outside the stroke)"
    return PressureForForce(f, y, p, success=ok, status=status, message=message)
