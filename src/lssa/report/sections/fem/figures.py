"""The FE section's figures: the forces against extension, the blocked force against pressure, the
static-load tests predicted, and the deformed section; an FE point that is not a result is drawn
hollow and never joined to the curve."""

from __future__ import annotations

import numpy as np

from ....units import convert
from ...blocks import ReportFigure
from ...context import Context
from ...fmt import number
from .findings import FemFindings, FemRun, static_data, trusted

__all__ = ["forces_figure", "blocked_figure", "static_load_figure", "shape_figure"]


def static_load_figure(ctx: Context, blocked) -> ReportFigure | None:
    """Measured static-load forces against pressure, each load's FE prediction max(F_blocked - W, 0)
    over the FE ramp's trusted points and the analytical model's (a ReportFigure, or None)."""
    from ....fem.comparison import static_load_force as fe_static
    from ....model.static_load import static_load_force
    from ....units import STANDARD_GRAVITY
    from ...figures import key_legend
    from ...style import PALETTE, new_figure, style

    data = static_data(ctx)
    if data is None or not blocked.force.size:
        return None
    loads = np.unique(data["load"].to_numpy(dtype=float))
    top = float(max(np.max(data["pressure"]), np.max(blocked.pressure)))
    p = np.linspace(0.0, top, 161)
    fig, (ax,) = new_figure(height=3.2, width=5.6)
    with style():
        for k, w in enumerate(loads):
            color = PALETTE[k % len(PALETTE)]
            d = data[data["load"] == w]
            ax.plot(
                convert(d["pressure"].to_numpy(dtype=float), "pressure", "kPa"),
                d["force"],
                "^",
                color=color,
                ms=5,
            )
            fe, an = (
                fe_static(blocked, p, np.full_like(p, w)),
                static_load_force(p, np.full_like(p, w), ctx.actuator),
            )
            ax.plot(convert(p, "pressure", "kPa"), fe, "-", color=color, lw=1.6)
            ax.plot(convert(p, "pressure", "kPa"), an, "--", color=color, lw=0.9)
            end = (
                fe[-1] if np.isfinite(fe[-1]) else an[-1]
            )  # the label at the FE curve's end, or the analytical one's
            ax.annotate(
                f"{number(w / STANDARD_GRAVITY)} kg",
                (convert(top, "pressure", "kPa"), float(end)),
                xytext=(3, 0),
                textcoords="offset points",
                fontsize=7,
                va="center",
                color=color,
            )
        ax.set_xlabel("pressure $P$ [kPa]")
        ax.set_ylabel("load-cell force [N]")
        key_legend(
            ax,
            [],
            [
                ("FE: max($F_{blocked}$ − W, 0)", {"ls": "-", "color": "0.3"}),
                ("Eq. 14, the same model", {"ls": "--", "color": "0.3"}),
                (
                    "measured" if not ctx.paper else "paper (Fig. 6)",
                    {"ls": "none", "marker": "^", "color": "0.3"},
                ),
            ],
            below=True,
        )
    fe_top = number(
        convert(
            float(np.max(blocked.pressure[trusted(blocked)])) if trusted(blocked).any() else 0.0,
            "pressure",
            "kPa",
        )
    )
    what = "Blind prediction of Fig. 6" if ctx.paper else "Prediction of the static-load tests"
    return ReportFigure(
        "fem_static_load",
        fig,
        title=f"{what} by the FE blocked ramp",
        caption=(
            f"{what}: the load cell's force against pressure for each hung load, measured (triangles), predicted by the FE blocked "
            f"force (solid, over its trusted points up to {fe_top} kPa, never extrapolated) and by Eq. 14 (dashed)."
        ),
    )


def forces_figure(ctx: Context, run: FemRun, found: FemFindings) -> ReportFigure:
    """FE and analytical net force at the reference pressure and stiffness force at 0 kPa against extension."""
    from ...figures import key_legend
    from ...style import PALETTE, mark_off_scale, new_figure, robust_limits, style

    frame, y, ok, ok_stf = found.frame, found.y, found.ok, found.ok_stf
    f_fe, f_an, fk_fe, fk = found.f_fe, found.f_an, found.fk_fe, found.fk
    kpa = run.kpa
    fig, (left, right) = new_figure(2, height=3.2)
    with style():
        for ax, fe, an, label in (
            (left, f_fe, f_an, "net force $F_y$ [N]"),
            (right, fk_fe, fk, "stiffness force $F_K$ [N]"),
        ):
            good = ok if ax is left else ok_stf
            ax.plot(y, an, "-", color=PALETTE[0])
            ax.plot(y, fe, "-", color=PALETTE[1], lw=1)
            ax.plot(y[good], fe[good], "o", color=PALETTE[1], mec="0.2", mew=0.4)
            ax.plot(y[~good], fe[~good], "o", mfc="none", color=PALETTE[1])
            lo, hi = robust_limits(
                [an] + ([frame["paper_force [N]"].to_numpy()] if ctx.paper else []),
                include=[0.0],
                pad=0.0,
            )
            span = hi - lo
            # the analytical curve sets the scale; FE points beyond 1.5 times its span are clipped and marked
            fe_lo, fe_hi = np.nanmin(fe), np.nanmax(fe)
            ax.set_ylim(
                max(lo - 0.75 * span, fe_lo - 0.08 * span), min(hi + 0.75 * span, fe_hi + 0.08 * span)
            )
            ax.set_ylim(min(ax.get_ylim()[0], lo - 0.08 * span), max(ax.get_ylim()[1], hi + 0.08 * span))
            mark_off_scale(ax, y, fe, color=PALETTE[1], unit="N")
            ax.set_xlabel("extension $y$ [mm]")
            ax.set_ylabel(label)
        if ctx.paper and frame["paper_force [N]"].notna().any():
            left.plot(y, frame["paper_force [N]"], "k^", ms=5)
        left.set_title(f"at {kpa} kPa")
        right.set_title("at 0 kPa")
        styles = [
            ("analytical (Eq. 14 / design $F_K$)", {"ls": "-", "color": PALETTE[0]}),
            ("FE", {"ls": "-", "marker": "o", "color": PALETTE[1], "mec": "0.2"}),
        ]
        if not (ok.all() and ok_stf.all()):
            styles.append(
                (
                    "FE, flagged (not a result)",
                    {"ls": "none", "marker": "o", "mfc": "none", "color": PALETTE[1]},
                )
            )
        if ctx.paper:
            styles.append(("paper (§3.1)", {"ls": "none", "marker": "^", "color": "k"}))
        key_legend(left, [], styles, below=True)
    return ReportFigure(
        "fem_forces",
        fig,
        title="FE and analytical forces against extension",
        caption=f"FE against the analytical model: net force at {kpa} kPa (left) and stiffness force at 0 kPa "
        "(right) against extension; hollow points are flagged, off-scale points are marked at the edge.",
    )


