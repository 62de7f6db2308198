"""The prescribed-extension section (Fig. 5): model against data, the net pressure area the data imply."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ...units import convert
from ..blocks import Bullets, Formula, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..context import Context
from ..fmt import number, symbols, tidy

if TYPE_CHECKING:  # pragma: no cover
    pass


#: How the page says each kind of a fit's flag (:attr:`lssa.identify.calibrate.Calibration.flags`), in
#: the order it lists them.
_PROBLEMS = (
    ("not identifiable", "the data do not change along a combination of them"),
    ("not significant", "standard error larger than the value"),
    ("on bound", "on a bound"),
    ("near bound", "within one standard error of a bound"),
    ("correlated", "correlated beyond ±0.99"),
    ("no degrees of freedom", "no degrees of freedom left"),
)


def condense(flags, names) -> str:
    """A fit's flags as one short line: which parameters are not identified, and why.

    Parameters
    ----------
    flags : sequence of (str, tuple of str)
        The fit's :attr:`~lssa.identify.calibrate.Calibration.flags`: each warning's kind and the
        parameters it names.
    names : sequence of str
        The fit's free parameters, in the order the line names them.
    """
    flagged = [n for n in names if any(n in named for _, named in flags)]
    why = [text for kind, text in _PROBLEMS if any(k == kind for k, _ in flags)]
    who = symbols(", ".join(flagged)) if flagged else "the parameters"
    return f"{who} not identified ({'; '.join(why) or 'see the fit'})"


def _pressures_text(test) -> str:
    p = sorted(set(np.round(convert(test.data["pressure"].to_numpy(), "pressure", "kPa"), 6)))
    return ", ".join(number(v) for v in p) + " kPa"


def prescribed_section(ctx: Context) -> SectionResult | None:
    """The prescribed-extension tests against the model, and the area they imply (None: no such test)."""
    import pandas as pd

    from ...identify.compare import compare
    from ...identify.diagnostics import area_diagnostic, hypotheses
    from ..figures import hypothesis_figure, prescribed_extension_figure

    tests = ctx.of_kind("prescribed_extension")
    if not tests:
        return None
    a = ctx.actuator
    fit = ctx.calibration()
    cal = ctx.calibrated_label()
    section = Section(
        "Force at prescribed extension (Fig. 5, §3.1)" if ctx.paper else "Force at prescribed extension",
        anchor="prescribed",
    )
    section.add(
        "The actuator is held at an extension $y$ and pressurised; the model (Eq. 14) predicts the net force as the "
        "pressure times the projected area of cap and walls, less the stiffness force:"
    )
    section.add(
        Formula(
            "F_y = P (A_1 + A_2 - A_3) - F_K(y), \\quad A_1 + A_2 - A_3 = π(R_{1o}^2 - R_{1i}^2) + 2π S \\cos θ (R_{2i} - R_{3i})",
            "Eqs 6–8, 14" if ctx.paper else "",
        )
    )
    section.add(
        "with the folds opening as $\\sin θ = \\sin θ_0 + y/(n S)$. Independently of any model of the area, the data "
        "and $F_K$ give the net pressure area the actuator actually had:"
    )
    section.add(Formula("A_{eff}(y) = \\frac{F + F_K(y)}{P}"))
    section.add(
        "A projected area can only shrink as the folds open; where $A_{eff}$ rises with $y$, no choice of geometry "
        "fits, and the best non-increasing area bounds how well any such model can do."
    )
    out: list[dict[str, Any]] = []
    summary: list[SummaryRow] = []
    findings: list[str] = []
    overview = []
    for i, test in enumerate(tests):
        c = compare(test, a)
        positive = (test.data["pressure"] > 0).any()
        diag = area_diagnostic(test, a) if positive else None
        record: dict[str, Any] = {
            "label": test.label,
            "source": test.source,
            "pressures [kPa]": sorted(set(convert(test.data["pressure"], "pressure", "kPa"))),
            "model": c.metrics,
            "points": c.to_frame().to_dict("list"),
        }
        row = {
            "test": test.label,
            "pressure": _pressures_text(test),
            "points": len(test),
            "model RMSE [N]": c.rmse,
            "model max error [N]": c.max_error,
            "R²": c.r2,
        }
        section.add(f"### {test.label} ({_pressures_text(test)}, {len(test)} points)")
        section.add(
            f"The model misses by {number(c.rmse)} N RMS and {number(c.max_error)} N at worst (R² {number(c.r2)})."
        )
        if diag is not None:
            order = np.argsort(diag.extension)
            pairs = ", ".join(
                f"{number(diag.effective_area[j])} mm² at {number(diag.extension[j])} mm" for j in order
            )
            text = f"The data imply $A_{{eff}}$ = {pairs}. "
            if diag.increasing:
                text += (
                    f"It rises with extension, which unfolding walls cannot do: the best non-increasing area misses by "
                    f"{number(diag.monotone_rms)} N RMS, and so does every projected-area model with this $F_K$, whatever its geometry."
                )
                if np.isfinite(diag.max_consistent_scale):
                    text += (
                        f" Either the walls are softer under pressure (a non-increasing area fits within "
                        f"{number(diag.tolerance)} N only if $F_K$ is scaled by s ≤ {number(diag.max_consistent_scale)}), or "
                        f"the pressure area grows with extension (the walls bulge) by "
                        f"{number((diag.effective_area.max() / diag.effective_area.min() - 1) * 100)} % from its smallest value; "
                        "at one pressure the two cannot be told apart, tests at several pressures can."
                    )
            else:
                text += f"It does not rise with extension beyond {number(diag.tolerance)} N RMS, as a projected area should."
            section.add(text)
            record.update(
                {
                    "area diagnostic": diag.to_frame().to_dict("list"),
                    "best non-increasing area RMS [N]": diag.monotone_rms,
                    "largest stiffness scale with a non-increasing area": diag.max_consistent_scale,
                    "tolerance [N]": diag.tolerance,
                }
            )
            row["best non-increasing area RMS [N]"] = diag.monotone_rms
        frame = c.to_frame()
        frame.columns = [
            {"measured [N]": "measured F [N]", "predicted [N]": "model F [N]"}.get(col, col)
            for col in frame.columns
        ]
        if fit is not None:
            cf = compare(test, fit.actuator, model="calibrated")
            record["calibrated"] = cf.metrics
            row[f"{cal} RMSE [N]"] = cf.rmse
            section.add(
                f"The {cal} model (see Calibration) misses by {number(cf.rmse)} N RMS, {number(cf.max_error)} N at worst."
            )
            frame[f"{cal} F [N]"] = cf.predicted
            frame[f"{cal} residual [N]"] = cf.residuals
        pressures = sorted(set(np.round(test.data["pressure"], 9)))
        what = "the model (solid)" + (f" and the {cal} model (dashed)" if fit is not None else "")
        colour = ", colour = pressure" if len(pressures) > 1 else ""
        name = "fig5" if ctx.paper and i == 0 else f"prescribed_{i + 1}"
        section.add(
            ReportFigure(
                name,
                prescribed_extension_figure(test, a, diag, fit, calibrated_label=cal),
                title=f"{test.label}: force and net pressure area against extension",
                caption=f"{test.label}: measured force (markers) against extension with {what}{colour} (left); "
                "the net pressure area the data imply beside the model's projected area and $dV/dy$ (right)."
                if diag is not None
                else f"{test.label}: measured force against extension with {what}.",
            )
        )
        section.add(
            ReportTable(f"{test.label}: every point, the model and the residual (model − measured).", frame)
        )
        if diag is not None:
            dframe = diag.to_frame()
            dframe.columns = [
                "extension y [mm]",
                "pressure [kPa]",
                "F [N]",
                "$F_K$ [N]",
                "$A_{eff}$ [mm²]",
                "$A_1 + A_2 - A_3$ [mm²]",
                "$dV/dy$ [mm²]",
                "best non-increasing [mm²]",
            ]
            section.add(
                ReportTable(
                    f"{test.label}: the net pressure area the data imply, beside the model's.",
                    dframe,
                    missing="$dV/dy$ does not exist at the stroke itself (the walls stand vertical)",
                )
            )
            table = hypotheses(test, a)
            fits = table.attrs.pop("fits", None) or [None] * len(table)  # (values, flags) of a fitted row
            values, notes = [], []
            for k, v in enumerate(table["values"]):
                head, flags = fits[k] if fits[k] is not None else (str(v or ""), ())
                values.append(
                    f"† {tidy(head)}" if flags else tidy(head)
                )  # a fit that flags a parameter: not a design
                if flags:
                    names = [n.strip() for n in str(table["free parameters"].iloc[k]).split(",")]
                    notes.append(f"hypothesis {k + 1}: {condense(flags, names)}")
            table = table.assign(
                values=values,
                hypothesis=[tidy(h) for h in table["hypothesis"]],
                **{"free parameters": [symbols(f) for f in table["free parameters"]]},
            )
            table = table.rename(columns={"values": "fitted values"})
            table.insert(0, "", [str(k + 1) for k in range(len(table))])
            section.add(
                ReportTable(
                    f"{test.label}: which explanation of these points holds, and how well (least squares; $F_K$ "
                    "as measured unless a factor s is free).",
                    table,
                    missing="a bound, not one fitted curve: no single worst point",
                )
            )
            if notes:
                section.add(
                    Bullets(
                        list(dict.fromkeys(notes)),
                        "The fits' own checks (a parameter they flag is not identified; "
                        "† marks such a fit's values, which are not a design):",
                        "warning",
                    )
                )
            record["hypotheses"] = table.to_dict("list")
            section.add(
                ReportFigure(
                    f"{name}_hypothesis",
                    hypothesis_figure(diag),
                    title=f"{test.label}: error against a factor on $F_K$",
                    caption=f"{test.label}: the best non-increasing area's RMS force error against a factor s on $F_K$.",
                )
            )
        overview.append(row)
        out.append(record)
        m = record["model"]
        summary.append(SummaryRow(f"{test.label}: model RMSE", m["rmse"], "N"))
        text = f"{test.label}: model RMSE {number(m['rmse'])} N (max {number(m['max_error'])} N)"
        if "calibrated" in record:
            summary.append(SummaryRow(f"{test.label}: {cal} RMSE", record["calibrated"]["rmse"], "N"))
            text += f"; {cal} RMSE {number(record['calibrated']['rmse'])} N"
        if diag is not None:
            summary.append(
                SummaryRow(
                    f"{test.label}: best non-increasing area RMSE (stiffness force as measured)",
                    diag.monotone_rms,
                    "N",
                )
            )
            text += (
                f"; with $F_K$ as measured no projected-area model does better than "
                f"{number(diag.monotone_rms)} N RMS"
            )
        findings.append(text + ".")
    if len(tests) > 1:
        section.blocks.insert(
            5,
            ReportTable(
                "Every prescribed-extension test against the model.",
                pd.DataFrame(overview),
                missing="no point at a positive pressure",
            ),
        )
    return SectionResult(section, summary=summary, results={"prescribed_extension": out}, findings=findings)
