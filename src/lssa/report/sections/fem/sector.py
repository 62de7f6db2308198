"""The FE section's discrete-tie study (``--fe-sector``): the 3D sector of :mod:`lssa.fem.sector`
with the design's ``[ties]`` as strips and as a ring, at the reference pressure over the extension
case's extensions, and what the strips do to the net pressure area (F + F_K) / P.

Without ``--fe-sector`` the section says that the study was not run and how to run it."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...blocks import Note, ReportFigure, ReportTable
from ...context import Context
from ...fmt import number
from .findings import FemFindings, FemRun, trusted

__all__ = ["JOBS", "jobs", "refusal", "study"]

#: The study's two runner jobs (:mod:`lssa.fem.runner`), each the sector with one tie layout.
JOBS = ("sector, ring", "sector, discrete")


def refusal(ctx: Context) -> str | None:
    """Why the sector cannot run the study on this design (no ties, strips that do not fit), or None."""
    from ....errors import InputError
    from ....fem.section import section_settings
    from ....fem.sector import sector_mesh, study_settings
    from ....fem.ties import tie_levels, tie_settings

    a = ctx.actuator
    name = a.name or "design"
    try:
        ties = tie_settings(a.ties, where=f"{name}: [ties]")
        if not ties.enabled or not len(tie_levels(a.geometry.fold_walls, ties)):
            return "the design has no tie-restraining layers ([ties]), so there are no strips to compare with a ring"
        sector_mesh(a, study_settings(section_settings(a.fem, where=f"{name}: [fem]")))
    except InputError as exc:
        return str(exc)
    return None


def jobs(ctx: Context, pressure: float, extension) -> dict[str, tuple]:
    """The study's two runner jobs (none without ``ctx.fem_sector`` or where :func:`refusal` says why)."""
    if not ctx.fem_sector or refusal(ctx) is not None:
        return {}
    return {name: (name, pressure, extension) for name in JOBS}


