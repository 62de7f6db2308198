"""Every value the paper publishes next to the model's (the paper's report only)."""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING

from ...units import convert, to_internal
from ..blocks import ReportTable, Section, SectionResult
from ..context import Context
from ..fmt import symbols, unit

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd


def paper_comparison_table(actuator, calibration=None) -> "pd.DataFrame":
    """Every value the paper publishes, next to the model's value and the difference.

    Parameters
    ----------
    actuator : Actuator
        The paper's design (``load_actuator("paper")``).
    calibration : Calibration, optional
        Adds a column with the calibrated model's value.
    """
    import pandas as pd

    from ...io.paper import paper_values
    from ...model.static_load import onset_pressure, static_load_force
    from ...units import STANDARD_GRAVITY

    values = paper_values()
    identified = {v: k for k, v in dict(actuator.metadata.get("identified_from", {})).items()}
    rows = []
    coefficients = actuator.stiffness.coefficients[::-1]  # k0, k1, ...
    material = dict(actuator.material.parameters) if actuator.material else {}
    for r in values.to_dict("records"):
        ident = r["id"]

        def model_of(act, y_c=0.0):
            if ident.startswith("table1."):
                return material.get(r["quantity"], 0.0 if r["quantity"] == "D1" else math.nan)
            if ident.startswith("eq10."):
                return coefficients["dcba".index(ident[-1])]
            if ident == "eq12.K0":
                return float(act.stiffness.stiffness(0.0))
            if r["test"] == "prescribed_extension" and r["unit"] == "mm":
                return float(
                    act.extension_limit(to_internal(r["pressure [kPa]"], "pressure", "kPa")).extension
                )
            if r["test"] == "prescribed_extension":
                return float(
                    act.force(to_internal(r["pressure [kPa]"], "pressure", "kPa"), r["extension [mm]"]).force
                )
            if r["test"] == "static_load" and r["unit"] == "N":
                return float(
                    static_load_force(
                        to_internal(r["pressure [kPa]"], "pressure", "kPa"),
                        r["load [kg]"] * STANDARD_GRAVITY,
                        act,
                        contact_extension=y_c,
                    )
                )
            if r["test"] == "static_load" and r["unit"] == "kPa":
                return convert(
                    float(onset_pressure(r["load [kg]"] * STANDARD_GRAVITY, act, contact_extension=y_c)),
                    "pressure",
                    "kPa",
                )
            return math.nan

        model = model_of(actuator)
        row = {
            "id": ident,
            "quantity": r["quantity"],
            "paper": r["value"] if r["kind"] != "qualitative" else math.nan,
            "unit": r["unit"],
            "model": model,
            "difference": model - r["value"] if math.isfinite(r["value"]) else math.nan,
        }
        if ident in identified:
            row["note"] = (
                f"used to identify the design's {symbols(identified[ident])}: not an independent check"
            )
        elif ident == "fig6.2kg":
            row["note"] = "qualitative; model: parallel to the 0 kg curve, 19.6 N (W) lower above the onset"
        elif ident == "fig6.3.5kg.onset":
            row["note"] = f"paper gives {r['low']:g}–{r['high']:g} kPa"
        else:
            row["note"] = "approximate (text)" if r["approximate"] else ""
        if calibration is not None:
            fitted = calibration.actuator
            row["calibrated"] = (
                model_of(fitted, calibration.contact_extension)
                if not ident.startswith(("table1.", "eq"))
                else math.nan
            )
        row["source"] = r["source"]
        rows.append(row)
    return pd.DataFrame(rows)


def paper_values_section(ctx: Context) -> SectionResult | None:
    """Every paper value beside the model's (None: not the paper's report)."""
    if not ctx.paper:
        return None
    table = paper_comparison_table(ctx.actuator, ctx.calibration())
    record = table.to_dict("records")
    cal = ctx.calibrated_label()
    section = Section("Every paper value next to the model", anchor="paper-values")
    section.add(
        "The numbers quoted in the paper's text (its figures are not available as data), each with its source. "
        "“model” is the shipped design (src/lssa/data/paper.toml: geometry assumed or identified, Eq. 10); "
        f"“{cal}” the model calibrated above. Differences are model − paper."
    )
    shown = table.drop(columns=["id"]).rename(columns={"calibrated": cal})  # ids are in results.json
    if "quantity" in shown:  # the data file's plain names, typeset
        shown["quantity"] = [
            re.sub(r"\bFK\b", "$F_K$", str(q)).replace("K_axial", "$K_{axial}$") for q in shown["quantity"]
        ]
    shown["unit"] = [unit(u) for u in shown["unit"]]
    section.add(
        ReportTable(
            "Paper values, model values and differences.",
            shown,
            missing="no number: a qualitative statement, or a constant the calibration does not change",
        )
    )
    return SectionResult(section, results={"paper values": record})
