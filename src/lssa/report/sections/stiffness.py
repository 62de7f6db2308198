"""The axial stiffness section: the stiffness force F_K (Eq. 10), its derivative, every stiffness test."""

from __future__ import annotations

import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..blocks import Formula, ReportFigure, ReportTable, Section, SectionResult
from ..context import Context
from ..fmt import number

if TYPE_CHECKING:  # pragma: no cover
    pass


def _poly_tex(coefficients) -> str:
    degree = len(coefficients) - 1
    terms = []
    for power, c in zip(range(degree, -1, -1), coefficients):
        if c == 0 and len(coefficients) > 1:
            continue
        mag = number(abs(c)).replace(" × 10", r" \times 10^{").replace("⁻", "-")
        mag = re.sub(
            r"\^\{([⁰¹²³⁴⁵⁶⁷⁸⁹-]+)",
            lambda m: "^{" + m.group(1).translate(str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹", "0123456789")) + "}",
            mag,
        )
        mag = mag.replace("\u2009", "")
        y = "" if power == 0 else " y" if power == 1 else f" y^{power}"
        terms.append(("- " if c < 0 else "+ ") + mag + y)
    text = " ".join(terms)
    return text[2:] if text.startswith("+ ") else "-" + text[1:]


def stiffness_section(ctx: Context) -> SectionResult:
    """The stiffness force F_K and the axial stiffness, and every stiffness test against them."""
    import pandas as pd

    from ...identify.compare import compare
    from ..figures import stiffness_figure

    a = ctx.actuator
    data = ctx.of_kind("stiffness")
    section = Section(
        "Axial stiffness (Fig. 4, Eqs 9–12)" if ctx.paper else "Axial stiffness", anchor="stiffness"
    )
    source = a.stiffness.source or ""
    source = "from the design file" if not source or source.endswith(".toml") else f"from {source}"
    section.add(
        f"The walls resist extension with the stiffness force $F_K(y)$, a polynomial in the extension $y$ (its "
        f"coefficients {source}), and the axial stiffness is its derivative:"
    )
    section.add(
        Formula(
            f"F_K(y) = {_poly_tex(a.stiffness.coefficients)} \\quad [\\text{{N}}, y \\text{{ in mm}}]",
            "Eq. 10" if ctx.paper else "",
        )
    )
    section.add(Formula("K_{axial}(y) = \\frac{dF_K}{dy}", "Eqs 11–12" if ctx.paper else ""))
    if ctx.paper:
        section.add("Eq. 12 of the paper is the derivative of Eq. 10 (1.24443 × 10⁻³ = 3 × 4.1481 × 10⁻⁴).")
    intercept = float(a.stiffness.force(0.0))
    if intercept != 0.0:  # what the maps and tables show at 0 kPa (the CLI's limits and force say it too)
        limit = float(a.extension_limit(0.0).extension) if intercept < 0 else None
        section.add(
            f"$F_K(0)$ = {number(intercept)} N, not 0: the polynomial's constant term, the fit's intercept. So at "
            f"0 kPa Eq. 14 gives a blocked force of {number(-intercept)} N"
            + (f" and an extension limit of {number(limit)} mm, where $F_K = 0$" if limit is not None else "")
            + ": the fit's offset, not a force or a motion of the unpressurised sleeve (read them as 0)."
        )
    y = ctx.extensions
    frame = pd.DataFrame(
        {
            "extension y [mm]": y,
            "$F_K$ [N]": a.stiffness.force(y),
            "$K_{axial}$ [N/mm]": a.stiffness.stiffness(y),
        }
    )
    frame.columns = ["extension y [mm]", "$F_K$ [N]", "$K_{axial}$ [N/mm]"]
    section.add(
        ReportTable(
            f"Stiffness force and axial stiffness from rest to the stroke ({number(a.geometry.stroke)} mm).",
            frame,
        )
    )
    record: dict[str, Any] = {
        "coefficients (highest power first)": list(a.stiffness.coefficients),
        "FK(0), the intercept [N]": intercept,
        "table": {
            "extension [mm]": y,
            "FK [N]": a.stiffness.force(y),
            "K_axial [N/mm]": a.stiffness.stiffness(y),
        },
    }
    if data:
        rows = []
        for test in data:
            c = compare(test, a)
            rows.append(
                {
                    "stiffness test": test.label,
                    "file": Path(test.source).name,
                    "points": len(test),
                    "RMSE [N]": c.rmse,
                    "max error [N]": c.max_error,
                    "R²": c.r2,
                    "source (the file's own line)": str(test.metadata.get("source", "")).strip()
                    or "not given",
                }
            )
        comparisons = pd.DataFrame(rows)
        if (comparisons["source (the file's own line)"] == "not given").all():
            comparisons = comparisons.drop(columns=["source (the file's own line)"])
        section.add(
            f"{len(data)} stiffness test{'s' if len(data) > 1 else ''} given, each set against $F_K$:"
        )
        section.add(ReportTable("The design's $F_K$ against each stiffness test.", comparisons))
        record["comparisons"] = comparisons.to_dict("records")
    else:
        section.add(
            "No stiffness test data given (the paper publishes only the fitted Eq. 10)."
            if ctx.paper
            else "No stiffness test was given: $F_K$ is the design file's polynomial, not checked here."
        )
    section.add(
        ReportFigure(
            "stiffness",
            stiffness_figure(a, data),
            title="stiffness force and axial stiffness",
            caption="Stiffness force (left) and axial stiffness (right) over the stroke"
            + (", with every stiffness test (markers)." if data else "."),
        )
    )
    return SectionResult(section, results={"stiffness": record})
