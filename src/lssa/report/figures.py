"""The report's figures, each a function that returns a :class:`matplotlib.figure.Figure`.

Made with :class:`matplotlib.figure.Figure` directly (no pyplot, no GUI backend) in one style
(:mod:`lssa.report.style`): the Okabe-Ito palette, fonts legible at the page width, compact
legends (colour = pressure or load, line style = model, markers = data). Axis ranges follow the
bulk of the values; a singular or off-scale value is clipped and marked at the edge. Curves
computed from published constants are labelled "regenerated ... not a measurement".
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..units import convert
from .fmt import number
from .style import PALETTE, new_figure, robust_limits, style, to_png

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from ..identify.calibrate import Calibration
    from ..identify.diagnostics import AreaDiagnostic
    from ..io.experiments import Experiment
    from ..model.actuator import Actuator

__all__ = [
    "new_figure",
    "to_png",
    "material_figure",
    "stiffness_figure",
    "prescribed_extension_figure",
    "hypothesis_figure",
    "static_load_figure",
    "maps_figure",
    "experiment_figure",
    "key_legend",
]

_DATA_MARKERS = "osD^vP*X"


def plain(text) -> str:
    """User text (a file's label) for matplotlib: a '$' is a dollar sign, not mathtext."""
    return str(text).replace("$", r"\$")


def key_legend(
    ax,
    colours: Sequence[tuple[str, str]],
    styles: Sequence[tuple[str, dict]],
    *,
    loc="best",
    ncols=1,
    below=False,
):
    """One compact legend: a line per colour (what colour means) and per style (what style means).

    `below`: under the figure's axes (for panels whose corners hold notes), in one row."""
    handles = [ax.plot([], [], "-", color=c, lw=3)[0] for _, c in colours]
    labels = [label for label, _ in colours]
    for label, kwargs in styles:
        handles.append(ax.plot([], [], **({"color": "0.3"} | kwargs))[0])
        labels.append(label)
    if below:
        return ax.figure.legend(
            handles, labels, loc="outside lower center", ncols=len(handles), frameon=False
        )
    return ax.legend(handles, labels, loc=loc, ncols=ncols)


def material_figure(curves: Sequence["Experiment"], measured: Sequence["Experiment"] = ()) -> "Figure":
    """Nominal stress against engineering strain: model curves (lines) and tensile tests (markers)."""
    fig, (ax,) = new_figure(height=3.4)
    with style():
        i = 0
        for test in curves:
            for case, group in test.data.groupby("loadcase", sort=False):
                ax.plot(
                    (group["stretch"] - 1.0) * 100.0,
                    group["nominal stress"],
                    "-",
                    color=PALETTE[i % 8],
                    label=plain(f"{test.label}, {case}"),
                )
                i += 1
        for j, test in enumerate(measured):
            for case, group in test.data.groupby("loadcase", sort=False):
                ax.plot(
                    (group["stretch"] - 1.0) * 100.0,
                    group["nominal stress"],
                    _DATA_MARKERS[j % 8],
                    color=PALETTE[i % 8],
                    ms=3.5,
                    mec="0.2",
                    mew=0.4,
                    label=plain(f"{test.label}, {case} (measured)"),
                )
                i += 1
        ax.set_xlabel("engineering strain [%]")
        ax.set_ylabel("nominal stress [MPa]")
        ax.legend()
    return fig


def stiffness_figure(
    actuator: "Actuator", data: Sequence["Experiment"] = (), *, reach: float | None = None
) -> "Figure":
    """FK(y) (Eq. 9/10) and K_axial = dFK/dy over the stroke, with every stiffness test."""
    if data is not None and not isinstance(data, (list, tuple)):
        data = [data]
    fig, (left, right) = new_figure(2, height=3.0)
    with style():
        y = np.linspace(0.0, reach or actuator.geometry.stroke, 201)
        left.plot(y, actuator.stiffness.force(y), color=PALETTE[0], label="$F_K(y)$ of the design")
        for j, test in enumerate(data or ()):
            left.plot(
                test.data["extension"],
                test.data["force"],
                _DATA_MARKERS[j % 8],
                color=PALETTE[(j + 1) % 8],
                ms=4,
                mec="0.2",
                mew=0.4,
                label=plain(test.label),
            )
        if data:  # where F_K is extrapolated beyond every test: shaded, on both panels
            top = max(float(np.max(test.data["extension"])) for test in data)
            if top < y[-1] * (1 - 1e-9):
                for ax in (left, right):
                    ax.axvspan(top, y[-1], color="0.9", zorder=0, lw=0)
                left.plot([], [], "s", color="0.9", ms=8, label="beyond the tests ($F_K$ extrapolated)")
        left.set_xlabel("extension $y$ [mm]")
        left.set_ylabel("stiffness force $F_K$ [N]")
        left.legend()
        right.plot(y, actuator.stiffness.stiffness(y), color=PALETTE[2], label="$K_{axial} = dF_K/dy$")
        right.set_xlabel("extension $y$ [mm]")
        right.set_ylabel("axial stiffness $K_{axial}$ [N/mm]")
        right.legend()
    return fig


def prescribed_extension_figure(
    data: "Experiment",
    actuator: "Actuator",
    diagnostic: "AreaDiagnostic | None",
    calibrated: "Calibration | None" = None,
    *,
    calibrated_label: str = "calibrated",
) -> "Figure":
    """Force against extension (left: data, model, calibrated model; colour = pressure) and the
    net pressure area the data imply beside the model's (right, clipped where dV/dy is singular)."""
    fig, (left, right) = new_figure(2, height=3.3)
    d = data.data
    pressures = sorted(set(np.round(d["pressure"].to_numpy(), 9)))
    with style():
        y = np.linspace(0.0, actuator.geometry.stroke, 201)
        colours = []
        for i, p in enumerate(pressures):
            c = PALETTE[i % 8]
            rows = np.isclose(d["pressure"], p)
            left.plot(d["extension"][rows], d["force"][rows], "o", color=c, mec="0.2", mew=0.4)
            left.plot(y, actuator.force(p, y).force, "-", color=c)
            if calibrated is not None:
                yc = np.linspace(0.0, calibrated.actuator.geometry.stroke, 201)
                left.plot(yc, calibrated.actuator.force(p, yc).force, "--", color=c)
            colours.append((f"{number(convert(p, 'pressure', 'kPa'))} kPa", c))
        styles = [
            (plain(data.label), {"marker": "o", "ls": "none", "mec": "0.2"}),
            ("model (Eq. 14)", {"ls": "-"}),
        ]
        if calibrated is not None:
            styles.append((f"{calibrated_label} model", {"ls": "--"}))
        left.axhline(0.0, color="0.6", lw=0.8)
        left.set_xlabel("extension $y$ [mm]")
        left.set_ylabel("net force $F_y$ [N]")
        key_legend(left, colours if len(colours) > 1 else [], styles)
        if diagnostic is not None:
            _area_panel(right, diagnostic, actuator)
        else:
            right.set_axis_off()
    return fig


def _area_panel(ax, diagnostic: "AreaDiagnostic", actuator: "Actuator") -> None:
    order = np.argsort(diagnostic.extension)
    y = diagnostic.extension[order]
    grid = np.linspace(0.0, actuator.geometry.stroke, 201)
    projected = actuator.pressure_area(grid)
    work = actuator.virtual_work_area(grid)
    ax.plot(
        y,
        diagnostic.effective_area[order],
        "o-",
        color=PALETTE[1],
        mec="0.2",
        mew=0.4,
        label="$A_{eff} = (F + F_K)/P$ (data)",
    )
    ax.plot(grid, projected, "-", color=PALETTE[0], label="$A_1 + A_2 - A_3$ (Eqs 6-8)")
    ax.plot(grid, work, "--", color=PALETTE[2], label="$dV/dy$ (virtual work)")
    ax.plot(y, diagnostic.monotone_area[order], "s", color=PALETTE[4], ms=4, label="best non-increasing area")
    lo, hi = robust_limits([diagnostic.effective_area, projected, diagnostic.monotone_area], include=[0.0])
    ax.set_ylim(lo, hi)
    finite = np.isfinite(work)
    if finite.any() and (np.nanmin(work) < lo or np.nanmax(work) > hi):
        off = np.flatnonzero(finite & ((work < lo) | (work > hi)))
        x0 = grid[off[0]]
        ax.annotate(
            f"$dV/dy$ off scale beyond {number(x0)} mm\n(singular at the stroke)",
            (x0, lo if work[off[0]] < lo else hi),
            xytext=(-6, 14),
            textcoords="offset points",
            ha="right",
            fontsize=7,
            color="0.25",
            arrowprops=dict(arrowstyle="->", lw=0.6, color="0.4"),
        )
    ax.set_xlabel("extension $y$ [mm]")
    ax.set_ylabel("net pressure area [mm²]")
    ax.legend(loc="best")


def hypothesis_figure(diagnostic: "AreaDiagnostic") -> "Figure":
    """The best non-increasing area's RMS error against a factor s on the stiffness force."""
    fig, (ax,) = new_figure(height=2.8, width=5.0)
    with style():
        ax.plot(diagnostic.scales, diagnostic.scale_rms, color=PALETTE[0])
        at_one = float(np.interp(1.0, diagnostic.scales, diagnostic.scale_rms))
        ax.axvline(1.0, color="0.5", ls=":", label=f"s = 1 ($F_K$ as measured): {number(at_one)} N")
        if np.isfinite(diagnostic.max_consistent_scale):
            ax.axvline(
                diagnostic.max_consistent_scale,
                color=PALETTE[1],
                ls="--",
                label=f"largest s fitting within {number(diagnostic.tolerance)} N: {number(diagnostic.max_consistent_scale)}",
            )
        ax.set_xlabel("stiffness under pressure / $F_K$ at 0 kPa, s [–]")
        ax.set_ylabel("RMS error [N]")
        ax.legend()
    return fig


def static_load_figure(
    actuator: "Actuator",
    data: "Experiment | Sequence[Experiment] | None" = None,
    calibrated: "Calibration | None" = None,
    *,
    masses=(0.0, 1.0, 2.0, 3.5),
    max_pressure: float = 0.2,
    calibrated_label: str = "calibrated",
) -> "Figure":
    """Load-cell force against pressure: colour = hung mass, solid = model, dashed = calibrated,
    markers = each static-load test."""
    from ..model.static_load import static_load_response
    from ..units import STANDARD_GRAVITY

    tests = [] if data is None else [data] if not isinstance(data, (list, tuple)) else list(data)
    fig, (ax,) = new_figure(height=3.4, width=5.6)
    with style():
        p = np.linspace(0.0, max_pressure, 201)
        model = static_load_response(p, masses, actuator)
        colours = []
        for i, (m, curve) in enumerate(zip(model.mass, model.force)):
            c = PALETTE[i % 8]
            ax.plot(convert(p, "pressure", "kPa"), curve, "-", color=c)
            colours.append(
                (f"{number(m)} kg (onset {number(convert(model.onset[i], 'pressure', 'kPa'))} kPa)", c)
            )
        if calibrated is not None:
            fit = static_load_response(
                p, masses, calibrated.actuator, contact_extension=calibrated.contact_extension
            )
            for i, curve in enumerate(fit.force):
                ax.plot(convert(p, "pressure", "kPa"), curve, "--", color=PALETTE[i % 8], lw=1.2)
        styles = [("model", {"ls": "-"})]
        if calibrated is not None:
            styles.append((f"{calibrated_label} model", {"ls": "--"}))
        for j, test in enumerate(tests):
            mass = test.data["load"].to_numpy() / STANDARD_GRAVITY
            for i, m in enumerate(model.mass):
                rows = np.isclose(mass, m, atol=1e-6)
                if rows.any():
                    ax.plot(
                        convert(test.data["pressure"][rows], "pressure", "kPa"),
                        test.data["force"][rows],
                        _DATA_MARKERS[j % 8],
                        color=PALETTE[i % 8],
                        mec="0.2",
                        mew=0.4,
                    )
            styles.append((plain(test.label), {"marker": _DATA_MARKERS[j % 8], "ls": "none", "mec": "0.2"}))
        ax.set_xlabel("pressure $P$ [kPa]")
        ax.set_ylabel("load-cell force [N]")
        key_legend(ax, colours, styles, loc="upper left")
    return fig


def maps_figure(actuator: "Actuator", *, max_pressure: float = 0.2, reach: float | None = None) -> "Figure":
    """Net force over pressure × extension (Eq. 14) with its zero line, and the extension limit."""
    fig, (left, right) = new_figure(2, height=3.2)
    with style():
        p = np.linspace(0.0, max_pressure, 81)
        y = np.linspace(0.0, reach or actuator.geometry.stroke, 81)
        force = actuator.force(p[:, None], y[None, :]).force
        mesh = left.contourf(y, convert(p, "pressure", "kPa"), force, levels=21, cmap="viridis")
        left.contour(y, convert(p, "pressure", "kPa"), force, levels=[0.0], colors="w", linewidths=1.4)
        fig.colorbar(mesh, ax=left, label="net force $F_y$ [N]")
        left.set_xlabel("extension $y$ [mm]")
        left.set_ylabel("pressure $P$ [kPa]")
        left.set_title("white line: $F_y = 0$ (the extension limit)")
        left.grid(False)
        limit = actuator.extension_limit(p)
        right.plot(
            convert(p, "pressure", "kPa"),
            limit.extension,
            color=PALETTE[0],
            label="extension limit $y^*$ ($F_y = 0$)",
        )
        right.axhline(
            actuator.geometry.stroke,
            color="0.5",
            ls=":",
            label=f"geometric stroke {number(actuator.geometry.stroke)} mm",
        )
        right.set_xlabel("pressure $P$ [kPa]")
        right.set_ylabel("extension limit $y^*$ [mm]")
        right.set_ylim(0, actuator.geometry.stroke * 1.08)
        right.legend(loc="lower right")
    return fig


def experiment_figure(
    data: "Experiment", actuator: "Actuator | None" = None, *, contact_extension: float = 0.0
) -> "Figure":
    """A quick figure of one test, with the model's prediction when an actuator is given."""
    return experiments_figure([data], actuator, contact_extension=contact_extension)


def experiments_figure(
    tests: Sequence["Experiment"], actuator: "Actuator | None" = None, *, contact_extension: float = 0.0
) -> "Figure":
    """Every test given, one panel per kind, each against the model when an actuator is given."""
    from ..units import STANDARD_GRAVITY

    kinds = list(dict.fromkeys(t.kind for t in tests))
    if len(kinds) == 1 and actuator is not None:
        kind = kinds[0]
        same = [t for t in tests if t.kind == kind]
        if kind == "static_load":
            masses = sorted({round(float(w) / STANDARD_GRAVITY, 6) for t in same for w in t.data["load"]})
            return static_load_figure(
                actuator, same, masses=masses, max_pressure=max(float(t.data["pressure"].max()) for t in same)
            )
        if kind == "stiffness":
            return stiffness_figure(actuator, same)
        if kind == "tensile":
            return material_figure([], same)
    fig, axes = new_figure(len(kinds), height=3.2)
    with style():
        for ax, kind in zip(axes, kinds):
            same = [t for t in tests if t.kind == kind]
            for j, test in enumerate(same):
                c = PALETTE[j % 8]
                d = test.data
                if kind == "tensile":
                    ax.plot(
                        (d["stretch"] - 1.0) * 100.0,
                        d["nominal stress"],
                        "o",
                        ms=3,
                        color=c,
                        label=plain(test.label),
                    )
                    ax.set(xlabel="engineering strain [%]", ylabel="nominal stress [MPa]")
                    continue
                x = convert(d["pressure"], "pressure", "kPa") if kind == "static_load" else d["extension"]
                ax.plot(x, d["force"], "o", color=c, mec="0.2", mew=0.4, label=plain(test.label))
                if actuator is not None:
                    from ..identify.compare import compare, model_curve

                    c_ = compare(test, actuator, contact_extension=contact_extension)
                    curves = model_curve(test, actuator, contact_extension=contact_extension)
                    for k, (_, xs, fs) in enumerate(curves):  # the model itself, not lines between points
                        label = f"model (RMSE {number(c_.rmse)} N)" if k == 0 else None
                        ax.plot(xs, fs, "-", color=c, label=label)
                ax.set_xlabel("pressure $P$ [kPa]" if kind == "static_load" else "extension $y$ [mm]")
                ax.set_ylabel("force [N]")
            ax.set_title(kind.replace("_", " "))
            ax.legend()
    return fig