def _at(curve, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The curve's force at each of `y` (NaN where it did not get there) and whether it is a result."""
    force = np.full(len(y), np.nan)
    ok = np.zeros(len(y), dtype=bool)
    good = trusted(curve)
    for i, v in enumerate(y):
        hit = np.flatnonzero(
            np.isclose(curve.extension, v, rtol=0.0, atol=1e-9)
        )  # the same extension, to round-off
        if hit.size:
            force[i], ok[i] = curve.force[hit[0]], good[hit[0]]
    return force, ok


def _change(after: float, before: float) -> str:
    """The relative change, signed, to 3 significant figures: "+53.9 %"."""
    d = 100 * (after / before - 1)
    return f"{'+' if d >= 0 else '−'}{number(abs(d), 3)} %"


def study(ctx: Context, run: FemRun, found: FemFindings) -> tuple[list[Any], dict[str, Any], list[str]]:
    """The study's blocks, its record for ``results.json`` and its finding lines."""
    from ....fem.sector import STUDY_ELEMENTS_AROUND, study_settings

    if run.sector is None:
        why = refusal(ctx) if ctx.fem_sector else None
        text = (
            f"Discrete tie strips (3D sector): not run, the sector cannot take this design ({why})."
            if why
            else "Discrete tie strips (3D sector): not run in this report. The option --fe-sector adds it: the sector "
            "of lssa.fem.sector with the [ties] as strips and as a ring at the reference pressure, and what the "
            "strips do to the pressure area (minutes: the paper design about 7 min on two cores; docs/fem.md)."
        )
        return (
            [Note(text, "warning" if why else "info")],
            {"run": False, "why": why or "--fe-sector not given"},
            [],
        )
    (ring, ring_fk), (strips, strips_fk) = run.sector
    y, p = found.y, run.pressure
    f_ring, ok_ring = _at(ring, y)
    f_strips, ok_strips = _at(strips, y)
    fk_ring, ok_fk_ring = _at(ring_fk, y)
    fk_strips, ok_fk_strips = _at(strips_fk, y)
    fk_ring, fk_strips = -fk_ring, -fk_strips  # the stiffness force pulls: F_K = -F(0)
    area_ring = (f_ring + fk_ring) / p
    area_strips = (f_strips + fk_strips) / p
    ok_ring, ok_strips = ok_ring & ok_fk_ring, ok_strips & ok_fk_strips
    both = ok_ring & ok_strips
    s = study_settings(run.settings)
    ties = ring.ties
    import pandas as pd

    table = pd.DataFrame(
        {
            "extension y [mm]": y,
            "ring $F_y$ [N]": f_ring,
            "strips $F_y$ [N]": f_strips,
            "ring $F_K$ [N]": fk_ring,
            "strips $F_K$ [N]": fk_strips,
            "ring area [mm²]": area_ring,
            "strips area [mm²]": area_strips,
            "ring quoted": ok_ring,
            "strips quoted": ok_strips,
        }
    )
    lines = []
    what = (
        f"the 3D sector (lssa.fem.sector, experimental) over half a tie period ({number(180 / ties.count, 3)}°), "
        f"{STUDY_ELEMENTS_AROUND} hexahedra round, on the section coarsened to {s.elements_through_wall} linear quads "
        f"through the wall and {number(s.element_size)} mm along it ({number(ring.dofs)} and {number(strips.dofs)} "
        "degrees of freedom)"
    )
    blocks: list[Any] = [
        f"Discrete tie strips: {what}. The same ties as above, swept round the whole circumference (a ring: the "
        f"axisymmetric model's), or as {ties.count} strips {number(ties.width)} mm wide with air between them (how the "
        "layers are printed; their count and width are assumed, the paper gives neither). The sector has no contact: a "
        "point whose section passes through itself is flagged. Each layout's pressure area is (F(P) − F(0)) / P = "
        "(F_y + F_K) / P of its own extension and stiffness cases.",
        ReportTable(
            f"The sector with the ties as a ring and as strips: net force at {run.kpa} kPa, stiffness force at 0 kPa and "
            "pressure area (a point not quoted is flagged or not reached).",
            table,
        ),
    ]
    record: dict[str, Any] = {
        "run": True,
        "elements around": STUDY_ELEMENTS_AROUND,
        "section": {"elements through wall": s.elements_through_wall, "element size [mm]": s.element_size},
        "dofs": {"ring": int(ring.dofs), "strips": int(strips.dofs)},
        "points": table.rename(columns=lambda c: c.replace("$", "")).to_dict("list"),
        **{
            f"{name} {curve.case}": {"complete": bool(curve.complete), "message": curve.message}
            for name, pair in (("ring", (ring, ring_fk)), ("strips", (strips, strips_fk)))
            for curve in pair
        },
    }
    if both.any():
        first, last = np.flatnonzero(both)[[0, -1]]
        change = _change(area_strips[first], area_ring[first])
        trend = (
            f"over y = {number(y[first])}–{number(y[last])} mm the strips' area goes {number(area_strips[first])} → "
            f"{number(area_strips[last])} mm² where the ring's goes {number(area_ring[first])} → "
            f"{number(area_ring[last])} mm²"
            if last > first
            else "at one extension only"
        )
        lines.append(
            f"Discrete tie strips (3D sector, {run.kpa} kPa): the pressure area at y = {number(y[first])} mm is {change} "
            f"against the ties as a ring, and {trend} (the points both layouts quote)."
        )
        record["area change at first quoted point"] = float(area_strips[first] / area_ring[first] - 1)
        if ctx.paper and found.frame["paper_force [N]"].notna().any():
            paper = found.frame["paper_force [N]"].to_numpy()
            use = both & np.isfinite(paper)
            if use.any():
                rms = {
                    name: float(np.sqrt(np.mean((f[use] - paper[use]) ** 2)))
                    for name, f in (("ring", f_ring), ("strips", f_strips))
                }
                record["Fig. 5 RMS [N]"] = rms | {"points": int(use.sum())}
                lines.append(
                    f"Blind Fig. 5 by the sector, over the {int(use.sum())} of its points both layouts quote (y = "
                    f"{', '.join(number(v) for v in y[use])} mm): RMS {number(rms['ring'], 3)} N with the ties as a ring, "
                    f"{number(rms['strips'], 3)} N as strips."
                )
    else:
        lines.append(
            "Discrete tie strips (3D sector): no extension where both layouts give a result (flagged or not reached); "
            "no effect is quoted."
        )
    for name, curve in (("a ring", ring), ("a ring", ring_fk), ("strips", strips), ("strips", strips_fk)):
        if not curve.complete:
            lines.append(
                f"The sector's {curve.case} case with the ties as {name} ends early: {curve.message}."
            )
    figure = _figure(ctx, run, found, y, area_ring, ok_ring, area_strips, ok_strips)
    return [*blocks, figure], record, lines


def _figure(ctx, run, found, y, area_ring, ok_ring, area_strips, ok_strips) -> ReportFigure:
    from ...style import PALETTE, new_figure, style

    fig, (ax,) = new_figure(height=4.0, width=5.6)
    with style():
        ok_axi = found.ok
        ax.plot(
            y[ok_axi],
            found.area_fe[ok_axi],
            "o-",
            color=PALETTE[1],
            mec="0.2",
            mew=0.4,
            label="axisymmetric FE",
        )
        for area, ok, color, label in (
            (area_ring, ok_ring, PALETTE[2], "sector, ties as a ring"),
            (area_strips, ok_strips, PALETTE[3], "sector, ties as strips"),
        ):
            ax.plot(y[ok], area[ok], "s-", color=color, mec="0.2", mew=0.4, label=label)
            bad = ~ok & np.isfinite(area)
            if bad.any():
                ax.plot(
                    y[bad], area[bad], "s", mfc="none", color=color, label=f"{label}, flagged (not a result)"
                )
        if ctx.paper and found.frame["paper_force [N]"].notna().any():
            implied = (found.frame["paper_force [N]"].to_numpy() + found.fk) / run.pressure
            ax.plot(y, implied, "k^", label="Fig. 5 with Eq. 10's $F_K$")
        ax.set_xlabel("extension $y$ [mm]")
        ax.set_ylabel("pressure area $(F + F_K)/P$ [mm²]")
        ax.figure.legend(loc="outside lower center", ncols=2, frameon=False, fontsize=7)
    return ReportFigure(
        "fem_sector",
        fig,
        title="What discrete tie strips do to the pressure area",
        caption=(
            f"The net pressure area at {run.kpa} kPa against extension: the axisymmetric FE, the 3D sector with the ties "
            "as a ring and as strips"
            + (", and the area Fig. 5 implies with Eq. 10's stiffness force" if ctx.paper else "")
            + "; hollow points are flagged (the sector has no contact: a section passing through itself)."
        ),
    )