def blocked_figure(ctx: Context, run: FemRun) -> ReportFigure:
    """FE and analytical blocked force against pressure over the longest blocked ramp."""
    import pandas as pd

    from ...style import PALETTE, new_figure, style

    a, longest, kpa = ctx.actuator, run.longest, run.kpa
    top = number(convert(float(longest.pressure[-1]), "pressure", "kPa")) if longest.pressure.size else kpa
    fig, (ax,) = new_figure(height=3.0, width=5.0)
    ok_longest = trusted(longest)
    with style():
        ax.plot(
            convert(longest.pressure, "pressure", "kPa"),
            a.blocked_force(longest.pressure).force,
            "-",
            color=PALETTE[0],
            label="analytical (Eq. 14, $y$ = 0)",
        )
        ax.plot(
            convert(longest.pressure[ok_longest], "pressure", "kPa"),
            longest.force[ok_longest],
            "o-",
            color=PALETTE[1],
            mec="0.2",
            mew=0.4,
            label="FE",
        )
        if (~ok_longest).any():
            ax.plot(
                convert(longest.pressure[~ok_longest], "pressure", "kPa"),
                longest.force[~ok_longest],
                "o",
                mfc="none",
                color=PALETTE[1],
                label="FE, flagged (not a result)",
            )
        if ctx.paper:  # Fig. 6's blocked force without load (§3.2: about 160 N at 200 kPa)
            zero = [t.data[t.data["load"] == 0] for t in ctx.of_kind("static_load")]
            zero = [d for d in zero if len(d)]
            if zero:
                d = pd.concat(zero)
                ax.plot(
                    convert(d["pressure"].to_numpy(dtype=float), "pressure", "kPa"),
                    d["force"],
                    "k^",
                    ms=5,
                    label="paper (Fig. 6, no load)",
                )
        ax.set_xlabel("pressure $P$ [kPa]")
        ax.set_ylabel("blocked force [N]")
        ax.legend()
    return ReportFigure(
        "fem_blocked",
        fig,
        title="FE and analytical blocked force",
        caption=f"Blocked force against pressure up to {top} kPa: FE and analytical model.",
    )


def shape_figure(run: FemRun) -> ReportFigure:
    """The section undeformed and deformed at the end of the blocked ramp and of the extension case."""
    from ...style import PALETTE, new_figure, style

    comparison, longest = run.comparison, run.longest
    # the deformed section at the end of the blocked ramp and at the last extension (if it got beyond y = 0)
    shapes = [(longest, "blocked")] + (
        [(comparison.extension, "extension")] if (comparison.extension.extension > 0).any() else []
    )
    fig, axes = new_figure(len(shapes), height=3.6)
    with style():
        for ax, (curve, case) in zip(np.atleast_1d(axes), shapes):
            curve.section.plot(ax, facecolor="none", edgecolor="0.75", linewidth=0.3)
            curve.section.plot(
                ax, points=curve.deformed, facecolor=PALETTE[5], edgecolor="0.25", linewidth=0.2, alpha=0.8
            )
            ax.grid(False)
            at = (
                f"{number(convert(float(curve.pressure[-1]), 'pressure', 'kPa'))} kPa"
                if curve.force.size
                else "at rest"
            )
            title = f"blocked, {at}" if case == "blocked" else f"$y$ = {number(curve.extension[-1])} mm, {at}"
            if curve.force.size and not trusted(curve)[-1]:
                title += " (flagged: not a result)"
            ax.set_title(title)
    where = (
        "at the last converged point of the blocked case (left) and of the extension case (right)"
        if len(shapes) == 2
        else "at the last converged point of the blocked case"
    )
    return ReportFigure(
        "fem_shape",
        fig,
        title="the FE section deformed",
        caption=f"The FE section undeformed (grey outline) and deformed (blue) {where}.",
    )
