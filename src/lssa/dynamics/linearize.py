"""A linear model of valve, chamber and cap about an operating point, for control design.

States ``x = [p - p*, y - y*, v]`` (gauge pressure [MPa], extension [mm], velocity [mm/s]),
input ``u - u*`` (the valve's opening, 0-1 for a proportional valve; for on/off valves the
opening of the side that is open at the operating point), outputs ``[y - y*, p - p*]``:

    dx/dt = A x + B u,   z = C x + D u.

The chamber's air temperature is held at its operating value (the supply's), so the air mass
is not a separate state (and material hysteresis terms are left out, their states at 0): the pressure equation of :mod:`lssa.dynamics.chamber` with
T = T_supply. A and B are central differences of the same right-hand side the simulation
integrates (:class:`lssa.dynamics.simulate._Model`), so the linear model and the nonlinear
simulation agree for small motions (a test checks the poles against a simulated free
oscillation).

With python-control installed (``pip install 'lssa[control]'``), :meth:`LinearModel.to_control`
gives a :class:`control.StateSpace`; without it the arrays are all there is.

>>> import lssa
>>> from lssa.dynamics import System, Valve, Pneumatics, Mechanics, linearize
>>> system = System.from_actuator(lssa.load_actuator("paper"),
...     Pneumatics(0.125, Valve(1.5e7, 0.3), kind="proportional"), Mechanics(1e-3, damping=0.02))
>>> lin = linearize(system, opening=0.7)
>>> lin.stable, lin.A.shape
(True, (3, 3))
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..units import convert
from .inputs import Step
from .simulate import System, _Model
from .valve import GAS_CONSTANT

__all__ = ["LinearModel", "linearize"]


@dataclass(frozen=True)
class LinearModel:
    """A, B, C, D about an operating point, with poles, natural frequencies and damping ratios.

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
        State-space matrices, states [p [MPa], y [mm], v [mm/s]], input u [-], outputs [y, p].
    pressure, extension, opening : float
        The operating point: gauge pressure [MPa], extension [mm], valve opening [-].
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    pressure: float
    extension: float
    opening: float
    states: tuple = ("pressure [MPa]", "extension [mm]", "velocity [mm/s]")
    outputs: tuple = ("extension [mm]", "pressure [MPa]")

    @property
    def poles(self) -> np.ndarray:
        """Eigenvalues of A, sorted by real part. [1/s]"""
        ev = np.linalg.eigvals(self.A)
        return ev[np.argsort(ev.real)]

    @property
    def stable(self) -> bool:
        """All poles in the open left half-plane (a pole at 0 counts as not stable)."""
        return bool(np.all(self.poles.real < 0))

    @property
    def natural_frequencies(self) -> np.ndarray:
        """``|λ|`` of each pole, as a frequency. [Hz]"""
        return np.abs(self.poles) / (2 * math.pi)

    @property
    def damping_ratios(self) -> np.ndarray:
        """ζ = -Re λ / ``|λ|`` of each pole. [-]"""
        p = self.poles
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(np.abs(p) > 0, -p.real / np.abs(p), np.nan)

    def oscillatory(self) -> tuple[float, float]:
        """(natural frequency [Hz], damping ratio [-]) of the complex pole pair (NaN if none)."""
        p = self.poles
        pair = p[np.abs(p.imag) > 1e-9 * np.maximum(np.abs(p), 1.0)]
        if not len(pair):
            return math.nan, math.nan
        lam = pair[np.argmax(pair.imag)]
        return float(abs(lam) / (2 * math.pi)), float(-lam.real / abs(lam))

    def to_control(self):
        """The model as a :class:`control.StateSpace` (needs python-control: ``lssa[control]``)."""
        try:
            import control
        except ImportError:
            raise InputError(
                "the python-control system needs the control package: pip install 'lssa[control]'"
            ) from None
        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            inputs=["opening"],
            outputs=["extension", "pressure"],
            states=["pressure", "extension", "velocity"],
        )

    def summary(self) -> str:
        """Poles, natural frequency and damping ratio, one line each."""
        f, z = self.oscillatory()
        lines = [
            f"operating point: {convert(self.pressure, 'pressure', 'kPa'):.4g} kPa, {self.extension:.4g} mm, opening {self.opening:.3g}",
            "poles [1/s]: "
            + ", ".join(
                f"{p.real:.4g}{p.imag:+.4g}j" if abs(p.imag) > 0 else f"{p.real:.4g}" for p in self.poles
            ),
            f"natural frequency {f:.4g} Hz, damping ratio {z:.3g}"
            if math.isfinite(f)
            else "no oscillatory pole pair",
            "stable" if self.stable else "NOT asymptotically stable (a pole at or right of 0)",
        ]
        return "\n".join(lines)

    def to_frame(self):
        """Poles with frequency and damping ratio."""
        import pandas as pd

        p = self.poles
        return pd.DataFrame(
            {
                "real [1/s]": p.real,
                "imag [1/s]": p.imag,
                "frequency [Hz]": self.natural_frequencies,
                "damping ratio [-]": self.damping_ratios,
            }
        )

    def plot(self, ax=None):
        """The poles in the complex plane. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(5, 4))
        p = self.poles
        ax.plot(p.real, p.imag, "x", ms=8)
        ax.axvline(0, color="0.6", lw=0.8)
        ax.set_xlabel("Re λ [1/s]")
        ax.set_ylabel("Im λ [1/s]")
        return ax


def _reduced_rhs(model: _Model, opening: float):
    """f(x, u) of the 3-state model (T = T_supply), x = [p_abs, y, v]; u is the command of a
    proportional valve (on/off valves: the command stays at `opening`)."""
    proportional = model.kind == "proportional"

    def f(x, u):
        p, y, v = x
        command = u if proportional else opening
        model.command = Step(-1.0, command, command)
        mair = p * (model.v_dead + model.vol(y)) / (GAS_CONSTANT * model.ts)
        d = model.rhs(0.0, [p, mair, y, v, 0.0, 0.0, 0.0] + [0.0] * (model.size - 7))
        return np.array([d[0], v, d[3]])

    return f


def linearize(
    system: System, *, opening: float = 1.0, pressure: float | None = None, extension: float | None = None
) -> LinearModel:
    """The linear model of `system` about a steady operating point.

    Parameters
    ----------
    system : System
    opening : float
        The valve command held at the operating point: for a proportional valve the opening
        u* (0-1, the input is its perturbation); for a 3/2 valve 1 (filled) or 0 (exhausted); for
        a 5/3 valve 1, 0 (sealed) or -1. [-]
    pressure : float, optional
        Gauge pressure of the operating point [MPa]; by default where the flows balance at
        `opening` (the supply pressure for an on/off valve that is open to the supply). For a
        sealed 5/3 valve it must be given.
    extension : float, optional
        By default the static equilibrium of the cap at that pressure and the load. [mm]

    Returns
    -------
    LinearModel
    """
    from scipy.optimize import brentq

    model = _Model(system, Step(-1.0, opening, opening))
    pn = system.pneumatics
    pa, ps = pn.atmosphere, pn.supply_absolute
    lo, hi = model.lower, model.upper
    kind = pn.kind
    if kind == "proportional" and not 0.0 <= opening <= 1.0:
        raise InputError(f"linearize: opening {opening:g} of a proportional valve must be in [0, 1]")

    def net_flow(p):
        qs, qe = model.flows(0.0, p, pn.supply_temperature)
        return qs - qe

    if pressure is None:
        if kind == "5/3" and -0.5 < opening < 0.5:
            raise InputError(
                "linearize: a sealed 5/3 valve has no steady pressure of its own; give pressure="
            )
        if abs(net_flow(pa)) == 0.0 and abs(net_flow(ps)) == 0.0:
            raise InputError("linearize: no flow at this opening; give pressure=")
        if net_flow(ps) >= 0:
            p_abs = ps
        elif net_flow(pa) <= 0:
            p_abs = pa
        else:
            p_abs = brentq(net_flow, pa, ps, xtol=1e-14)
    else:
        p_abs = pa + pressure
    pg = p_abs - pa
    if extension is None:
        g = lambda y: model.force(pg, y) - model.load(0.0, y)  # noqa: E731
        if g(lo) <= 0 or g(hi) >= 0:
            raise InputError(
                f"linearize: at {convert(pg, 'pressure', 'kPa'):.4g} kPa the cap rests on an end stop (net force {g(lo):.4g} N at {lo:g} mm, "
                f"{g(hi):.4g} N at {hi:g} mm); a linear model about a stop is not meaningful"
            )
        y0 = brentq(g, lo, hi, xtol=1e-12)
    else:
        y0 = extension
    f = _reduced_rhs(model, opening)
    x0 = np.array([p_abs, y0, 0.0])
    u0 = opening
    steps = np.array([1e-7 * max(p_abs, 1e-3), 1e-6 * max(abs(y0), 1.0), 1e-4])
    A = np.empty((3, 3))
    for j in range(3):
        e = np.zeros(3)
        e[j] = steps[j]
        A[:, j] = (f(x0 + e, u0) - f(x0 - e, u0)) / (2 * steps[j])
    B = np.zeros((3, 1))
    if kind == "proportional":
        h = 1e-6
        B[:, 0] = (f(x0, min(u0 + h, 1.0)) - f(x0, max(u0 - h, 0.0))) / (min(u0 + h, 1.0) - max(u0 - h, 0.0))
    else:
        # on/off: the input scales the conductance of the open side; d/du of (opening · q) at u* is q
        qs, qe = model.flows(0.0, p_abs, pn.supply_temperature)
        vol = model.v_dead + model.vol(y0)
        nc, nd, _ = pn.indices
        if qs != 0.0:
            B[0, 0] = GAS_CONSTANT * nc * pn.supply_temperature * qs / vol
        elif qe != 0.0:
            B[0, 0] = -GAS_CONSTANT * nd * pn.supply_temperature * qe / vol
    C = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
    D = np.zeros((2, 1))
    return LinearModel(A, B, C, D, float(pg), float(y0), float(opening))
