"""``lssa force``, ``pressure``, ``limits``, ``fit-stiffness``: the analytical force model (Eqs 2-14).

These start fast: no pandas, no unit registry for the common units (:mod:`lssa.units`), tables printed by :mod:`._common`.
"""

from __future__ import annotations

import click

from ..units import convert
from ._common import (
    check_stroke,
    emit_table,
    emit_text,
    extension_option,
    flush_notes,
    format_option,
    load_option,
    need_matplotlib,
    note,
    output_option,
    overwrite_option,
    parse_loads,
    parse_range,
    parse_ranges,
    parse_values,
    plot_option,
    pressure_option,
    render,
    warn,
    warn_untested_pressure,
)
from ._reader import stored_reader_options

_DESIGN = click.argument("design", metavar="DESIGN")
_PRESSURES = pressure_option(
    "Gauge pressure(s): '125 kPa', '1.25 bar', '18 psi', a list '50,125,200 kPa' or a range "
    "'0:200:25 kPa'; bare numbers in kPa. Repeatable.",
    required=True,
)


def force_columns(result) -> dict:
    """The columns of :meth:`lssa.ForceResult.to_frame`, as arrays (no pandas)."""
    import numpy as np

    shape = result.force.shape
    p, y = (np.broadcast_to(a, shape) for a in np.broadcast_arrays(result.pressure, result.extension))
    columns = {
        "pressure [kPa]": convert(p, "pressure", "kPa"),
        "extension [mm]": y,
        "force [N]": result.force,
        "cap_force [N]": result.cap_force,
        "outer_wall_force [N]": result.outer_wall_force,
        "inner_wall_force [N]": result.inner_wall_force,
        "stiffness_force [N]": result.stiffness_force,
        "pressure_area [mm^2]": np.broadcast_to(result.pressure_area, shape),
        "virtual_work_area [mm^2]": np.broadcast_to(result.virtual_work_area, shape),
    }
    return {k: np.ravel(v) for k, v in columns.items()}


@click.command("force")
@_DESIGN
@_PRESSURES
@extension_option(
    "Extensions: START:STOP:STEP (STOP included) or a list, with a unit ('0:1.5:0.25 in'); "
    "bare numbers in mm. Default: the whole stroke in 8 steps."
)
@format_option
@output_option("Write the table to PATH (format from --format or the suffix).")
@plot_option
@overwrite_option
def force(
    design: str,
    pressures: tuple[str, ...],
    extension: str | None,
    fmt: str | None,
    output: str | None,
    plot: str | None,
    overwrite: bool,
) -> None:
    """Net force and its components over pressure x extension (Eqs 2-8, 14).

    DESIGN is a design file (TOML) or the name of a shipped design, e.g. 'paper'.

    \b
    Example:
      lssa force paper --pressure 125kPa --extension 0:40:10
    """
    import numpy as np

    from ..io.design import load_actuator
    from ..io.files import check_figure_path, check_writable

    if plot:
        check_figure_path(plot, overwrite=overwrite)
    if output:
        check_writable(output, overwrite=overwrite)
    actuator = load_actuator(design)
    p = np.array(parse_ranges(pressures, "pressure", "kPa", "--pressure"))
    stroke = actuator.geometry.stroke
    y = (
        np.array(parse_range(extension, "length", "mm", "--extension"))
        if extension
        else np.linspace(0, stroke, 9)
    )
    check_stroke(y, actuator)
    result = actuator.force(p[:, None], y[None, :])
    intercept_note(actuator, p)
    flush_notes()
    warn_untested_pressure(p, "--pressure")
    emit_table(force_columns(result), fmt, output, overwrite)
    if plot:
        from ..io.files import save_figure

        ax = result.plot()
        ax.set_title(f"{actuator.name}: net force (Eq. 14)")
        save_figure(ax.figure, plot, overwrite=overwrite)
        click.echo(f"wrote {plot}", err=True)


