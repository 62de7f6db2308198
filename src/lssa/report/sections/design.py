"""The design section: every input value with its unit and origin, the half-section drawn; and
the report's own front matter (the lead paragraph, the headline rows of the summary)."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ...units import convert
from ..blocks import Bullets, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..context import Context
from ..fmt import GEOMETRY_SYMBOLS, PARAMETER_SYMBOLS, number, symbols, unit
from .names import MODEL_NAMES as _MODEL_NAMES

if TYPE_CHECKING:  # pragma: no cover
    pass


def _g(ctx) -> Any:
    return ctx.actuator.geometry


# -- the inputs: every value of the design, with unit and origin ------------------------------------


def _identified_from(ident: str, paper: bool, how: str | None = None) -> str:
    """The origin of an identified value: from which published value (the paper's) and how."""
    if paper:
        from ...io.paper import paper_values

        rows = paper_values().set_index("id")
        if ident in rows.index:
            r = rows.loc[ident]
            at = [
                f"{pre}{number(float(r[c]))} {u}"
                for c, pre, u in (("pressure [kPa]", "", "kPa"), ("extension [mm]", "y = ", "mm"))
                if c in r and np.isfinite(r[c])
            ]
            value = f"the paper's {r['quantity']}{' at ' + ' and '.join(at) if at else ''}, {number(float(r['value']))} {unit(str(r['unit']))}"
            return f"identified: {how} {value}" if how else f"identified from {value}"
    return f"identified (from {ident})"


def _origins(ctx: Context) -> dict[str, str]:
    meta = dict(ctx.actuator.metadata)
    identified = dict(meta.get("identified_from", {}) or {})
    how = dict(meta.get("identified_how", {}) or {})
    out = {}
    for name in GEOMETRY_SYMBOLS:
        if name in identified:
            out[name] = _identified_from(identified[name], ctx.paper, how.get(name))
        elif ctx.paper:
            out[name] = "assumption (not in the paper)"
        else:
            out[name] = "design file"
    return out


def _material_unit(material, key: str) -> str:
    unit_of = getattr(material, "parameter_unit", None)
    if unit_of is not None:
        text = unit_of(key)
        return "–" if text in {"", "-", "1"} else text
    return "MPa" if key[0] in "CDμm" and not key.startswith(("alpha", "lambda", "J")) else "–"


def design_inputs(ctx: Context) -> list[dict[str, Any]]:
    """Every input of the report's model with unit and origin (also ``results.json["inputs"]``)."""
    a = ctx.actuator
    g = a.geometry
    rows = []
    origins = _origins(ctx)
    for name, (symbol, what) in GEOMETRY_SYMBOLS.items():
        value, unit = getattr(g, name), "–" if name == "fold_walls" else "mm"
        if name == "fold_angle":
            value, unit = math.degrees(value), "deg"
        rows.append(
            dict(
                group="geometry",
                name=name,
                symbol=symbol,
                quantity=what,
                value=value,
                unit=unit,
                origin=origins[name],
            )
        )
    rows.append(
        dict(
            group="geometry",
            name="stroke",
            symbol="n S (1 - sin θ_0)",
            quantity="geometric stroke (walls vertical)",
            value=g.stroke,
            unit="mm",
            origin="derived",
        )
    )
    coefficients = list(a.stiffness.coefficients)
    degree = len(coefficients) - 1
    source = a.stiffness.source or ("design file" if not ctx.paper else "Eq. 10")
    if source.endswith(".toml"):  # the file's name, not where it lies on this machine
        source = Path(source).name
    letters = ctx.paper and degree == 3  # Eq. 10 names them a, b, c, d
    for power, c in zip(range(degree, -1, -1), coefficients):
        rows.append(
            dict(
                group="stiffness",
                name=f"k{power}",
                symbol="dcba"[power] if letters else f"k_{power}",
                quantity=f"coefficient of $y^{power}$ in $F_K$"
                + (f" (Eq. 10's {'dcba'[power]})" if letters else ""),
                value=c,
                unit="N" if power == 0 else "N/mm" if power == 1 else f"N/mm{power}",
                origin="paper value (Eq. 10)" if ctx.paper else f"design file: {source}",
            )
        )
    if a.material is not None:
        for key, value in a.material.parameters.items():
            rows.append(
                dict(
                    group="material",
                    name=key,
                    symbol=key,
                    quantity=f"{_MODEL_NAMES.get(a.material.model, a.material.model)} constant",
                    value=value,
                    unit=_material_unit(a.material, key),
                    origin="paper value (Table 1)" if ctx.paper else "design file [material]",
                )
            )
    rows.extend(_tie_inputs(ctx))
    for row in _fem_inputs(ctx):
        rows.append(row)
    fit = ctx.calibration()
    if fit is not None:
        shaky, small = set(ctx.not_identified()), set(ctx.not_significant())
        from ...identify.calibrate import _unit

        for name in fit.names:
            u = _unit(name)
            value, se = fit.values[name], fit.standard_errors[name]
            if u == "rad":
                value, se, u = math.degrees(value), math.degrees(se), "deg"
            symbol = PARAMETER_SYMBOLS.get(name, "")
            rows.append(
                dict(
                    group="calibrated",
                    name=name,
                    symbol=symbol,
                    quantity=f"{name.replace('_', ' ')}, {ctx.calibrated_label()}",
                    value=value,
                    unit=u,
                    standard_error=se,
                    origin="calibrated, not identified by the data"
                    if name in shaky
                    else "calibrated, not significant (indistinguishable from zero)"
                    if name in small
                    else "calibrated (identified)",
                )
            )
    return rows


_TIE_QUANTITIES = {
    "levels": (
        "fold levels tied",
        "",
        "which pairs of fold tips a tie joins: all, the outer or the inner ones, or none",
    ),
    "thickness": ("strip or web thickness", "mm", "a strip's; a web's axially"),
    "width": ("strip width", "mm", "springs only"),
    "count": ("strips around the circumference at a level", "", "springs only"),
    "stiffness": ("a level's axial stiffness", "N/mm", "springs only"),
    "representation": (
        "FE representation",
        "",
        "springs: axial springs between the paired fold tips; web: meshed TPU rings joining the walls",
    ),
}


def _tie_inputs(ctx: Context) -> list[dict[str, Any]]:
    """The tie-restraining layers of the design, one row per setting, with unit and meaning."""
    import dataclasses

    from ..schematic import ties_of

    given = ties_of(ctx.actuator)
    if given is None:
        return []
    try:
        from ...fem.ties import tie_settings

        ties = tie_settings(given, where="[ties]")
    except Exception:  # noqa: BLE001 - an invalid [ties] table is the FE section's to report; shown as given
        ties = None
    items = (
        dataclasses.asdict(ties).items()
        if ties is not None
        else dict(given).items()
        if hasattr(given, "items")
        else []
    )
    keys = set(dict(given)) if hasattr(given, "items") else set()
    rows = []
    for key, value in items:
        quantity, u, meaning = _TIE_QUANTITIES.get(key, (key.replace("_", " "), "", ""))
        if value is None:
            value = "from the strips: 3 μ0 × thickness × width × count / ℓ0 (μ0 the wall's initial shear modulus, ℓ0 a tie's rest length)"
        origin = (
            ("assumption (not in the paper)" if ctx.paper else "design file [ties]")
            if key in keys
            else "lssa default (assumption)"
        )
        rows.append(
            dict(
                group="ties",
                name=f"ties.{key}",
                symbol="",
                quantity=quantity + (f" — {meaning}" if meaning else ""),
                value=value,
                unit=u,
                origin=origin,
            )
        )
    return rows


def _fem_inputs(ctx: Context) -> list[dict[str, Any]]:
    """The FE section's parameters: the design's [fem] table, lssa's defaults for the rest."""
    if ctx.fem is False:
        return []
    try:
        from dataclasses import fields

        from ...fem.section import section_settings

        settings = section_settings(ctx.actuator.fem, where=f"{ctx.actuator.name or 'design'}: [fem]")
    except Exception:  # noqa: BLE001 - an invalid [fem] table is the FE section's to report
        return []
    given = set(dict(ctx.actuator.fem))
    identified = dict(ctx.actuator.metadata.get("identified_from", {}) or {})
    rows = []
    for f in fields(settings):
        value = getattr(settings, f.name)
        if not isinstance(value, (int, float)):
            continue
        length = f.name.endswith(("thickness", "height", "fillet", "size", "width"))
        if f.name in identified:
            origin = _identified_from(identified[f.name], ctx.paper)
        elif f.name in given:
            origin = "assumption (not in the paper)" if ctx.paper else "design file [fem]"
        else:
            origin = "lssa default (assumption)"
        rows.append(
            dict(
                group="FE",
                name=f.name,
                symbol="",
                quantity=f.name.replace("_", " "),
                value=value,
                unit="mm" if length else "–",
                origin=origin,
            )
        )
    return rows


def _symbol_tex(symbol: str) -> str:
    if not symbol:
        return ""
    symbol = {"mu": "μ", "alpha": "α"}.get(symbol, symbol)
    m = re.fullmatch(r"([A-Za-zμα]+)(\d+)", symbol)
    if m:
        symbol = f"{m.group(1)}_{{{m.group(2)}}}"
    symbol = symbol.replace("sin ", "\\sin ")
    return f"${symbol}$"


def _design(ctx: Context) -> Section:
    from ..schematic import schematic_figure, ties_of

    a = ctx.actuator
    g = a.geometry
    section = Section("The design", anchor="design")
    meta = dict(a.metadata)
    described = meta.get("description") or ""
    section.add(
        f"**{a.name or 'design'}**{': ' + described if described else ''}. Every value the models below use, with its "
        "unit and where it comes from. Geometry symbols are those of the paper's Fig. 3: the cap is an annulus from "
        "$R_{1i}$ to $R_{1o}$; the internal and external folded walls stand at $R_{3i}$ and $R_{2i}$, each made of "
        "$n$ segments of length $S$ at the fold angle $θ_0$ from the horizontal at rest."
    )
    section.add(
        ReportFigure(
            "design",
            schematic_figure(a),
            title="the half-section at rest and at full stroke",
            caption=f"Half-section of {'the paper’s sleeve' if ctx.paper else a.name or 'the design'} drawn from its numbers, to scale: at rest (left) and at full stroke "
            f"$y$ = {number(g.stroke)} mm (right), where the walls stand vertical; radii are measured from the axis (r = 0)."
            + ("" if ties_of(a) else " The design file gives no tie-restraining layers; none are drawn."),
        )
    )
    import pandas as pd

    rows = design_inputs(ctx)
    frame = pd.DataFrame(
        {
            "group": [r["group"] for r in rows],
            "symbol": [_symbol_tex(r["symbol"]) for r in rows],
            "quantity": [r["quantity"] for r in rows],
            "value": [r["value"] for r in rows],
            "unit": [unit(r["unit"]) for r in rows],
            "origin": [r["origin"] for r in rows],
        }
    )
    section.add(
        ReportTable(
            "Inputs: every value with its unit and origin (full precision in results.json, “inputs”).",
            frame,
            name="inputs",
        )
    )
    notes = [
        f"{k.replace('_', ' ')}: {symbols(v)}"
        for k, v in meta.items()
        if k in {"geometry_status", "source", "print_settings"} and v
    ]
    if ctx.paper:
        notes.insert(
            0,
            "The radii, fold length, fold angle and number of walls are not published (they are only in the "
            "paper's Fig. 3); lssa assumes round values and identifies two of them from published forces "
            "(the shipped design file, paper.toml, says how).",
        )
    reach = g.inner_fold_reach
    if reach > g.outer_wall_radius:
        notes.append(
            f"The internal wall's folds reach $R_{{3i}} + S \\cos θ_0$ = {number(reach)} mm, past the external wall at "
            f"$R_{{2i}}$ = {number(g.outer_wall_radius)} mm: as drawn, the two walls pass through each other at rest. "
            "The analytical model does not see this (it uses only the projected areas); a printed sleeve cannot be so."
        )
    if a.material is None:
        notes.append(
            "The design has no [material]: the analytical model needs none (its stiffness is the measured $F_K$)"
            + (", the material section shows only the tensile tests given" if ctx.of_kind("tensile") else "")
            + ", and the FE model (if run) says which material it used."
        )
    if notes:
        section.add(Bullets(notes, "Where the values come from:", "assumption"))
    return section


def intro(ctx: Context) -> list[str]:
    """The lead paragraph above the contents: what the report is about, its units and rounding."""
    a = ctx.actuator
    kinds = {}
    for e in ctx.experiments:
        kinds.setdefault(e.kind.replace("_", "-"), []).append(e.label)
    given = (
        "; ".join(f"{len(v)} {k} test{'s' if len(v) > 1 else ''}" for k, v in kinds.items()) or "no test data"
    )
    text = (
        f"The force analysis of the linear soft sleeve actuator “{a.name or 'design'}” (stroke {number(a.geometry.stroke)} mm) "
        f"with {given}. Units: mm, N, MPa (pressures shown in kPa). Numbers are rounded to four significant figures; "
        "results.json holds them at full precision."
    )
    if ctx.paper:
        text = (
            "The analysis of M. Abboodi, “Analytical and Experimental Force Analysis of a Soft Linear Pneumatic Actuator”, "
            "re-run from the values quoted in the paper. " + text
        )
    return [text]


def headline(ctx: Context) -> list[SummaryRow]:
    """The summary's first rows: the stroke, and the blocked force and the extension limit at the
    reference pressure (:attr:`Context.reference_pressure`)."""
    a = ctx.actuator
    p_ref, _ = ctx.reference_pressure
    kpa = number(convert(p_ref, "pressure", "kPa"))
    return [
        SummaryRow("geometric stroke", a.geometry.stroke, "mm"),
        SummaryRow(f"blocked force at {kpa} kPa", float(a.blocked_force(p_ref).force), "N"),
        SummaryRow(f"extension limit at {kpa} kPa", float(a.extension_limit(p_ref).extension), "mm"),
    ]


def design_section(ctx: Context) -> SectionResult:
    """The design: its half-section drawn and every input with its unit and origin."""
    return SectionResult(_design(ctx))
