"""The calibration section: the free parameters, the fit, and what the data do not identify."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ..blocks import Bullets, Note, ReportTable, Section, SectionResult
from ..context import Context
from ..fmt import number, symbols, tidy, unit

if TYPE_CHECKING:  # pragma: no cover
    pass


_MEANING = {
    "cap_outer_radius": "the cap's outer radius $R_{1o}$ (sets the force at rest)",
    "cap_inner_radius": "the cap's inner radius $R_{1i}$",
    "outer_wall_radius": "the external wall's radius $R_{2i}$",
    "inner_wall_radius": "the internal wall's radius $R_{3i}$",
    "fold_length": "the fold length $S$ (sets the stroke)",
    "fold_angle": "the fold angle at rest $θ_0$",
    "stiffness_scale": "a factor $s$ on $F_K$ under pressure (the walls may be softer when pressurised)",
    "contact_extension": "the static-load test's contact extension $y_c$ (slack before the cap meets the cell)",
}


def calibration_section(ctx: Context) -> SectionResult | None:
    """The calibration of the free parameters (None: none free, or no actuator test)."""
    import pandas as pd

    fit = ctx.calibration()
    if fit is None:
        return None
    from ...identify.calibrate import _unit

    shaky, small = ctx.not_identified(), ctx.not_significant()
    tests = [e for e in ctx.experiments if e.kind in {"prescribed_extension", "static_load"}]
    section = Section("Calibration", anchor="calibration")
    section.add(
        f"The sections that follow show, beside the design as given, a **calibrated** model: the same equations with "
        f"{len(fit.names)} parameter{'s' if len(fit.names) > 1 else ''} chosen by bounded least squares so that the model "
        f"meets all {fit.dof + len(fit.names)} points of the actuator tests together "
        f"({', '.join(t.label for t in tests)}). The free parameters:"
    )
    section.add(Bullets([_MEANING.get(name, name) for name in fit.names]))
    section.add(
        f"The {ctx.calibrated_label()} model misses the points by {number(fit.rmse)} N RMS. Standard errors come from the Jacobian at the "
        "optimum. A calibration fits; it does not confirm the model: a parameter the data do not identify can take any "
        "value along a valley of equal error."
    )
    if not getattr(fit, "converged", True):
        section.add(
            Note(
                f"The fit did not converge ({tidy(getattr(fit, 'message', ''))}): its values are where it stopped, "
                "not an optimum, and are marked † wherever they appear.",
                "warning",
            )
        )
    if not getattr(fit, "identifiable", True) and not shaky:
        section.add(
            Note(
                "The data do not identify these parameters together; every value of this calibrated model is "
                "marked † wherever it appears.",
                "warning",
            )
        )
    if shaky:
        section.add(
            Note(
                f"Not identified by these data: {symbols(', '.join(shaky))} (see the warnings). Every value of this calibrated "
                "model is marked † wherever it appears: it is a fit, not a measurement of the design.",
                "warning",
            )
        )
    if small:
        section.add(
            Note(
                f"Not significant: {symbols(', '.join(small))}, indistinguishable from zero (a standard error above the value, "
                "but small on the fit's scale); the data do not show this parameter's effect.",
                "warning",
            )
        )
    section.add(
        "A parameter is not identifiable when its standard error exceeds 10 times its value and 10 times the fit's "
        "scale of it, is not finite, or when it is correlated beyond 0.99 with another (lssa.identifiability)."
    )
    if fit.warnings:
        section.add(Bullets([tidy(w) for w in fit.warnings], "What the fit's own checks found:", "warning"))
    rows = []
    for name in fit.names:
        u = _unit(name)
        k = 180.0 / math.pi if u == "rad" else 1.0
        se = fit.standard_errors[name]
        rows.append(
            {
                "parameter": symbols(name),
                "unit": "deg" if u == "rad" else unit(u),
                "initial": fit.initial_values[name] * k,
                "calibrated": fit.values[name] * k,
                "standard error": se * k,
                "lower bound": fit.lower[name] * k,
                "upper bound": fit.upper[name] * k,
                "identified": "no" if name in shaky else "not significant" if name in small else "yes",
            }
        )
    for row in rows:
        for bound in ("lower bound", "upper bound"):
            if not math.isfinite(row[bound]):
                row[bound] = "none"
    section.add(
        ReportTable(
            "Calibrated parameters.",
            pd.DataFrame(rows).rename(columns={"calibrated": ctx.calibrated_label()}),
            missing="no standard error: the data do not determine the parameter (or no bound)",
        )
    )
    if len(fit.names) > 1:
        corr = fit.correlation_frame().reset_index(names="parameter")
        corr = corr.rename(columns={c: symbols(c) for c in corr.columns if c != "parameter"})
        corr["parameter"] = [symbols(v) for v in corr["parameter"]]
        section.add(
            ReportTable(
                "Correlation of the calibrated parameters (±1: only a combination is identified).",
                corr,
                missing="not computed (no standard errors)",
            )
        )
    record = {
        "free": list(fit.names),
        "values": fit.values,
        "standard errors": fit.standard_errors,
        "correlation": fit.correlation.tolist(),
        "rmse [N]": fit.rmse,
        "warnings": list(fit.warnings),
        "not identified": shaky,
        "not significant": small,
        "identifiability": fit.identifiability.to_dict()
        if getattr(fit, "identifiability", None) is not None
        else {},
        "contact extension [mm]": fit.contact_extension,
        "converged": bool(getattr(fit, "converged", True)),
        "identifiable": bool(getattr(fit, "identifiable", True)) and not shaky,
        "message": str(getattr(fit, "message", "")),
    }
    return SectionResult(section, results={"calibration": record}, dagger=tuple(shaky))