@click.command("pressure")
@_DESIGN
@click.option(
    "-F",
    "--target",
    "forces",
    multiple=True,
    required=True,
    metavar="F",
    help="Net force(s) wanted: '50 N', '0.05 kN', a list '20,50 N'; bare numbers in N. Repeatable.",
)
@extension_option("Extension(s), as for 'lssa force'; bare numbers in mm.", default="0 mm")
@format_option
@output_option("Write the table to PATH (format from --format or the suffix).")
@overwrite_option
def pressure(
    design: str, forces: tuple[str, ...], extension: str, fmt: str | None, output: str | None, overwrite: bool
) -> None:
    """Pressure needed for a net force at an extension (Eq. 14 solved for P).

    \b
    Example:
      lssa pressure paper --target 50N --extension 0:30:10
    """
    import numpy as np

    from ..io.design import load_actuator

    if output:
        from ..io.files import check_writable

        check_writable(output, overwrite=overwrite)
    actuator = load_actuator(design)
    f = np.array(parse_values(forces, "force", "N", "--target"))
    y = np.array(parse_range(extension, "length", "mm", "--extension"))
    check_stroke(y, actuator)
    ff, yy = (a.ravel() for a in np.meshgrid(f, y, indexing="ij"))
    solved = actuator.pressure_for_force(ff, yy)
    p = np.asarray(getattr(solved, "pressure", solved), float)
    flush_notes()
    success = np.broadcast_to(np.asarray(getattr(solved, "success", True)), p.shape)
    if not success.all():
        warn(
            f"{int((~success).sum())} of {p.size} pressures could not be solved for ({getattr(solved, 'message', 'no solution')}): NaN"
        )
    warn_untested_pressure(p, "the answer")
    emit_table(
        {"force [N]": ff, "extension [mm]": yy, "pressure [kPa]": convert(p, "pressure", "kPa")},
        fmt,
        output,
        overwrite,
    )
    if np.any(p < 0):
        click.echo(
            "lssa: note: a negative pressure means the stiffness alone gives that force there; "
            "no gauge pressure is needed (the actuator would have to be held back)",
            err=True,
        )


@click.command("limits")
@_DESIGN
@_PRESSURES
@load_option(
    "External axial load opposing extension: '30 N', a hung mass '3.5 kg' (x g), a list '1,3.5 kg' or "
    "a range '0:5:1 kg'; bare numbers in N. Repeatable."
)
@format_option
@output_option("Write the table to PATH (format from --format or the suffix).")
@overwrite_option
def limits(
    design: str,
    pressures: tuple[str, ...],
    loads: tuple[str, ...],
    fmt: str | None,
    output: str | None,
    overwrite: bool,
) -> None:
    """Blocked force, extension limit and geometric stroke at each pressure.

    With --load, the equilibrium extension under that load (Fy = W) instead of the free limit.

    \b
    Example:
      lssa limits paper --pressure 50,125,200kPa --load 3.5kg
    """
    import numpy as np

    from ..io.design import load_actuator

    if output:
        from ..io.files import check_writable

        check_writable(output, overwrite=overwrite)
    actuator = load_actuator(design)
    p = np.array(parse_ranges(pressures, "pressure", "kPa", "--pressure"))
    w = np.array(parse_loads(loads) or [0.0])
    blocked = actuator.blocked_force(p)
    blocked = np.asarray(getattr(blocked, "force", blocked), float)
    intercept_note(actuator, p, limit=not np.any(w))
    columns: dict[str, list] = {
        k: []
        for k in (
            "pressure [kPa]",
            "load [N]",
            "blocked_force [N]",
            "extension_limit [mm]",
            "limited_by",
            "stroke [mm]",
        )
    }
    beyond, failed = [], []
    for load in w:
        eq = actuator.equilibrium_extension(p, load)
        extension = np.broadcast_to(eq.extension, p.shape)
        why = np.broadcast_to(eq.limited_by, p.shape)
        columns["pressure [kPa]"] += list(convert(p, "pressure", "kPa"))
        columns["load [N]"] += [float(load)] * len(p)
        columns["blocked_force [N]"] += list(blocked)
        columns["extension_limit [mm]"] += list(extension)
        columns["limited_by"] += [str(v) for v in why]
        columns["stroke [mm]"] += [actuator.geometry.stroke] * len(p)
        beyond += [(pi, load, b) for pi, b in zip(p, blocked) if load > 0 and load > b]
        success = np.broadcast_to(np.asarray(getattr(eq, "success", True)), p.shape)
        failed += [(pi, load) for pi, ok in zip(p, success) if not ok]
    flush_notes()
    warn_untested_pressure(p, "--pressure")
    emit_table(columns, fmt, output, overwrite)
    for pi, load in failed:
        warn(
            f"at {convert(pi, 'pressure', 'kPa'):.4g} kPa under {load:.4g} N the root finder did not converge: the extension is NaN, not a result"
        )
    for pi, load, b in beyond:
        warn(
            f"at {convert(pi, 'pressure', 'kPa'):.4g} kPa the load {load:.4g} N exceeds the blocked force {b:.4g} N: no equilibrium in the "
            "stroke; extension 0 means the actuator stays at rest, held down by the load"
        )


