"""The report of a sweep (``lssa sweep``'s Parquet dataset): what it is built on, the feasible
fraction, the outputs' distributions and a scatter of two of them.

The dataset is read part by part, only the columns shown. The counts (valid, feasible) are over
every design; the distributions over the feasible designs, every k-th row of each part where the
sweep holds more than :data:`MAX_ROWS` designs (so a sweep of 10⁷ designs is reported in bounded
memory), which the page says.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from ...errors import InputError
from ..blocks import Bullets, Note, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..fmt import number
from ..fmt import unit as fmt_unit

__all__ = ["sweep_sections", "MAX_ROWS", "SHOWN", "SURROGATE", "INSIDE", "PERCENTILES"]

#: Most designs whose outputs are held for the distributions (more: every k-th row).
MAX_ROWS = 1_000_000
#: The outputs whose distributions are shown, where the sweep has them (units in the names).
SHOWN = (
    "blocked_force [N]",
    "extension_limit [mm]",
    "force_at_extension [N]",
    "pressure_for_force [kPa]",
    "work [mJ]",
    "air_per_stroke [mm^3]",
    "outer_radius [mm]",
)
#: The surrogate's columns (a sweep with stiffness = "surrogate"): its FK and predictive standard
#: deviation at the required extension, its largest standard deviation; tabulated, not drawn.
SURROGATE = ("stiffness_at_extension [N]", "stiffness_sd_at_extension [N]", "stiffness_sd_max [N]")
#: The flag of a design inside the surrogate's sampled space (a sweep with the surrogate).
INSIDE = "in_sampled_space"
#: The percentiles of each output's table.
PERCENTILES = (5.0, 50.0, 95.0)


def label(column: str) -> str:
    """``force_at_extension [N]`` -> ``force at extension [N]`` (an axis label, unit kept)."""
    name, _, rest = column.partition(" [")
    return name.replace("_", " ").replace(".", ": ") + (f" [{fmt_unit(rest.rstrip(']'))}]" if rest else "")


def count(n: int) -> str:
    """A count shown whole (never rounded to four figures), thousands grouped by thin spaces."""
    return f"{int(n):,d}".replace(",", "\u2009")


def operating_point(spec: str | None, key: str | None, result: Path) -> tuple[str, dict[str, str]]:
    """The spec's operating point in words, where the spec is found (as named, or beside the result)
    and its hash is the result's, else why it is not stated; and the axis labels it allows
    (``force_at_extension [N]`` -> ``force at 20 mm [N]``)."""
    from ...design.spec import read_spec
    from ...units import convert

    if not spec:
        return "The result does not name its spec: the operating point is not stated.", {}
    named = Path(str(spec))
    for candidate in dict.fromkeys(
        (named, result.parent / named, result / named.name, result.parent / named.name)
    ):
        if not candidate.is_file():
            continue
        try:
            space = read_spec(candidate)
        except InputError:
            continue
        if key and space.key() != key:
            return (
                f"The spec {candidate} no longer has the result's hash (it was edited or its base design "
                "changed): the operating point is not stated."
            ), {}
        op = space.operating
        names: dict[str, str] = {}
        text = f"Operating point (from {candidate}): {number(convert(op.pressure, 'pressure', 'kPa'))} kPa"
        if op.extension is not None:
            text += f"; force at extension is the force at {number(op.extension)} mm"
            names["force_at_extension [N]"] = f"force at {number(op.extension)} mm [N]"
        if op.force is not None:
            text += f"; pressure for force is the pressure for {number(op.force)} N there"
            names["pressure_for_force [kPa]"] = (
                f"pressure for {number(op.force)} N at {number(op.extension)} mm [kPa]"
            )
        return text + f"; {op.points} extensions a design.", names
    return f"The spec {spec} is not found beside the result: the operating point is not stated.", {}


def _read(path: Path, manifest: dict, columns: list[str]):
    import pyarrow.parquet as pq

    parts = sorted(path.glob("part-*.parquet"))
    if not parts:
        raise InputError("a sweep without part files", where=str(path))
    names = pq.read_schema(parts[0]).names
    shown = [c for c in columns if c in names]
    total = int(manifest.get("designs") or 0)
    stride = max(1, math.ceil(total / MAX_ROWS))
    counts = {"designs": 0, "valid": 0, "feasible": 0}
    inside = INSIDE in names
    if inside:
        counts.update({"inside": 0, "feasible outside": 0})
    kept: dict[str, list[np.ndarray]] = {c: [] for c in shown}
    for part in parts:
        table = pq.read_table(part, columns=["valid", "feasible", *([INSIDE] if inside else []), *shown])
        valid = table.column("valid").to_numpy(zero_copy_only=False).astype(bool)
        feasible = table.column("feasible").to_numpy(zero_copy_only=False).astype(bool)
        counts["designs"] += len(valid)
        counts["valid"] += int(valid.sum())
        counts["feasible"] += int(feasible.sum())
        if inside:
            flag = table.column(INSIDE).to_numpy(zero_copy_only=False).astype(bool)
            counts["inside"] += int(flag.sum())
            counts["feasible outside"] += int((feasible & ~flag).sum())
        rows = np.flatnonzero(feasible[::stride]) * stride
        for c in shown:
            kept[c].append(table.column(c).to_numpy(zero_copy_only=False).astype(float)[rows])
        del table
    if counts["designs"] != total:
        raise InputError(
            f"the manifest says {total} designs, the parts hold {counts['designs']}", where=str(path)
        )
    values = {c: np.concatenate(v) if v else np.zeros(0) for c, v in kept.items()}
    return counts, values, stride, parts


def _scatter_pair(shown: list[str]) -> tuple[str, str]:
    for pair in (
        ("extension_limit [mm]", "force_at_extension [N]"),
        ("extension_limit [mm]", "blocked_force [N]"),
    ):
        if all(c in shown for c in pair):
            return pair
    return shown[0], shown[1]


def _histograms(values: dict[str, np.ndarray], columns: list[str], names: dict[str, str]):
    from ..style import PALETTE, new_figure, style

    ncols = 3
    nrows = math.ceil(len(columns) / ncols)
    fig, axes = new_figure(ncols, height=2.3, nrows=nrows)
    with style():
        for ax, c in zip(axes, columns, strict=False):
            v = values[c][np.isfinite(values[c])]
            ax.hist(v, bins=min(40, max(5, int(math.sqrt(len(v))))), color=PALETTE[0], alpha=0.85)
            ax.set_xlabel(names.get(c, label(c)))
            ax.set_ylabel("feasible designs")
        for ax in axes[len(columns) :]:
            ax.set_visible(False)
    return fig


def _scatter(values: dict[str, np.ndarray], x: str, y: str, names: dict[str, str]):
    from ..style import PALETTE, new_figure, style

    fig, (ax,) = new_figure(1, width=5.6, height=4.0)
    with style():
        xv, yv = values[x], values[y]
        ok = np.isfinite(xv) & np.isfinite(yv)
        if ok.sum() > 20_000:
            hb = ax.hexbin(xv[ok], yv[ok], gridsize=70, bins="log", mincnt=1, cmap="viridis")
            fig.colorbar(hb, ax=ax, label="feasible designs (a bin)")
        else:
            ax.plot(xv[ok], yv[ok], ".", ms=3, color=PALETTE[0])
        ax.set_xlabel(names.get(x, label(x)))
        ax.set_ylabel(names.get(y, label(y)))
    return fig


def sweep_sections(found):
    """The sections of a sweep's report (:class:`~lssa.report.results_report.DesignSections`)."""
    import pandas as pd

    from .design_result import DesignSections

    path = found.path
    manifest_file = found.files[0]
    try:
        manifest = json.loads(manifest_file.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise InputError(f"the sweep's manifest cannot be read ({exc})", where=str(manifest_file)) from None
    if not manifest.get("complete"):
        raise InputError(
            "an interrupted sweep: run `lssa sweep` on its spec again to finish it", where=str(path)
        )
    counts, values, stride, parts = _read(path, manifest, [*SHOWN, *SURROGATE])
    tabulated = [c for c in (*SHOWN, *SURROGATE) if c in values]
    shown = [c for c in SHOWN if c in values]
    designs, valid, feasible = counts["designs"], counts["valid"], counts["feasible"]
    fraction = 100.0 * feasible / designs
    stiffness = str(manifest.get("stiffness", ""))
    fixed = "held fixed" in stiffness
    built_on = {
        "kind": "sweep",
        "spec": manifest.get("spec"),
        "spec_key": manifest.get("spec_key"),
        "designs": designs,
        "method": manifest.get("method"),
        "seed": manifest.get("seed"),
        "parameters": list(manifest.get("parameters", [])),
        "stiffness": stiffness,
        "chunks": len(parts),
    }
    operating, names = operating_point(manifest.get("spec"), manifest.get("spec_key"), path)
    basis = Section("What the sweep is built on", anchor="built-on")
    basis.add(
        Bullets(
            [
                f"Spec {manifest.get('spec')!s}, its hash (SHA-256 of the resolved space) "
                f"{manifest.get('spec_key')}.",
                f"{count(designs)} designs, {manifest.get('method')} sample (seed {manifest.get('seed')}), "
                f"in {len(parts)} Parquet part{'s' if len(parts) != 1 else ''}.",
                "Varied: " + ", ".join(label(p) for p in manifest.get("parameters", [])) + ".",
                operating,
                f"Stiffness: {stiffness}.",
            ]
        )
    )
    if fixed:
        basis.add(
            Note(
                "FK(y) is held fixed: every design has the base design's stiffness polynomial, whatever its "
                "geometry, as the spec asked. The forces, extension limits and work below are the model's "
                "with that stiffness, not predictions of each design's own; lssa fem DESIGN --case stiffness "
                "gives a design's FE stiffness.",
                "warning",
            )
        )
    feas = Section("Feasible designs", anchor="feasible")
    frame = pd.DataFrame(
        {
            "designs": ["all", "valid geometry", "feasible (every constraint met)"],
            "count": [count(designs), count(valid), count(feasible)],
            "fraction [%]": [100.0, 100.0 * valid / designs, fraction],
        }
    )
    if "inside" in counts:
        frame.loc[len(frame)] = [
            "inside the stiffness surrogate's sampled space",
            count(counts["inside"]),
            100.0 * counts["inside"] / designs,
        ]
    feas.add(
        f"Of the {count(designs)} designs, {count(designs - valid)} have no valid geometry (their outputs are "
        f"missing) and {count(feasible)} meet every constraint of the spec: {number(fraction)}\u00a0%.",
        ReportTable("Designs of the sweep by status.", frame, name="sweep_status"),
    )
    if counts.get("feasible outside"):
        feas.add(
            Note(
                f"{count(counts['feasible outside'])} feasible "
                + ("design lies" if counts["feasible outside"] == 1 else "designs lie")
                + " outside the stiffness surrogate's sampled "
                "space (or their extensions outside its sampled extensions): their FK(y) is extrapolated, and "
                "their outputs with it.",
                "warning",
            )
        )
    dist = Section("Distributions of the outputs", anchor="distributions")
    sampled = int(len(values[shown[0]])) if shown else 0
    dist.add(
        f"Over the feasible designs{'' if stride == 1 else f', one row in {stride} of each part ({count(sampled)} designs)'}"
        f"; at the spec's operating point."
    )
    rows = []
    for c in tabulated:
        v = values[c][np.isfinite(values[c])]
        q = np.percentile(v, PERCENTILES) if len(v) else [math.nan] * len(PERCENTILES)
        name, _, unit = c.partition(" [")
        rows.append(
            {
                "output": name.replace("_", " "),
                "unit": fmt_unit(unit.rstrip("]")),
                "raw unit": unit.rstrip("]"),
                "designs": count(len(v)),
                "min": float(v.min()) if len(v) else math.nan,
                **{f"P{p:g}": float(x) for p, x in zip(PERCENTILES, q, strict=True)},
                "max": float(v.max()) if len(v) else math.nan,
            }
        )
    table = pd.DataFrame(rows).drop(columns="raw unit")
    dist.add(
        ReportTable(
            "Each output over the feasible designs: least, percentiles, largest (in the unit of its row).",
            table,
            missing="no feasible design has this output",
            name="sweep_distributions",
        )
    )
    results: dict = {"sweep": {"counts": counts, "feasible fraction [%]": fraction, "stride": stride}}
    if feasible and shown:
        dist.add(
            ReportFigure(
                "sweep_histograms",
                _histograms(values, shown, names),
                title="The outputs' distributions",
                caption="Histograms of the outputs over the feasible designs"
                + (" (FK(y) held fixed: the base design's)." if fixed else "."),
            )
        )
        if len(shown) >= 2:
            x, y = _scatter_pair(shown)
            dist.add(
                ReportFigure(
                    "sweep_scatter",
                    _scatter(values, x, y, names),
                    title=f"{names.get(y, label(y))} against {names.get(x, label(x))}",
                    caption=f"{names.get(y, label(y))} against {names.get(x, label(x))}, one point a feasible design"
                    + (" (a hexbin past 20,000)." if np.isfinite(values[x]).sum() > 20_000 else ".")
                    + (" FK(y) held fixed." if fixed else ""),
                )
            )
    else:
        dist.add(Note("No design of the sweep is feasible: nothing to draw.", "warning"))
    results["sweep"]["distributions"] = table.to_dict("records")
    summary = [
        SummaryRow("designs swept", float(designs), "-"),
        SummaryRow("feasible designs", float(feasible), "-"),
        SummaryRow("feasible fraction", fraction, "%"),
    ]
    if "feasible outside" in counts:
        summary.append(
            SummaryRow(
                "feasible designs outside the surrogate's sampled space",
                float(counts["feasible outside"]),
                "-",
            )
        )
    for r in rows:
        if r["output"] in ("blocked force", "extension limit", "force at extension") and r["designs"] != "0":
            summary.append(
                SummaryRow(f"median {r['output']} of the feasible designs", r["P50"], r["raw unit"])
            )
    findings = [
        f"{count(feasible)} of {count(designs)} designs ({number(fraction)} %) are feasible."
        + (" Every force rests on FK(y) held fixed (the base design's)." if fixed else "")
    ]
    parts_out = (
        SectionResult(basis),
        SectionResult(feas, summary=summary, results=results, findings=findings),
        SectionResult(dist),
    )
    intro = [
        f"The sweep in {path}: {count(designs)} designs of the spec {manifest.get('spec')!s}, evaluated by the "
        "analytical model at its operating point" + (", with FK(y) held fixed." if fixed else ".")
    ]
    return DesignSections(
        f"Design sweep: {Path(str(manifest.get('spec', path))).name}",
        tuple(intro),
        parts_out,
        (manifest_file, *parts),
        str(manifest_file),
        manifest.get("lssa"),
        built_on,
    )
