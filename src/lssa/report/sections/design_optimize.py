"""The report of an optimisation (``lssa optimize``'s directory): what it is built on, the Pareto
front, the chosen designs' table and each chosen design's half-section.

Read from the directory alone: the marker ``_lssa_optimize.json`` (the spec and its hash, the
objectives, the generations and evaluations, whether any design was feasible, what the result is
not), ``front.csv`` (every design of the front: parameters, outputs, margins, units in the names)
and ``designs/design-NN.toml`` (the chosen designs, drawn by :func:`lssa.report.schematic.schematic_figure`).
"""

from __future__ import annotations

import json
import math

import numpy as np

from ...errors import InputError
from ..blocks import Bullets, Note, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..fmt import number
from .design_sweep import label, operating_point

__all__ = ["optimize_sections"]


def _objective(text: str, columns) -> tuple[str, str]:
    """``"max force_at_extension"`` -> (``"max"``, its column of the front)."""
    sense, _, name = str(text).partition(" ")
    matches = [c for c in columns if c.split(" [", 1)[0] == name]
    if sense not in ("max", "min") or len(matches) != 1:
        raise InputError(f"objective {text!r} is not a column of front.csv")
    return sense, matches[0]


def _axis(sense: str, column: str, names: dict[str, str] | None = None) -> str:
    return f"{(names or {}).get(column, label(column))}, {'maximised' if sense == 'max' else 'minimised'}"


def _front_figure(front, objectives, chosen_rows, feasible: bool, names: dict[str, str]):
    from ..style import PALETTE, new_figure, style

    (s1, c1), (s2, c2) = objectives[:2]
    fig, (ax,) = new_figure(1, width=6.2, height=4.4)
    with style():
        x, y = front[c1].to_numpy(float), front[c2].to_numpy(float)
        if len(objectives) > 2:
            s3, c3 = objectives[2]
            points = ax.scatter(x, y, c=front[c3].to_numpy(float), cmap="viridis", s=22)
            fig.colorbar(points, ax=ax, label=_axis(s3, c3, names))
        else:
            ax.scatter(x, y, s=22, color=PALETTE[0])
        for rank, i in enumerate(chosen_rows, start=1):
            ax.scatter([x[i]], [y[i]], s=80, facecolors="none", edgecolors=PALETTE[1], lw=1.2)
            ax.annotate(str(rank), (x[i], y[i]), xytext=(5, 4), textcoords="offset points", fontsize=8)
        ax.set_xlabel(_axis(s1, c1, names))
        ax.set_ylabel(_axis(s2, c2, names))
        if not feasible:
            ax.set_title("NO FEASIBLE DESIGN: the least infeasible designs")
    return fig


def _fe_check_section(path, marker, front, chosen_names, chosen_rows):
    """The chosen designs' FE check (``fe_check.csv``, ``lssa optimize --fe-check``), or None without one."""
    verdicts = dict(marker.get("fe_check") or {})
    if not verdicts or not (path / "fe_check.csv").is_file():
        return None
    from ...design.fe_check import WITHIN, plot_checks, read_checks

    inside = {}
    if "in_sampled_space" in front.columns:
        for name, row in zip(chosen_names, chosen_rows):
            inside[name] = str(front["in_sampled_space"].iloc[row]).lower() in ("true", "1")
    checks = read_checks(path / "fe_check.csv", inside)
    section = Section("The chosen designs in the FE", anchor="fe-check")
    section.add(
        "Each chosen design's FE stiffness case (lssa fem DESIGN --case stiffness), its FK(y) beside the FK(y) "
        f"it was chosen with and, from the stiffness surrogate, that prediction's ± {WITHIN:g} standard "
        "deviations. As F = P A(y) - FK(y) (Eq. 14), an error of FK is, with its sign turned, the error of "
        "the design's force at that extension."
    )
    table = {"design": [], "verdict": []}
    for c in checks:
        table["design"].append(c.name)
        table["verdict"].append(verdicts.get(c.name, c.verdict()))
        if c.within is False:
            section.add(Note(f"{c.name}: {verdicts.get(c.name, c.verdict())}", "warning"))
    import pandas as pd

    section.add(
        ReportTable(
            "Each chosen design's FE check: whether every error of the predicted FK(y) (0 mm left out, "
            "where FK = 0 by construction) lies within the stated uncertainty.",
            pd.DataFrame(table),
            name="fe_check",
        ),
        ReportFigure(
            "fe_check",
            plot_checks(checks),
            title="The chosen designs in the FE",
            caption=f"FK(y) of each chosen design: the FE's points over the prediction it was chosen with "
            f"(line) and its ± {WITHIN:g} sd band.",
        ),
    )
    return section, {
        c.name: {"verdict": table["verdict"][i], "within": c.within} for i, c in enumerate(checks)
    }