def intercept_note(actuator, pressures, *, limit: bool = False) -> None:
    """A note when a pressure is 0 and FK(0) is not: what the numbers at 0 kPa are.

    A fitted stiffness polynomial need not pass through 0 (Eq. 10's constant is -0.2246 N), so at
    0 kPa Eq. 14 gives a "blocked force" of -FK(0) and an "extension limit" at the root of FK: the
    fit's intercept, not a force or a motion of the unpressurised sleeve.
    """
    import numpy as np

    offset = float(actuator.stiffness.force(0.0))
    if offset == 0.0 or not np.any(np.asarray(pressures) == 0.0):
        return
    where = ""
    if limit and offset < 0:
        root = float(actuator.extension_limit(0.0).extension)
        where = f", and the 'extension limit' {root:.3g} mm is where FK = 0"
    note(
        f"at 0 kPa the 'blocked force' {-offset:.4g} N is -FK(0), the stiffness polynomial's constant term "
        f"(its intercept: FK(0) = {offset:.4g} N){where}: the fit's offset, within its accuracy, not a "
        "force or a motion of the unpressurised sleeve (read them as 0)"
    )


@click.command("fit-stiffness")
@stored_reader_options
@click.argument("data", nargs=-1, required=True, metavar="DATA.csv...")
@click.option(
    "-d",
    "--degree",
    type=click.IntRange(0, 12),
    default=3,
    show_default=True,
    help="Degree of FK(y) (3 in the paper, Eq. 10).",
)
@format_option
@output_option("Write a [stiffness] table (TOML) for a design file (one DATA file).")
@overwrite_option
@plot_option
def fit_stiffness(
    data: tuple[str, ...],
    degree: int,
    fmt: str | None,
    output: str | None,
    overwrite: bool,
    plot: str | None = None,
) -> None:
    """Fit the stiffness polynomial FK(y) (Eq. 9) to axial stiffness tests (Fig. 4), one fit per file.

    DATA.csv has an extension and a force column with units in the headers
    ('extension [mm]', 'force [N]'; instrument names such as 'Extension (mm)', 'Load (N)' work),
    measured at zero pressure; or an instrument's export or an actuator log as it is
    (docs/experiments.md). Several files: one start, one table (a 'data' column). --plot draws
    each file's points, its fitted FK(y) and K_axial, one panel a file.

    \b
    Example:
      lssa fit-stiffness examples/stiffness.csv --degree 3 -o out/stiffness.toml --plot out/stiffness.png
    """
    from ..errors import InputError
    from ..io.files import check_figure_path, check_writable, save_figure, write_atomic

    if output and len(data) > 1:
        raise InputError(
            f"writes one [stiffness] table: give one DATA file, not {len(data)}", where="--output"
        )
    if output:
        check_writable(output, overwrite=overwrite)
    if plot:
        need_matplotlib()
        check_figure_path(plot, overwrite=overwrite)
    fits = [(path, _fit_stiffness_file(path, degree)) for path in data]
    if output:
        path, result = fits[0]
        write_atomic(output, stiffness_toml(result, path), overwrite=overwrite)
        click.echo(f"wrote {output}", err=True)
    if plot:
        save_figure(_stiffness_figure(fits), plot, overwrite=overwrite)
        click.echo(f"wrote {plot}", err=True)
    fmt = fmt or "table"
    flush_notes()
    if len(fits) == 1 and fmt != "table":  # one file: the shape of earlier versions
        path, result = fits[0]
        frame = _coefficients(result)
        summary = {"r2 [-]": result.r2, "rms [N]": result.rms, "points": len(result.extension)}
        if fmt == "json":
            from ..json_format import jsonable
            from ._common import to_json

            records = [dict(zip(frame, row)) for row in zip(*frame.values())]
            emit_text(to_json({"coefficients": jsonable(records), **summary}), None, False)
        else:
            emit_text(
                "".join(f"# {k}: {v:.10g}\n" for k, v in summary.items()) + render(frame, "csv"), None, False
            )
        return
    if fmt == "table":
        for path, result in fits:
            if len(fits) > 1:
                click.echo(f"{path}:")
            click.echo(str(result.polynomial))
            click.echo(f"R² = {result.r2:.6f}, RMS = {result.rms:.4g} N, {len(result.extension)} points")
            emit_text(render(_coefficients(result), "table", floatfmt="{:.6g}"), None, False)
        return
    columns: dict[str, list] = {"data": [], "r2 [-]": [], "rms [N]": [], "points": []}
    for path, result in fits:
        frame = _coefficients(result)
        for i in range(len(frame["power"])):
            columns["data"].append(path)
            for key in ("r2 [-]", "rms [N]"):
                columns[key].append(result.r2 if key == "r2 [-]" else result.rms)
            columns["points"].append(len(result.extension))
            for key, values in frame.items():
                columns.setdefault(key, []).append(values[i])
    emit_text(render(columns, fmt), None, False)


