"""Whether the data pin each fitted parameter: the one criterion every fit of lssa applies.

Every fit of lssa (:func:`lssa.materials.fit`, :func:`lssa.dynamics.hysteresis.fit_hysteresis`,
:func:`lssa.fit_stiffness`, :func:`lssa.identify.calibrate.calibrate`,
:func:`lssa.fem.identify.fem_calibrate`) estimates standard errors and correlations from the
Jacobian at the optimum (``cov = s² (JᵀJ)⁻¹``, :func:`uncertainty`) and judges each fitted
parameter with :func:`assess`. A parameter is

**not identifiable** (the data cannot pin it) when any of

(a) its standard error is more than :data:`RELATIVE_LIMIT` = 10 times its value **and** more than
    :data:`SCALE_LIMIT` = 10 times the fit's natural magnitude of that parameter (its *scale*);
(b) its standard error is not finite (the Jacobian is rank-deficient, or no degrees of freedom
    are left);
(c) its correlation with another fitted parameter exceeds :data:`CORRELATION_LIMIT` = 0.99 in
    magnitude;

**not significant** (indistinguishable from zero) when none of these holds but its standard
error exceeds its value: a small term the data do not show, which a simpler model could drop;

**identified** otherwise.

Why these thresholds. A standard error ten times the value means a t-ratio below 0.1: the
one-standard-error interval spans zero and the value ten times over. That alone is also what a
negligible term looks like (Mooney-Rivlin's C01 = -0.0008 ± 0.005 MPa on Treloar's rubber), which
is why (a) also asks for the standard error to be large on the fit's own scale: ten times the
magnitude that parameter has in the fit, e.g. ten times the initial shear modulus for a modulus of a
rubber (Ogden-2's mu2 = -76 ± 944 MPa, on a rubber of 0.4 MPa: 2,400 times). Such a parameter can
change the fitted curve by more than all the data show, which a negligible one cannot. The
correlation limit 0.99 is a variance inflation 1/(1 - r²) of 50: each standard error is then at
least 7 times what it would be with the other parameter known, the data determine a combination
of the two, not each. 0.99 is also the limit :mod:`lssa.identify.calibrate` has always used.

Each fit documents its scales (the unit of a scale is the parameter's unit): the initial shear
modulus for a material's moduli and 1 for its exponents; the force range over the input range
(and its powers) for a hysteresis or stiffness fit; the starting design's values for a calibration;
the width of the bounds for an FE calibration.

>>> import numpy as np
>>> r = assess({"mu1": 0.0215, "mu2": -76.2, "C01": -8.5e-4},
...            {"mu1": 0.0051, "mu2": 944.0, "C01": 5.1e-3}, scale=0.4)
>>> r.verdicts
{'mu1': 'identified', 'mu2': 'not identifiable', 'C01': 'not significant'}
>>> r.identifiable, r.not_identifiable, r.not_significant
(False, ('mu2',), ('C01',))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = [
    "RELATIVE_LIMIT",
    "SCALE_LIMIT",
    "CORRELATION_LIMIT",
    "IDENTIFIABLE_COND",
    "IDENTIFIED",
    "NOT_SIGNIFICANT",
    "NOT_IDENTIFIABLE",
    "Finding",
    "Identifiability",
    "assess",
    "uncertainty",
]

#: (a): a standard error more than this many times the value ...
RELATIVE_LIMIT = 10.0
#: ... and more than this many times the parameter's scale makes it not identifiable.
SCALE_LIMIT = 10.0
#: (c): a correlation above this in magnitude makes both parameters not identifiable.
CORRELATION_LIMIT = 0.99
#: Condition number of the column-scaled Jacobian above which :func:`uncertainty` takes it as
#: rank-deficient (the covariance would be lost in rounding): standard errors inf, case (b).
IDENTIFIABLE_COND = 1e10

IDENTIFIED = "identified"
NOT_SIGNIFICANT = "not significant"
NOT_IDENTIFIABLE = "not identifiable"


@dataclass(frozen=True)
class Finding:
    """What :func:`assess` found for one parameter.

    Attributes
    ----------
    name : str
    value, standard_error, scale : float
        In the parameter's unit; `scale` is the fit's natural magnitude of it.
    verdict : str
        :data:`IDENTIFIED`, :data:`NOT_SIGNIFICANT` or :data:`NOT_IDENTIFIABLE`.
    reason : str
        Why, in words ("" for an identified parameter).
    large : bool
        Case (a) holds.
    correlated : tuple of (str, float)
        Case (c): the other parameters correlated with this one beyond the limit, with r.
    """

    name: str
    value: float
    standard_error: float
    scale: float
    verdict: str
    reason: str = ""
    large: bool = False
    correlated: tuple = ()

    def to_dict(self) -> dict:
        """Verdict, reason, and the numbers it rests on (NaN and inf kept as floats)."""
        return {
            "verdict": self.verdict,
            "reason": self.reason,
            "value": self.value,
            "standard error": self.standard_error,
            "scale": self.scale,
        }


@dataclass(frozen=True)
class Identifiability:
    """The verdict on every fitted parameter of one fit (:func:`assess`).

    Attributes
    ----------
    findings : tuple of Finding
        One per parameter, in the fit's order.
    """

    findings: tuple[Finding, ...]

    @property
    def verdicts(self) -> dict[str, str]:
        """Parameter -> verdict."""
        return {f.name: f.verdict for f in self.findings}

    @property
    def not_identifiable(self) -> tuple[str, ...]:
        """Names of the parameters the data cannot pin."""
        return tuple(f.name for f in self.findings if f.verdict == NOT_IDENTIFIABLE)

    @property
    def not_significant(self) -> tuple[str, ...]:
        """Names of the parameters indistinguishable from zero (but small on the fit's scale)."""
        return tuple(f.name for f in self.findings if f.verdict == NOT_SIGNIFICANT)

    @property
    def identifiable(self) -> bool:
        """True if no parameter is :data:`NOT_IDENTIFIABLE`."""
        return not self.not_identifiable

    def __getitem__(self, name: str) -> Finding:
        for f in self.findings:
            if f.name == name:
                return f
        raise KeyError(name)

    def messages(self) -> list[str]:
        """One line per flagged parameter, ``"<name>: <verdict>: <reason>"``; identified ones say nothing."""
        return [f"{f.name}: {f.verdict}: {f.reason}" for f in self.findings if f.verdict != IDENTIFIED]

    def describe(self) -> str:
        """The parameters not identifiable and why, each reason once ("" if none), e.g.
        ``"mu2 = -76.22 ± 944 MPa: the standard error is ...; correlated beyond 0.99: mu2 and alpha2
        (-1.0000): the data determine only a combination"``."""
        parts, pairs = [], []
        for f in self.findings:
            if f.verdict != NOT_IDENTIFIABLE:
                continue
            if not math.isfinite(f.standard_error):
                parts.append(f"{f.name}: no finite standard error")
            elif f.large:
                parts.append(f"{f.name} = {f.reason.split('; correlated with ')[0]}")
            pairs += [
                (f.name, other, r)
                for other, r in f.correlated
                if not any(p[:2] == (other, f.name) for p in pairs)
            ]
        if pairs:
            parts.append(
                f"correlated beyond {CORRELATION_LIMIT:g}: "
                + ", ".join(f"{a} and {b} ({r:+.4f})" for a, b, r in pairs)
                + (
                    ": the data determine only a combination"
                    if len(pairs) == 1
                    else ": the data determine only combinations"
                )
            )
        return "; ".join(parts)

    def summary(self) -> str:
        """One line: which parameters are not identifiable and which not significant ("" if none)."""
        parts = []
        if self.not_identifiable:
            parts.append(f"NOT IDENTIFIABLE: {', '.join(self.not_identifiable)}")
        if self.not_significant:
            parts.append(f"not significant (indistinguishable from zero): {', '.join(self.not_significant)}")
        return "; ".join(parts)

    def to_dict(self) -> dict:
        """Parameter -> :meth:`Finding.to_dict` (JSON via the CLI, which spells NaN and inf)."""
        return {f.name: f.to_dict() for f in self.findings}


def _number(x: float) -> str:
    return f"{x:.3g}" if math.isfinite(x) else str(x)


def assess(
    values: Mapping[str, float],
    standard_errors: Mapping[str, float],
    *,
    scale: float | Mapping[str, float],
    correlation: Sequence[Sequence[float]] | np.ndarray | None = None,
    scale_text: str | Mapping[str, str] = "the fit's scale",
    units: Mapping[str, str] | None = None,
) -> Identifiability:
    """Judge each fitted parameter by the criterion of this module.

    Parameters
    ----------
    values, standard_errors : mapping
        Parameter -> value and its standard error, in the same order (the order of the rows of
        `correlation`).
    scale : float or mapping
        The fit's natural magnitude of each parameter, in its unit (one number for all, or one per
        name). A scale that is not a positive finite number leaves only the relative test of (a).
    correlation : array_like, optional
        The parameters' correlation matrix; NaN entries (no covariance) are left to (b).
    scale_text : str or mapping
        What the scale is, for the reasons ("the initial shear modulus 0.401 MPa").
    units : mapping, optional
        Parameter -> unit, for the reasons.

    Returns
    -------
    Identifiability

    Examples
    --------
    The four branches on hand-made numbers: (a) a huge standard error, (b) none, (c) a correlation
    of 0.995, and a small term that is merely not significant.

    >>> r = assess({"a": 1.0, "b": 2.0, "c": 3.0, "d": 0.01, "e": 5.0},
    ...            {"a": 50.0, "b": float("inf"), "c": 0.1, "d": 0.02, "e": 0.1}, scale=1.0,
    ...            correlation=[[1, 0, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 1, 0, 0.995],
    ...                         [0, 0, 0, 1, 0], [0, 0, 0.995, 0, 1]])
    >>> r.verdicts
    {'a': 'not identifiable', 'b': 'not identifiable', 'c': 'not identifiable', 'd': 'not significant', 'e': 'not identifiable'}
    >>> r["c"].reason
    'correlated with e at +0.9950: the data determine only a combination'
    """
    names = list(values)
    if list(standard_errors) != names:
        raise ValueError(
            f"values ({', '.join(names)}) and standard errors ({', '.join(standard_errors)}) name different parameters"
        )
    units = dict(units or {})
    corr = None if correlation is None else np.asarray(correlation, dtype=float)
    if corr is not None and corr.shape != (len(names), len(names)):
        raise ValueError(f"correlation of shape {corr.shape} for {len(names)} parameters")
    findings = []
    for i, name in enumerate(names):
        value, se = float(values[name]), float(standard_errors[name])
        s = float(scale[name]) if isinstance(scale, Mapping) else float(scale)
        what = scale_text[name] if isinstance(scale_text, Mapping) else scale_text
        unit = f" {units[name]}" if units.get(name, "-") not in ("", "-") else ""
        s_ok = math.isfinite(s) and s > 0
        reasons, large, correlated = [], False, []
        if not math.isfinite(se):
            reasons.append("no finite standard error: the data do not determine it")
        else:
            large = se > RELATIVE_LIMIT * abs(value) and (se > SCALE_LIMIT * s if s_ok else True)
            if large:
                reasons.append(
                    f"{value:.4g} ± {se:.3g}{unit}: the standard error is "
                    + (
                        f"{se / abs(value):.3g} times the value"
                        if value != 0
                        else "not small beside a value of 0"
                    )
                    + (f" and {se / s:.3g} times {what} ({_number(s)}{unit})" if s_ok else "")
                )
        if corr is not None:
            for j, other in enumerate(names):
                r = corr[i, j]
                if j != i and math.isfinite(r) and abs(r) > CORRELATION_LIMIT:
                    correlated.append((other, float(r)))
                    reasons.append(
                        f"correlated with {other} at {r:+.4f}: the data determine only a combination"
                    )
        if reasons:
            findings.append(
                Finding(name, value, se, s, NOT_IDENTIFIABLE, "; ".join(reasons), large, tuple(correlated))
            )
        elif se > abs(value):
            findings.append(
                Finding(
                    name,
                    value,
                    se,
                    s,
                    NOT_SIGNIFICANT,
                    f"{value:.4g} ± {se:.3g}{unit}: the standard error exceeds the value (indistinguishable from zero)"
                    + (f", but only {se / s:.2g} times {what} ({_number(s)}{unit})" if s_ok else ""),
                )
            )
        else:
            findings.append(Finding(name, value, se, s, IDENTIFIED))
    return Identifiability(tuple(findings))


def uncertainty(jacobian, objective: float, points: int, parameters: int):
    """Standard errors, correlation, rank and undetermined directions from the Jacobian at the optimum.

    ``cov = s² (JᵀJ)⁻¹`` with ``s² = objective / (points - parameters)``. The columns of J are
    scaled to unit norm first (parameters of very different size, e.g. MR9's C03 and C10, would
    otherwise give a condition number of JᵀJ of 1e20 for a well-posed fit); the covariance follows
    from the SVD of the scaled J, never from JᵀJ. A scaled condition number above
    :data:`IDENTIFIABLE_COND`, a zero column, a non-finite J, or no degrees of freedom make the
    standard errors inf and the correlation NaN (case (b) of :func:`assess`).

    Parameters
    ----------
    jacobian : array_like, shape (m, n)
        d(residual)/d(parameter) at the optimum.
    objective : float
        Sum of squared residuals there.
    points, parameters : int
        m and n, for the degrees of freedom.

    Returns
    -------
    se : ndarray (n,), corr : ndarray (n, n), rank : int, null : ndarray (k, n)
        `null` holds the undetermined directions in parameter units (rows), empty if the rank is full.

    Examples
    --------
    A straight line through x = 0..3 with s² = 1: (JᵀJ)⁻¹ = [[0.7, -0.3], [-0.3, 0.2]].

    >>> J = np.array([[1.0, 0.0], [1.0, 1.0], [1.0, 2.0], [1.0, 3.0]])
    >>> se, corr, rank, null = uncertainty(J, 2.0, 4, 2)
    >>> se.round(4).tolist(), round(float(corr[0, 1]), 4), rank
    ([0.8367, 0.4472], -0.8018, 2)
    """
    J = np.asarray(jacobian, dtype=float)
    n = J.shape[1]
    inf = np.full(n, np.inf), np.full((n, n), np.nan)
    if not np.all(np.isfinite(J)):
        return (*inf, 0, np.zeros((0, n)))
    c = np.sqrt(np.einsum("mj,mj->j", J, J))
    scale = np.where(c > 0, c, 1.0)
    _, S, Vt = np.linalg.svd(J / scale, full_matrices=True)
    S = np.concatenate([S, np.zeros(n - S.size)])
    rank = int(np.sum(S > S[0] / IDENTIFIABLE_COND)) if S[0] > 0 else 0
    if rank < n:
        null = Vt[rank:] / scale  # directions that leave the residuals unchanged, parameter units
        return (*inf, rank, null)
    dof = points - parameters
    s2 = objective / dof if dof > 0 else np.nan
    cov = (Vt.T / S**2) @ Vt / np.outer(scale, scale)  # (JᵀJ)^-1
    se = np.sqrt(np.abs(np.diag(cov)) * s2)
    if not np.all(np.isfinite(se)):
        return (*inf, rank, np.zeros((0, n)))
    d = np.sqrt(np.abs(np.diag(cov)))
    return se, cov / np.outer(d, d), rank, np.zeros((0, n))
