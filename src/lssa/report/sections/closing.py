"""The closing note: the headline numbers and each section's findings, and what † stands for."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ...units import convert
from ..blocks import Bullets, Section, SectionResult
from ..context import Context
from ..fmt import number, symbols

if TYPE_CHECKING:  # pragma: no cover
    pass


def closing_section(ctx: Context) -> SectionResult:
    """The headline numbers at the reference pressure, the findings of the sections before
    (:attr:`SectionResult.findings`) and what † stands for."""
    section = Section("Closing note", anchor="closing")
    items = []
    g = ctx.actuator.geometry
    p_ref, origin = ctx.reference_pressure
    items.append(
        f"At {number(convert(p_ref, 'pressure', 'kPa'))} kPa, {origin}, the model gives a blocked force of "
        f"{number(float(ctx.actuator.blocked_force(p_ref).force))} N and an extension limit of "
        f"{number(float(ctx.actuator.extension_limit(p_ref).extension))} mm (geometric stroke {number(g.stroke)} mm)."
    )
    items.extend(line for done in ctx.done for line in done.findings)  # each section's, in order
    if ctx.unidentified():  # what the † of ctx.calibrated_label() stands for
        flagged = ctx.unidentified()
        shaky = [n for n in flagged if n in ctx.not_identified()]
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
    return SectionResult(section)
