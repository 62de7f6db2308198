"""Identify uncertain section parameters of the FE model from a measured stiffness curve.

The real section is not published (its sizes are in Fig. 3 of [1], which we do not have). Given
a measured stiffness force FK(y) at zero pressure (Fig. 4 / Eq. 10, or a user's stiffness test),
:func:`fem_calibrate` fits the chosen section parameters, within bounds, so that the FE stiffness
case reproduces it: bounded nonlinear least squares (:func:`scipy.optimize.least_squares`,
trust-region reflective) on the residuals ``FK_FE(y_i) - FK_i`` [N], with a forward-difference
Jacobian (each column one FE run). Standard errors and correlations come from the column-scaled
SVD of :func:`lssa.identifiability.uncertainty` (``s² (JᵀJ)⁻¹``, ``s² = Σ r² / (m - k)``), and each
parameter is judged by the one criterion of :mod:`lssa.identifiability`, the scale of a parameter
being the width of its bounds (what the fit may choose from). The identified model is then used,
with no further fitting, for predictions (the blind prediction of Figs 5 and 6).

Parameters that can be freed (:data:`FREE_PARAMETERS`): the fold geometry ``fold_walls`` (n, a
whole number), ``fold_length`` (S) and ``fold_angle`` (θ0) of the design's ``[geometry]``;
``wall_thickness``, ``fold_fillet``, ``cap_thickness``, ``base_thickness`` (the ``[fem]`` table);
and ``tie_stiffness`` (the ring stiffness of the ``[ties]``, N/mm).

**The fillet follows the wall.** With ``wall_thickness`` free and ``fold_fillet`` not, the fold
fillet is scaled with the wall, ``ρ = ρ0 t / t0`` (ρ0, t0 the design's), so that the rule
``ρ > t/2`` (:class:`~lssa.fem.section.SectionSettings`) never caps the thickness the fit may take.

**The fold count is profiled.** n is discrete: for each n tried the continuous parameters are
fitted (least squares, started from the neighbour's optimum), and the n with the least residual
wins. Only n of the design's parity is tried (steps of 2): the FE cap lies where the walls end,
on R3i .. R2i for an even n and out at the folds' reach for an odd one, so a change of parity
moves the cap, not only the folds. The search walks from the start n downhill until the residual
rises, and always evaluates both neighbours of the best; the profile (n, the continuous optimum,
RMS) is returned (:meth:`FemCalibration.profile_frame`). For the standard errors and correlations
n is treated as continuous at the optimum: its Jacobian column is the central difference of the
FE between n - 2 and n + 2 at the optimum's continuous values, per unit of n. A best n on the
search's bounds makes the fit unsuccessful (the profile did not turn).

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

__all__ = ["FREE_PARAMETERS", "GEOMETRY_PARAMETERS", "FemCalibration", "fem_calibrate", "read_stiffness_csv"]

#: Section parameters that can be identified, with default bounds and units.
FREE_PARAMETERS: dict[str, tuple[float, float, str]] = {
    "fold_walls": (4, 40, "-"),
    "fold_length": (2.0, 10.0, "mm"),
    "fold_angle": (math.radians(10.0), math.radians(45.0), "rad"),
    "wall_thickness": (0.3, 1.0, "mm"),
    "fold_fillet": (0.26, 1.0, "mm"),
    "cap_thickness": (0.5, 3.0, "mm"),
    "base_thickness": (0.5, 3.0, "mm"),
    "tie_stiffness": (0.0, 2000.0, "N/mm"),
}

#: The free parameters that are the design's ``[geometry]`` (the others are ``[fem]`` or ``[ties]``).
GEOMETRY_PARAMETERS = ("fold_walls", "fold_length", "fold_angle")

#: The stiffness force given to the least-squares fit where the FE could not be solved (a section
#: that cannot exist, a step that failed): far off any measured one, so the fit turns away. [N]
FAILED = 1e6

#: Relative step of the least-squares' forward-difference Jacobian (each column one FE run). [-]
DIFF_STEP = 1e-3

#: Relative step tolerance of the least-squares fits (1e-4 of a 0.8 mm wall is 0.08 µm, far below
#: the standard errors the stiffness test gives; a tighter one costs FE runs, not accuracy).
XTOL = 1e-4


def read_stiffness_csv(path, **options) -> tuple[np.ndarray, np.ndarray]:
    """Read a stiffness test as ``lssa fit-stiffness`` and ``lssa fem-calibrate`` read it (the one
    reader, :func:`lssa.io.experiments.read_stiffness`: lssa's CSV or an instrument's export), sorted
    by extension.

    Parameters
    ----------
    path : path-like
    **options
        The reader's options (``columns``, ``delimiter``, ``decimal``, ``sheet``, ...).

    Returns
    -------
    extension, force : numpy.ndarray
        [mm], [N]

    Raises
    ------
    InputError
        What the reader refuses; fewer than two rows, or a negative extension.
    """
    from ..io.experiments import read_stiffness

    test = read_stiffness(path, **options)
    y, f = test.data["extension"].to_numpy(float), test.data["force"].to_numpy(float)
    if y.size < 2 or not (np.isfinite(y).all() and np.isfinite(f).all()) or (y < 0).any():
        raise InputError("needs at least two rows of finite values with extension >= 0", where=str(path))
    order = np.argsort(y, kind="stable")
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
        The design with the fitted ``[geometry]``, ``[fem]`` and ``[ties]`` values.
    identifiability : Identifiability or None
        Each parameter's verdict (:mod:`lssa.identifiability`): identified, not significant or
        not identifiable.
    correlation : numpy.ndarray or None
        Correlations of the parameters, in the order of ``parameters``. [-]
    profile : tuple of dict
        With ``fold_walls`` free: one row per n tried, ``{"fold_walls": n, <continuous>: value,
        "rms [N]": ...}``; empty otherwise.
    fillet_ratio : float or None
        ρ / t kept while the wall thickness was fitted (the fillet followed the wall); None if
        the fillet was not scaled. [-]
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
    correlation: np.ndarray | None = field(default=None, repr=False)
    profile: tuple = field(default=(), repr=False)
    fillet_ratio: float | None = None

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

    def correlation_frame(self):
        """The parameters' correlation matrix as a frame (rows and columns: the parameters)."""
        import pandas as pd

        names = list(self.parameters)
        corr = self.correlation if self.correlation is not None else np.full((len(names),) * 2, np.nan)
        return pd.DataFrame(corr, index=names, columns=names)

    def profile_frame(self):
        """The fold-count profile: one row per n tried (empty without ``fold_walls`` free)."""
        import pandas as pd

        return pd.DataFrame(list(self.profile))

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

    def design_toml(self, *, accept_unconverged: bool = False) -> str:
        """The design file text with the identified values, each marked as identified.

        Parameters
        ----------
        accept_unconverged : bool
            Write it even from a fit that is not successful (not converged, on a bound, or not
            identifiable); the values are then marked as such in their comments.

        Raises
        ------
        InputError
            For an unsuccessful fit, unless `accept_unconverged`.
        """
        from ..io.design import design_toml

        if not self.success and not accept_unconverged:
            raise InputError(
                f"the FE identification is not successful ({self.message}); no design file written "
                "(accept_unconverged=True, or --accept-unconverged, writes it marked as such)",
                where="fem-calibrate",
            )
        comments = {}
        verdicts = self.identifiability.verdicts if self.identifiability is not None else {}
        for k, v in self.parameters.items():
            table, key = (
                ("ties", "stiffness")
                if k == "tie_stiffness"
                else ("geometry", k)
                if k in GEOMETRY_PARAMETERS
                else ("fem", k)
            )
            how = {
                "not identifiable": "NOT IDENTIFIABLE, fitted",
                "not significant": "not significant, fitted",
            }.get(verdicts.get(k), "identified")
            value, se, unit = v, self.standard_errors[k], FREE_PARAMETERS[k][2]
            if k == "fold_angle":
                value, se, unit = math.degrees(v), math.degrees(se), "deg"
            comments[f"{table}.{key}"] = (
                f"{how} by lssa fem-calibrate: {value:.4g} ± {se:.2g} {unit}, "
                f"RMS residual {self.rmse:.3g} N over {len(self.extension)} points"
            )
        if self.fillet_ratio is not None:
            comments["fem.fold_fillet"] = (
                f"scaled with the identified wall: {self.fillet_ratio:.4g} × wall_thickness (the design's ratio)"
            )
        return design_toml(self.actuator, comments=comments)