def _stiffness_figure(fits):
    """One panel a fit: the points, FK(y) and K_axial (:meth:`lssa.model.stiffness.StiffnessFit.plot`)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(fits), figsize=(6.4 * len(fits), 4.2), squeeze=False)
    for ax, (path, result) in zip(axes[0], fits):
        result.plot(ax)
        ax.set_title(str(path), fontsize=9)
    fig.tight_layout()
    return fig


def _fit_stiffness_file(data: str, degree: int):
    from ..io.experiments import read_stiffness
    from ..model.stiffness import fit_stiffness as fit
    from ._reader import stored_reader_kwargs

    test = read_stiffness(data, **stored_reader_kwargs())  # the one reader, as fem-calibrate reads it
    return _fit_or_say_where(
        fit, test.data["extension"].to_numpy(), test.data["force"].to_numpy(), degree, data
    )


def _fit_or_say_where(fit, extension, force, degree: int, data: str):
    from ..errors import InputError

    try:
        return fit(extension, force, degree)
    except InputError as exc:
        if exc.where:  # already says where
            raise
        raise InputError(str(exc), where=data) from exc


def _coefficients(result) -> dict[str, list]:
    """The columns of :meth:`lssa.StiffnessFit.to_frame`, without pandas."""
    frame = result.to_frame()
    return {str(c): frame[c].tolist() for c in frame.columns}


def stiffness_toml(result, source: str) -> str:
    """A ``[stiffness]`` table of a fit, standard errors as comments."""
    lines = [
        "[stiffness]",
        f"# least-squares fit of degree {result.polynomial.degree} to {source}: R² = {result.r2:.6f}, RMS = {result.rms:.4g} N",
        "# coefficient ± standard error, highest power first [N/mm^k]:",
    ]
    lines += [f"#   {c:.8g} ± {e:.3g}" for c, e in zip(result.coefficients, result.standard_errors)]
    lines += [
        "coefficients = [" + ", ".join(f"{c:.10g}" for c in result.coefficients) + "]",
        'extension_unit = "mm"',
        'force_unit = "N"',
        f'source = "fit to {source}"'.replace("\\", "/"),
    ]
    return "\n".join(lines) + "\n"


__all__ = ["force", "pressure", "limits", "fit_stiffness", "force_columns", "stiffness_toml"]
