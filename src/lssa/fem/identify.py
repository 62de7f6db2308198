"""Identify uncertain section parameters of the FE model from a measured stiffness curve.

The real section is not published (its sizes are in Fig. 3 of [1], which we do not have). Given
a measured stiffness force FK(y) at zero pressure (Fig. 4 / Eq. 10, or a user's stiffness test),
:func:`fem_calibrate` fits the chosen section parameters, within bounds, so that the FE stiffness
case reproduces it: bounded nonlinear least squares (:func:`scipy.optimize.least_squares`,
trust-region reflective) on the residuals ``FK_FE(y_i) - FK_i`` [N], with a forward-difference
Jacobian (each column one FE run), standard errors from ``s² (JᵀJ)⁻¹`` with
``s² = Σ r² / (m - k)``, and the RMS residual. Each parameter is judged by the one criterion of
:mod:`lssa.identifiability`, the scale of a parameter being the width of its bounds (what the fit
may choose from). The identified model is then used, with no further fitting, for predictions (the
blind prediction of Figs 5 and 6).

Parameters that can be freed (:data:`FREE_PARAMETERS`): ``wall_thickness``, ``fold_fillet``,
``cap_thickness``, ``base_thickness`` (the ``[fem]`` table) and ``tie_stiffness`` (the ring
stiffness of the ``[ties]``, N/mm).

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", Fig. 4, Eq. 10.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..identifiability import Identifiability, assess, uncertainty
from .section import SectionSettings, section_settings
from .ties import TieSettings, tie_settings

__all__ = ["FREE_PARAMETERS", "FemCalibration", "fem_calibrate", "read_stiffness_csv"]

#: Section parameters that can be identified, with default bounds and units.
FREE_PARAMETERS: dict[str, tuple[float, float, str]] = {
    "wall_thickness": (0.3, 1.0, "mm"),
    "fold_fillet": (0.26, 1.0, "mm"),
    "cap_thickness": (0.5, 3.0, "mm"),
    "base_thickness": (0.5, 3.0, "mm"),
    "tie_stiffness": (0.0, 2000.0, "N/mm"),
}


def read_stiffness_csv(path) -> tuple[np.ndarray, np.ndarray]:
    """Read a stiffness test: columns ``extension [mm]`` and ``force [N]`` (``#`` comments allowed).

    Returns
    -------
    extension, force : numpy.ndarray
        [mm], [N]

    Raises
    ------
    InputError
        Missing file or columns, non-numeric or negative extensions.
    """
    import pandas as pd

    try:
        frame = pd.read_csv(path, comment="#")
    except FileNotFoundError:
        raise InputError("no such file", where=str(path)) from None
    except Exception as exc:  # noqa: BLE001 (pandas raises many kinds)
        raise InputError(f"not a CSV table ({exc})", where=str(path)) from None
    columns = {c.strip().lower(): c for c in frame.columns}
    try:
        y = pd.to_numeric(frame[columns["extension [mm]"]]).to_numpy(float)
        f = pd.to_numeric(frame[columns["force [N]".lower()]]).to_numpy(float)
    except KeyError:
        raise InputError(
            f"needs columns 'extension [mm]' and 'force [N]' (has {', '.join(frame.columns)})",
            where=str(path),
        ) from None
    except ValueError as exc:
        raise InputError(f"non-numeric value ({exc})", where=str(path)) from None
    if y.size < 2 or not (np.isfinite(y).all() and np.isfinite(f).all()) or (y < 0).any():
        raise InputError("needs at least two rows of finite values with extension >= 0", where=str(path))
    order = np.argsort(y)
    return y[order], f[order]


@dataclass(frozen=True)
class FemCalibration:
    """Section parameters of the FE model identified from a stiffness curve.

    Attributes
    ----------
    parameters, standard_errors : dict
        Fitted values and their standard errors, keyed by name (units in :data:`FREE_PARAMETERS`).
    bounds : dict
        The bounds of each free parameter.
    extension, measured, fitted : numpy.ndarray
        The data [mm], [N] and the identified FE stiffness force there [N].
    rmse : float
        RMS residual. [N]
    success : bool
        Converged, no parameter on a bound, and every parameter identifiable.
    message : str
    evaluations : int
        FE runs. [-]
    wall_time : float
        [s]
    actuator : Actuator
        The design with the fitted ``[fem]`` and ``[ties]`` values.
    identifiability : Identifiability or None
        Each parameter's verdict (:mod:`lssa.identifiability`): identified, not significant or
        not identifiable.
    """

    parameters: dict
    standard_errors: dict
    bounds: dict
    extension: np.ndarray = field(repr=False)
    measured: np.ndarray = field(repr=False)
    fitted: np.ndarray = field(repr=False)
    rmse: float
    success: bool
    message: str
    evaluations: int
    wall_time: float
    actuator: object = field(repr=False)
    identifiability: Identifiability | None = field(default=None, repr=False)

    @property
    def residual(self) -> np.ndarray:
        """FE minus measured at each extension. [N]"""
        return self.fitted - self.measured

    def to_frame(self):
        """One row per parameter: value, standard error, bounds, unit, on a bound, identifiability;
        plus the RMS residual."""
        import pandas as pd

        verdicts = self.identifiability.verdicts if self.identifiability is not None else {}
        rows = [
            {
                "parameter": k,
                "value": v,
                "standard error": self.standard_errors[k],
                "lower": self.bounds[k][0],
                "upper": self.bounds[k][1],
                "unit": FREE_PARAMETERS[k][2],
                "on bound": bool(np.isclose(v, self.bounds[k][0]) or np.isclose(v, self.bounds[k][1])),
                "identifiability": verdicts.get(k, ""),
            }
            for k, v in self.parameters.items()
        ]
        rows.append(
            {
                "parameter": "RMS residual",
                "value": self.rmse,
                "standard error": np.nan,
                "lower": np.nan,
                "upper": np.nan,
                "unit": "N",
                "on bound": False,
                "identifiability": "",
            }
        )
        return pd.DataFrame(rows)

    def plot(self, ax=None):
        """Measured and identified FE stiffness force against extension. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        ax.plot(self.extension, self.measured, "ks", label="measured")
        ax.plot(self.extension, self.fitted, "o-", label=f"FE identified (RMS {self.rmse:.3g} N)")
        ax.set(xlabel="extension y [mm]", ylabel="stiffness force $F_K$ [N]")
        ax.legend()
        return ax

    def design_toml(self) -> str:
        """The design file text with the identified values, each marked as identified."""
        from ..io.design import design_toml

        comments = {}
        verdicts = self.identifiability.verdicts if self.identifiability is not None else {}
        for k, v in self.parameters.items():
            table, key = ("ties", "stiffness") if k == "tie_stiffness" else ("fem", k)
            how = {
                "not identifiable": "NOT IDENTIFIABLE, fitted",
                "not significant": "not significant, fitted",
            }.get(verdicts.get(k), "identified")
            comments[f"{table}.{key}"] = (
                f"{how} by lssa fem-calibrate: {v:.4g} ± {self.standard_errors[k]:.2g} {FREE_PARAMETERS[k][2]}, "
                f"RMS residual {self.rmse:.3g} N over {len(self.extension)} points"
            )
        return design_toml(self.actuator, comments=comments)


def _apply(actuator, base: SectionSettings, ties: TieSettings, names, x):
    changes = {n: float(v) for n, v in zip(names, x) if n != "tie_stiffness"}
    settings = base.replace(**changes) if changes else base
    if "tie_stiffness" in names:
        ties = ties.replace(stiffness=float(x[list(names).index("tie_stiffness")]))
        if ties.levels == "none":
            ties = ties.replace(levels="all")
    return settings, ties


def _fitted_actuator(actuator, settings: SectionSettings, ties: TieSettings, names):
    from dataclasses import replace

    fem = dict(actuator.fem)
    for n in names:
        if n != "tie_stiffness":
            fem[n] = f"{getattr(settings, n):.6g} mm"
    tie_table = dict(actuator.ties) if actuator.ties is not None else None
    if "tie_stiffness" in names:
        tie_table = {k: v for k, v in (tie_table or {}).items() if k not in ("thickness", "width", "count")}
        tie_table["levels"] = ties.levels
        tie_table["stiffness"] = f"{ties.stiffness:.6g} N/mm"
    return replace(actuator, fem=fem, ties=tie_table)


def fem_calibrate(
    actuator,
    extension: Sequence[float],
    force: Sequence[float],
    *,
    free: Sequence[str] = ("wall_thickness",),
    bounds: Mapping[str, tuple[float, float]] | None = None,
    x0: Mapping[str, float] | None = None,
    settings: SectionSettings | None = None,
    ties: TieSettings | None = None,
    max_evaluations: int = 40,
    progress: Callable[[], None] | None = None,
) -> FemCalibration:
    """Fit section parameters so that the FE stiffness case reproduces a measured FK(y).

    Parameters
    ----------
    actuator : Actuator
    extension, force : sequence of float
        The measured stiffness curve: y [mm] (within the stroke) and FK [N].
    free : sequence of str
        Names from :data:`FREE_PARAMETERS`.
    bounds : mapping, optional
        ``name -> (low, high)``; default the bounds of :data:`FREE_PARAMETERS`.
    x0 : mapping, optional
        Start values (default: the design's, clipped into the bounds).
    settings, ties : optional
        Override the design's ``[fem]`` / ``[ties]`` tables.
    max_evaluations : int
        FE runs at most (the Jacobian's included). [-]
    progress : callable, optional
        Called after each FE run.

    Returns
    -------
    FemCalibration
        ``success`` False (with the reason) if the fit did not converge or a parameter is on a
        bound (then its standard error is not meaningful).

    Raises
    ------
    InputError
        Unknown parameter names, bounds that are not increasing, data outside the stroke.
    """
    from scipy.optimize import least_squares

    from .model import solve_case

    names = tuple(free)
    for n in names:
        if n not in FREE_PARAMETERS:
            raise InputError(f"free parameter {n!r}: must be one of {', '.join(FREE_PARAMETERS)}")
    if len(set(names)) != len(names):
        raise InputError(f"free parameters {', '.join(names)}: each at most once")
    y = np.asarray(extension, dtype=float)
    fk = np.asarray(force, dtype=float)
    if y.shape != fk.shape or y.ndim != 1 or y.size <= len(names):
        raise InputError(
            f"{y.size} points for {len(names)} free parameters: need more points than parameters, of equal length"
        )
    if (y < 0).any() or (y > actuator.geometry.stroke * (1 + 1e-12)).any():
        raise InputError(
            f"extensions {y.min():g}..{y.max():g} mm: must lie within the stroke 0..{actuator.geometry.stroke:.4g} mm"
        )
    base = settings or section_settings(actuator.fem, where=f"{actuator.name or 'design'}: [fem]")
    ties = ties or tie_settings(getattr(actuator, "ties", None), where=f"{actuator.name or 'design'}: [ties]")
    bnd = {n: tuple(map(float, (bounds or {}).get(n, FREE_PARAMETERS[n][:2]))) for n in names}
    for n, (lo, hi) in bnd.items():
        if not lo < hi:
            raise InputError(f"bounds of {n}: {lo:g} .. {hi:g} must increase")
    start = []
    for n in names:
        if x0 is not None and n in x0:
            v = float(x0[n])
        elif n == "tie_stiffness":
            v = ties.stiffness if ties.stiffness is not None else 50.0
        else:
            v = float(getattr(base, n))
        lo, hi = bnd[n]
        start.append(min(max(v, lo + 1e-3 * (hi - lo)), hi - 1e-3 * (hi - lo)))
    target = np.unique(y[y > 0])
    count = [0]
    cache: dict[tuple, np.ndarray] = {}

    def fe_fk(x):
        key = tuple(np.round(x, 12))
        if key in cache:
            return cache[key]
        s, t = _apply(actuator, base, ties, names, x)
        values = np.full(y.shape, 1e6)  # a section that cannot exist, or a step that failed: far off
        try:
            curve = solve_case(actuator, "stiffness", extension=target, settings=s, ties=t)
        except InputError:
            pass
        else:
            for i, v in enumerate(y):
                hit = np.flatnonzero(np.isclose(curve.extension, v))
                if hit.size:
                    values[i] = -curve.force[hit[0]]
        count[0] += 1
        if progress is not None:
            progress()
        cache[key] = values
        return values

    def residual(x):
        return fe_fk(x) - fk

    started = time.perf_counter()
    lo = np.array([bnd[n][0] for n in names])
    hi = np.array([bnd[n][1] for n in names])
    result = least_squares(
        residual,
        np.array(start),
        bounds=(lo, hi),
        method="trf",
        diff_step=1e-3,
        x_scale=np.maximum(np.abs(start), 1e-3),
        max_nfev=max_evaluations,
        xtol=1e-6,
        ftol=1e-8,
    )
    r = result.fun
    m, k = r.size, len(names)
    # the column-scaled SVD of lssa.identifiability (inf where the Jacobian is rank-deficient)
    se, corr, _, _ = uncertainty(result.jac, float(r @ r), m, k)
    values = {n: float(v) for n, v in zip(names, result.x)}
    errors = {n: float(e) for n, e in zip(names, se)}
    verdict = assess(
        values,
        errors,
        scale={n: bnd[n][1] - bnd[n][0] for n in names},
        correlation=corr,
        scale_text="the width of its bounds",
        units={n: FREE_PARAMETERS[n][2] for n in names},
    )
    on_bound = [
        n
        for n in names
        if np.isclose(values[n], bnd[n][0], rtol=1e-4) or np.isclose(values[n], bnd[n][1], rtol=1e-4)
    ]
    success = bool(result.success) and not on_bound and verdict.identifiable
    message = result.message if result.success else f"not converged: {result.message}"
    if on_bound:
        message += f"; {', '.join(on_bound)} on its bound (its standard error is not meaningful)"
    if verdict.not_identifiable:
        message += f"; NOT IDENTIFIABLE from these data: {verdict.describe()}"
    if verdict.not_significant:
        message += f"; not significant (indistinguishable from zero): {', '.join(verdict.not_significant)}"
    s, t = _apply(actuator, base, ties, names, result.x)
    return FemCalibration(
        parameters=values,
        standard_errors=errors,
        bounds=bnd,
        extension=y,
        measured=fk,
        fitted=fe_fk(result.x),
        rmse=float(math.sqrt(np.mean(r**2))),
        success=success,
        message=message,
        evaluations=count[0],
        wall_time=time.perf_counter() - started,
        actuator=_fitted_actuator(actuator, s, t, names),
        identifiability=verdict,
    )
