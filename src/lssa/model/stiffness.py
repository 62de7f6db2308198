"""Axial stiffness of the actuator: the polynomial FK(y) of Eq. 9 and its derivative (Eqs 9-12).

The stiffness force is what the unpressurised actuator resists an extension ``y`` with. The paper
measures it and fits a cubic (Fig. 4, Eq. 10); :func:`fit_stiffness` does that fit for any degree,
with standard errors, correlations and R², each coefficient judged by the one criterion of
:mod:`lssa.identifiability`, and :data:`PAPER_EQ10` is the paper's result.

Eq. 12 of the paper is the derivative of Eq. 10: 1.24443e-3 = 3 × 4.1481e-4 and
2.5730e-2 = 2 × 1.2865e-2.

>>> round(float(PAPER_EQ10.force(10.0)), 4)   # FK(10 mm), Eq. 10 [N]
22.2657
>>> PAPER_EQ10.derivative().coefficients      # Eq. 12 [N/mm]
(0.00124443, 0.02573, 2.0789)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..identifiability import Identifiability, assess

__all__ = ["StiffnessPolynomial", "StiffnessFit", "fit_stiffness", "PAPER_EQ10"]


@dataclass(frozen=True)
class StiffnessPolynomial:
    """Stiffness force FK(y) = a y³ + b y² + c y + d (Eq. 9), of any degree.

    Parameters
    ----------
    coefficients : tuple of float
        Highest power first (as :func:`numpy.polyval`). The coefficient of ``y**k`` is in
        [N/mm**k].
    source : str
        Where the coefficients come from.
    """

    coefficients: tuple[float, ...]
    source: str = field(default="", compare=False)

    def __post_init__(self) -> None:
        try:
            values = tuple(float(c) for c in self.coefficients)
        except (TypeError, ValueError):
            raise InputError(f"coefficients = {self.coefficients!r}: must be numbers") from None
        if not values:
            raise InputError("coefficients = (): a stiffness polynomial needs at least one coefficient")
        if not all(math.isfinite(c) for c in values):
            raise InputError(f"coefficients = {values}: must be finite")
        object.__setattr__(self, "coefficients", values)

    @property
    def degree(self) -> int:
        """Degree of the polynomial."""
        return len(self.coefficients) - 1

    def force(self, extension: ArrayLike) -> np.ndarray:
        """Stiffness force FK(y) (Eqs 9-10). [N]

        Parameters
        ----------
        extension : array_like
            y. [mm]
        """
        return np.polyval(self.coefficients, extension)

    def stiffness(self, extension: ArrayLike) -> np.ndarray:
        """Axial stiffness K_axial = dFK/dy (Eqs 11-12). [N/mm]

        Parameters
        ----------
        extension : array_like
            y. [mm]
        """
        return np.polyval(self.derivative().coefficients, extension)

    def derivative(self) -> "StiffnessPolynomial":
        """The polynomial of K_axial = dFK/dy (Eq. 11)."""
        n = self.degree
        coefficients = tuple(c * (n - i) for i, c in enumerate(self.coefficients[:-1])) or (0.0,)
        return StiffnessPolynomial(coefficients, source=f"d/dy of {self.source}" if self.source else "")

    def __str__(self) -> str:
        terms = []
        for i, c in enumerate(self.coefficients):
            power = self.degree - i
            terms.append(f"{c:+.6g}" + ("" if power == 0 else " y" if power == 1 else f" y^{power}"))
        return "FK(y) = " + " ".join(terms).lstrip("+") + "  [N, y in mm]"


#: Eq. 10 of the paper: the cubic fitted to the axial stiffness test (Fig. 4). [N, y in mm]
PAPER_EQ10 = StiffnessPolynomial(
    (4.1481e-4, 1.2865e-2, 2.0789, -0.2246),
    source="Abboodi, Analytical and Experimental Force Analysis of a Soft Linear Pneumatic Actuator, Eq. 10",
)


@dataclass(frozen=True)
class StiffnessFit:
    """A least-squares fit of a stiffness polynomial (the Fig. 4 procedure).

    Attributes
    ----------
    polynomial : StiffnessPolynomial
        The fitted FK(y).
    standard_errors : tuple of float
        One standard error per coefficient, highest power first. [N/mm**k]
    r2 : float
        Coefficient of determination. [-]
    rms : float
        Root-mean-square residual. [N]
    extension, force : numpy.ndarray
        The data fitted. [mm], [N]
    correlation : numpy.ndarray or None
        Correlation matrix of the coefficients, highest power first (None: not computed).
    """

    polynomial: StiffnessPolynomial
    standard_errors: tuple[float, ...]
    r2: float
    rms: float
    extension: np.ndarray = field(repr=False)
    force: np.ndarray = field(repr=False)
    correlation: np.ndarray | None = field(default=None, repr=False)

    @property
    def identifiability(self) -> Identifiability:
        """Each coefficient's verdict (:mod:`lssa.identifiability`), keyed ``"k3"``, ..., ``"k0"``
        (the coefficient of y**k). The scale of the coefficient of y**k is F_R / Y_R**k [N/mm**k],
        F_R the force range of the data and Y_R the largest extension: the coefficient that alone
        would span the measured forces at the largest extension."""
        n = self.polynomial.degree
        names = [f"k{k}" for k in range(n, -1, -1)]
        force_range = float(np.ptp(self.force)) if self.force.size else 0.0
        reach = float(np.max(np.abs(self.extension))) if self.extension.size else 0.0
        scales = {
            name: force_range / reach**k if reach > 0 else force_range
            for name, k in zip(names, range(n, -1, -1))
        }
        units = {
            name: "N" if k == 0 else "N/mm" if k == 1 else f"N/mm^{k}"
            for name, k in zip(names, range(n, -1, -1))
        }
        texts = {
            name: "the force range"
            if k == 0
            else "the force range per extension reached" + (f"^{k}" if k > 1 else "")
            for name, k in zip(names, range(n, -1, -1))
        }
        return assess(
            dict(zip(names, self.coefficients)),
            dict(zip(names, self.standard_errors)),
            scale=scales,
            correlation=self.correlation,
            scale_text=texts,
            units=units,
        )

    @property
    def success(self) -> bool:
        """True: a linear least-squares fit is solved exactly (QR), there is nothing to converge;
        False only if a coefficient or its standard error came out non-finite."""
        return bool(np.all(np.isfinite(self.coefficients)) and np.all(np.isfinite(self.standard_errors)))

    @property
    def status(self) -> int:
        """0 for an exact solve (as :attr:`success`), -3 for a non-finite value."""
        return 0 if self.success else -3

    @property
    def message(self) -> str:
        """One line on how the fit was solved, and what :attr:`identifiability` found."""
        found = self.identifiability
        flags = (
            f"; NOT IDENTIFIABLE from these data: {found.describe()}" if found.not_identifiable else ""
        ) + (
            f"; not significant (indistinguishable from zero): {', '.join(found.not_significant)}"
            if found.not_significant
            else ""
        )
        if self.success:
            return f"linear least squares (QR), exact; R² = {self.r2:.6g}, RMS {self.rms:.4g} N" + flags
        return (
            "linear least squares: a coefficient or standard error is not finite (too few distinct points?)"
            + flags
        )

    @property
    def coefficients(self) -> tuple[float, ...]:
        """The fitted coefficients, highest power first. [N/mm**k]"""
        return self.polynomial.coefficients

    @property
    def residuals(self) -> np.ndarray:
        """Measured minus fitted force. [N]"""
        return self.force - self.polynomial.force(self.extension)

    def to_frame(self):
        """The coefficients with their standard errors, units and verdicts (identified, not
        significant, not identifiable: :attr:`identifiability`), as a pandas DataFrame."""
        import pandas as pd

        n = self.polynomial.degree
        return pd.DataFrame(
            {
                "power": list(range(n, -1, -1)),
                "coefficient": self.coefficients,
                "standard error": self.standard_errors,
                "unit": [f"N/mm^{k}" if k > 1 else "N/mm" if k == 1 else "N" for k in range(n, -1, -1)],
                "identifiability": list(self.identifiability.verdicts.values()),
            }
        )

    def plot(self, ax=None):
        """Data and fitted FK(y), with K_axial on a second axis. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        y = np.linspace(min(0.0, self.extension.min()), self.extension.max(), 200)
        ax.plot(self.extension, self.force, "o", ms=4, label="measured")
        ax.plot(
            y,
            self.polynomial.force(y),
            "-",
            label=f"fit, degree {self.polynomial.degree} (R² = {self.r2:.4f})",
        )
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("stiffness force $F_K$ [N]")
        twin = ax.twinx()
        twin.plot(y, self.polynomial.stiffness(y), "--", color="C2", label="$K_{axial}$")
        twin.set_ylabel("axial stiffness $K_{axial}$ [N/mm]")
        lines = ax.get_legend_handles_labels()
        more = twin.get_legend_handles_labels()
        ax.legend(lines[0] + more[0], lines[1] + more[1], loc="upper left")
        return ax


