"""The report's sections, in the order a reader needs them, each derived from the design and data.

Every pressure, extension, load and range a section shows comes from the design (its stroke) and
the tests given (their pressures and loads); the paper's own values, remarks and titles appear
only in the paper's report (``Context.paper``). Each data file given is drawn and tabulated.
The calibration is explained before any calibrated value is used; a value from a fit whose
parameters are not all identified carries a dagger (†) wherever it appears.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..units import convert, to_internal
from .build import Bullets, Context, Formula, Note, ReportFigure, ReportTable, Section
from .fmt import number, unit
from .sections_names import MODEL_NAMES as _MODEL_NAMES

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

__all__ = ["SECTIONS", "design_inputs", "summary_frame", "tidy", "paper_comparison_table"]

_SYMBOLS = {
    "cap_outer_radius": ("R_{1o}", "cap outer radius"),
    "cap_inner_radius": ("R_{1i}", "cap inner radius"),
    "outer_wall_radius": ("R_{2i}", "external wall radius (inner)"),
    "inner_wall_radius": ("R_{3i}", "internal wall radius"),
    "fold_length": ("S", "fold wall length"),
    "fold_angle": ("θ_0", "fold angle at rest (from the horizontal)"),
    "fold_walls": ("n", "fold wall segments in series"),
}

#: The page's symbol of each parameter a fit or table names (no snake_case on the page).
_PARAMETER_SYMBOLS = {name: symbol for name, (symbol, _) in _SYMBOLS.items()} | {
    "stiffness_scale": "s",
    "contact_extension": "y_c",
}


def symbols(text: str) -> str:
    """`text` with each parameter name written as its symbol (``fold_length`` -> ``$S$``)."""
    pattern = r"(?<![\w$])(" + "|".join(map(re.escape, _PARAMETER_SYMBOLS)) + r")(?![\w$])"
    return re.sub(pattern, lambda m: f"${_PARAMETER_SYMBOLS[m.group(1)]}$", str(text))


def tidy(text: str) -> str:
    """A message from a fit or solver as the page shows it: numbers to 4 figures, no 'nan', parameters
    by their symbols."""
    # "25.89 ± nan mm": the value keeps its unit, the missing standard error is said
    text = re.sub(
        r"±\s*nan\b\s*(mm|N|rad|-)?",
        lambda m: (f"{m.group(1)} " if m.group(1) not in (None, "-") else "") + "(no standard error)",
        str(text),
    )
    text = re.sub(r"\bnan\b", "–", text)

    def repl(m):
        s = m.group(0)
        try:
            v = float(s)
        except ValueError:
            return s
        return number(v)

    text = re.sub(r"(?<![\w.])-?\d+\.\d{4,}(?:e[+-]?\d+)?|(?<![\w.])-?\d+(?:\.\d+)?e[+-]?\d+", repl, text)
    text = re.sub(r"(\d) -(?=;|\)|$|:|,)", r"\1", text)  # a dimensionless value's '-' unit
    return symbols(
        text.replace("<=", "≤").replace(">=", "≥").replace("N/mm^2", "N/mm²").replace("N/mm^3", "N/mm³")
    )


_PROBLEMS = (
    ("not identifiable", "the data do not change along a combination of them"),
    ("standard error exceeds", "standard error larger than the value"),
    ("on its bound", "on a bound"),
    ("within one standard error", "within one standard error of a bound"),
    ("correlated at", "correlated beyond ±0.99"),
    ("no degrees of freedom", "no degrees of freedom left"),
)


def condense(messages, names) -> str:
    """A fit's warnings as one short line: which parameters are not identified, and why."""
    import re as _re

    flagged = [n for n in names if any(_re.search(rf"\b{_re.escape(n)}\b", m) for m in messages)]
    why = [text for key, text in _PROBLEMS if any(key in m for m in messages)]
    who = symbols(", ".join(flagged)) if flagged else "the parameters"
    return f"{who} not identified ({'; '.join(why) or 'see the fit'})"


