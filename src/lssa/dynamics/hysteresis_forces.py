"""Hysteresis of the sleeve's material as force terms on the cap, for :func:`lssa.dynamics.simulate`.

The quasi-static force model (Eq. 14) is elastic: loading and unloading follow one curve. A fitted
hysteresis model (:mod:`lssa.dynamics.hysteresis`) adds what the material dissipates:

- :class:`BoucWenForce`: the hysteretic part ``h z`` of a Bouc–Wen fit (its elastic slope ``k``
  is the sleeve's own stiffness, FK), with ``dz/dt = ẏ (1 - (β sgn(ẏ z) + γ) |z|)``;
- :class:`PronyForce`: the overstress ``Σ q_i`` of a Prony series on the stiffness force,
  ``dq_i/dt = g_i K(y) ẏ - q_i / τ_i`` (K = dFK/dy, Eq. 12).

Each adds its states to the ODE and a force against extension on the cap.

>>> BoucWenForce(3.0, 0.15, 0.05).force([0.5], 10.0, 1.0)
1.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

__all__ = ["BoucWenForce", "PronyForce", "from_fit", "from_toml"]


@dataclass(frozen=True)
class BoucWenForce:
    """Bouc–Wen (n = 1) hysteretic force ``h z`` against extension.

    Parameters
    ----------
    h : float
        Weight of z. [N/mm]
    beta, gamma : float
        Loop shape, β + γ > 0. [1/mm]
    """

    h: float
    beta: float
    gamma: float

    def __post_init__(self):
        if not self.beta + self.gamma > 0 or self.h < 0:
            raise InputError(
                f"Bouc-Wen force: need h >= 0 and beta + gamma > 0, got h = {self.h:g}, beta = {self.beta:g}, gamma = {self.gamma:g}"
            )

    @property
    def size(self) -> int:
        """Number of states."""
        return 1

    def initial(self) -> list[float]:
        """States at rest: z = 0. [mm]"""
        return [0.0]

    def force(self, states, y: float, v: float) -> float:
        """The force against extension, h z. [N]"""
        return self.h * states[0]

    def rates(self, states, y: float, v: float, stiffness: float) -> list[float]:
        """dz/dt. [mm/s]"""
        z = states[0]
        s = 1.0 if v * z > 0 else -1.0 if v * z < 0 else 0.0
        return [v * (1.0 - (self.beta * s + self.gamma) * abs(z))]


@dataclass(frozen=True)
class PronyForce:
    """Prony-series overstress ``Σ q_i`` on the stiffness force, against extension.

    Parameters
    ----------
    g : tuple of float
        Relative moduli g_i. [-]
    tau : tuple of float
        Relaxation times τ_i > 0. [s]
    """

    g: tuple
    tau: tuple

    def __post_init__(self):
        g, tau = tuple(float(a) for a in self.g), tuple(float(a) for a in self.tau)
        if len(g) != len(tau) or not g:
            raise InputError("Prony force: g and tau must be equal-length, non-empty")
        if any(not (t > 0 and math.isfinite(t)) for t in tau):
            raise InputError(f"Prony force: relaxation times {tau} s must be positive")
        object.__setattr__(self, "g", g)
        object.__setattr__(self, "tau", tau)

    @property
    def size(self) -> int:
        """Number of states."""
        return len(self.g)

    def initial(self) -> list[float]:
        """States at rest: q_i = 0. [N]"""
        return [0.0] * len(self.g)

    def force(self, states, y: float, v: float) -> float:
        """Σ q_i. [N]"""
        return float(sum(states))

    def rates(self, states, y: float, v: float, stiffness: float) -> list[float]:
        """dq_i/dt = g_i K(y) ẏ - q_i/τ_i. [N/s]"""
        rate = stiffness * v
        return [gi * rate - qi / ti for gi, qi, ti in zip(self.g, states, self.tau)]


def from_fit(fit) -> BoucWenForce | PronyForce:
    """The force term of a :class:`~lssa.dynamics.hysteresis.HysteresisFit` (Bouc–Wen or Prony,
    fitted with extension as input and force as output)."""
    if not fit.success:
        raise InputError(f"the {fit.model} fit did not converge ({fit.message}); not used in a simulation")
    p = fit.parameters
    if fit.model == "bouc_wen":
        return BoucWenForce(p["h"], p["beta"], p["gamma"])
    if fit.model == "prony":
        return PronyForce(tuple(p["g"]), tuple(p["tau"]))
    raise InputError(f"a {fit.model} fit is not a force term for the simulation (use bouc_wen or prony)")


def from_toml(data: dict, *, where: str = "fit") -> BoucWenForce | PronyForce:
    """The force term of a fit written by ``lssa fit-hysteresis -o FIT.toml`` (parsed TOML)."""
    table = data.get("hysteresis") if isinstance(data, dict) else None
    if not isinstance(table, dict) or "model" not in table or "parameters" not in table:
        raise InputError(
            "not a hysteresis fit (no [hysteresis] table with model and parameters)", where=where
        )
    if not table.get("success", False):
        raise InputError("the fit did not converge; not used in a simulation", where=where)
    p = table["parameters"]
    try:
        if table["model"] == "bouc_wen":
            return BoucWenForce(float(p["h"]), float(p["beta"]), float(p["gamma"]))
        if table["model"] == "prony":
            return PronyForce(tuple(p["g"]), tuple(p["tau"]))
    except KeyError as exc:
        raise InputError(f"missing parameter {exc.args[0]!r}", where=where) from None
    raise InputError(
        f"a {table['model']} fit is not a force term for the simulation (use bouc_wen or prony)", where=where
    )
