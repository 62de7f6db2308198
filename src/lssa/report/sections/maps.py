"""The maps section: the force and the extension limit over the whole working range."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...units import convert
from ..blocks import Bullets, ReportFigure, ReportTable, Section, SectionResult
from ..context import Context
from ..fmt import number

if TYPE_CHECKING:  # pragma: no cover
    pass


_LIMITED = {
    "balance": "force balance: $F_y$ = 0 inside the stroke",
    "stroke": "the geometric stroke: force is left at full extension",
    "rest": "no extension: the pressure does not overcome $F_K$(0)",
}


def maps_section(ctx: Context) -> SectionResult:
    """The blocked force and the extension limit over the working range, and the force map."""
    import pandas as pd

    from ..figures import maps_figure

    a = ctx.actuator
    p_max, origin = ctx.max_pressure
    stroke = a.geometry.stroke
    section = Section(
        f"Force and extension limit over 0–{number(convert(p_max, 'pressure', 'kPa'))} kPa × 0–{number(stroke)} mm",
        anchor="maps",
    )
    section.add(
        f"The net force of Eq. 14 over the whole working range: pressures up to {number(convert(p_max, 'pressure', 'kPa'))} kPa ({origin}) "
        f"and extensions up to the geometric stroke, {number(stroke)} mm. The extension limit $y^*(P)$ is where the net "
        "force falls to zero."
    )
    p_ref = ctx.reference_pressure[0]
    p = np.unique(
        np.round(np.concatenate([np.linspace(0.25, 1.0, 4) * p_max, [p_ref], ctx.test_pressures]), 9)
    )
    p = p[p > 0]
    limit = a.extension_limit(p)
    reasons = sorted(set(limit.limited_by.tolist()))
    frame = pd.DataFrame(
        {
            "pressure $P$ [kPa]": convert(p, "pressure", "kPa"),
            "blocked force $F_y(P, 0)$ [N]": a.blocked_force(p).force,
            "extension limit $y^*$ [mm]": limit.extension,
            "limited by": limit.limited_by,
        }
    )
    section.add(
        ReportTable(
            "Blocked force and extension limit "
            + ("at the tests' pressures and " if ctx.test_pressures.size else "")
            + "across the range.",
            frame,
        )
    )
    section.add(Bullets([f"“{r}”: {_LIMITED.get(r, r)}" for r in reasons], "What limits the extension:"))
    record = {
        "pressure range [kPa]": [0.0, convert(p_max, "pressure", "kPa")],
        "extension range [mm]": [0.0, stroke],
        "pressure [kPa]": convert(p, "pressure", "kPa"),
        "blocked force [N]": a.blocked_force(p).force,
        "extension limit [mm]": limit.extension,
        "limited by": limit.limited_by.tolist(),
    }
    section.add(
        ReportFigure(
            "maps",
            maps_figure(a, max_pressure=p_max, reach=stroke),
            title="force map and extension limit",
            caption="Net force over pressure and extension (left; the white line is the extension limit) and the "
            "extension limit against pressure beside the geometric stroke (right).",
        )
    )
    return SectionResult(section, results={"maps": record})
