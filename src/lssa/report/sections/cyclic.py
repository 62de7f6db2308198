"""The report's cyclic section: each cyclic test's loops and a Bouc–Wen fit.

Where the data include a cyclic test (kind ``cyclic`` of :mod:`lssa.io.experiments`: extension
and force over several loading–unloading cycles, a ``# test: cyclic`` line), the report draws its
loops (force against extension, the first cycle apart: Mullins-type softening), fits the Bouc–Wen
model with :func:`lssa.dynamics.hysteresis.fit_hysteresis` (what ``lssa fit-hysteresis`` does by
default: the first cycle left out when there are three or more) and quotes its parameters with
their standard errors, the fit's RMS and the energy each loop dissipates. A fit that did not
converge is said and its numbers are not quoted. Data without a cyclic test give no section.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from ..blocks import Note, ReportFigure, ReportTable, Section, SectionResult
from ..context import Context
from ..fmt import number

__all__ = ["cyclic_section", "BOUC_WEN_UNITS"]

#: The Bouc–Wen parameters (F = k x + h z + offset, dz/dx = 1 − (β sgn(ẋ z) + γ)|z|) and their units.
BOUC_WEN_UNITS = {"k": "N/mm", "h": "N/mm", "beta": "1/mm", "gamma": "1/mm", "offset": "N"}
_SYMBOLS = {"k": "$k$", "h": "$h$", "beta": "$\\beta$", "gamma": "$\\gamma$", "offset": "offset $F_0$"}


def _finite(value: float) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def _figure(test, fit, converged: bool):
    from ..style import new_figure, style

    x, f = fit.x, fit.force
    fig, (ax,) = new_figure(1, height=3.4, width=5.5)
    with style():
        k = fit.first
        if k > 0:
            ax.plot(
                x[: k + 1],
                f[: k + 1],
                color="0.6",
                lw=1.0,
                ls="--",
                label=f"first {'cycle' if fit.cycles.skipped == 1 else f'{fit.cycles.skipped} cycles'} (Mullins-type softening), left out",
            )
        ax.plot(x[k:], f[k:], ".", ms=2, color="C0", label="data")
        if converged:
            ax.plot(
                x[k:], fit.fitted[k:], color="C3", lw=1.0, label=f"Bouc–Wen fit (RMS {number(fit.rms)} N)"
            )
        ax.set_xlabel("extension [mm]")
        ax.set_ylabel("force [N]")
        ax.set_title(test.label if converged else f"{test.label}: the fit did not converge")
        ax.legend(fontsize=7)
    return fig


def _one(ctx: Context, section: Section, test, index: int, notes: list[str]) -> dict[str, Any]:
    from ...dynamics.hysteresis import fit_hysteresis

    data = test.data
    time = data["time"].to_numpy() if "time" in data else None
    fit = fit_hysteresis(data["extension"].to_numpy(), data["force"].to_numpy(), model="bouc_wen", time=time)
    c = fit.cycles
    finite = all(math.isfinite(float(v)) for v in fit.parameters.values()) and math.isfinite(fit.rms)
    converged = bool(fit.success) and finite
    record: dict[str, Any] = {
        "label": test.label,
        "source": test.source,
        "model": "bouc_wen",
        "success": converged,
        "message": str(fit.message),
        "samples": len(data),
        "cycles": len(c.energy),
        "cycles left out": int(c.skipped),
    }
    section.add(
        f"**{test.label}** ({Path(test.source).name}): {len(data)} samples, {len(c.energy)} whole "
        f"cycle{'s' if len(c.energy) != 1 else ''}"
        + (
            f"; the first {'cycle is' if c.skipped == 1 else f'{c.skipped} cycles are'} left out of the fit "
            "(Mullins-type softening of the first loading)"
            if c.skipped
            else ""
        )
        + "."
    )
    name = f"cyclic_{index + 1}"
    if not converged:
        why = fit.message if not fit.success else "a parameter or the residual is not finite"
        section.add(
            Note(
                f"The Bouc–Wen fit of {test.label} did not converge ({why}); its parameters are not quoted. "
                "Try `lssa fit-hysteresis` on the file with another model or --skip-cycles.",
                "warning",
            )
        )
        notes.append(f"cyclic: the Bouc–Wen fit of {test.label} did not converge ({why}); nothing quoted")
        record.update({"parameters": {}, "standard errors": {}})
    else:
        rows = [
            (_SYMBOLS[k], float(v), float(fit.standard_errors[k]), BOUC_WEN_UNITS[k])
            for k, v in fit.parameters.items()
        ]
        import pandas as pd

        frame = pd.DataFrame(rows, columns=["parameter", "value", "standard error", "unit"])
        section.add(
            ReportTable(
                f"{test.label}: the Bouc–Wen parameters (F = k x + h z + F₀) fitted to "
                + (
                    (
                        "the cycles after the first"
                        if c.skipped == 1
                        else f"the cycles after the first {c.skipped}"
                    )
                    if c.skipped
                    else "all the cycles"
                )
                + f"; RMS residual {number(fit.rms)} N, R² {number(fit.r2)}.",
                frame,
                missing="not identifiable from these data",
                name=f"{name}_parameters",
            )
        )
        record.update(
            {
                "parameters": {f"{k} [{BOUC_WEN_UNITS[k]}]": float(v) for k, v in fit.parameters.items()},
                "standard errors": {
                    f"{k} [{BOUC_WEN_UNITS[k]}]": _finite(fit.standard_errors[k]) for k in fit.parameters
                },
                "rms [N]": float(fit.rms),
                "r2": _finite(fit.r2),
            }
        )
    import pandas as pd

    energy = pd.DataFrame(
        {
            "cycle": list(range(1, len(c.energy) + 1)),
            "energy dissipated, data [N·mm]": [float(e) for e in c.energy],
            "energy dissipated, model [N·mm]": [float(e) if converged else math.nan for e in c.model_energy],
            "peak force [N]": [float(p) for p in c.peak],
        }
    )
    if len(energy):
        section.add(
            ReportTable(
                f"{test.label}: the energy each loop dissipates (∮ F dx) and its peak force.",
                energy,
                missing="a cycle left out of the fit" if converged else "no converged fit",
                name=f"{name}_energy",
            )
        )
    soft = _finite(c.softening)
    if soft is not None and c.skipped:
        section.add(
            f"First-cycle softening (the peak force of cycle 1 less the mean peak of the fitted cycles, over the "
            f"peak of cycle 1): {number(soft)} %."
        )
    section.add(
        ReportFigure(
            name,
            _figure(test, fit, converged),
            title=f"{test.label}: loops and Bouc–Wen fit",
            caption=f"{test.label}: force against extension over the cycles; the first cycle dashed "
            "(left out of the fit: Mullins-type softening), the later cycles' data as points"
            + (", the Bouc–Wen fit as a line." if converged else "; the fit did not converge."),
        )
    )
    record.update(
        {
            "energy per cycle [N·mm]": [float(e) for e in c.energy],
            "model energy per cycle [N·mm]": [_finite(e) if converged else None for e in c.model_energy],
            "peak force per cycle [N]": [float(p) for p in c.peak],
            "first-cycle softening [%]": soft,
        }
    )
    return record


def cyclic_section(ctx: Context) -> SectionResult | None:
    """The cyclic section (None where the data hold no cyclic test)."""
    tests = ctx.of_kind("cyclic")
    if not tests:
        return None
    section = Section("Cyclic loading and hysteresis", anchor="cyclic")
    section.add(
        "Each cyclic test (force against extension over several loading and unloading cycles) is fitted with the "
        "Bouc–Wen model (n = 1), as `lssa fit-hysteresis` does: $F = k x + h z + F_0$, with the hysteretic "
        "variable $z$ following dz/dx = 1 − (β sgn(z dx) + γ)|z| along the "
        "extension path (rate-independent). Standard errors are from the fit's Jacobian."
    )
    notes: list[str] = []
    record = [_one(ctx, section, test, i, notes) for i, test in enumerate(tests)]
    return SectionResult(section, results={"cyclic": record}, notes=notes)