def fit_stiffness(extension: ArrayLike, force: ArrayLike, degree: int = 3) -> StiffnessFit:
    """Fit FK(y) (Eq. 9) to measured (extension, force) points by linear least squares.

    Parameters
    ----------
    extension : array_like
        y, measured extensions at zero pressure. [mm]
    force : array_like
        The force the actuator resists with. [N]
    degree : int
        Degree of the polynomial (3 in the paper).

    Returns
    -------
    StiffnessFit
        Coefficients (highest power first) with standard errors and correlations from the
        covariance ``s² (XᵀX)⁻¹``, ``s²`` the residual variance on ``N - degree - 1`` degrees of
        freedom, each coefficient judged by :mod:`lssa.identifiability`.

    Raises
    ------
    InputError
        For NaN, mismatched lengths, a negative degree, or fewer points than coefficients.

    Examples
    --------
    >>> y = np.linspace(0, 40, 9)
    >>> fit = fit_stiffness(y, PAPER_EQ10.force(y))
    >>> np.allclose(fit.coefficients, PAPER_EQ10.coefficients), round(fit.r2, 12)
    (True, 1.0)
    """
    y = np.asarray(extension, dtype=float).ravel()
    f = np.asarray(force, dtype=float).ravel()
    if isinstance(degree, bool) or int(degree) != degree or degree < 0:
        raise InputError(f"degree = {degree!r}: must be a whole number >= 0")
    degree = int(degree)
    if y.shape != f.shape:
        raise InputError(f"extension has {y.size} values but force has {f.size}")
    for name, values in (("extension", y), ("force", f)):
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise InputError(f"{name}[{bad[0]}] = {values[bad[0]]}: must be a finite number")
    n_coef = degree + 1
    if y.size < n_coef:
        raise InputError(f"{y.size} points: a degree-{degree} polynomial needs at least {n_coef}")
    if np.unique(y).size < n_coef:
        raise InputError(
            f"{np.unique(y).size} distinct extensions: a degree-{degree} polynomial needs at least {n_coef}"
        )

    # Scale y to [-1, 1]-ish columns so that the normal matrix stays well conditioned.
    scale = float(np.max(np.abs(y))) or 1.0
    powers = np.arange(degree, -1, -1)
    design = (y[:, None] / scale) ** powers
    q, r = np.linalg.qr(design)
    scaled = np.linalg.solve(r, q.T @ f)
    coefficients = scaled / scale**powers
    residual = f - design @ scaled
    dof = y.size - n_coef
    variance = float(residual @ residual) / dof if dof > 0 else math.nan
    r_inv = np.linalg.inv(r)
    errors = np.sqrt(variance * np.sum(r_inv**2, axis=1)) / scale**powers
    # (XᵀX)⁻¹ = R⁻¹ R⁻ᵀ of the scaled columns: the correlation does not depend on the scaling
    gram_inv = r_inv @ r_inv.T
    d = np.sqrt(np.diag(gram_inv))
    correlation = gram_inv / np.outer(d, d) if dof > 0 else np.full((n_coef, n_coef), np.nan)
    total = float(np.sum((f - f.mean()) ** 2))
    r2 = 1.0 - float(residual @ residual) / total if total > 0 else math.nan
    rms = float(np.sqrt(np.mean(residual**2)))
    return StiffnessFit(
        StiffnessPolynomial(tuple(coefficients), source="least-squares fit"),
        tuple(float(e) for e in errors),
        r2,
        rms,
        y,
        f,
        correlation,
    )
