"""The report of a tolerance analysis (``lssa tolerance``'s two tables in one directory): what it is
built on, the force curve's Monte Carlo band and the Sobol indices with their intervals.

The bands (``-o DIR/bands.csv``: extension, the force as designed, its percentiles, the fraction of
sleeves reaching each extension) and the indices (``--sensitivity DIR/sensitivity.csv``: S1, ST
and their bootstrap intervals a pair of output and input) are read as written. A design file
(a ``[geometry]`` table) and a tolerance spec (a ``[scatter]`` table) beside them are read too,
where there is one of each: the design is drawn and hashed, the spec gives the sleeves' count and
how FK(y) followed the wall thickness. Without them the page says what it cannot state.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from pathlib import Path

import numpy as np

from ...errors import InputError
from ..blocks import Bullets, Note, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..fmt import number
from .design_sweep import label

__all__ = ["tolerance_sections"]


def _frame(path: Path):
    import pandas as pd

    try:
        if path.suffix.lower() == ".json":
            frame = pd.DataFrame(json.loads(path.read_text(encoding="utf-8")))
            return frame.replace({"NaN": np.nan, "inf": np.inf, "-inf": -np.inf})
        return pd.read_csv(path)
    except (OSError, ValueError) as exc:
        raise InputError(f"cannot be read as a table ({exc})", where=str(path)) from None


def _tomls(path: Path) -> tuple[Path | None, Path | None]:
    """The design file and the tolerance spec in `path`, where there is exactly one of each."""
    designs, specs = [], []
    for f in sorted(path.glob("*.toml")):
        try:
            data = tomllib.loads(f.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if "scatter" in data:
            specs.append(f)
        elif "geometry" in data:
            designs.append(f)
    return (designs[0] if len(designs) == 1 else None), (specs[0] if len(specs) == 1 else None)


def _percentile_columns(bands) -> list[tuple[float, str]]:
    out = []
    for c in bands.columns:
        m = re.fullmatch(r"P([0-9.]+) force \[N\]", c)
        if m:
            out.append((float(m.group(1)), c))
    return sorted(out)


def _band_figure(bands, pcols, extension: float | None):
    from ..style import PALETTE, new_figure, style

    fig, (ax,) = new_figure(1, width=6.2, height=3.8)
    with style():
        y = bands["extension [mm]"].to_numpy(float)
        (plo, clo), (phi, chi) = pcols[0], pcols[-1]
        ax.fill_between(
            y,
            bands[clo].to_numpy(float),
            bands[chi].to_numpy(float),
            color=PALETTE[0],
            alpha=0.25,
            label=f"P{plo:g}–P{phi:g} of the printed sleeves",
            lw=0,
        )
        if len(pcols) > 2:
            pm, cm = pcols[len(pcols) // 2]
            ax.plot(y, bands[cm].to_numpy(float), "--", color=PALETTE[0], lw=1.2, label=f"P{pm:g}")
        ax.plot(y, bands["nominal force [N]"].to_numpy(float), "-", color="k", lw=1.2, label="as designed")
        ax.axhline(0.0, color="0.6", lw=0.8)
        if extension is not None:
            ax.axvline(
                extension,
                color=PALETTE[1],
                lw=0.8,
                ls=":",
                label=f"required extension {number(extension)} mm",
            )
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("net force $F_y$ [N]")
        ax.legend(loc="upper right")
    return fig


def _sobol_figure(indices, outputs, inputs):
    from ..style import PALETTE, new_figure, style

    fig, axes = new_figure(len(outputs), height=3.2)
    with style():
        x = np.arange(len(inputs))
        for ax, out in zip(axes, outputs, strict=True):
            rows = indices[indices["output"] == out].set_index("input").loc[inputs]
            for k, (key, colour, shift) in enumerate((("S1", PALETTE[0], -0.19), ("ST", PALETTE[1], 0.19))):
                v = rows[key].to_numpy(float)
                lo, hi = rows[f"{key} low"].to_numpy(float), rows[f"{key} high"].to_numpy(float)
                err = np.vstack([np.clip(v - lo, 0, None), np.clip(hi - v, 0, None)])
                ax.bar(x + shift, v, 0.38, color=colour, label="first order S1" if k == 0 else "total ST")
                ax.errorbar(x + shift, v, yerr=err, fmt="none", ecolor="0.2", elinewidth=0.8, capsize=2)
            ax.set_xticks(x, [_short(i) for i in inputs], rotation=40, ha="right", fontsize=7)
            ax.set_title(f"indices of the {label(out).split(' [')[0]}")
            ax.set_ylim(min(-0.05, ax.get_ylim()[0]), max(1.0, ax.get_ylim()[1]))
            ax.axhline(0.0, color="0.5", lw=0.6)
        axes[0].set_ylabel("Sobol index [-]")
        axes[0].legend(loc="upper left", fontsize=7)
    return fig


def _short(name: str) -> str:
    return {
        "fem.wall_thickness": "wall t",
        "geometry.outer_wall_radius": "R₂ᵢ",
        "geometry.inner_wall_radius": "R₃ᵢ",
        "geometry.cap_outer_radius": "R₁ₒ",
        "geometry.cap_inner_radius": "R₁ᵢ",
        "geometry.fold_angle": "θ₀",
        "geometry.fold_length": "S",
        "stiffness.scale": "stiffness scale",
    }.get(name, name.split(".")[-1].replace("_", " "))


def tolerance_sections(found):
    """The sections of a tolerance analysis' report (:class:`~lssa.report.results_report.DesignSections`)."""
    import pandas as pd

    from .design_result import DesignSections

    path = found.path
    bands_file, indices_file = found.files
    bands, indices = _frame(bands_file), _frame(indices_file)
    pcols = _percentile_columns(bands)
    design_file, spec_file = _tomls(path)
    actuator = spec = None
    if design_file is not None:
        from ...io.design import load_actuator

        actuator = load_actuator(design_file)
    if spec_file is not None:
        from ...design.tolerance import read_tolerance

        spec = read_tolerance(spec_file)
    outputs = list(dict.fromkeys(indices["output"]))
    inputs = list(dict.fromkeys(indices["input"]))
    extension = None if spec is None else float(spec.extension)
    basis = Section("What the tolerance analysis is built on", anchor="built-on")
    items = [
        f"Bands: {bands_file.name} ({len(bands)} extensions, percentiles "
        + ", ".join(f"P{p:g}" for p, _ in pcols)
        + f"); Sobol indices: {indices_file.name} ({len(outputs)} outputs × {len(inputs)} scattered values).",
        "Scattered: " + ", ".join(_short(i) + f" ({i})" for i in inputs) + ".",
    ]
    if actuator is not None:
        items.append(f"Design: {design_file.name} (“{actuator.name or 'unnamed'}”).")
    else:
        items.append(
            "No design file beside the tables (one with a [geometry] table): the design is not named or drawn."
        )
    if spec is not None:
        from ...units import convert

        items.append(
            f"Tolerance spec {spec_file.name}: {number(spec.samples)} Monte Carlo sleeves for the bands, "
            f"{number(spec.sobol_samples)} × {len(spec.scatter) + 2} evaluations for the Sobol indices, at "
            f"{number(convert(spec.pressure, 'pressure', 'kPa'))} kPa, seed {spec.seed}."
        )
    else:
        items.append(
            "No tolerance spec beside the tables (one with a [scatter] table): how many sleeves, the pressure "
            "and the seed are not stated."
        )
    basis.add(Bullets(items))
    if spec is not None and spec.stiffness_exponent is not None:
        stiffness = (
            f"FK(y) held fixed: the design's polynomial times stiffness.scale, times (t/t0)^{spec.stiffness_exponent:g} "
            "for the wall thickness t (an assumption, not the FE)"
        )
    else:
        stiffness = (
            "FK(y) held fixed: the design's polynomial times stiffness.scale (lssa tolerance runs no FE)"
        )
    basis.add(
        Note(
            f"{stiffness}. The bands and the wall thickness's indices rest on it; the tables themselves do not "
            "record it" + ("; the spec states the exponent." if spec is not None else "."),
            "warning",
        )
    )
    sections = [SectionResult(basis)]
    if actuator is not None:
        from ..schematic import schematic_figure

        sections[0].section.add(
            ReportFigure(
                "tolerance_design",
                schematic_figure(actuator),
                title="The design: half-section",
                caption=f"The design as drawn ({design_file.name}), at rest and at full stroke, to scale.",
            )
        )
    bsec = Section("The force curve's tolerance band", anchor="band")
    (plo, clo), (phi, chi) = pcols[0], pcols[-1]
    y = bands["extension [mm]"].to_numpy(float)
    width = bands[chi].to_numpy(float) - bands[clo].to_numpy(float)
    bsec.add(
        f"Over the printed sleeves that reach each extension, the force Fy(y) at the pressure; a band is "
        f"missing where fewer than 10 % of them reach it (the reach column). At rest the P{plo:g}–P{phi:g} band "
        f"is {number(width[0])} N wide.",
        ReportFigure(
            "tolerance_band",
            _band_figure(bands, pcols, extension),
            title="The force curve's tolerance band",
            caption=f"Net force against extension: as designed (black), the P{plo:g}–P{phi:g} band of the printed "
            f"sleeves (shaded) and their median (dashed). {stiffness}.",
        ),
        ReportTable(
            "The band: the force as designed and its percentiles over the printed sleeves, and the fraction of "
            "them reaching each extension.",
            bands,
            missing="fewer than 10 % of the sleeves reach this extension",
            name="tolerance_band",
        ),
    )
    sections.append(SectionResult(bsec))
    ssec = Section("Sensitivity: Sobol indices", anchor="sobol")
    ssec.add(
        "First-order (S1: the share of an output's variance due to one value alone) and total (ST: with all its "
        "interactions) Sobol indices, with their bootstrap confidence intervals (error bars; the intervals of "
        "scipy.stats.sobol_indices, 95 % as lssa tolerance computes them). ST ≈ S1 means the value acts alone.",
        ReportFigure(
            "sobol_indices",
            _sobol_figure(indices, outputs, inputs),
            title="Sobol indices with their intervals",
            caption="S1 (blue) and ST (vermillion) of each output to each scattered value; the bars' whiskers are "
            "the bootstrap intervals.",
        ),
    )
    both = indices[["S1", "ST"]].to_numpy(float)
    both = both[np.isfinite(both)]
    if len(both) and (both.min() < 0.0 or both.max() > 1.0):
        ssec.add(
            Note(
                f"Some estimates lie outside [0, 1] (from {number(float(both.min()))} to {number(float(both.max()))}): "
                "that is the estimator's sampling error at this sample size, not a property of the design; "
                "their intervals show how far to trust them, and more sobol_samples narrow them.",
                "warning",
            )
        )
    table = indices.copy()
    table.insert(2, "value", [_short(i) for i in table["input"]])
    table = table.rename(
        columns={c: f"{c} [-]" for c in ("S1", "S1 low", "S1 high", "ST", "ST low", "ST high")}
    )
    table["output"] = [label(o) for o in table["output"]]
    ssec.add(
        ReportTable(
            "The indices and the ends of their intervals, an output and a scattered value a row.",
            table,
            missing="the output does not vary (no index)",
            name="sobol_indices",
        )
    )
    sections.append(SectionResult(ssec))
    summary = [
        SummaryRow("force at rest as designed", float(bands["nominal force [N]"].iloc[0]), "N"),
        SummaryRow(f"P{plo:g}–P{phi:g} band width at rest", float(width[0]), "N"),
    ]
    findings = [
        f"At rest the force is {number(float(bands['nominal force [N]'].iloc[0]))} N as designed, "
        f"P{plo:g}–P{phi:g} {number(float(bands[clo].iloc[0]))}–{number(float(bands[chi].iloc[0]))} N."
    ]
    if extension is not None and np.any(np.isclose(y, extension)):
        i = int(np.flatnonzero(np.isclose(y, extension))[0])
        summary.append(
            SummaryRow(f"P{plo:g}–P{phi:g} band width at {number(extension)} mm", float(width[i]), "N")
        )
    top = {}
    for out in outputs:
        rows = indices[indices["output"] == out]
        st = rows["ST"].to_numpy(float)
        if np.all(~np.isfinite(st)):
            continue
        j = int(np.nanargmax(st))
        name = rows["input"].iloc[j]
        top[out] = {"input": name, "ST": float(st[j])}
        summary.append(
            SummaryRow(f"largest ST of {label(out).split(' [')[0]} ({_short(name)})", float(st[j]), "-")
        )
        findings.append(
            f"{label(out).split(' [')[0]}: most sensitive to {_short(name)} (ST {number(float(st[j]))}, interval "
            f"{number(float(rows['ST low'].iloc[j]))}–{number(float(rows['ST high'].iloc[j]))})."
        )
    findings.append(f"All of it rests on {stiffness}.")
    sections[-1] = SectionResult(
        ssec,
        summary=summary,
        results={"tolerance": {"largest total index": top, "band width at rest [N]": float(width[0])}},
        findings=findings,
    )
    built_on = {
        "kind": "tolerance",
        "bands": bands_file.name,
        "indices": indices_file.name,
        "design": None if design_file is None else design_file.name,
        "spec": None if spec_file is None else spec_file.name,
        "samples": None if spec is None else spec.samples,
        "sobol_samples": None if spec is None else spec.sobol_samples,
        "stiffness": stiffness,
    }
    name = actuator.name if actuator is not None and actuator.name else path.name
    files = tuple(
        f for f in (design_file or bands_file, bands_file, indices_file, spec_file) if f is not None
    )
    files = tuple(dict.fromkeys(files))
    intro = [
        f"The tolerance analysis in {path}: printing scatter of {name}, by the analytical model, {stiffness}."
    ]
    _ = pd  # tables are pandas frames throughout
    _ = math
    return DesignSections(
        f"Tolerance and sensitivity: {name}",
        tuple(intro),
        tuple(sections),
        files,
        str(files[0]),
        None,
        built_on,
    )
