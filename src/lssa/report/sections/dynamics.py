"""The report's dynamics section: the design's ``[pneumatics]`` table run through the valve.

Where the design file has a ``[pneumatics]`` table (:mod:`lssa.dynamics.config`), the report
simulates the sleeve in time with :func:`lssa.dynamics.pneumatic_summary`: the valve's command
(a step by default), the pressure and extension it gives, the rise and settling times, the
overshoot, the -3 dB bandwidth of a frequency sweep and the air a fill-and-exhaust cycle takes.
A run that did not finish is said, with its reason, and its numbers are not quoted. A design
without the table has no such section.
"""

from __future__ import annotations

import math
from typing import Any

from ..blocks import Bullets, Note, ReportFigure, ReportTable, Section, SectionResult, SummaryRow
from ..context import Context
from ..fmt import number

__all__ = ["dynamics_section"]

_LABELS = {
    "pressure rise time 10-90 %": "pressure rise time, 10–90 %",
    "extension rise time 10-90 %": "extension rise time, 10–90 %",
    "extension settling time 2 %": "extension settling time, 2 % band",
    "extension overshoot": "extension overshoot",
    "final extension": "extension at the end of the run",
    "final pressure": "pressure at the end of the run (gauge)",
    "air per step (ANR)": "air per step (ANR)",
    "air per fill-and-exhaust cycle (ANR)": "air per fill-and-exhaust cycle (ANR, 0.5 Hz)",
    "bandwidth (-3 dB of the extension swing)": "bandwidth (−3 dB of the extension swing)",
}


def _valve_text(valve) -> str:
    """A valve as the page writes it: C [dm³/(s·bar)] and b (ISO 6358)."""
    c = valve.conductance / 1e7  # mm³/(s·MPa) -> dm³/(s·bar)
    return f"$C$ = {number(c)} dm³/(s·bar), $b$ = {number(valve.critical_ratio)}"


def _assumptions(table, config) -> list[str]:
    from ...dynamics.inputs import Step
    from ...dynamics.valve import ANR_TEMPERATURE, ATMOSPHERE

    pn, me = config.pneumatics, config.mechanics
    given = set(table)

    def origin(*keys: str) -> str:
        return "" if any(k in given for k in keys) else ", lssa's default (not in the table)"

    kinds = {
        "3/2": "a 3/2 on/off valve that fills from the supply and exhausts to the atmosphere",
        "5/3": "a 5/3 on/off valve",
        "proportional": "a proportional valve (the command is its opening)",
    }
    index = pn.polytropic_index
    index_text = (
        f"{number(index[0])} charging, {number(index[1])} discharging"
        if isinstance(index, tuple)
        else number(index)
    )
    items = [
        f"Supply: {number(pn.supply_pressure * 1000)} kPa gauge, air at {number(ANR_TEMPERATURE - 273.15)} °C; "
        f"atmosphere {number(ATMOSPHERE * 1000)} kPa.",
        f"Valve: {kinds.get(pn.kind, pn.kind)}{origin('valve_kind')}; supply side {_valve_text(pn.valve)}; exhaust side "
        + (_valve_text(pn.exhaust_valve) if pn.exhaust_valve is not None else "as the supply side")
        + " (ISO 6358 flow).",
        f"Chamber: the sleeve's volume from its geometry plus a dead volume of {number(pn.dead_volume / 1000)} cm³"
        f"{origin('dead_volume')}; polytropic index {index_text}{origin('polytropic_index')}"
        + (f"; a leak of {_valve_text(pn.leakage)}" if pn.leakage is not None else "; no leak")
        + ".",
        f"Cap: a moving mass of {number(me.mass * 1000)} kg{origin('mass')}, viscous damping "
        f"{number(me.damping)} N·s/mm{origin('damping')}, a constant load of {number(me.load.force)} N{origin('load')}; "
        "the sleeve's force is Eq. 14's, with the pressure area "
        + ("$A_1 + A_2 - A_3$ of Eqs 6–8" if config.area == "paper" else "$dV/dy$ (virtual work)")
        + f"{origin('area')}.",
    ]
    command = config.command
    if isinstance(command, Step):
        items.append(
            f"Command: the valve opens at $t$ = {number(command.time * 1000)} ms{origin('command')}; the run lasts "
            f"{number(config.duration)} s{origin('duration')}."
        )
    else:
        items.append(
            f"Command: “{table.get('command')}”; the metrics are taken from $t$ = 0; the run lasts "
            f"{number(config.duration)} s{origin('duration')}."
        )
    return items


def _figure(summary, title: str):
    from ..style import new_figure, style

    sweep = summary.sweep
    fig, axes = new_figure(
        2 if sweep is not None else 1, height=3.0, width=None if sweep is not None else 5.0
    )
    with style():
        summary.plot(axes[0])
        axes[0].set_title(title)
        if sweep is not None:
            ok = [math.isfinite(s) for s in sweep.swing]
            if any(ok):
                from dataclasses import replace

                import numpy as np

                mask = np.asarray(ok)
                replace(sweep, frequency=sweep.frequency[mask], swing=sweep.swing[mask]).plot(axes[1])
            bw = sweep.bandwidth
            axes[1].set_title(
                f"bandwidth {number(bw)} Hz" if math.isfinite(bw) else "no −3 dB point in the sweep"
            )
    return fig


