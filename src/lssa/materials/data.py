"""Stretch-stress data of one load case, as the fits take them (:class:`LoadCaseData`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping

import numpy as np

from ..errors import InputError
from .loadcases import check_loadcase

__all__ = ["LoadCaseData", "as_data"]

_ERRORS = ("relative", "absolute")


@dataclass(frozen=True, eq=False)
class LoadCaseData:
    """Stretch–stress data of one homogeneous load case.

    Parameters
    ----------
    loadcase : {"uniaxial", "equibiaxial", "planar"}
    stretch : array_like
        Stretch :math:`\\lambda` [-], > 0 (below 1 is compression).
    stress : array_like
        Nominal stress, force per undeformed area [MPa]; its sign must be that of
        :math:`\\lambda - 1`.
    weight : float, default 1
        Weight of this data set in the objective (multiplies its squared residuals).
    strain_range : (float, float), optional
        Only points with engineering strain :math:`\\lambda - 1` in this closed range are fitted.
    source : str, optional
        Where the data came from (a file), for error messages.
    lines : sequence of int, optional
        The line of `source` of each point, for error messages.
    """

    loadcase: str
    stretch: np.ndarray
    stress: np.ndarray
    weight: float = 1.0
    strain_range: tuple[float, float] | None = None
    source: str = ""
    lines: tuple[int, ...] | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "loadcase", check_loadcase(self.loadcase, where=self.source or None))
        for name in ("stretch", "stress"):
            try:
                value = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            except (TypeError, ValueError):
                raise InputError(f"{name} must be numbers", where=self._where()) from None
            if value.ndim != 1:
                raise InputError(
                    f"{name} must be one-dimensional, got shape {value.shape}", where=self._where()
                )
            value.setflags(write=False)
            set_(self, name, value)
        if self.stretch.size != self.stress.size:
            raise InputError(
                f"{self.stretch.size} stretches but {self.stress.size} stresses", where=self._where()
            )
        if self.stretch.size == 0:
            raise InputError("no data points", where=self._where())
        if not (np.isfinite(self.weight) and self.weight > 0):
            raise InputError(f"weight must be a positive number, got {self.weight!r}", where=self._where())
        if self.lines is not None:
            set_(self, "lines", tuple(int(x) for x in self.lines))
        for name in ("stretch", "stress"):
            bad = np.flatnonzero(~np.isfinite(getattr(self, name)))
            if bad.size:
                raise InputError(
                    f"{name} is {getattr(self, name)[bad[0]]} (not a number)", where=self._where(bad[0])
                )
        bad = np.flatnonzero(self.stretch <= 0)
        if bad.size:
            raise InputError(f"stretch must be > 0, got {self.stretch[bad[0]]:g}", where=self._where(bad[0]))
        bad = np.flatnonzero((self.stretch - 1.0) * self.stress < 0)
        if bad.size:
            i = bad[0]
            kind = "tension" if self.stretch[i] > 1 else "compression"
            raise InputError(
                f"stress {self.stress[i]:g} MPa at stretch {self.stretch[i]:g} has the wrong sign for "
                f"{self.loadcase} {kind}",
                where=self._where(i),
            )
        if self.strain_range is not None:
            lo, hi = _check_range(self.strain_range, self._where())
            set_(self, "strain_range", (lo, hi))

    def _where(self, i: int | None = None) -> str:
        src = self.source or f"{getattr(self, 'loadcase', '?')} data"
        if i is None:
            return src
        if self.lines is not None and i < len(self.lines):
            return f"{src}, line {self.lines[i]}"
        return f"{src}, point {i + 1}"

    def mask(self, strain_range=None) -> np.ndarray:
        """Points inside the strain range (this data set's, else `strain_range`)."""
        rng = self.strain_range if self.strain_range is not None else strain_range
        if rng is None:
            return np.ones(self.stretch.size, bool)
        eps = self.stretch - 1.0
        return (eps >= rng[0] - 1e-12) & (eps <= rng[1] + 1e-12)


def _check_range(rng, where) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in rng)
    except (TypeError, ValueError):
        raise InputError(f"strain range must be two numbers (low, high), got {rng!r}", where=where) from None
    if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi and lo > -1):
        raise InputError(f"strain range must be low < high with low > -1, got {lo:g}:{hi:g}", where=where)
    return lo, hi


def as_data(data) -> tuple[LoadCaseData, ...]:
    """Data sets from a :class:`LoadCaseData`, a sequence of them, or ``{loadcase: (stretch, stress)}``.

    Parameters
    ----------
    data : LoadCaseData, sequence of LoadCaseData, or dict
        A dict maps a load case to ``(stretch [-], nominal stress [MPa])``.
    """
    if isinstance(data, LoadCaseData):
        return (data,)
    if isinstance(data, Mapping):
        return tuple(v if isinstance(v, LoadCaseData) else _from_pair(lc, v) for lc, v in data.items())
    if isinstance(data, Iterable):
        out = tuple(data)
        if out and all(isinstance(d, LoadCaseData) for d in out):
            return out
    raise InputError("data must be LoadCaseData, a list of them, or {loadcase: (stretch, stress)}")


def _from_pair(loadcase, value) -> LoadCaseData:
    """The data set of ``{loadcase: (stretch, stress)}``: the first two rows of `value` (a stretch
    and a stress of different lengths are LoadCaseData's to report)."""
    try:
        stretch, stress = list(value)[:2]
    except (TypeError, ValueError):
        raise InputError("data must be a pair (stretch, stress)", where=f"{loadcase} data") from None
    return LoadCaseData(loadcase, stretch, stress)


def _fit_mask(d: LoadCaseData, strain_range) -> np.ndarray:
    rng = strain_range.get(d.loadcase) if isinstance(strain_range, Mapping) else strain_range
    return d.mask(rng)
