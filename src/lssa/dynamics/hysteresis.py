"""Hysteresis of the sleeve under cyclic loading: models, their fits to cyclic data, loop energy.

Three models of the loop between an input ``x`` (extension [mm], or pressure) and an output
``F`` (force [N], or extension):

- **Bouc–Wen** [1] with exponent n = 1, ``F = k x + h z + F0``,
  ``dz/dx = 1 - (β sgn(ẋ z) + γ) |z|``: on each monotone branch this has a closed form (an
  exponential approach to ``±1/(β+γ)``), so the model is evaluated exactly, branch by branch,
  without an ODE solver.
- **Prandtl–Ishlinskii** [2]: ``F = Σ w_i P_{r_i}[φ(x)]``, a weighted sum of play operators of
  thresholds ``0 = r_0 < r_1 < ...`` on the input passed through the envelope
  ``φ(x) = x + a x|x|`` (a = 0: the classical model; a > 0: the generalized model of [3] with a
  stiffening, odd envelope). Its inverse is analytic (:meth:`PrandtlIshlinskii.inverse`):
  another PI model with thresholds ``r'_j = Σ_{i<=j} w_i (r_j - r_i)`` and weights
  ``w'_0 = 1/w_0``, ``w'_j = -w_j / (W_j W_{j-1})``, ``W_j = Σ_{i<=j} w_i`` [2], followed by
  ``φ⁻¹(v) = sgn(v) (√(1 + 4a|v|) - 1) / (2a)``; for feed-forward compensation.
- **Prony series** (generalized Maxwell, quasi-linear viscoelasticity [4]) on the stiffness
  force: ``F(t) = F_e(x(t)) + Σ q_i``, ``dq_i/dt = g_i dF_e/dt - q_i/τ_i``, with the equilibrium
  force ``F_e`` a polynomial in x; the rate-dependent part of the TPU.

:func:`cycles` splits a record into cycles (minimum to minimum of the input);
:func:`loop_energy` is the area ∮ F dx of each, the energy dissipated per cycle [N·mm = mJ].
:func:`fit_hysteresis` fits a model with standard errors, leaving the first cycles apart (the
Mullins-type softening of a virgin elastomer, reported separately): the model runs over the whole
record from rest (its state at the fitted cycles' start is what the left-out cycles left), the
residuals count on the fitted cycles only. Each fitted parameter is judged by the one criterion of
:mod:`lssa.identifiability` (scales: the force range F_R over the input range X_R for a slope
or a weight, 1/X_R for β, γ and the envelope a, F_R for the offset, F_R/X_R^k for the coefficient
of x^k of the Prony equilibrium force, 1 for a Prony modulus g and the fitted duration for τ).

References
----------
.. [1] Y.-K. Wen, "Method for random vibration of hysteretic systems", J. Eng. Mech. Div. ASCE
   102 (1976) 249-263.
.. [2] K. Kuhnen, "Modeling, identification and compensation of complex hysteretic
   nonlinearities: a modified Prandtl-Ishlinskii approach", Eur. J. Control 9 (2003) 407-418.
.. [3] M. Al Janaideh, S. Rakheja, C.-Y. Su, "An analytical generalized Prandtl-Ishlinskii model
   inversion for hysteresis compensation in micropositioning control", IEEE/ASME Trans.
   Mechatronics 16 (2011) 734-744.
.. [4] Y. C. Fung, Biomechanics: Mechanical Properties of Living Tissues, 2nd ed., §7.6 (1993).

>>> x = np.r_[np.linspace(0, 10, 11), np.linspace(9, 0, 10)]
>>> pi = PrandtlIshlinskii((0.0, 2.0), (1.0, 0.5))
>>> y = pi(x)
>>> float(np.max(np.abs(pi.inverse()(y) - x))) < 1e-12
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..identifiability import Identifiability, assess, uncertainty

__all__ = [
    "branches",
    "cycles",
    "loop_energy",
    "bouc_wen",
    "play",
    "PrandtlIshlinskii",
    "prony",
    "CycleSummary",
    "HysteresisFit",
    "fit_hysteresis",
    "MODELS",
]

MODELS = ("bouc_wen", "prandtl_ishlinskii", "prony")


def branches(x: ArrayLike) -> np.ndarray:
    """Indices where the input turns (first and last sample included): monotone branches between them.

    >>> branches([0, 1, 2, 1, 0, 1]).tolist()
    [0, 2, 4, 5]
    """
    x = np.asarray(x, dtype=float)
    d = np.diff(x)
    s = np.sign(d)
    # carry the last non-zero direction through flat steps
    nz = np.nonzero(s)[0]
    if not len(nz):
        return np.array([0, len(x) - 1])
    filled = s.copy()
    idx = np.where(s != 0, np.arange(len(s)), 0)
    np.maximum.accumulate(idx, out=idx)
    filled = s[idx]
    filled[: nz[0]] = s[nz[0]]
    turns = np.nonzero(filled[1:] != filled[:-1])[0] + 1
    return np.unique(np.r_[0, turns, len(x) - 1])


def cycles(x: ArrayLike) -> list[tuple[int, int]]:
    """(start, stop) index pairs of whole cycles, each from one minimum of `x` to the next (stop inclusive).

    >>> cycles([0, 2, 0, 2, 0])
    [(0, 2), (2, 4)]
    """
    x = np.asarray(x, dtype=float)
    b = branches(x)
    minima = [
        int(i)
        for i in b
        if (i == 0 and len(x) > 1 and x[1] >= x[0]) or (0 < i < len(x) - 1 and x[i - 1] >= x[i] <= x[i + 1])
    ]
    if len(x) > 1 and x[-1] <= x[-2] and (not minima or minima[-1] != len(x) - 1):
        minima.append(len(x) - 1)
    return [(a, b_) for a, b_ in zip(minima[:-1], minima[1:]) if b_ > a]


def loop_energy(x: ArrayLike, force: ArrayLike, spans: list[tuple[int, int]] | None = None) -> np.ndarray:
    """∮ F dx of each cycle (trapezoidal): the energy the loop dissipates. [N·mm = mJ]

    Positive for a loop run counter-clockwise in (x, F) with loading above unloading.

    >>> x = np.r_[np.linspace(0, 1, 101), np.linspace(1, 0, 101)[1:]]
    >>> f = np.r_[np.full(101, 1.0), np.full(100, 0.0)]   # 1 N up, 0 N down: a 1 N·mm loop
    >>> round(float(loop_energy(x, f)[0]), 6)
    0.995
    """
    x = np.asarray(x, dtype=float)
    f = np.asarray(force, dtype=float)
    spans = cycles(x) if spans is None else spans
    return np.array(
        [float(np.sum(0.5 * (f[a + 1 : b + 1] + f[a:b]) * np.diff(x[a : b + 1]))) for a, b in spans]
    )


# --------------------------------------------------------------------------------------------
# Bouc-Wen, n = 1, exactly per monotone branch


def _bw_branch(xi: np.ndarray, u0: float, lam1: float, lam2: float) -> np.ndarray:
    """u(ξ) for du/dξ = 1 - λ1 u (u >= 0), 1 + λ2 u (u < 0), u(0) = u0, ξ >= 0 increasing."""
    out = np.empty_like(xi)
    if u0 >= 0:
        out[:] = 1.0 / lam1 + (u0 - 1.0 / lam1) * np.exp(-lam1 * xi)
        return out
    # negative part until u = 0 at ξ*, then the positive part from 0
    if abs(lam2) > 1e-12:
        arg = 1.0 + lam2 * u0
        xi_star = -math.log(arg) / lam2 if arg > 0 else math.inf
        with np.errstate(over="ignore", invalid="ignore"):  # where it overflows, xi >= xi* picks `pos`
            neg = u0 * np.exp(lam2 * xi) + np.expm1(lam2 * xi) / lam2
    else:
        xi_star = -u0
        neg = u0 + xi
    pos = 1.0 / lam1 * -np.expm1(-lam1 * np.maximum(xi - xi_star, 0.0))
    return np.where(xi < xi_star, neg, pos)


def bouc_wen(
    x: ArrayLike, k: float, h: float, beta: float, gamma: float, offset: float = 0.0, *, z0: float = 0.0
) -> np.ndarray:
    """Bouc–Wen (n = 1) output ``F = k x + h z + offset`` along the input path `x`. [N]

    Parameters
    ----------
    x : array_like
        The input in time order (extension [mm] or pressure). Only its path matters
        (rate-independent).
    k : float
        Elastic slope. [N/mm]
    h : float
        Weight of the hysteretic variable z (z in the unit of x). [N/mm]
    beta, gamma : float
        Shape of the loop, β + γ > 0; z saturates at ±1/(β+γ). [1/mm]
    offset : float
        F at x = 0, z = 0. [N]
    z0 : float
        z at the first sample. [mm]

    Examples
    --------
    >>> x = np.linspace(0, 50, 6)
    >>> bouc_wen(x, 0.0, 1.0, 0.5, 0.5).round(4).tolist()  # z → 1/(β+γ) = 1: 1 - e^(-x)
    [0.0, 1.0, 1.0, 1.0, 1.0, 1.0]
    """
    x = np.asarray(x, dtype=float)
    lam1, lam2 = beta + gamma, gamma - beta
    if not lam1 > 0:
        raise InputError(f"Bouc-Wen: beta + gamma = {lam1:g} must be positive")
    z = np.empty_like(x)
    b = branches(x)
    z[0] = z0
    zc = z0
    for i0, i1 in zip(b[:-1], b[1:]):
        seg = x[i0 : i1 + 1]
        s = 1.0 if seg[-1] >= seg[0] else -1.0
        xi = s * (seg - seg[0])
        u = _bw_branch(xi, s * zc, lam1, lam2)
        z[i0 : i1 + 1] = s * u
        zc = z[i1]
    return k * x + h * z + offset


# --------------------------------------------------------------------------------------------
# Prandtl-Ishlinskii


def play(x: ArrayLike, thresholds: ArrayLike, initial: ArrayLike | None = None) -> np.ndarray:
    """Play (backlash) operators ``z = max(x - r, min(x + r, z_prev))`` of each threshold r.

    Exact per monotone branch: on a rising branch ``z = max(z_start, x - r)``, on a falling one
    ``z = min(z_start, x + r)``.

    Parameters
    ----------
    x : array_like
        Input, shape (N,).
    thresholds : array_like
        r >= 0, shape (M,).
    initial : array_like, optional
        State before the first sample (default 0); it is first played against x[0].

    Returns
    -------
    numpy.ndarray
        Shape (N, M).
    """
    x = np.asarray(x, dtype=float)
    r = np.asarray(thresholds, dtype=float)
    z = np.empty((len(x), len(r)))
    zc = np.zeros(len(r)) if initial is None else np.asarray(initial, dtype=float).copy()
    zc = np.maximum(x[0] - r, np.minimum(x[0] + r, zc))
    b = branches(x)
    z[0] = zc
    for i0, i1 in zip(b[:-1], b[1:]):
        seg = x[i0 : i1 + 1, None]
        if seg[-1, 0] >= seg[0, 0]:
            part = np.maximum(zc, seg - r)
        else:
            part = np.minimum(zc, seg + r)
        z[i0 : i1 + 1] = part
        zc = part[-1]
    return z


@dataclass(frozen=True)
class PrandtlIshlinskii:
    """``F = Σ w_i P_{r_i}[φ(x)]`` with φ(x) = x + a x|x| (a = 0: classical PI).

    Parameters
    ----------
    thresholds : tuple of float
        0 = r_0 < r_1 < ... (in the unit of φ(x)).
    weights : tuple of float
        w_0 > 0 and W_j = Σ_{i<=j} w_i > 0 for every j (so the model is invertible).
    envelope : float
        a, the envelope's quadratic coefficient, >= 0. [1/(unit of x)]
    """

    thresholds: tuple
    weights: tuple
    envelope: float = 0.0

    def __post_init__(self):
        r = np.asarray(self.thresholds, dtype=float)
        w = np.asarray(self.weights, dtype=float)
        if r.shape != w.shape or r.ndim != 1 or len(r) < 1:
            raise InputError("Prandtl-Ishlinskii: thresholds and weights must be equal-length lists")
        if r[0] != 0 or np.any(np.diff(r) <= 0):
            raise InputError(f"Prandtl-Ishlinskii: thresholds must start at 0 and increase, got {r.tolist()}")
        if self.envelope < 0:
            raise InputError(f"Prandtl-Ishlinskii: envelope a = {self.envelope:g} must not be negative")
        object.__setattr__(self, "thresholds", tuple(r.tolist()))
        object.__setattr__(self, "weights", tuple(w.tolist()))

    def phi(self, x):
        """The envelope φ(x) = x + a x|x|."""
        x = np.asarray(x, dtype=float)
        return x + self.envelope * x * np.abs(x)

    def phi_inverse(self, v):
        """φ⁻¹(v) = sgn(v) (√(1 + 4a|v|) - 1) / (2a) (v itself for a = 0)."""
        v = np.asarray(v, dtype=float)
        a = self.envelope
        if a == 0:
            return v
        # written as 2|v| / (1 + √(1 + 4a|v|)) to avoid cancellation at small a|v|
        return np.sign(v) * 2.0 * np.abs(v) / (1.0 + np.sqrt(1.0 + 4.0 * a * np.abs(v)))

    def __call__(self, x: ArrayLike) -> np.ndarray:
        """The output along the input path `x` (initial play states 0)."""
        return play(self.phi(x), self.thresholds) @ np.asarray(self.weights)

    def inverse(self) -> "_InversePI":
        """The analytic inverse: ``x = φ⁻¹(Σ w'_j P_{r'_j}[F])`` (Kuhnen [2], Eqs 21-22)."""
        r = np.asarray(self.thresholds)
        w = np.asarray(self.weights)
        W = np.cumsum(w)
        if np.any(W <= 0):
            raise InputError(
                "Prandtl-Ishlinskii: a partial sum of the weights is not positive; the model has no inverse"
            )
        r_inv = np.array([np.sum(w[: j + 1] * (r[j] - r[: j + 1])) for j in range(len(r))])
        w_inv = np.empty_like(w)
        w_inv[0] = 1.0 / w[0]
        w_inv[1:] = -w[1:] / (W[1:] * W[:-1])
        return _InversePI(tuple(r_inv), tuple(w_inv), self)


@dataclass(frozen=True)
class _InversePI:
    thresholds: tuple
    weights: tuple
    model: PrandtlIshlinskii

    def __call__(self, force: ArrayLike) -> np.ndarray:
        return self.model.phi_inverse(
            play(np.asarray(force, dtype=float), self.thresholds) @ np.asarray(self.weights)
        )


# --------------------------------------------------------------------------------------------
# Prony series on the stiffness force


def _relax(fe: np.ndarray, time: np.ndarray, tau: float) -> np.ndarray:
    """q with dq/dt = dFe/dt - q/τ, q(0) = 0, exact for Fe linear between samples."""
    dt = np.diff(time)
    a = np.exp(-dt / tau)
    with np.errstate(invalid="ignore", divide="ignore"):
        gain = np.where(dt > 0, tau * (1.0 - a) / dt, 1.0)
    b = gain * np.diff(fe)
    if len(dt) and np.allclose(dt, dt[0], rtol=1e-9, atol=0):
        from scipy.signal import lfilter

        q = lfilter([1.0], [1.0, -a[0]], b)
    else:
        q = np.empty(len(dt))
        acc = 0.0
        for i in range(len(dt)):
            acc = a[i] * acc + b[i]
            q[i] = acc
    return np.r_[0.0, q]


def prony(time: ArrayLike, x: ArrayLike, coefficients: ArrayLike, g: ArrayLike, tau: ArrayLike) -> np.ndarray:
    """Quasi-linear viscoelastic force ``F = Fe(x) + Σ q_i``, ``dq_i/dt = g_i dFe/dt - q_i/τ_i``. [N]

    Parameters
    ----------
    time : array_like
        Increasing. [s]
    x : array_like
        Input (extension [mm]).
    coefficients : array_like
        Fe(x), highest power first (as FK of Eq. 9). [N/mm**k]
    g : array_like
        Relative moduli g_i of the Prony terms. [-]
    tau : array_like
        Relaxation times τ_i > 0. [s]

    Examples
    --------
    >>> t = np.linspace(0, 5, 5001)
    >>> x = np.minimum(t / 1e-3, 1.0)  # a fast ramp to 1 mm, then held
    >>> f = prony(t, x, [2.0, 0.0], [0.5], [1.0])
    >>> round(float(f[-1]), 3)  # 2 (1 + 0.5 e^(-5)) relaxed
    2.007
    """
    t = np.asarray(time, dtype=float)
    fe = np.polyval(np.asarray(coefficients, dtype=float), np.asarray(x, dtype=float))
    out = fe.copy()
    for gi, ti in zip(np.atleast_1d(g), np.atleast_1d(tau)):
        if not ti > 0:
            raise InputError(f"Prony: relaxation time {ti!r} s must be positive")
        out += gi * _relax(fe, t, float(ti))
    return out


# --------------------------------------------------------------------------------------------
# Fits


@dataclass(frozen=True)
class CycleSummary:
    """Per cycle: the loop's energy and the peak output; the first cycles' softening.

    Attributes
    ----------
    energy : numpy.ndarray
        ∮ F dx per cycle (data). [N·mm = mJ]
    model_energy : numpy.ndarray
        The same for the model (NaN for cycles left out). [N·mm]
    peak : numpy.ndarray
        Largest output per cycle. [N]
    skipped : int
        Cycles left out of the fit (Mullins-type softening of the first loading).
    softening : float
        (peak of cycle 1 - mean peak of the fitted cycles) / peak of cycle 1. [%]
    """

    energy: np.ndarray
    model_energy: np.ndarray
    peak: np.ndarray
    skipped: int
    softening: float


@dataclass(frozen=True)
class HysteresisFit:
    """A fitted hysteresis model.

    Attributes
    ----------
    model : str
        One of :data:`MODELS`.
    parameters : dict
        Keyed like the model function's arguments (for ``prandtl_ishlinskii``: ``weights``,
        ``thresholds``, ``envelope``).
    standard_errors : dict
        Same keys (0 for what is not fitted: the thresholds and the input origin). NaN or inf
        where the data give none.
    rms : float
        Root-mean-square residual on the fitted cycles. [unit of the output]
    r2 : float
    success : bool
        True if the optimizer converged (and, for Prandtl–Ishlinskii, the model is invertible).
    status : str
        ``"converged"``, ``"not identifiable"`` (converged, but a parameter the data cannot pin:
        :attr:`identifiability`) or ``"failed"``.
    message : str
        The optimizer's message, and what :attr:`identifiability` found.
    cycles : CycleSummary
    x, force, fitted, time : numpy.ndarray
        The data (all cycles), the model over all of it, and time (or None).
    first : int
        Index of the first fitted sample.
    identifiability : Identifiability or None
        Each fitted parameter's verdict (:mod:`lssa.identifiability`), keyed ``"k"``,
        ``"weights[0]"``, ``"g[1]"``, ...
    """

    model: str
    parameters: dict
    standard_errors: dict
    rms: float
    r2: float
    success: bool
    status: str
    message: str
    cycles: CycleSummary
    x: np.ndarray = field(repr=False)
    force: np.ndarray = field(repr=False)
    fitted: np.ndarray = field(repr=False)
    time: Any = field(default=None, repr=False)
    first: int = 0
    identifiability: Identifiability | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        """A JSON-ready summary: model, status, parameters with standard errors, each parameter's
        verdict, RMS, R² (NaN and inf as floats: the CLI's JSON spells them)."""

        def plain(v):
            return np.asarray(v, dtype=float).tolist() if np.ndim(v) else float(v)

        return {
            "model": self.model,
            "success": bool(self.success),
            "status": self.status,
            "message": self.message,
            "parameters": {k: plain(v) for k, v in self.parameters.items()},
            "standard errors": {k: plain(v) for k, v in self.standard_errors.items()},
            "identifiable": self.identifiability.identifiable if self.identifiability is not None else True,
            "identifiability": self.identifiability.to_dict() if self.identifiability is not None else {},
            "rms": self.rms,
            "r2": self.r2,
            "cycles": len(self.cycles.energy),
            "left out": self.cycles.skipped,
        }

    def to_frame(self):
        """Data, model and residual per sample."""
        import pandas as pd

        frame = pd.DataFrame(
            {
                "input": self.x,
                "output": self.force,
                "model": self.fitted,
                "residual": self.force - self.fitted,
            }
        )
        frame["fitted"] = np.arange(len(self.x)) >= self.first
        if self.time is not None:
            frame.insert(0, "time [s]", self.time)
        return frame

    def plot(self, ax=None):
        """The loops: data (the left-out first cycles in grey) and model. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4.5))
        k = self.first
        if k > 0:
            ax.plot(
                self.x[: k + 1],
                self.force[: k + 1],
                color="0.7",
                lw=1,
                label=f"first {self.cycles.skipped} cycle(s), left out",
            )
        ax.plot(self.x[k:], self.force[k:], ".", ms=2, color="C0", label="data")
        ax.plot(self.x[k:], self.fitted[k:], color="C3", lw=1, label=f"{self.model} fit (RMS {self.rms:.3g})")
        ax.set_xlabel("input")
        ax.set_ylabel("output")
        ax.legend(fontsize=8)
        if not self.success:
            ax.set_title(f"NOT CONVERGED: {self.message}", color="red", fontsize=8)
        return ax

    def toml(self) -> str:
        """The fit as TOML: parameters with standard errors, the figures of merit, the cycles."""

        def value(v):
            if isinstance(v, (list, tuple, np.ndarray)):
                return "[" + ", ".join(f"{float(a):.10g}" for a in v) + "]"
            return f"{float(v):.10g}" if math.isfinite(float(v)) else "nan"

        def text(t):
            return '"' + str(t).replace("\\", "\\\\").replace('"', '\\"') + '"'

        lines = [
            "[hysteresis]",
            f'model = "{self.model}"',
            f"success = {'true' if self.success else 'false'}",
            f"status = {text(self.status)}",
            f"message = {text(self.message)}",
            f"rms = {value(self.rms)}",
            f"r2 = {value(self.r2)}",
            "",
            "[hysteresis.parameters]",
        ]
        lines += [f"{k} = {value(v)}" for k, v in self.parameters.items()]
        lines += ["", "[hysteresis.standard_errors]"] + [
            f"{k} = {value(v)}" for k, v in self.standard_errors.items()
        ]
        if (
            self.identifiability is not None
        ):  # lssa.identifiability: identified, not significant, not identifiable
            lines += ["", "[hysteresis.identifiability]"] + [
                f"{text(f.name)} = {text(f.verdict)}" for f in self.identifiability.findings
            ]
        c = self.cycles
        lines += [
            "",
            "[hysteresis.cycles]",
            f"count = {len(c.energy)}",
            f"left_out = {c.skipped}",
            f"energy_per_cycle = {value(c.energy)}  # N*mm (mJ), data",
            f"model_energy_per_cycle = {value(c.model_energy)}",
            f"peak = {value(c.peak)}",
            f"first_cycle_softening_percent = {value(c.softening)}",
        ]
        return "\n".join(lines) + "\n"


#: What the scales of lssa.identifiability are, for its reasons.
_OUTPUT, _PER_INPUT, _INVERSE = "the output range", "the output range per input range", "1/(the input range)"


def _covariance(jac: np.ndarray, residual: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Standard errors and covariance from the Jacobian at the optimum (lssa.identifiability's
    column-scaled SVD: inf and NaN where the data give none)."""
    n, p = jac.shape
    se, corr, _, _ = uncertainty(jac, float(residual @ residual), n, p)
    with np.errstate(invalid="ignore"):
        cov = corr * np.outer(se, se) if np.all(np.isfinite(se)) else np.full((p, p), np.nan)
    return se, cov


def _verdict(names, values, cov, scales, texts) -> Identifiability:
    """The one criterion on parameters with covariance `cov` (in the order of `names`)."""
    cov = np.asarray(cov, dtype=float)
    se = (
        np.sqrt(np.clip(np.diag(cov), 0, None))
        if np.all(np.isfinite(np.diag(cov)))
        else np.full(len(names), np.inf)
    )
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(se, se)
    return assess(
        dict(zip(names, map(float, values))),
        dict(zip(names, map(float, se))),
        scale=dict(zip(names, scales)),
        correlation=corr,
        scale_text=dict(zip(names, texts)),
    )


def fit_hysteresis(
    x: ArrayLike,
    force: ArrayLike,
    *,
    model: str = "bouc_wen",
    time: ArrayLike | None = None,
    skip_cycles: int | None = None,
    thresholds: int = 8,
    terms: int = 2,
    degree: int = 1,
) -> HysteresisFit:
    """Fit a hysteresis model to cyclic data.

    Parameters
    ----------
    x : array_like
        Input in time order (extension [mm], or pressure).
    force : array_like
        Output (force [N], or extension).
    model : str
        ``"bouc_wen"``, ``"prandtl_ishlinskii"`` or ``"prony"`` (needs `time`).
    time : array_like, optional
        [s]
    skip_cycles : int, optional
        Cycles left out at the start (Mullins-type softening); default 1 when there are at least
        3 cycles, else 0.
    thresholds : int
        Number of play operators (Prandtl–Ishlinskii).
    terms : int
        Number of Prony terms.
    degree : int
        Degree of the equilibrium force Fe(x) (Prony).

    Returns
    -------
    HysteresisFit
    """
    from scipy.optimize import least_squares

    x = np.asarray(x, dtype=float)
    f = np.asarray(force, dtype=float)
    if x.shape != f.shape or x.ndim != 1 or len(x) < 10:
        raise InputError(
            f"hysteresis fit: input and output must be equal-length series of at least 10 samples, got {x.shape} and {f.shape}"
        )
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(f))):
        raise InputError("hysteresis fit: the data hold NaN or infinite values")
    if model not in MODELS:
        raise InputError(f"hysteresis model {model!r}: expected one of {', '.join(MODELS)}")
    t = None if time is None else np.asarray(time, dtype=float)
    if model == "prony":
        if t is None:
            raise InputError("hysteresis fit: the Prony model needs a time column")
        if np.any(np.diff(t) <= 0):
            i = int(np.nonzero(np.diff(t) <= 0)[0][0]) + 1
            raise InputError(f"hysteresis fit: time goes back or repeats at sample {i + 1}")
    spans = cycles(x)
    skip = (1 if len(spans) >= 3 else 0) if skip_cycles is None else int(skip_cycles)
    if skip < 0 or (spans and skip >= len(spans)):
        raise InputError(f"hysteresis fit: cannot leave out {skip} of {len(spans)} cycles")
    first = spans[skip][0] if spans and skip else 0
    xs, fs = x[first:], f[first:]
    ts = t[first:] - t[first] if t is not None else None

    message = ""
    force_range = max(float(np.ptp(fs)), 1e-300)  # F_R and X_R: the scales of lssa.identifiability
    input_range = max(float(np.ptp(xs)), 1e-300)
    if model == "bouc_wen":
        k0 = float(np.polyfit(xs, fs, 1)[0])
        span = max(float(np.ptp(xs)), 1e-9)
        lam0 = 8.0 / span
        # half the loop's height at mid-input, from the spread of F about the line
        resid = fs - np.polyval(np.polyfit(xs, fs, 1), xs)
        h0 = max(float(np.ptp(resid)) / 2.0 * lam0, 1e-9)
        p0 = np.array([k0, h0, 0.75 * lam0, lam0, float(np.median(fs - k0 * xs))])  # k, h, beta, lam1, offset

        def model_f(p, xx):
            k, h, beta, lam1, off = p
            return bouc_wen(xx, k, h, beta, lam1 - beta, off)

        # the model runs over the whole record from z = 0 (its state at the fitted cycles' start
        # is what the left-out cycles left), the residual counts on the fitted cycles only
        res = least_squares(
            lambda p: model_f(p, x)[first:] - fs,
            p0,
            bounds=([-np.inf, 0, 0, 1e-9, -np.inf], np.inf),
            x_scale="jac",
            method="trf",
        )
        se, cov = _covariance(res.jac, res.fun)
        k, h, beta, lam1, off = res.x
        # the reported (k, h, beta, gamma = lam1 - beta, offset) are a linear map T of the fitted ones
        T = np.eye(5)
        T[3, 2] = -1.0
        cov = T @ cov @ T.T
        se = np.sqrt(np.clip(np.diag(cov), 0, None)) if np.all(np.isfinite(cov)) else np.full(5, math.nan)
        params = {"k": k, "h": h, "beta": beta, "gamma": lam1 - beta, "offset": off}
        errors = dict(zip(params, se))
        slope, inverse = force_range / input_range, 1.0 / input_range
        verdict = _verdict(
            list(params),
            list(params.values()),
            cov,
            [slope, slope, inverse, inverse, force_range],
            [_PER_INPUT] * 2 + [_INVERSE] * 2 + [_OUTPUT],
        )
        fitted = model_f(res.x, x)
        success, message = bool(res.success), res.message
    elif model == "prandtl_ishlinskii":
        from scipy.optimize import minimize_scalar, nnls

        x0 = float(x[0])
        # the play operators start at 0 at the record's first sample (the test starts at rest) and
        # run over the whole record, as Bouc-Wen's z does: at the fitted cycles' start their states
        # are what the left-out cycles left. The least squares counts the fitted samples only.
        base = x - x0
        span = max(float(np.ptp(base)), 1e-9)

        def operators(a):
            pi_r = np.linspace(0.0, 1.0, thresholds, endpoint=False) * (span + a * span * span) / 2.0
            phi = base + a * base * np.abs(base)
            return pi_r, np.c_[play(phi, pi_r)[first:], np.ones(len(fs))]

        def solve(a):
            pi_r, P = operators(a)
            # invertible when every partial sum W_j = Σ_{i<=j} w_i is positive (Kuhnen): solve for
            # W >= 0 (w = diff W, so single weights may be negative: either loop orientation),
            # with the constant (F at the first fitted sample) free
            n = len(pi_r)
            Q = P[:, :n].copy()
            Q[:, :-1] -= P[:, 1:n]
            A = np.c_[Q, P[:, -1], -P[:, -1]]
            # the same NNLS on the reduced system R W ≈ R^-T Aᵀ F with RᵀR = AᵀA (a few columns,
            # thousands of rows: the Gram matrix is cheap where a QR of A is not)
            gram = A.T @ A
            scale = np.sqrt(np.maximum(np.diag(gram), 1e-300))
            gram_s = gram / np.outer(scale, scale)
            try:
                r_ = np.linalg.cholesky(gram_s + 1e-15 * np.eye(len(gram_s))).T
                rhs = np.linalg.solve(r_.T, (A.T @ fs) / scale)
                W, _ = nnls(r_, rhs)
                W = W / scale
            except np.linalg.LinAlgError:
                W, _ = nnls(A, fs)
            w = np.r_[np.diff(np.r_[0.0, W[:n]]), W[n] - W[n + 1]]
            return pi_r, w, P

        def cost(log_a):
            _, w, P = solve(math.exp(log_a) if log_a > -30 else 0.0)
            r = P @ w - fs
            return float(r @ r)

        # the envelope a from a bounded 1-D search (a = 0 compared too)
        lo = math.log(1e-6 / span)
        sol = minimize_scalar(
            cost, bounds=(lo, math.log(10.0 / span)), method="bounded", options={"xatol": 1e-3}
        )
        a = math.exp(sol.x) if sol.fun < cost(-31.0) else 0.0
        r_, w, P = solve(a)
        residual = P @ w - fs
        # the Jacobian of the fitted samples in (weights, offset, a): the play outputs, ones, and
        # dF/da at fixed weights (thresholds and envelope move with a) by a difference of 1e-6/X_R,
        # one-sided at a = 0 (a >= 0)
        step = 1e-6 / span
        lo_a, hi_a = (a - step, a + step) if a > step else (a, a + step)
        dfda = (operators(hi_a)[1] @ w - operators(lo_a)[1] @ w) / (hi_a - lo_a)
        se_all, cov = _covariance(np.c_[P, dfda], residual)
        params = {"weights": w[:-1], "thresholds": r_, "envelope": a, "offset": w[-1], "input_origin": x0}
        errors = {
            "weights": se_all[: len(r_)],
            "thresholds": np.zeros(len(r_)),
            "envelope": float(se_all[-1]),
            "offset": float(se_all[len(r_)]),
            "input_origin": 0.0,
        }
        names = [f"weights[{i}]" for i in range(len(r_))] + ["offset", "envelope"]
        phi_range = max(float(np.ptp(base + a * base * np.abs(base))), 1e-300)
        verdict = _verdict(
            names,
            [*w[:-1], w[-1], a],
            cov,
            [force_range / phi_range] * len(r_) + [force_range, 1.0 / input_range],
            ["the output range per range of φ"] * len(r_) + [_OUTPUT, _INVERSE],
        )
        partial = np.cumsum(w[:-1])
        success = bool(np.all(partial > 0))
        message = (
            "least squares on the play operators with positive partial sums of the weights (invertible); envelope by a bounded search"
            if success
            else "a partial sum of the weights is 0: the fitted model is not invertible"
        )
        pi = PrandtlIshlinskii(tuple(r_), tuple(w[:-1]), a) if success else None
        # the model over the whole record, from rest at the first sample
        fitted = (pi(base) if pi is not None else play(base + a * base * np.abs(base), r_) @ w[:-1]) + w[-1]
    else:  # prony
        deg = int(degree)
        c0 = np.polyfit(xs, fs, deg)
        dur = max(float(ts[-1]), 1e-9)
        taus0 = np.geomspace(dur / 50.0, dur / 2.0, terms) if terms > 1 else np.array([dur / 10.0])
        p0 = np.r_[c0, np.full(terms, 0.2), np.log(taus0)]

        def model_f(p, tt, xx):
            c, g, lt = p[: deg + 1], p[deg + 1 : deg + 1 + terms], p[deg + 1 + terms :]
            return prony(tt, xx, c, g, np.exp(lt))

        # no bounds: MINPACK's Levenberg-Marquardt (QR), much cheaper than trf's SVD on long records
        res = least_squares(lambda p: model_f(p, ts, xs) - fs, p0, x_scale="jac", method="lm")
        se, cov = _covariance(res.jac, res.fun)
        c, g, lt = res.x[: deg + 1], res.x[deg + 1 : deg + 1 + terms], res.x[deg + 1 + terms :]
        tau = np.exp(lt)
        # τ = exp(log τ): to first order se(τ) = τ se(log τ), the correlations unchanged
        J = np.diag(np.r_[np.ones(deg + 1 + terms), tau])
        cov = J @ cov @ J.T
        params = {"coefficients": c, "g": g, "tau": tau}
        errors = {
            "coefficients": se[: deg + 1],
            "g": se[deg + 1 : deg + 1 + terms],
            "tau": tau * se[deg + 1 + terms :],
        }
        names = (
            [f"coefficients[{i}]" for i in range(deg + 1)]
            + [f"g[{i}]" for i in range(terms)]
            + [f"tau[{i}]" for i in range(terms)]
        )
        scales = (
            [force_range / input_range ** (deg - i) for i in range(deg + 1)] + [1.0] * terms + [dur] * terms
        )
        texts = [
            _PER_INPUT + ("" if deg - i == 1 else f"^{deg - i}") if deg - i else _OUTPUT
            for i in range(deg + 1)
        ]
        texts += ["the order of a relative modulus"] * terms + ["the fitted duration"] * terms
        verdict = _verdict(names, [*c, *g, *tau], cov, scales, texts)
        fitted = np.full(len(x), np.nan)
        fitted[first:] = model_f(res.x, ts, xs)
        success, message = bool(res.success), res.message
    r = fs - fitted[first:]
    rms = float(np.sqrt(np.mean(r * r)))
    ss = float(np.sum((fs - fs.mean()) ** 2))
    r2 = 1.0 - float(r @ r) / ss if ss > 0 else math.nan
    energy = loop_energy(x, f, spans)
    model_energy = np.array(
        [np.nan if i < skip else e for i, e in enumerate(loop_energy(x, np.nan_to_num(fitted), spans))]
    )
    peaks = np.array([float(np.max(f[a : b + 1])) for a, b in spans])
    softening = (
        float((peaks[0] - np.mean(peaks[skip:])) / peaks[0] * 100.0)
        if skip and len(peaks) > skip and peaks[0] != 0
        else math.nan
    )
    summary = CycleSummary(energy, model_energy, peaks, skip, softening)
    status = "failed" if not success else "not identifiable" if not verdict.identifiable else "converged"
    if verdict.not_identifiable:
        message += f"; NOT IDENTIFIABLE from these data: {verdict.describe()}"
    if verdict.not_significant:
        message += f"; not significant (indistinguishable from zero): {', '.join(verdict.not_significant)}"
    return HysteresisFit(
        model,
        {k: (np.asarray(v) if isinstance(v, np.ndarray) else float(v)) for k, v in params.items()},
        {k: (np.asarray(v) if isinstance(v, np.ndarray) else float(v)) for k, v in errors.items()},
        rms,
        r2,
        success,
        status,
        str(message),
        summary,
        x,
        f,
        fitted,
        t,
        first,
        verdict,
    )
