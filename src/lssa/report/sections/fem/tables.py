"""The FE section's tables: the FE beside the analytical model against extension (or the stiffness
case alone, where the extension case got no further than rest), and the blocked force over the
pressure ramp; and the FE points as ``results.json`` keeps them."""

from __future__ import annotations

from typing import Any

import numpy as np

from ....units import convert
from ...blocks import Note, ReportTable
from ...context import Context
from ...fmt import number
from .findings import FemFindings, FemRun, flag_columns

__all__ = ["tables", "points"]


def tables(ctx: Context, run: FemRun, found: FemFindings) -> list[Any]:
    """The section's blocks between its findings and its figures (tables, and a note where the
    forces against extension cannot be drawn)."""
    import pandas as pd

    a = ctx.actuator
    comparison, longest, kpa = run.comparison, run.longest, run.kpa
    frame, y, ok = found.frame, found.y, found.ok
    f_fe, f_an, fk_fe, fk, area_fe, area_an = (
        found.f_fe,
        found.f_an,
        found.fk_fe,
        found.fk,
        found.area_fe,
        found.area_an,
    )
    y_st, fk_fe_st, fk_st, st = found.y_st, found.fk_fe_st, found.fk_st, comparison.stiffness
    extended = found.extended
    blocks: list[Any] = []
    if not extended:
        why = comparison.extension.message if not comparison.extension.complete else "no extension given"
        why = why.replace("; the curve ends at the last converged point", "")
        blocks.append(
            Note(
                f"The FE forces against extension are not drawn: the extension case has no converged point "
                f"beyond $y$ = 0 ({why}).",
                "warning",
            )
        )
        if y_st.size > 1:
            blocks.append(
                ReportTable(
                    "FE and design stiffness force at 0 kPa over the stiffness case's extensions.",
                    pd.DataFrame(
                        {
                            "extension y [mm]": y_st,
                            "FE $F_K$ [N]": fk_fe_st,
                            "design $F_K$ [N]": fk_st,
                            **flag_columns(st),
                        }
                    ),
                )
            )
    if extended:
        table = pd.DataFrame({"extension y [mm]": y, "FE F_y [N]": f_fe, "Eq. 14 F_y [N]": f_an})
        table.columns = ["extension y [mm]", "FE $F_y$ [N]", "Eq. 14 $F_y$ [N]"]
        if ctx.paper:
            table["paper $F_y$ [N]"] = frame["paper_force [N]"].to_numpy()
        table["FE $F_K$ [N]"] = fk_fe
        table["design $F_K$ [N]"] = fk
        table["FE area [mm²]"] = area_fe
        table["$A_1 + A_2 - A_3$ [mm²]"] = area_an
        for name, values in flag_columns(comparison.extension).items():
            if len(values) == len(comparison.extension.extension):
                table[f"{name}"] = values[np.isin(comparison.extension.extension, y)]
        table["quoted"] = ok
        blocks.append(
            ReportTable(
                f"FE and analytical model: net force at {kpa} kPa, stiffness force at 0 kPa, and the pressure areas (FE: (F(P) − F(0))/P).",
                table,
                missing="no value quoted by the paper at this extension",
            )
        )
    top = number(convert(float(longest.pressure[-1]), "pressure", "kPa")) if longest.pressure.size else kpa
    btable = pd.DataFrame(
        {
            "pressure P [kPa]": convert(longest.pressure, "pressure", "kPa"),
            "FE blocked force [N]": longest.force,
            "Eq. 14 blocked force [N]": a.blocked_force(longest.pressure).force,
            **{k: v for k, v in flag_columns(longest).items()},
            "Newton iterations": longest.iterations,
        }
    )
    blocks.append(ReportTable(f"Blocked force over the pressure ramp to {top} kPa.", btable))
    return blocks


def points(run: FemRun, found: FemFindings) -> dict[str, Any]:
    """Every FE point of each case, with the trust mask of the extension case (``results.json``)."""
    comparison, blocked, ramp, frame, ok = run.comparison, run.blocked, run.ramp, found.frame, found.ok
    points = {
        "extension": frame.assign(quoted=ok).to_dict("list"),
        "blocked": blocked.to_frame().to_dict("list"),
        "stiffness": comparison.stiffness.to_frame().to_dict("list"),
    }
    if ramp is not None:
        points["blocked ramp"] = ramp.to_frame().to_dict("list")

    return points