def _not_identified(ctx: Context) -> list[str]:
    """The calibrated parameters the data do not pin: not identifiable by the one criterion
    (:mod:`lssa.identifiability`), or on (or within one standard error of) a bound. A parameter
    that is merely not significant (indistinguishable from zero) is not among them."""
    fit = ctx.calibration()
    if fit is None:
        return []
    ident = getattr(fit, "identifiability", None)
    if ident is None:
        return ctx.unidentified()
    bound = {
        n for n in fit.names for w in fit.warnings if re.search(rf"\b{re.escape(n)}\b", w) and "bound" in w
    }
    return [n for n in fit.names if n in ident.not_identifiable or n in bound]


def _not_significant(ctx: Context) -> list[str]:
    """The calibrated parameters indistinguishable from zero but small on the fit's scale."""
    fit = ctx.calibration()
    ident = getattr(fit, "identifiability", None) if fit is not None else None
    return [n for n in ident.not_significant if n not in _not_identified(ctx)] if ident is not None else []


def _g(ctx) -> Any:
    return ctx.actuator.geometry


# -- the inputs: every value of the design, with unit and origin ------------------------------------


def _identified_from(ident: str, paper: bool, how: str | None = None) -> str:
    """The origin of an identified value: from which published value (the paper's) and how."""
    if paper:
        from ..io.paper import paper_values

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
    for name in _SYMBOLS:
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
    for name, (symbol, what) in _SYMBOLS.items():
        value = getattr(g, name)
        if name == "fold_angle":
            rows.append(
                dict(
                    group="geometry",
                    name=name,
                    symbol=symbol,
                    quantity=what,
                    value=math.degrees(value),
                    unit="deg",
                    origin=origins[name],
                )
            )
        else:
            rows.append(
                dict(
                    group="geometry",
                    name=name,
                    symbol=symbol,
                    quantity=what,
                    value=value,
                    unit="–" if name == "fold_walls" else "mm",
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
        shaky, small = set(_not_identified(ctx)), set(_not_significant(ctx))
        from ..identify.calibrate import _unit

        for name in fit.names:
            u = _unit(name)
            value, se = fit.values[name], fit.standard_errors[name]
            if u == "rad":
                value, se, u = math.degrees(value), math.degrees(se), "deg"
            symbol = _PARAMETER_SYMBOLS.get(name, "")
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
    "thickness": ("strip thickness", "mm", ""),
    "width": ("strip width", "mm", ""),
    "count": ("strips around the circumference at a level", "", ""),
    "stiffness": ("a level's axial stiffness", "N/mm", ""),
    "representation": ("FE representation", "", "axial springs between the paired fold tips"),
}


def _tie_inputs(ctx: Context) -> list[dict[str, Any]]:
    """The tie-restraining layers of the design, one row per setting, with unit and meaning."""
    import dataclasses

    from .schematic import ties_of

    given = ties_of(ctx.actuator)
    if given is None:
        return []
    try:
        from ..fem.ties import tie_settings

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

        from ..fem.section import section_settings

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
    from .schematic import schematic_figure, ties_of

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

    rows = ctx.results["inputs"]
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


# -- material ---------------------------------------------------------------------------------------


def _design_material_curve(actuator, paper: bool, top: float | None = None):
    import pandas as pd

    from .. import materials
    from ..io.experiments import Experiment

    stretch = np.linspace(1.0, top or 7.6, 67)  # the paper's coupons: to ≈ 660 % (§2.1)
    stress = materials.get_model(actuator.material.model).stress(
        "uniaxial", stretch, **dict(actuator.material.parameters)
    )
    data = pd.DataFrame(
        {"loadcase": "uniaxial", "stretch": stretch, "nominal stress": np.asarray(stress, dtype=float)}
    )
    label = (
        "regenerated from Table 1's constants, not a measurement"
        if paper
        else "regenerated from the design's constants, not a measurement"
    )
    return Experiment("tensile", data, {"note": label}, "design file [material]", label)


def _model_stress(material, case: str, stretch):
    from .. import materials

    return np.asarray(
        materials.get_model(material.model).stress(case, stretch, **dict(material.parameters)), dtype=float
    )


def _material(ctx: Context) -> Section | None:
    from ..materials import stable_ranges
    from .figures import material_figure

    tensile = ctx.of_kind("tensile")
    material = ctx.actuator.material
    if material is None and not tensile:
        return None
    section = Section("Material: TPU 85A (Table 1)" if ctx.paper else "Material", anchor="material")
    curves = []
    record: dict[str, Any] = {}
    if material is not None:
        top = max([float(t.data["stretch"].max()) for t in tensile] or [7.6 if ctx.paper else 3.0])
        curve = _design_material_curve(ctx.actuator, ctx.paper, top)
        curves.append(curve)
        if material.model == "mooney_rivlin_5":
            section.add("The wall material is a five-parameter Mooney-Rivlin solid, incompressible:")
            section.add(
                Formula(
                    "W = C_{10}(I_1 - 3) + C_{01}(I_2 - 3) + C_{20}(I_1 - 3)^2 + C_{11}(I_1 - 3)(I_2 - 3) + C_{02}(I_2 - 3)^2",
                    "Eq. 1, corrected" if ctx.paper else "",
                )
            )
            if ctx.paper:
                section.add(
                    "Eq. 1 of the paper repeats the $C_{10}$ term and writes $C_{02}$ with $(I_1 - 3)^2$; the form above is "
                    "the standard one, and with Table 1's constants it gives a stress consistent with a TPU 85A curve."
                )
        else:
            section.add(
                f"The wall material is the {_MODEL_NAMES.get(material.model, material.model)} model of lssa.materials with the "
                "design's constants (table above)."
            )
        stress = curve.data["nominal stress"].to_numpy()
        strain = float((curve.data["stretch"].iloc[-1] - 1) * 100)
        stable = {
            case: [list(r) for r in stable_ranges(material.model, dict(material.parameters), case)]
            for case in ("uniaxial", "equibiaxial", "planar")
        }
        record.update(
            {
                "model": material.model,
                "parameters [MPa]": dict(material.parameters),
                "label": curve.label,
                "max strain [%]": strain,
                "nominal stress at max strain [MPa]": float(stress[-1]),
                "Drucker-stable stretch ranges (0.1-10)": stable,
            }
        )
        section.add(
            f"The model curve is {curve.label}: at {number(strain)} % strain it gives {number(float(stress[-1]))} MPa."
        )
        items = []
        for case, ranges in stable.items():
            text = ", ".join(f"{number(lo)} to {number(hi)}" for lo, hi in ranges) or "none"
            items.append(f"{case}: stretch {text}")
        flagged = "; the FE section flags such points" if ctx.fem is not False else ""
        section.add(
            Bullets(
                items,
                "Drucker-stable stretch ranges within 0.1–10 (outside them the constants must not be "
                f"trusted{flagged}):",
            )
        )
    if tensile:
        import pandas as pd

        rows = []
        for test in tensile:
            d = test.data
            row = {
                "test": test.label,
                "file": Path(test.source).name,
                "load cases": ", ".join(dict.fromkeys(d["loadcase"])),
                "points": len(d),
                "max strain [%]": float((d["stretch"].max() - 1) * 100),
                "max stress [MPa]": float(d["nominal stress"].max()),
            }
            if material is not None:
                residual = np.concatenate(
                    [
                        _model_stress(material, case, g["stretch"].to_numpy())
                        - g["nominal stress"].to_numpy()
                        for case, g in d.groupby("loadcase", sort=False)
                    ]
                )
                row["model RMSE [MPa]"] = float(np.sqrt(np.mean(residual**2)))
            rows.append(row)
        frame = pd.DataFrame(rows)
        section.add(
            f"{len(tensile)} tensile test{'s' if len(tensile) > 1 else ''} given; each is drawn and listed"
            + (", with the model's RMS stress error at its stretches." if material is not None else ".")
        )
        section.add(ReportTable("Tensile tests.", frame, name="tensile"))
        record["tests"] = frame.to_dict("records")
    what = " and ".join(
        ([("the model curve (line)")] if curves else [])
        + (["every tensile test (markers)"] if tensile else [])
    )
    section.add(
        ReportFigure(
            "material",
            material_figure(curves, tensile),
            title="stress against strain",
            caption=f"Nominal stress against engineering strain: {what}.",
        )
    )
    ctx.results["material"] = record
    return section


# -- stiffness ----------------------------------------------------------------------------------------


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


def _stiffness(ctx: Context) -> Section:
    import pandas as pd

    from ..identify.compare import compare
    from .figures import stiffness_figure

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
    ctx.results["stiffness"] = record
    return section


# -- calibration (before any calibrated value is used) ------------------------------------------------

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


def _calibration(ctx: Context) -> Section | None:
    import pandas as pd

    fit = ctx.calibration()
    if fit is None:
        return None
    from ..identify.calibrate import _unit

    shaky, small = _not_identified(ctx), _not_significant(ctx)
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
    ctx.results["calibration"] = {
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
    return section


# -- prescribed extension -----------------------------------------------------------------------------


def _pressures_text(test) -> str:
    p = sorted(set(np.round(convert(test.data["pressure"].to_numpy(), "pressure", "kPa"), 6)))
    return ", ".join(number(v) for v in p) + " kPa"


def _prescribed(ctx: Context) -> Section | None:
    import pandas as pd

    from ..identify.compare import compare
    from ..identify.diagnostics import area_diagnostic, hypotheses
    from .figures import hypothesis_figure, prescribed_extension_figure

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
    out = ctx.results.setdefault("prescribed_extension", [])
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
            ctx.cache.setdefault("diagnostics", []).append(diag)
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
            values, notes = [], []
            for k, v in enumerate(table["values"]):
                head, _, tail = str(v or "").partition(" (warnings: ")
                values.append(
                    f"† {tidy(head)}" if tail else tidy(head)
                )  # a fit that flags a parameter: not a design
                if tail:
                    names = [n.strip() for n in str(table["free parameters"].iloc[k]).split(",")]
                    notes.append(f"hypothesis {k + 1}: {condense(tail.rstrip(')').split(' | '), names)}")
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
    if len(tests) > 1:
        section.blocks.insert(
            5,
            ReportTable(
                "Every prescribed-extension test against the model.",
                pd.DataFrame(overview),
                missing="no point at a positive pressure",
            ),
        )
    return section


# -- static load ----------------------------------------------------------------------------------------


def _static(ctx: Context) -> Section | None:
    import pandas as pd

    from ..identify.compare import compare
    from ..model.static_load import onset_pressure
    from ..units import STANDARD_GRAVITY
    from .figures import static_load_figure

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
    ctx.results["static_load"] = record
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
    return section


# -- maps -------------------------------------------------------------------------------------------

_LIMITED = {
    "balance": "force balance: $F_y$ = 0 inside the stroke",
    "stroke": "the geometric stroke: force is left at full extension",
    "rest": "no extension: the pressure does not overcome $F_K$(0)",
}


def _maps(ctx: Context) -> Section:
    import pandas as pd

    from .figures import maps_figure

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
    ctx.results["maps"] = {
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
    return section


# -- the paper's values ------------------------------------------------------------------------------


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

    from ..io.paper import paper_values
    from ..model.static_load import onset_pressure, static_load_force
    from ..units import STANDARD_GRAVITY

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


def _paper_values(ctx: Context) -> Section | None:
    if not ctx.paper:
        return None
    table = paper_comparison_table(ctx.actuator, ctx.calibration())
    ctx.results["paper values"] = table.to_dict("records")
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
    return section


# -- closing ---------------------------------------------------------------------------------------------


def _closing(ctx: Context) -> Section:
    section = Section("Closing note", anchor="closing")
    items = []
    g = ctx.actuator.geometry
    p_ref, origin = ctx.reference_pressure
    items.append(
        f"At {number(convert(p_ref, 'pressure', 'kPa'))} kPa, {origin}, the model gives a blocked force of "
        f"{number(float(ctx.actuator.blocked_force(p_ref).force))} N and an extension limit of "
        f"{number(float(ctx.actuator.extension_limit(p_ref).extension))} mm (geometric stroke {number(g.stroke)} mm)."
    )
    cal = ctx.calibrated_label()
    for record in ctx.results.get("prescribed_extension", []):
        m = record["model"]
        text = f"{record['label']}: model RMSE {number(m['rmse'])} N (max {number(m['max_error'])} N)"
        if "calibrated" in record:
            text += f"; {cal} RMSE {number(record['calibrated']['rmse'])} N"
        if "best non-increasing area RMS [N]" in record:
            text += f"; with $F_K$ as measured no projected-area model does better than {number(record['best non-increasing area RMS [N]'])} N RMS"
        items.append(text + ".")
    for record in ctx.results.get("static_load", {}).get("tests", []):
        m = record["model"]
        text = f"{record['label']}: model RMSE {number(m['rmse'])} N (max {number(m['max_error'])} N)"
        if "calibrated" in record:
            text += f"; {cal} RMSE {number(record['calibrated']['rmse'])} N"
        items.append(text + ".")
    fem = ctx.results.get("fem", {})
    if fem.get("finding"):
        items.append(fem["finding"])
    if ctx.unidentified():  # what the † of ctx.calibrated_label() stands for
        flagged = ctx.unidentified()
        shaky = [n for n in flagged if n in _not_identified(ctx)]
        small = [n for n in flagged if n not in shaky]
        text = (
            f"† marks values of a calibration whose parameter{'s' if len(shaky) > 1 else ''} {symbols(', '.join(shaky))} "
            "the data do not identify"
            if shaky
            else "† marks values of a calibration its own checks flag"
        )
        if small:
            text += f" ({symbols(', '.join(small))}: not significant, indistinguishable from zero)"
        items.append(text + ".")
    section.add(Bullets(items))
    return section


def _intro(ctx: Context) -> None:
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
    ctx.cache["intro"] = [f"{text}"]


def _start(ctx: Context) -> None:
    _intro(ctx)


def _design_builder(ctx: Context) -> Section:
    _start(ctx)
    return _design(ctx)


from .cyclic_section import cyclic_section as _cyclic  # noqa: E402 - the cyclic tests' builder lives beside
from .dynamics_section import dynamics_section as _dynamics  # noqa: E402 - the [pneumatics] builder lives beside
from .fem_section import fem_section as _fem  # noqa: E402 - the FE builder lives beside

#: The builders of a report, in order. Append yours (``builder(context) -> Section | None``).
SECTIONS: list[Callable[[Context], Section | None]] = [
    _design_builder,
    _material,
    _stiffness,
    _calibration,
    _prescribed,
    _static,
    _maps,
    _dynamics,
    _cyclic,
    _fem,
    _paper_values,
    _closing,
]


def summary_frame(ctx: Context) -> "pd.DataFrame":
    """The summary's rows: quantity, value (full precision), unit; each quoted from its section."""
    import pandas as pd

    a = ctx.actuator
    p_ref, _ = ctx.reference_pressure
    kpa = number(convert(p_ref, "pressure", "kPa"))
    cal = ctx.calibrated_label()
    rows = [
        ("geometric stroke", a.geometry.stroke, "mm"),
        (f"blocked force at {kpa} kPa", float(a.blocked_force(p_ref).force), "N"),
        (f"extension limit at {kpa} kPa", float(a.extension_limit(p_ref).extension), "mm"),
    ]
    for record in ctx.results.get("prescribed_extension", []):
        rows.append((f"{record['label']}: model RMSE", record["model"]["rmse"], "N"))
        if "calibrated" in record:
            rows.append((f"{record['label']}: {cal} RMSE", record["calibrated"]["rmse"], "N"))
        if "best non-increasing area RMS [N]" in record:
            rows.append(
                (
                    f"{record['label']}: best non-increasing area RMSE (stiffness force as measured)",
                    record["best non-increasing area RMS [N]"],
                    "N",
                )
            )
    for record in ctx.results.get("static_load", {}).get("tests", []):
        rows.append((f"{record['label']}: model RMSE", record["model"]["rmse"], "N"))
        if "calibrated" in record:
            rows.append((f"{record['label']}: {cal} RMSE", record["calibrated"]["rmse"], "N"))
    for quantity, value, u in ctx.results.get("dynamics", {}).get("summary", []):
        rows.append((quantity, value, u))
    fem = ctx.results.get("fem", {})
    for quantity, value, u in fem.get("summary", []):
        rows.append((quantity, value, u))
    return pd.DataFrame(rows, columns=["quantity", "value", "unit"])
