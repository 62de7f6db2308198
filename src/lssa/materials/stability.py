r"""Drucker stability of an incompressible hyperelastic model, as in Abaqus's material evaluation.

Drucker's postulate asks that an increment of logarithmic strain does positive work on the
Kirchhoff (= Cauchy, incompressible) stress it causes: :math:`d\tau : d\varepsilon > 0`. With
the principal log strains :math:`\varepsilon_a` and the constraint
:math:`\varepsilon_3 = -\varepsilon_1 - \varepsilon_2`, the pressure does no work and the
condition is that the tangent

.. math::

    D_{ij} = \frac{\partial^2 \hat\Psi}{\partial\varepsilon_i\,\partial\varepsilon_j}
           = h_{ij} - h_{i3} - h_{3j} + h_{33}, \qquad i, j \in \{1, 2\}

of :math:`\hat\Psi(\varepsilon_1, \varepsilon_2) = \Psi(e^{\varepsilon_1}, e^{\varepsilon_2},
e^{-\varepsilon_1-\varepsilon_2})` is positive definite: :math:`D_{11} + D_{22} > 0` and
:math:`\det D > 0` (Abaqus Theory Manual, "Hyperelastic material behavior", Sect. 4.6.1).
It is a property of the state, so uniaxial compression at :math:`\lambda` is the same check as
equibiaxial tension at :math:`\lambda^{-1/2}`.

>>> from lssa.materials import TPU85A_MR5
>>> drucker_stable("mooney_rivlin_5", TPU85A_MR5, "equibiaxial", [1.2, 1.3]).tolist()
[True, False]
>>> report = stability_report("mooney_rivlin_5", TPU85A_MR5)
>>> [(round(lo, 3), round(hi, 3)) for lo, hi in report.ranges["equibiaxial"]]
[(0.142, 1.275)]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from .loadcases import LOADCASES, check_loadcase, principal_stretches
from .models import HyperelasticModel, _stack, get_model

__all__ = [
    "drucker_tangent",
    "drucker_margin",
    "drucker_stable",
    "drucker_stable_at",
    "stable_ranges",
    "stability_report",
    "StabilityReport",
]

#: The stretch range checked by default [-], as Abaqus's material evaluation (0.1 to 10).
DEFAULT_RANGE = (0.1, 10.0)


def _model_vector(model, parameters):
    model = get_model(model)
    return model, model.vector(parameters)


def _tangent(model: HyperelasticModel, p, loadcase, stretch):
    return _tangent_lam(model, p, _stack(principal_stretches(loadcase, np.asarray(stretch, dtype=float))))


def _tangent_lam(model: HyperelasticModel, p, lam):
    """D11, D12, D22 of the isochoric tangent at principal stretches `lam` (3, ...)."""
    h = model._h(lam, p)
    D11 = h[0, 0] - 2.0 * h[0, 2] + h[2, 2]
    D22 = h[1, 1] - 2.0 * h[1, 2] + h[2, 2]
    D12 = h[0, 1] - h[0, 2] - h[1, 2] + h[2, 2]
    return D11, D12, D22


def drucker_tangent(model, parameters: dict, loadcase: str, stretch) -> np.ndarray:
    r"""The tangent :math:`D` (2 × 2, in log strains) of the model in a load case [MPa].


    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    loadcase : {"uniaxial", "equibiaxial", "planar"}
    stretch : float or array_like
        Stretch [-].

    Returns
    -------
    numpy.ndarray of shape (..., 2, 2)
    """
    model, p = _model_vector(model, parameters)
    D11, D12, D22 = _tangent(model, p, check_loadcase(loadcase), stretch)
    return np.moveaxis(np.array([[D11, D12], [D12, D22]]), (0, 1), (-2, -1))


def drucker_margin(model, parameters: dict, loadcase: str, stretch):
    r"""The smaller eigenvalue of :math:`D` [MPa]: positive where the model is Drucker-stable.

    NaN outside the model's domain (a Gent model beyond its limit).

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    loadcase : {"uniaxial", "equibiaxial", "planar"}
    stretch : float or array_like
        Stretch [-].
    """
    model, p = _model_vector(model, parameters)
    return _margin(model, p, check_loadcase(loadcase), stretch)


def _margin(model, p, loadcase, stretch):
    D11, D12, D22 = _tangent(model, p, loadcase, stretch)
    return 0.5 * (D11 + D22) - np.sqrt(0.25 * (D11 - D22) ** 2 + D12**2)


def drucker_stable(model, parameters: dict, loadcase: str, stretch) -> np.ndarray:
    r"""Where the model is Drucker-stable: :math:`D` positive definite.

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name (:func:`lssa.materials.get_model`) or model.
    parameters : dict
        The model's parameters [MPa].
    loadcase : {"uniaxial", "equibiaxial", "planar"}
        The homogeneous deformation; stretches below 1 are compression.
    stretch : float or array_like
        Stretch :math:`\lambda` [-], > 0.

    Returns
    -------
    numpy.ndarray of bool
        The shape of `stretch`; False outside the model's domain.
    """
    model, p = _model_vector(model, parameters)
    with np.errstate(invalid="ignore"):
        return np.asarray(_margin(model, p, check_loadcase(loadcase), stretch) > 0.0)


def drucker_stable_at(model, parameters: dict, stretches) -> np.ndarray:
    r"""Where the model is Drucker-stable at general principal-stretch states (e.g. FE points).

    The stretches are made isochoric first (:math:`\lambda_a J^{-1/3}`); stability is the same
    criterion as :func:`drucker_stable` (the 2 × 2 tangent :math:`D` in log strains, from the
    model's analytic second derivatives, positive definite), at any coaxial state rather than on a
    load-case path.

    Parameters
    ----------
    model : str or HyperelasticModel
    parameters : dict
        The model's parameters [MPa].
    stretches : array_like of shape (..., 3)
        Principal stretches [-], > 0.

    Returns
    -------
    numpy.ndarray of bool
        Shape ``stretches.shape[:-1]``; False outside the model's domain.

    Examples
    --------
    >>> from lssa.materials import TPU85A_MR5
    >>> lam = np.array([1.2, 1.3])  # equibiaxial stretches λ, λ, 1/λ²: stable up to 1.275
    >>> drucker_stable_at("mooney_rivlin_5", TPU85A_MR5, np.stack([lam, lam, lam**-2], axis=-1)).tolist()
    [True, False]
    """
    model, p = _model_vector(model, parameters)
    lam = np.asarray(stretches, dtype=float)
    if lam.shape[-1:] != (3,):
        raise InputError(f"stretches of shape {lam.shape}: the last axis must hold the 3 principal stretches")
    positive = np.all(lam > 0, axis=-1)  # a collapsed point is not stable
    lam = np.where(positive[..., None], lam, 1.0)
    lam = lam / np.prod(lam, axis=-1, keepdims=True) ** (1.0 / 3.0)
    D11, D12, D22 = _tangent_lam(model, p, np.moveaxis(lam, -1, 0))
    with np.errstate(invalid="ignore"):
        return np.asarray(positive & (D11 + D22 > 0.0) & (D11 * D22 - D12**2 > 0.0))


def stable_ranges(
    model,
    parameters: dict,
    loadcase: str,
    stretch_range: tuple[float, float] = DEFAULT_RANGE,
    *,
    num: int = 2001,
) -> list[tuple[float, float]]:
    r"""The stretch intervals within `stretch_range` where the model is Drucker-stable.

    The range is sampled at `num` stretches evenly spaced in :math:`\ln\lambda`, and each change
    of stability is located to 1e-10 by bisection of :func:`drucker_margin`.

    Parameters
    ----------
    model : str or HyperelasticModel
        A model name or model.
    parameters : dict
        The model's parameters [MPa].
    loadcase : {"uniaxial", "equibiaxial", "planar"}
    stretch_range : (float, float), default (0.1, 10)
        Stretches checked [-].
    num : int, default 2001
        Samples before bisection.

    Returns
    -------
    list of (float, float)
        Stable intervals ``(lo, hi)`` [-]; empty if nowhere stable.
    """
    model, p = _model_vector(model, parameters)
    return _ranges(model, p, check_loadcase(loadcase), stretch_range, num)


def _ranges(model, p, loadcase, stretch_range, num=2001, domain=False):
    """Stable intervals; with `domain`, the intervals where the model is defined (margin not NaN)."""
    lo, hi = float(stretch_range[0]), float(stretch_range[1])
    lam = np.exp(np.linspace(np.log(lo), np.log(hi), num))

    def ok(x):
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            m = np.asarray(_margin(model, p, loadcase, x))
            return ~np.isnan(m) if domain else m > 0.0

    flags = ok(lam)
    ranges = []
    start = lo if flags[0] else None
    for k in range(1, num):
        if flags[k] != flags[k - 1]:
            a, b = lam[k - 1], lam[k]
            fa = flags[k - 1]
            while b - a > 1e-10 * b:
                m = 0.5 * (a + b)
                if ok(m) == fa:
                    a = m
                else:
                    b = m
            edge = float(0.5 * (a + b))
            if flags[k]:
                start = edge
            else:
                ranges.append((start, edge))
                start = None
    if start is not None:
        ranges.append((start, hi))
    return ranges


@dataclass(frozen=True)
class StabilityReport:
    """Drucker-stable stretch ranges of a model in the three load cases.

    Attributes
    ----------
    model : str
    parameters : dict
        [MPa]
    stretch_range : (float, float)
        The stretches checked [-].
    ranges : dict
        Load case -> list of stable intervals ``(lo, hi)`` [-].
    domain : dict
        Load case -> list of intervals ``(lo, hi)`` [-] where the model is defined (all of the
        checked range but for a limiting-chain model: Gent beyond :math:`I_1 - 3 = J_m`). Outside
        them the model has no stress at all, which is reported as outside the domain, not as a
        Drucker instability.
    """

    model: str
    parameters: dict
    stretch_range: tuple[float, float]
    ranges: dict = field(default_factory=dict)
    domain: dict = field(default_factory=dict)

    def outside_domain(self, loadcase: str) -> list[tuple[float, float]]:
        """The stretch intervals of the checked range where the model is not defined."""
        return _complement(
            self.domain.get(check_loadcase(loadcase), [self.stretch_range]), self.stretch_range
        )

    @property
    def stable_everywhere(self) -> bool:
        """True if stable over the whole range in every load case."""
        lo, hi = self.stretch_range
        return all(r == [(lo, hi)] for r in self.ranges.values())

    def stable_between(self, loadcase: str, lo: float, hi: float) -> bool:
        """True if the model is stable for every stretch from `lo` to `hi` in `loadcase`."""
        return any(a <= lo and hi <= b for a, b in self.ranges[check_loadcase(loadcase)])

    def unstable_ranges(self, loadcase: str) -> list[tuple[float, float]]:
        """The intervals of the checked range where the model is defined but Drucker-unstable."""
        lc = check_loadcase(loadcase)
        bad = _complement(self.ranges[lc], self.stretch_range)
        out = []
        for a, b in bad:  # minus the parts outside the model's domain
            for c, d in self.domain.get(lc, [self.stretch_range]):
                lo, hi = max(a, c), min(b, d)
                if hi - lo > 1e-9 * hi:
                    out.append((lo, hi))
        return out

    def summary(self, loadcase: str) -> str:
        """The stable ranges as text, e.g. ``'0.615-10'``, ``'none'``, or for Gent
        ``'0.305-7.608 (outside the domain beyond 7.608)'``."""
        lc = check_loadcase(loadcase)
        r = self.ranges[lc]
        text = ", ".join(f"{a:.4g}-{b:.4g}" for a, b in r) if r else "none"
        out = self.outside_domain(lc)
        if out:
            lo, hi = self.stretch_range
            parts = [
                f"beyond {a:.4g}"
                if np.isclose(b, hi)
                else f"below {b:.4g}"
                if np.isclose(a, lo)
                else f"{a:.4g}-{b:.4g}"
                for a, b in out
            ]
            text += f" (outside the domain {', '.join(parts)})"
        return text

    def to_dict(self) -> dict:
        out = {lc: [[a, b] for a, b in r] for lc, r in self.ranges.items()}
        return out

    def domain_dict(self) -> dict:
        """Load case -> intervals outside the model's domain, as lists (JSON)."""
        return {lc: [[a, b] for a, b in self.outside_domain(lc)] for lc in self.ranges}

    def __str__(self) -> str:
        lines = [
            f"Drucker stability of {self.model}, stretch {self.stretch_range[0]:g} to {self.stretch_range[1]:g}:"
        ]
        lines += [f"  {lc:<12} stable {self.summary(lc)}" for lc in self.ranges]
        return "\n".join(lines)


def stability_report(
    model, parameters: dict, stretch_range: tuple[float, float] = DEFAULT_RANGE
) -> StabilityReport:
    """Stable ranges of `model` with `parameters` in uniaxial, equibiaxial and planar deformation.

    Parameters
    ----------
    model : str or HyperelasticModel
    parameters : dict
        [MPa]
    stretch_range : (float, float), default (0.1, 10)
        Stretches to check [-]; below 1 is compression.
    """
    model, p = _model_vector(model, parameters)
    ranges = {lc: _ranges(model, p, lc, stretch_range) for lc in LOADCASES}
    domain = {lc: _ranges(model, p, lc, stretch_range, domain=True) for lc in LOADCASES}
    return StabilityReport(model.name, model.parameters(p), tuple(map(float, stretch_range)), ranges, domain)


def _complement(intervals, rng):
    lo, hi = rng
    out, at = [], lo
    for a, b in intervals:
        if a > at:
            out.append((at, a))
        at = b
    if at < hi:
        out.append((at, hi))
    return out
