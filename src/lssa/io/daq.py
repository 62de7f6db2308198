"""Actuator logs (a DAQ or LabVIEW time series) to test points: the steady plateaus, averaged.

A prescribed-extension test (§3.1) holds the pressure and the extension while the force settles;
a static-load test (§3.2) holds the pressure with a load hung. In a log of pressure, extension and
force against time such a hold is a *plateau*: every held signal stays within its tolerance of its
mean for at least ``min_duration``. Each plateau becomes one point, the mean of each signal, with
its standard deviation as the point's uncertainty.

The tolerance of a signal is, unless given, four times its noise, estimated from the median
absolute difference of successive samples (robust to the steps between plateaus: for white noise
of standard deviation s the successive differences have standard deviation s √2, and the median
absolute deviation of a normal variable is 0.6745 of its standard deviation), and no less than a
floor (0.5 kPa, 0.05 mm) so that a noise-free log still has a tolerance.

>>> import numpy as np
>>> t = np.arange(0.0, 30.0, 0.1)
>>> y = np.where(t < 10, 0.0, np.where(t < 12, (t - 10) * 5.0, 10.0))    # hold, ramp, hold [mm]
>>> p = np.full_like(t, 0.125)
>>> found = find_plateaus(t, {"pressure": p, "extension": y}, min_duration=2.0)
>>> [(round(f.start, 1), round(f.end, 1), round(f.mean["extension"], 3)) for f in found]
[(0.0, 10.0, 0.0), (12.0, 29.9, 10.0)]
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError

__all__ = ["Plateau", "find_plateaus", "noise", "FLOORS"]

#: The smallest tolerance of each signal, in the unit system: 0.5 kPa, 0.05 mm, 0.05 N.
FLOORS: dict[str, float] = {"pressure": 0.0005, "extension": 0.05, "force": 0.05, "load": 0.05}


@dataclass(frozen=True)
class Plateau:
    """One steady hold of a log.

    Attributes
    ----------
    start, end : float
        Its first and last sample's time. [s]
    first, last : int
        Their indices in the log (``last`` included).
    mean, std : dict
        Each signal's mean and standard deviation over the plateau (unit system).
    """

    start: float
    end: float
    first: int
    last: int
    mean: dict = field(default_factory=dict)
    std: dict = field(default_factory=dict)

    @property
    def samples(self) -> int:
        """Number of samples averaged."""
        return self.last - self.first + 1

    @property
    def duration(self) -> float:
        """end - start. [s]"""
        return self.end - self.start


def noise(values: np.ndarray) -> float:
    """Robust estimate of a signal's white-noise standard deviation (see the module's note)."""
    diff = np.diff(np.asarray(values, float))
    if diff.size == 0:
        return 0.0
    return float(np.median(np.abs(diff - np.median(diff))) / 0.6745 / np.sqrt(2.0))


def find_plateaus(
    time,
    held: Mapping[str, np.ndarray],
    *,
    averaged: Mapping[str, np.ndarray] | None = None,
    tolerance: Mapping[str, float] | None = None,
    min_duration: float = 1.0,
    min_samples: int = 3,
) -> list[Plateau]:
    """The plateaus of a log: stretches where every `held` signal stays within its tolerance.

    Parameters
    ----------
    time : array_like
        Sample times, increasing. [s]
    held : mapping
        Signals that must be steady (pressure, extension), unit system.
    averaged : mapping, optional
        Further signals averaged over each plateau (force, load).
    tolerance : mapping, optional
        Signal -> half-width of the band it must stay in (default: 4 × its noise, at least
        :data:`FLOORS`).
    min_duration : float
        Shortest plateau. [s]
    min_samples : int
        Fewest samples in a plateau.

    Returns
    -------
    list of Plateau
    """
    t = np.asarray(time, float)
    signals = {k: np.asarray(v, float) for k, v in held.items()}
    others = {k: np.asarray(v, float) for k, v in (averaged or {}).items()}
    tol = {}
    for k, v in signals.items():
        given = (tolerance or {}).get(k)
        tol[k] = float(given) if given is not None else max(4.0 * noise(v), FLOORS.get(k, 0.0))
    n = t.size
    columns = [signals[k].tolist() for k in signals]
    widths = [2.0 * tol[k] for k in signals]
    found: list[tuple[int, int]] = []
    i = 0
    while i < n:
        lo = [c[i] for c in columns]
        hi = list(lo)
        j = i + 1
        while j < n:
            ok = True
            for s, c in enumerate(columns):
                v = c[j]
                a = lo[s] if v > lo[s] else v
                b = hi[s] if v < hi[s] else v
                if b - a > widths[s]:
                    ok = False
                    break
                lo[s], hi[s] = a, b
            if not ok:
                break
            j += 1
        if t[j - 1] - t[i] >= min_duration and j - i >= min_samples:
            found.append((i, j - 1))
            i = j
        else:
            i += 1
    # a slow drift splits one hold in two: join neighbours whose means agree within the tolerance
    merged: list[tuple[int, int]] = []
    for a, b in found:
        if merged and a == merged[-1][1] + 1:
            pa, pb = merged[-1]
            if all(
                abs(signals[k][pa : pb + 1].mean() - signals[k][a : b + 1].mean()) <= tol[k] for k in signals
            ):
                merged[-1] = (pa, b)
                continue
        merged.append((a, b))
    out = []
    for a, b in merged:
        everything = {**signals, **others}
        out.append(
            Plateau(
                float(t[a]),
                float(t[b]),
                a,
                b,
                {k: float(v[a : b + 1].mean()) for k, v in everything.items()},
                {k: float(v[a : b + 1].std(ddof=1)) if b > a else 0.0 for k, v in everything.items()},
            )
        )
    return out


def check_time(time: np.ndarray, where: str, lines=None) -> None:
    """A log's time runs forward."""
    bad = np.flatnonzero(np.diff(time) <= 0)
    if bad.size:
        i = int(bad[0]) + 1
        at = f"line {lines[i]}" if lines is not None else f"sample {i + 1}"
        raise InputError(
            f"{at}: time {time[i]:g} s does not follow {time[i - 1]:g} s; a log's time must increase",
            where=where,
        )
