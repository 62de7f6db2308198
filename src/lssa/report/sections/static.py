"""The static-load section (Fig. 6): the cell force for each hung mass, model against data."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ...units import convert
from ..blocks import Formula, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..context import Context
from ..fmt import number

if TYPE_CHECKING:  # pragma: no cover
    pass


def static_section(ctx: Context) -> SectionResult | None:
    """The static-load tests against the model (None: no such test, and not the paper's report)."""
    import pandas as pd

    from ...identify.compare import compare
    from ...model.static_load import onset_pressure
    from ...units import STANDARD_GRAVITY
    from ..figures import static_load_figure

    tests = ctx.of_kind("static_load")
    if not tests and not ctx.paper:
        return None
    a = ctx.actuator
    fit = ctx.calibration()
    cal = ctx.calibrated_label()
    section = Section(
        "Force under a static load (Fig. 6, §3.2)" if ctx.paper else "Force under a static load",
        anchor="static",
    )
    section.add(
        "A mass $m$ hangs from the cap, a load $W = m g$ opposing extension; the cap travels to the load cell at the "
        "contact extension $y_c$ (0: resting on it) and is held there. The cell reads"
    )
    section.add(
        Formula(
            "F_{cell} = F_y(P, y_c) - W \\quad \\text{for } P \\ge P_{onset}, \\qquad "
            "P_{onset} = \\max_{y \\le y_c} \\frac{W + F_K(y)}{A(y)}"
        )
    )
    section.add(
        "and nothing below the onset pressure. In this model the curves for different loads are parallel, W apart."
    )
    masses = ctx.masses
    p_max, p_origin = ctx.max_pressure
    onset = convert(onset_pressure(masses * STANDARD_GRAVITY, a), "pressure", "kPa")
    record: dict[str, Any] = {
        "masses [kg]": masses.tolist(),
        "onset pressure [kPa] (y_c = 0)": dict(zip([f"{m:g} kg" for m in masses], onset.tolist())),
        "tests": [],
    }
    frame = pd.DataFrame(
        {
            "mass m [kg]": masses,
            "load W [N]": masses * STANDARD_GRAVITY,
            "onset pressure ($y_c$ = 0) [kPa]": onset,
            "cell force at top pressure [N]": [
                float(a.force(p_max, 0.0).force) - m * STANDARD_GRAVITY
                if convert(p_max, "pressure", "kPa") >= o
                else 0.0
                for m, o in zip(masses, onset)
            ],
        }
    )
    frame = frame.rename(
        columns={
            "cell force at top pressure [N]": f"cell force at {number(convert(p_max, 'pressure', 'kPa'))} kPa [N]"
        }
    )
    section.add(
        ReportTable(
            "Onset pressure and cell force for each hung mass "
            + ("(the paper's four masses)." if ctx.paper else "(the masses of the tests)."),
            frame,
        )
    )
    rows = []
    summary: list[SummaryRow] = []
    findings: list[str] = []
    for test in tests:
        c = compare(test, a)
        rec = {
            "label": test.label,
            "source": test.source,
            "model": c.metrics,
            "points": c.to_frame().to_dict("list"),
        }
        row = {
            "test": test.label,
            "masses [kg]": ", ".join(
                number(m) for m in np.unique(np.round(test.data["load"] / STANDARD_GRAVITY, 6))
            ),
            "points": len(test),
            "model RMSE [N]": c.rmse,
            "model max error [N]": c.max_error,
        }
        points = c.to_frame()
        points.insert(
            points.columns.get_loc("load [N]") + 1,
            "mass [kg]",
            test.data["load"].to_numpy() / STANDARD_GRAVITY,
        )
        points.columns = [
            {"measured [N]": "measured [N]", "predicted [N]": "model [N]"}.get(col, col)
            for col in points.columns
        ]
        if fit is not None:
            cf = compare(test, fit.actuator, contact_extension=fit.contact_extension, model="calibrated")
            rec["calibrated"] = cf.metrics
            row[f"{cal} RMSE [N]"] = cf.rmse
            points[f"{cal} [N]"] = cf.predicted
            points[f"{cal} residual [N]"] = cf.residuals
        rows.append(row)
        record["tests"].append(rec)
        summary.append(SummaryRow(f"{test.label}: model RMSE", c.metrics["rmse"], "N"))
        text = (
            f"{test.label}: model RMSE {number(c.metrics['rmse'])} N (max {number(c.metrics['max_error'])} N)"
        )
        if fit is not None:
            summary.append(SummaryRow(f"{test.label}: {cal} RMSE", rec["calibrated"]["rmse"], "N"))
            text += f"; {cal} RMSE {number(rec['calibrated']['rmse'])} N"
        findings.append(text + ".")
        section.add(
            ReportTable(f"{test.label}: every point, the model and the residual (model − measured).", points)
        )
    if rows:
        overview = pd.DataFrame(rows)
        section.blocks.insert(5, ReportTable("Each static-load test against the model.", overview))
        if fit is not None:
            how = "calibrated" if "contact_extension" in fit.names else "given (not calibrated)"
            section.blocks.insert(
                6,
                f"The {cal} model uses the {how} contact extension $y_c$ = {number(fit.contact_extension)} mm.",
            )
    if ctx.paper:
        section.add(
            "Against §3.2: at 200 kPa the paper's 1 kg and 3.5 kg curves lie about 5 and 30 N below the no-load curve, "
            "close to but smaller than W = 9.8 and 34.3 N; its 3.5 kg onset (≈ 60–70 kPa) is later than the blocked "
            "model's, which a contact extension (slack before the cell takes load) can explain; its 2 kg curve "
            "“became closer to the lower-load cases at higher pressures”, which parallel curves do not do: "
            "the model does not reproduce that convergence."
        )
    section.add(
        ReportFigure(
            "fig6" if ctx.paper else "static_load",
            static_load_figure(
                a,
                tests,
                fit,
                masses=masses if masses.size else (0.0,),
                max_pressure=p_max,
                calibrated_label=cal,
            ),
            title="load-cell force against pressure for each hung mass",
            caption=f"Load-cell force against pressure up to {number(convert(p_max, 'pressure', 'kPa'))} kPa ({p_origin}) for "
            f"{', '.join(number(m) for m in masses)} kg: colour = mass, solid = model"
            + (f", dashed = {cal} model" if fit is not None else "")
            + (", markers = the tests." if tests else "."),
        )
    )
    return SectionResult(section, summary=summary, results={"static_load": record}, findings=findings)