def _apply(actuator, base: SectionSettings, ties: TieSettings, names, x, ratio):
    """The actuator, section settings and ties at parameter values `x` (in the order of `names`)."""
    from dataclasses import replace

    values = {n: float(v) for n, v in zip(names, x)}
    changes = {n: v for n, v in values.items() if n not in GEOMETRY_PARAMETERS and n != "tie_stiffness"}
    if ratio is not None:
        changes["fold_fillet"] = ratio * changes["wall_thickness"]
    settings = base.replace(**changes) if changes else base
    if "tie_stiffness" in values:
        ties = ties.replace(stiffness=values["tie_stiffness"])
        if ties.levels == "none":
            ties = ties.replace(levels="all")
    geometry = {n: values[n] for n in GEOMETRY_PARAMETERS if n in values}
    if "fold_walls" in geometry:
        geometry["fold_walls"] = int(round(geometry["fold_walls"]))
    if geometry:
        actuator = replace(actuator, geometry=replace(actuator.geometry, **geometry))
    return actuator, settings, ties


def _fitted_actuator(actuator, settings: SectionSettings, ties: TieSettings, names, ratio):
    from dataclasses import replace

    fem = dict(actuator.fem)
    for n in list(names) + (["fold_fillet"] if ratio is not None else []):
        if n != "tie_stiffness" and n not in GEOMETRY_PARAMETERS:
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
    material=None,
    max_evaluations: int = 40,
    scale_fillet: bool = True,
    progress: Callable[[], None] | None = None,
) -> FemCalibration:
    """Fit section parameters so that the FE stiffness case reproduces a measured FK(y).

    Parameters
    ----------
    actuator : Actuator
    extension, force : sequence of float
        The measured stiffness curve: y [mm] (within the stroke) and FK [N].
    free : sequence of str
        Names from :data:`FREE_PARAMETERS`; with ``fold_walls`` the fold count is profiled
        (module docstring).
    bounds : mapping, optional
        ``name -> (low, high)``; default the bounds of :data:`FREE_PARAMETERS`.
    x0 : mapping, optional
        Start values (default: the design's, clipped into the bounds).
    settings, ties : optional
        Override the design's ``[fem]`` / ``[ties]`` tables.
    material : lssa.materials.Material, optional
        The wall material of the FE runs (default: the design's, :func:`lssa.fem.model.fem_material`).
    max_evaluations : int
        FE runs at most of each least-squares fit (the Jacobian's included; one fit per n
        tried). [-]
    scale_fillet : bool
        With ``wall_thickness`` free and ``fold_fillet`` not, scale the fold fillet with the
        wall (ρ / t kept at the design's). [-]
    progress : callable, optional
        Called after each FE run.

    Returns
    -------
    FemCalibration
        ``success`` False (with the reason) if a fit did not converge, a parameter is on a bound
        (then its standard error is not meaningful), or a parameter is not identifiable.

    Raises
    ------
    InputError
        Unknown parameter names, bounds that are not increasing, data outside the stroke.
    """
    from scipy.optimize import least_squares

    from . import model as fe_model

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
    if not set(names) & {"fold_walls", "fold_length", "fold_angle"} and (
        (y < 0).any() or (y > actuator.geometry.stroke * (1 + 1e-12)).any()
    ):
        raise InputError(
            f"extensions {y.min():g}..{y.max():g} mm: must lie within the stroke 0..{actuator.geometry.stroke:.4g} mm"
        )
    if (y < 0).any():
        raise InputError(f"extensions {y.min():g}..{y.max():g} mm: must not be negative")
    base = settings or section_settings(actuator.fem, where=f"{actuator.name or 'design'}: [fem]")
    ties = ties or tie_settings(getattr(actuator, "ties", None), where=f"{actuator.name or 'design'}: [ties]")
    bnd = {n: tuple(map(float, (bounds or {}).get(n, FREE_PARAMETERS[n][:2]))) for n in names}
    for n, (lo, hi) in bnd.items():
        if not lo < hi:
            raise InputError(f"bounds of {n}: {lo:g} .. {hi:g} must increase")
    ratio = (
        base.fold_fillet / base.wall_thickness
        if scale_fillet and "wall_thickness" in names and "fold_fillet" not in names
        else None
    )
    g = actuator.geometry

    def design_value(n):
        if n == "tie_stiffness":
            return ties.stiffness if ties.stiffness is not None else 50.0
        if n in GEOMETRY_PARAMETERS:
            return float(getattr(g, n))
        return float(getattr(base, n))

    start = {}
    for n in names:
        v = float(x0[n]) if x0 is not None and n in x0 else design_value(n)
        lo, hi = bnd[n]
        start[n] = min(max(v, lo + 1e-3 * (hi - lo)), hi - 1e-3 * (hi - lo))
    target = np.unique(y[y > 0])
    count = [0]
    cache: dict[tuple, np.ndarray] = {}
    profiled = "fold_walls" in names
    cont = tuple(n for n in names if n != "fold_walls")

    failures: dict[tuple, str] = {}  # the FE runs that gave no stiffness curve, and why

    def key(values: dict) -> tuple:
        return tuple(round(values[n], 12) for n in names)

    def fe_fk(values: dict) -> np.ndarray:
        k = key(values)
        if k in cache:
            return cache[k]
        a, s, t = _apply(actuator, base, ties, names, [values[n] for n in names], ratio)
        out = np.full(y.shape, FAILED)  # a section that cannot exist, or a step that failed: far off
        try:
            curve = fe_model.solve_case(
                a, "stiffness", extension=target, settings=s, ties=t, material=material
            )
        except InputError as exc:
            failures[k] = str(exc)
        else:
            for i, v in enumerate(y):
                hit = np.flatnonzero(np.isclose(curve.extension, v))
                if hit.size:
                    out[i] = -curve.force[hit[0]]
            if (out == FAILED).any():
                failures[k] = (
                    getattr(curve, "message", "") or "the stiffness case did not reach every extension"
                )
        count[0] += 1
        if progress is not None:
            progress()
        cache[k] = out
        return out

    def fit_continuous(fixed: dict, x_start: dict):
        """Least squares over the continuous parameters with `fixed` held. -> (values, result or None)"""
        if not cont:
            return dict(fixed), None
        lo = np.array([bnd[n][0] for n in cont])
        hi = np.array([bnd[n][1] for n in cont])
        x_init = np.clip([x_start[n] for n in cont], lo + 1e-3 * (hi - lo), hi - 1e-3 * (hi - lo))

        def residual(x):
            return fe_fk({**fixed, **dict(zip(cont, x))}) - fk

        result = least_squares(
            residual,
            x_init,
            bounds=(lo, hi),
            method="trf",
            diff_step=DIFF_STEP,
            x_scale=np.maximum(np.abs(x_init), 1e-3),
            max_nfev=max_evaluations,
            xtol=XTOL,
            ftol=1e-8,
        )
        return {**fixed, **dict(zip(cont, map(float, result.x)))}, result

    def rss(values: dict) -> float:
        r = fe_fk(values) - fk
        return float(r @ r)

    started = time.perf_counter()
    profile: list[dict] = []
    results: dict[int, tuple] = {}
    if profiled:
        lo_n, hi_n = int(math.ceil(bnd["fold_walls"][0])), int(math.floor(bnd["fold_walls"][1]))
        n0 = int(round(start["fold_walls"]))
        parity = g.fold_walls % 2
        if n0 % 2 != parity:
            n0 += 1
        n0 = min(max(n0, lo_n + (lo_n % 2 != parity)), hi_n - (hi_n % 2 != parity))

        def at(n: int, x_start: dict):
            if n not in results:
                values, result = fit_continuous({"fold_walls": float(n)}, x_start)
                results[n] = (values, result, rss(values))
            return results[n]

        best = n0
        at(n0, start)
        for direction in (2, -2):  # walk downhill from n0 in each direction until the residual rises
            n = best
            while lo_n <= n + direction <= hi_n:
                at(n + direction, results[n][0])
                if results[n + direction][2] < results[best][2]:
                    best = n + direction
                    n = best
                else:
                    break
        for n in (best - 2, best + 2):  # both neighbours of the best
            if lo_n <= n <= hi_n:
                at(n, results[best][0])
        for n in sorted(results):
            values, _, r2 = results[n]
            profile.append(
                {"fold_walls": n, **{c: values[c] for c in cont}, "rms [N]": math.sqrt(r2 / y.size)}
            )
        values, result, _ = results[best]
        on_profile_bound = best - 2 < lo_n or best + 2 > hi_n
    else:
        values, result = fit_continuous({}, start)
        on_profile_bound = False
    r = fe_fk(values) - fk
    # the Jacobian at the optimum, from FE runs next to it that solved: each continuous column by the
    # least-squares' own forward difference (its step, so the same, cached, runs), the fold count's
    # by a central one over n - 2 .. n + 2 (per unit n). A neighbour the FE cannot solve (a section
    # that cannot exist, a step that failed) is not differenced across: the column comes from the
    # other side, and the optimum is flagged as lying on a limit of the FE, not inside it
    limits: dict[str, str] = {}

    def solved(n: str, v: float) -> bool:
        """Whether the FE solved at `values` with n = v (run now if it was not yet)."""
        fe_fk({**values, n: v})
        reason = failures.get(key({**values, n: v}))
        if reason is not None:
            limits.setdefault(n, f"not solved at {n} = {v:.6g} {FREE_PARAMETERS[n][2]} ({reason})")
        return reason is None

    def slope(n: str, a: float, b: float) -> np.ndarray:
        return (fe_fk({**values, n: b}) - fe_fk({**values, n: a})) / (b - a)

    columns = []
    for n in names:
        x, (lo, hi) = values[n], bnd[n]
        if n == "fold_walls":  # both neighbours where they solve
            ok = [
                float(int(v)) for v in (max(x - 2, lo), min(x + 2, hi)) if v != x and solved(n, float(int(v)))
            ]
        else:  # the first side that solves
            h = DIFF_STEP * abs(x) or DIFF_STEP
            ok = []
            for v in (x + h, x - h):  # forward, as least_squares, unless past the bound
                if lo <= v <= hi and solved(n, v):
                    ok = [v]
                    break
        if len(ok) == 2:
            columns.append(slope(n, ok[0], ok[1]))
        elif ok and key(values) not in failures:
            columns.append(slope(n, x, ok[0]))
        else:
            columns.append(np.zeros_like(r))
    jac = np.column_stack(columns) if columns else np.zeros((r.size, 0))
    m, k = r.size, len(names)
    # the column-scaled SVD of lssa.identifiability (inf where the Jacobian is rank-deficient)
    se, corr, _, _ = uncertainty(jac, float(r @ r), m, k)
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
        for n in cont
        if np.isclose(values[n], bnd[n][0], rtol=1e-4) or np.isclose(values[n], bnd[n][1], rtol=1e-4)
    ]
    if on_profile_bound:
        on_bound.insert(0, "fold_walls")
    converged = result is None or bool(result.success)
    success = (
        converged and not on_bound and not limits and key(values) not in failures and verdict.identifiable
    )
    message = (
        "converged"
        if result is None
        else result.message
        if result.success
        else f"not converged: {result.message}"
    )
    if on_bound:
        message += f"; {', '.join(on_bound)} on its bound (its standard error is not meaningful)"
    if key(values) in failures:
        message += f"; the FE could not be solved at the optimum ({failures[key(values)]})"
    for n, why in limits.items():
        message += (
            f"; {n} on a limit of the FE, {why} next to the optimum (its standard error is not meaningful)"
        )
    if verdict.not_identifiable:
        message += f"; NOT IDENTIFIABLE from these data: {verdict.describe()}"
    if verdict.not_significant:
        message += f"; not significant (indistinguishable from zero): {', '.join(verdict.not_significant)}"
    a, s, t = _apply(actuator, base, ties, names, [values[n] for n in names], ratio)
    if profiled:
        values["fold_walls"] = float(int(round(values["fold_walls"])))
    return FemCalibration(
        parameters=values,
        standard_errors=errors,
        bounds=bnd,
        extension=y,
        measured=fk,
        fitted=fe_fk(values),
        rmse=float(math.sqrt(np.mean(r**2))),
        success=success,
        message=message,
        evaluations=count[0],
        wall_time=time.perf_counter() - started,
        actuator=_fitted_actuator(a, s, t, names, ratio),
        identifiability=verdict,
        correlation=corr,
        profile=tuple(profile),
        fillet_ratio=ratio,
    )
