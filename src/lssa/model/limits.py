"""Plausible magnitudes of the model's inputs: one check that the Python API and the CLI share.

The model is for inflation of a soft sleeve by gauge pressure, in MPa (DESIGN.md's unit system).
A negative gauge pressure is refused (the command line has always refused it). A pressure above
:data:`MAX_PRESSURE`, 10 MPa (100 bar), is refused too: no soft pneumatic actuator runs there
(the paper's tests stop at 200 kPa, and a 0.5 mm TPU wall bursts long before), and such a number is
almost always kPa given where MPa is meant (``paper.blocked_force(125)`` for 125 kPa gave 111 767 N).
Between :data:`TESTED_PRESSURE` and :data:`MAX_PRESSURE` the model still answers; the command line
warns there that the paper's tests do not cover it.

>>> check_pressure([0.0, 0.125])
array([0.   , 0.125])
>>> check_pressure(125)
Traceback (most recent call last):
...
lssa.errors.InputError: pressure: 125 MPa is above 10 MPa (100 bar), beyond any soft pneumatic actuator: pressures are in MPa here (125 kPa is 0.125 MPa)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError

__all__ = ["TESTED_PRESSURE", "MAX_PRESSURE", "NEGATIVE_PRESSURE", "check_pressure", "untested_pressure"]

#: The highest pressure of the paper's tests [MPa]: its Fig. 6 ramps to 200 kPa (§3.2), Fig. 5 is
#: at 125 kPa. Beyond it the model has not been compared with any measurement.
TESTED_PRESSURE = 0.2
#: The highest pressure the model accepts [MPa] (100 bar).
MAX_PRESSURE = 10.0
#: Why a negative pressure is refused.
NEGATIVE_PRESSURE = "a gauge pressure must not be negative (the model is for inflation)"


def check_pressure(pressure: ArrayLike, *, where: str = "pressure") -> np.ndarray:
    """`pressure` as a float array, refused when negative or above :data:`MAX_PRESSURE`. [MPa]

    NaN passes (a masked point); so do values between :data:`TESTED_PRESSURE` and
    :data:`MAX_PRESSURE` (see :func:`untested_pressure`).

    Parameters
    ----------
    pressure : array_like
        Gauge pressure P. [MPa]
    where : str
        What the value is, for the message (an argument's or an option's name).

    Returns
    -------
    numpy.ndarray
        The pressure, unchanged. [MPa]

    Raises
    ------
    InputError
        One line naming `where` and the value.
    """
    p = np.asarray(pressure, dtype=float)
    finite = p[np.isfinite(p)]
    if finite.size and finite.min() < 0.0:
        raise InputError(f"{finite.min():.6g} MPa: {NEGATIVE_PRESSURE}", where=where)
    if finite.size and finite.max() > MAX_PRESSURE:
        top = float(finite.max())
        raise InputError(
            f"{top:.6g} MPa is above {MAX_PRESSURE:g} MPa (100 bar), beyond any soft pneumatic actuator: "
            f"pressures are in MPa here ({top:.6g} kPa is {top / 1000.0:.6g} MPa)",
            where=where,
        )
    return p


def untested_pressure(pressure: ArrayLike) -> float | None:
    """The largest finite pressure above :data:`TESTED_PRESSURE`, or None when all are within it. [MPa]

    >>> untested_pressure([0.1, 0.125]), untested_pressure([0.1, 0.3])
    (None, 0.3)
    """
    p = np.asarray(pressure, dtype=float)
    finite = p[np.isfinite(p)]
    if finite.size and finite.max() > TESTED_PRESSURE * (1 + 1e-9):
        return float(finite.max())
    return None
