"""What a material fit returns, and what it says about itself (:class:`MaterialFit`,
:class:`ModelComparison`): convergence, identifiability, degeneracy, Drucker stability, warnings.

The fit itself is :mod:`lssa.materials.fitting`; the figures are :mod:`lssa.materials.plots`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..identifiability import Identifiability, assess
from .data import _fit_mask
from .loadcases import LOADCASES
from .models import HyperelasticModel, get_model
from .stability import DEFAULT_RANGE, StabilityReport, stability_report

__all__ = ["MaterialFit", "ModelComparison", "material_identifiability"]


def material_identifiability(
    model, parameters: dict, standard_errors: dict, correlation=None
) -> Identifiability:
    """The one criterion (:mod:`lssa.identifiability`) on a material fit's parameters.

    The scale of a modulus [MPa] is the magnitude of the fit's initial shear modulus
    (:meth:`HyperelasticModel.initial_shear_modulus`, e.g. ½ Σ mu_p alpha_p for Ogden): what
    the data show of the material's stiffness, whatever the split between terms. The scale of an
    exponent or a limit [-] (alpha_p, lambda_m, Jm) is 1: a standard error of 10 on an exponent
    (2 is neo-Hookean) moves the curve beyond anything a tensile test shows.
    """
    m = get_model(model)
    with np.errstate(all="ignore"):
        try:
            mu0 = abs(float(m.initial_shear_modulus(**parameters)))
        except (ValueError, ArithmeticError):
            mu0 = float("nan")
    scales = {k: 1.0 if m.parameter_unit(k) == "-" else mu0 for k in parameters}
    texts = {
        k: "the order of an exponent" if m.parameter_unit(k) == "-" else "the fit's initial shear modulus"
        for k in parameters
    }
    return assess(
        dict(parameters),
        {k: standard_errors[k] for k in parameters},
        scale=scales,
        correlation=correlation,
        scale_text=texts,
        units={k: m.parameter_unit(k) for k in parameters},
    )


@dataclass(frozen=True, eq=False)
class MaterialFit:
    """The result of :func:`fit`.

    Attributes
    ----------
    model : str
        Model name; ``get_model(fit.model).stress(lc, stretch, **fit.parameters)`` evaluates it.
    parameters : dict
        Best parameters, keyed like the model's keyword arguments [MPa, or - for exponents].
    standard_errors : dict
        Their standard errors (same units); inf where not identifiable from the data.
        Computed from the SVD of the column-scaled Jacobian at the optimum.
    correlation : numpy.ndarray
        Correlation matrix of the parameters, in ``parameters`` order.
    error : {"relative", "absolute"}
        The residuals minimized.
    objective : float
        Sum of squared weighted residuals at the best point ([-] relative, [MPa²] absolute).
    rms : dict
        Load case -> RMS of the absolute stress error over the fitted points [MPa].
    r2 : float
        Coefficient of determination of the stresses, all fitted points together.
    r2_by_loadcase : dict
        Load case -> R².
    converged : bool
        True only if the optimizer reported convergence.
    message : str
        The optimizer's message, and for multi-start fits how many starts reached the best.
    starts, starts_at_best : int
        Number of starts, and how many of them reached the best objective (within 1e-6).
    nfev : int
        Evaluations of the residuals, all starts together.
    data : tuple of LoadCaseData
        The data fitted (with strain ranges applied through `strain_range`).
    strain_range : tuple or dict or None
        The strain range applied to data sets without their own.
    identifiable : bool
        False if the data cannot determine all parameters: the column-scaled Jacobian at the
        optimum has rank below the number of parameters (condition number above
        :data:`IDENTIFIABLE_COND`), the standard errors are not finite, or a parameter is not
        identifiable by the one criterion of :mod:`lssa.identifiability` (a standard error more
        than 10 times its value and 10 times the initial shear modulus, or a correlation above
        0.99; see :attr:`identifiability`). Such a fit has status ``"not identifiable"``: another
        split of the parameters fits the data equally well.
    unidentified : str
        For a fit that is not identifiable, which parameters or combination the data do and do
        not determine, e.g. ``"rank 1 of 2: the data determine C10 and C01 only as C10 + 1·C01"``,
        or ``"mu2: not identifiable: -76.22 ± 944 MPa: ..."``.
    rank : int
        Rank of the column-scaled Jacobian at the optimum.
    """

    model: str
    parameters: dict
    standard_errors: dict
    correlation: np.ndarray
    error: str
    objective: float
    rms: dict
    r2: float
    r2_by_loadcase: dict
    converged: bool
    message: str
    starts: int = 1
    starts_at_best: int = 1
    nfev: int = 0
    data: tuple = field(default=(), repr=False)
    strain_range: object = field(default=None, repr=False)
    identifiable: bool = True
    unidentified: str = ""
    rank: int = -1

    @cached_property
    def identifiability(self) -> Identifiability:
        """Each parameter's verdict by the one criterion (:func:`material_identifiability`):
        identified, not significant (indistinguishable from zero) or not identifiable."""
        return material_identifiability(self.model, self.parameters, self.standard_errors, self.correlation)

    def _identified(self) -> bool:
        return bool(self.identifiable) and self.identifiability.identifiable

    @property
    def success(self) -> bool:
        """True if the optimizer converged (scipy's ``OptimizeResult.success``); see :attr:`status`
        for the verdict on the fit, which needs more (identifiable, not degenerate, stable)."""
        return bool(self.converged)

    @property
    def model_object(self) -> HyperelasticModel:
        return get_model(self.model)

    def stress(self, loadcase: str, stretch):
        """The fitted model's nominal stress [MPa] at `stretch` in `loadcase`."""
        return self.model_object.stress(loadcase, stretch, **self.parameters)

    @cached_property
    def stability(self) -> StabilityReport:
        """Drucker-stable ranges over stretch 0.1-10 in the three load cases."""
        return stability_report(self.model, self.parameters, DEFAULT_RANGE)

    @property
    def stable_on_data(self) -> bool:
        """True if the model is Drucker-stable at every stretch between the fitted data's extremes."""
        for d in self.data:
            lam = d.stretch[_fit_mask(d, self.strain_range)]
            lo, hi = min(lam.min(), 1.0), max(lam.max(), 1.0)
            if not self.stability.stable_between(
                d.loadcase, max(lo, DEFAULT_RANGE[0]), min(hi, DEFAULT_RANGE[1])
            ):
                return False
        return True

    @property
    def degenerate(self) -> list[str]:
        """Why the fitted parameters are degenerate (model-specific, e.g. an Ogden term with
        negligible μ·α); empty if not."""
        return self.model_object.degenerate_terms(self.model_object.vector(self.parameters))

    @property
    def unstable_beyond_data(self) -> list[str]:
        """Load cases (with the stretch ranges) where the model is Drucker-unstable outside the data,
        within stretch 0.1-10, e.g. ``["equibiaxial above 3.57"]``; domain limits excluded."""
        out = []
        for lc in LOADCASES:
            bad = [(a, b) for a, b in self.stability.unstable_ranges(lc)]
            if bad:
                out.append(
                    f"{lc} " + ", ".join(_range_text(a, b, self.stability.stretch_range) for a, b in bad)
                )
        return out

    @property
    def status(self) -> str:
        """The fit's verdict, the first that applies:

        ``"NOT CONVERGED"`` (the optimizer did not converge), ``"not identifiable"`` (rank-deficient
        Jacobian, non-finite standard errors, or a parameter the one criterion flags: see
        :attr:`unidentified` and :attr:`identifiability`), ``"degenerate"`` (see
        :attr:`degenerate`), ``"unstable"`` (Drucker-unstable within the data), ``"ok"``.
        Only ``"ok"`` is a trustworthy fit; it may still be unstable beyond the data
        (:attr:`unstable_beyond_data`), and a parameter of it may be not significant (a small
        term indistinguishable from zero, :attr:`identifiability`).
        """
        if not self.converged:
            return "NOT CONVERGED"
        if not self._identified():
            return "not identifiable"
        if self.degenerate:
            return "degenerate"
        return "ok" if self.stable_on_data else "unstable"

    @property
    def trustworthy(self) -> bool:
        """True if the status is ``"ok"``."""
        return self.status == "ok"

    @property
    def warnings(self) -> list[str]:
        """One line per reason not to trust the fit (or its card) beyond the data; empty if none."""
        out = []
        if not self.converged:
            out.append(f"{self.model}: the fit did NOT converge (best point found is shown)")
        if not self.identifiable:
            out.append(f"{self.model}: not identifiable from these data: {self.unidentified}")
        elif not self.identifiability.identifiable:
            out.append(f"{self.model}: not identifiable from these data: {self.identifiability.describe()}")
        for reason in self.degenerate:
            out.append(f"{self.model}: degenerate: {reason}")
        if self.converged and not self.stable_on_data:
            out.append(f"{self.model}: Drucker-unstable within the data")
        beyond = self.unstable_beyond_data
        if beyond:
            out.append(f"{self.model}: unstable beyond the data: {'; '.join(beyond)}")
        return out

    def to_dict(self) -> dict:
        """A JSON-serializable summary (the CLI's JSON output for one model)."""
        return {
            "parameters": dict(self.parameters),
            "standard errors": {k: float(v) for k, v in self.standard_errors.items()},
            "rms [MPa]": dict(self.rms),
            "r2": self.r2,
            "error": self.error,
            "objective": self.objective,
            "converged": self.converged,
            "status": self.status,
            "identifiable": self.identifiable,
            "unidentified": self.unidentified,
            "identifiability": self.identifiability.to_dict(),
            "degenerate": self.degenerate,
            "warnings": self.warnings,
            "message": self.message,
            "starts": self.starts,
            "starts at best": self.starts_at_best,
            "stable": {
                "on data": self.stable_on_data,
                "everywhere": self.stability.stable_everywhere,
                "stretch range": list(self.stability.stretch_range),
                "ranges": self.stability.to_dict(),
                "outside the model's domain": self.stability.domain_dict(),
            },
        }

    def to_frame(self):
        """One row per parameter: value, standard error (pandas.DataFrame)."""
        import pandas as pd

        return pd.DataFrame(
            {
                "value": pd.Series(self.parameters),
                "standard error": pd.Series(self.standard_errors),
            }
        ).rename_axis(f"{self.model} [MPa]")

    def __str__(self) -> str:
        lines = [f"{self.model}: {self.status}, {self.error} error, objective {self.objective:.6g}"]
        lines += [f"  {k:<9} = {v: .6g}  ± {self.standard_errors[k]:.3g}" for k, v in self.parameters.items()]
        lines += [f"  rms {lc:<12} {v:.4g} MPa" for lc, v in self.rms.items()]
        lines.append(f"  r2 = {self.r2:.6f}; {self.message}")
        return "\n".join(lines)

    def plot(self, ax=None, *, color=None, label=None, data=True):
        """Data (markers) and the fitted model (solid where stable, dashed where unstable), every
        load case on one axes. Returns the axes (:meth:`plot_loadcases` draws one per load case).
        """
        from .plots import plot_fit, single_axes

        return plot_fit(self, single_axes(ax), color=color, label=label, data=data, one=True)

    def plot_loadcases(self, axes=None, *, color=None, label=None, data=True) -> list:
        """As :meth:`plot`, one axes per load case of the data (new ones if omitted). Returns the list."""
        from .plots import axes_for, plot_fit

        return plot_fit(
            self, axes_for(axes, [d.loadcase for d in self.data]), color=color, label=label, data=data
        )


def _range_text(a, b, rng):
    if np.isclose(b, rng[1]):
        return f"above {a:.4g}"
    if np.isclose(a, rng[0]):
        return f"below {b:.4g}"
    return f"{a:.4g}-{b:.4g}"


@dataclass(frozen=True, eq=False)
class ModelComparison:
    """Fits of several models to the same data, ranked (see :meth:`ranking`).

    Attributes
    ----------
    fits : dict
        Model name -> :class:`MaterialFit`.
    """

    fits: dict

    def ranking(self) -> list[str]:
        """Model names, best first: converged before not converged, identifiable before not
        identifiable (:attr:`MaterialFit.status`), not degenerate before degenerate, stable over the data before unstable,
        then by the objective (the fits' common error measure)."""
        return sorted(
            self.fits,
            key=lambda k: (
                not self.fits[k].converged,
                not self.fits[k]._identified(),
                bool(self.fits[k].degenerate),
                not self.fits[k].stable_on_data,
                self.fits[k].objective,
            ),
        )

    def by_error(self) -> list[str]:
        """Model names by objective only, best first."""
        return sorted(self.fits, key=lambda k: self.fits[k].objective)

    def to_frame(self):
        """One row per model in ranking order: status, objective, RMS per load case, R², stable ranges."""
        import pandas as pd

        rows = []
        for rank, name in enumerate(self.ranking(), 1):
            f = self.fits[name]
            row = {"rank": rank, "model": name, "status": f.status, "objective": f.objective, "r2": f.r2}
            row.update({f"rms {lc} [MPa]": v for lc, v in f.rms.items()})
            row.update({f"stable {lc}": f.stability.summary(lc) for lc in LOADCASES})
            rows.append(row)
        return pd.DataFrame(rows).set_index("model")

    def plot(self, ax=None):
        """Data and every model's fit, all load cases on one axes (dashed where unstable).

        Returns the axes; :meth:`plot_loadcases` draws one axes per load case.
        """
        from .plots import plot_comparison, single_axes

        return plot_comparison(self, single_axes(ax), one=True)

    def plot_loadcases(self, axes=None) -> list:
        """Data and every model's fit, one axes per load case. Returns the list of axes.

        Each model has its own colour and marker-free line style from a cycle of 20 colours
        (matplotlib's ``tab20``) times 4 line styles, so up to 80 models are distinct; one legend
        is drawn to the right of the last axes, outside the curves.
        """
        from .plots import axes_for, plot_comparison

        first = next(iter(self.fits.values()))
        return plot_comparison(self, axes_for(axes, [d.loadcase for d in first.data]))