def dynamics_section(ctx: Context) -> SectionResult | None:
    """The dynamics section (None where the design has no ``[pneumatics]`` table)."""
    table = getattr(ctx.actuator, "pneumatics", None)
    if table is None:
        return None
    import pandas as pd

    from ...dynamics import pneumatic_summary
    from ...dynamics.config import read_pneumatics

    where = f"{ctx.actuator.name or 'design'}: [pneumatics]"
    config = read_pneumatics(table, where=where)  # an InputError names the key: the report is not written
    summary = pneumatic_summary(
        ctx.actuator, table, where=where, sweep=True
    )  # the sweep: a dozen short runs, about half a second
    step_ok = bool(summary.step.success)
    sweep_ok = summary.sweep is not None and summary.sweep.success

    section = Section("Dynamics through the valve", anchor="dynamics")
    section.add(
        "The design file's [pneumatics] table sets a valve, a supply and a moving cap; lssa.dynamics simulates them in "
        "time: air flows through the valve into the chamber (ISO 6358: sonic conductance $C$, critical pressure ratio "
        "$b$), the chamber's pressure follows a polytropic law, and the cap moves under the sleeve's net force, its "
        "mass and its damping, between the rest position and the stroke. A frequency sweep of the valve "
        "(50 % PWM, or a sine of the opening for a proportional valve) gives the bandwidth."
    )
    section.add(
        Bullets(
            _assumptions(table, config),
            "What the simulation assumes (from the [pneumatics] table):",
            "assumption",
        )
    )

    record: dict[str, Any] = {
        "inputs": {str(k): v for k, v in table.items()},
        "success": bool(summary.success),
        "message": summary.message,
    }
    if not step_ok:
        section.add(
            Note(
                f"The step response did not finish: {summary.message.removeprefix('step: ')}. Its numbers are not quoted as results; change the "
                "[pneumatics] table (docs/dynamics.md) or run `lssa simulate` on the design to see where it stops.",
                "warning",
            )
        )
        notes = [f"dynamics: the step response did not finish ({summary.message}); no dynamic result quoted"]
        record["values"] = {}
        record = record | {"summary": []}
        section.add(
            ReportFigure(
                "dynamics_step",
                _figure(summary, "step response, INCOMPLETE"),
                title="step response through the valve (incomplete)",
                caption="The incomplete run: pressure (left axis) and extension (right axis) against time up to where "
                "the integrator stopped; not a result.",
            )
        )
        return SectionResult(section, results={"dynamics": record}, notes=notes)
    notes = []
    if summary.sweep is not None and not sweep_ok:
        section.add(
            Note(
                f"The frequency sweep did not finish ({summary.message}): the bandwidth is not quoted.",
                "warning",
            )
        )
        notes.append(
            f"dynamics: the frequency sweep did not finish ({summary.message}); bandwidth not quoted"
        )

    rows, values, why = [], {}, {}
    for what, value, u in summary.rows():
        if what.startswith("bandwidth"):
            if summary.sweep is None:
                continue
            if not sweep_ok:
                value, why[what] = math.nan, "the sweep did not finish"
            elif not math.isfinite(value):
                why[what] = summary.sweep.message
        elif what.startswith("air per fill") and not math.isfinite(value):
            why[what] = "the fill-and-exhaust run did not finish"
        elif not math.isfinite(value):
            why[what] = "not reached within the run"
        rows.append((_LABELS.get(what, what), value, u))
        values[f"{_LABELS.get(what, what)} [{u}]"] = value if math.isfinite(value) else None
    frame = pd.DataFrame(rows, columns=["quantity", "value", "unit"])
    missing = "; ".join(f"{_LABELS.get(k, k)}: {v}" for k, v in why.items())
    section.add(
        ReportTable(
            "The step response's figures, the bandwidth and the air use (times from the valve's opening).",
            frame,
            missing=missing or "not computed",
        )
    )
    em = summary.extension_metrics
    kpa = number(config.pneumatics.supply_pressure * 1000)
    section.add(
        ReportFigure(
            "dynamics_step",
            _figure(summary, f"step to {kpa} kPa supply"),
            title="step response through the valve",
            caption=f"Pressure (left axis) and extension (right axis) against time after the valve opens to the "
            f"{kpa} kPa supply (left)"
            + (
                "; the extension swing against the drive frequency, −3 dB dashed (right)."
                if summary.sweep is not None
                else "."
            ),
        )
    )
    if (
        math.isfinite(em.final)
        and math.isfinite(ctx.actuator.extension_limit(config.pneumatics.supply_pressure).extension)
        and config.mechanics.load.force == 0
    ):
        limit = float(ctx.actuator.extension_limit(config.pneumatics.supply_pressure).extension)
        section.add(
            f"At the end of the run the cap is at {number(em.final)} mm; the static extension limit at {kpa} kPa "
            f"(Eq. 14, the Force and extension limit section) is {number(limit)} mm."
        )
    record["values"] = values
    quoted = [
        ("extension rise time 10-90 %", "valve step: extension rise time (10–90 %)"),
        ("bandwidth (-3 dB of the extension swing)", "valve: bandwidth (−3 dB)"),
    ]
    by_name = {what: (value, u) for what, value, u in summary.rows()}
    record["summary"] = [
        (label, by_name[what][0], by_name[what][1])
        for what, label in quoted
        if math.isfinite(by_name[what][0]) and (not what.startswith("bandwidth") or sweep_ok)
    ]
    return SectionResult(
        section,
        summary=[SummaryRow(*row) for row in record["summary"]],
        results={"dynamics": record},
        notes=notes,
    )