def optimize_sections(found):
    """The sections of an optimisation's report (:class:`~lssa.report.results_report.DesignSections`)."""
    import pandas as pd

    from ...design.fe_check import is_summary
    from ...io.design import load_actuator
    from ..schematic import schematic_figure
    from .design_result import DesignSections

    path = found.path
    marker_file = found.files[0]
    try:
        marker = json.loads(marker_file.read_text(encoding="utf-8"))
        front_file = path / "front.csv"
        front = pd.read_csv(front_file, keep_default_na=False, na_values=["", "NaN", "nan"])
    except (OSError, ValueError) as exc:
        raise InputError(f"an optimisation result that cannot be read ({exc})", where=str(path)) from None
    front["chosen"] = front["chosen"].fillna("").astype(str)
    objectives = [_objective(o, front.columns) for o in marker.get("objectives", [])]
    if not objectives:
        raise InputError("the marker names no objective", where=str(marker_file))
    feasible = bool(marker.get("feasible"))
    notes = [str(n).replace("`", "") for n in marker.get("notes", [])]
    fem_problems = dict(marker.get("fem_section", {}))
    chosen_names = [str(n) for n in marker.get("designs", [])]
    chosen_rows = []
    for name in chosen_names:
        rows = np.flatnonzero(front["chosen"].to_numpy() == name.split("/")[-1])
        if len(rows) != 1:
            raise InputError(f"front.csv does not mark {name} once", where=str(path))
        chosen_rows.append(int(rows[0]))
    parameters = [c for c in front.columns if c.startswith(("geometry.", "fem.", "ties.", "stiffness."))]
    built_on = {
        "kind": "optimization",
        "spec": marker.get("spec"),
        "spec_key": marker.get("spec key"),
        "objectives": list(marker.get("objectives", [])),
        "generations": marker.get("generations"),
        "evaluations": marker.get("evaluations"),
        "front designs": int(len(front)),
        "feasible": feasible,
        "notes": notes,
    }
    operating, names = operating_point(marker.get("spec"), marker.get("spec key"), path)
    basis = Section("What the optimisation is built on", anchor="built-on")
    basis.add(
        Bullets(
            [
                f"Spec {marker.get('spec')!s}, its hash (SHA-256 of the resolved space) {marker.get('spec key')}.",
                "Objectives: " + ", ".join(_axis(s, c) for s, c in objectives) + ".",
                f"{number(marker.get('evaluations'))} designs evaluated over {number(marker.get('generations'))} "
                f"generations; {number(len(front))} on the {'front' if len(objectives) > 1 else 'result'}, "
                f"{len(chosen_names)} chosen and written as design files.",
                f"Varied: {', '.join(label(p) for p in parameters)}.",
                operating,
            ]
        )
    )
    for n in notes:
        # what the result is not is a warning; an FE check whose every design agrees is not
        agreed = is_summary(n) and all(
            str(v).startswith("within") for v in (marker.get("fe_check") or {}).values()
        )
        basis.add(Note(n, "info" if agreed else "warning"))
    if not feasible:
        basis.add(
            Note("No design met every constraint: the designs below are the least infeasible.", "warning")
        )
    sections = [SectionResult(basis)]
    columns = [c for _, c in objectives]
    results: dict = {"optimization": {"chosen": [], "front": int(len(front))}}
    if len(objectives) >= 2:
        fsec = Section("The Pareto front", anchor="front")
        fsec.add(
            f"The {number(len(front))} non-dominated designs of the last generation; the chosen designs are circled "
            "and numbered as in the table below."
            + (" The colour is the third objective." if len(objectives) > 2 else ""),
            ReportFigure(
                "pareto_front",
                _front_figure(front, objectives, chosen_rows, feasible, names),
                title="The Pareto front",
                caption=f"{names.get(columns[1], label(columns[1]))} against {names.get(columns[0], label(columns[0]))} "
                "over the front"
                + (f", coloured by {names.get(columns[2], label(columns[2]))}" if len(objectives) > 2 else "")
                + "; circled and numbered: the chosen designs. The analytical model at the spec's operating point"
                + (
                    ", FK(y) from the stiffness surrogate."
                    if "in_sampled_space" in front.columns  # a sweep with the surrogate writes it
                    else ", FK(y) held fixed (the base design's)."
                ),
            ),
        )
        sections.append(SectionResult(fsec))
    csec = Section("The chosen designs", anchor="chosen")
    shown = ["chosen", *parameters, *[c for c in columns if c not in parameters]]
    extras = ("blocked_force [N]", "extension_limit [mm]", "outer_radius [mm]", "feasible")
    surrogate = ("stiffness_at_extension [N]", "stiffness_sd_at_extension [N]", "in_sampled_space")
    for extra in (
        *extras,
        *surrogate,
    ):  # the surrogate's columns: an optimisation with stiffness = "surrogate"
        if extra in front.columns and extra not in shown:
            shown.append(extra)
    if "in_sampled_space" in front.columns:
        outside = [
            rank
            for rank, row in enumerate(chosen_rows, start=1)
            if str(front["in_sampled_space"].iloc[row]).lower() not in ("true", "1")
        ]
        if outside:
            csec.add(
                Note(
                    f"Design{'s' if len(outside) > 1 else ''} {', '.join(map(str, outside))} "
                    f"{'lie' if len(outside) > 1 else 'lies'} outside the "
                    "stiffness surrogate's sampled space: their FK(y), and so their outputs, are extrapolated.",
                    "warning",
                )
            )
    table = pd.DataFrame({"quantity": [names.get(c, label(c)) for c in shown]})
    for rank, row in enumerate(chosen_rows, start=1):
        table[f"design {rank}"] = [front[c].iloc[row] for c in shown]
    table.loc[0, "quantity"] = "design file"
    csec.add(
        ReportTable(
            "The chosen designs, spread along the front (its ends included), one a column: the design file "
            "(in designs/), the varied values and the outputs (objectives first), each with its unit.",
            table,
            name="chosen_designs",
        )
    )
    for rank, (name, row) in enumerate(zip(chosen_names, chosen_rows, strict=True), start=1):
        record = {"design": rank, "file": name}
        record.update({c: front[c].iloc[row] for c in shown if c != "chosen"})
        results["optimization"]["chosen"].append(record)
        file = path / name
        try:
            actuator = load_actuator(file)
        except InputError as exc:
            csec.add(Note(f"Design {rank} ({name}) cannot be read: {exc}", "warning"))
            continue
        values = ", ".join(f"{names.get(c, label(c))} = {number(float(front[c].iloc[row]))}" for c in columns)
        csec.add(f"### Design {rank}: {name}")
        if name in fem_problems:
            csec.add(Note(f"lssa fem cannot build this design's section: {fem_problems[name]}", "warning"))
        csec.add(
            ReportFigure(
                f"chosen_{rank:02d}",
                schematic_figure(actuator),
                title=f"Design {rank}: half-section",
                caption=f"Design {rank} ({name}): its half-section at rest and at full stroke, to scale; {values}.",
            )
        )
    check = _fe_check_section(path, marker, front, chosen_names, chosen_rows)
    if check is not None:
        results["optimization"]["fe_check"] = check[1]
    where = "front" if len(objectives) > 1 else "result"
    summary = [
        SummaryRow("designs evaluated", float(marker.get("evaluations") or math.nan), "-"),
        SummaryRow(f"designs on the {where}", float(len(front)), "-"),
    ]
    for sense, c in objectives:
        v = front[c].to_numpy(float)
        best = float(np.nanmax(v) if sense == "max" else np.nanmin(v))
        name, _, unit = c.partition(" [")
        summary.append(
            SummaryRow(f"best {label(name)} on the {where} ({sense})", best, unit.rstrip("]") or "-")
        )
    findings = [
        f"{len(chosen_names)} design{'s' if len(chosen_names) != 1 else ''} chosen from a {where} of {number(len(front))} "
        f"({number(marker.get('evaluations'))} evaluations); "
        + ("every one feasible." if feasible else "NONE feasible.")
    ] + [n if is_summary(n) else f"Not checked: {n}" for n in notes]
    sections.append(SectionResult(csec, summary=summary, results=results, findings=findings))
    if check is not None:
        sections.append(SectionResult(check[0]))
    intro = [
        f"The optimisation in {path}: {', '.join(_axis(s, c) for s, c in objectives)}, "
        f"on the spec {marker.get('spec')!s}, by the analytical model."
    ]
    files = (marker_file, front_file, *[path / n for n in chosen_names if (path / n).is_file()])
    if check is not None:
        files = (*files, path / "fe_check.csv")
    return DesignSections(
        f"Design optimisation: {', '.join(label(c).split(' [')[0] for c in columns)}",
        tuple(intro),
        tuple(sections),
        files,
        str(marker_file),
        marker.get("lssa version"),
        built_on,
    )
