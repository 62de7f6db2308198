"""Commands on test data: ``reproduce``, ``report``, ``compare``, ``calibrate``, ``plot``.

Thin: they parse, call :mod:`lssa.io.experiments`, :mod:`lssa.identify.compare`, :mod:`lssa.identify.calibrate` and
:mod:`lssa.report`, and format. Bad input is an :class:`~lssa.InputError` (one line, exit code 2,
nothing written), raised before any output is made.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import click

from ..units import convert
from ._common import (
    case_option,
    emit_table,
    flush_notes,
    format_option,
    format_table,
    load_option,
    need_matplotlib,
    output_option,
    overwrite_option,
    pressure_option,
    render,
    to_json,
)

__all__ = ["reproduce", "report", "compare", "calibrate", "plot"]

#: The kinds of test (lssa.experiments.KINDS), named by --case.
CASES = ("tensile", "stiffness", "prescribed_extension", "static_load")


def _refuse_cyclic(tests, command: str):
    """`command` models the paper's four tests: a cyclic test is refused in one line, naming the file."""
    from ..errors import InputError

    for test in tests:
        if test.kind == "cyclic":
            raise InputError(
                f"a cyclic test: lssa {command} models the tensile, stiffness, prescribed_extension and "
                "static_load tests; fit it with lssa fit-hysteresis, or show it with lssa report",
                where=test.source,
            )
    return tests


def _read(paths, kind, pressure, load, meta):
    from ..errors import InputError
    from ..io.experiments import read_experiment
    from ..units import parse_load
    from ._common import parse_load as parse_load_option
    from ._common import parse_values

    extra = {}
    for item in meta:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--meta {item!r}: expected KEY=VALUE")
        key, value = key.strip().lower(), value.strip()
        if key == "pressure":  # the quantities the reader uses: checked here, so that errors name --meta
            parse_values((value,), "pressure", "kPa", f"--meta {key}")
        elif key in {"load", "mass", "weight"}:
            parse_load(value, where=f"--meta {key}")
        extra[key] = value
    if pressure:  # read here, so that a mistake names the option, not the file
        (value,) = parse_values((pressure,), "pressure", "kPa", "--pressure")
        extra["pressure"] = f"{convert(value, 'pressure', 'kPa'):.12g} kPa"
    if load:
        extra["load"] = f"{parse_load_option(load):.12g} N"
    from ..io.experiments import GuessedKindWarning
    from ..io.reader import ReadingNote
    from ._common import relayed
    from ._reader import stored_reader_kwargs

    reader = stored_reader_kwargs()

    tests = []
    for path in paths:  # warnings caught per file, and only lssa's own kinds
        with relayed(GuessedKindWarning, ReadingNote):
            tests.append(read_experiment(path, kind, **extra, **reader))
    return tests


def _contact_extension(text: str, actuator) -> float:
    """--contact-extension, in mm (bare numbers too), within the design's stroke."""
    from ._common import check_stroke, parse_values

    (value,) = parse_values((text,), "length", "mm", "--contact-extension")
    check_stroke([value], actuator, option="--contact-extension")
    return value


_FEM = click.option(
    "--fem/--no-fem",
    default=None,
    help="Add the finite-element section (needs the 'fem' extra). Default: when felupe is installed; without it the report says how to get it.",
)
_FULL_RAMP = click.option(
    "--fe-full-ramp",
    is_flag=True,
    help="Take the finite-element blocked ramp on past the reference pressure to the report's top pressure, so that every "
    "static-load test is predicted (the paper's Fig. 6: to 200 kPa, about 20 s more).",
)
_SECTOR = click.option(
    "--fe-sector",
    is_flag=True,
    help="Add the 3D sector's discrete-tie study to the finite-element section: the sector with the [ties] as strips "
    "and as a ring at the reference pressure, and what the strips do to the pressure area (EXPERIMENTAL; minutes: "
    "the paper design about 7 min on two cores).",
)
_NO_CACHE = click.option(
    "--no-cache",
    is_flag=True,
    help="Solve the finite-element cases afresh (default: reuse results kept in ~/.cache/lssa/fem for the same design, mesh and lssa version).",
)


def _announce_fem(fem: bool | None, full_ramp: bool = False, sector: bool = False) -> None:
    from ..report.build import fem_available

    if fem or (fem is None and fem_available()):
        cases = "the stiffness, blocked and extension cases" + (
            " and the blocked ramp on to the top test pressure" if full_ramp else ""
        )
        if sector:
            cases += ", and the 3D sector's discrete-tie study (minutes)"
        click.echo(f"finite-element section: solving {cases} with felupe (--no-fem skips it) ...", err=True)


def _cache(no_cache: bool):
    if no_cache:
        return None
    from ..fem.runner import default_cache_dir

    return default_cache_dir()


def _finish(result, output: str, fmt: str | None, start: float) -> None:
    """The summary (4 significant figures on the terminal), what was skipped, and the command's one timing."""
    _summary(result, fmt)
    for text in result.notes:
        click.echo(f"lssa: note: {text}", err=True)
    click.echo(
        f"wrote {Path(output) / 'report.html'} in {time.perf_counter() - start:.1f} s",
        err=fmt not in (None, "table"),
    )


def _data_options(f):
    from ._reader import stored_reader_options

    f = stored_reader_options(f)
    f = click.option(
        "--meta",
        multiple=True,
        metavar="KEY=VALUE",
        help="Metadata overriding the file's '# key: value' lines.",
    )(f)
    f = load_option(
        "Hung load of a static-load test: '3.5 kg' (x g) or '34 N'; bare numbers in N.", multiple=False
    )(f)
    f = pressure_option(
        "Pressure of a prescribed-extension test, e.g. '125 kPa'; bare numbers in kPa.", multiple=False
    )(f)
    f = case_option(
        CASES,
        "Kind of test of the DATA files (default: their '# test:' line, else guessed from the columns).",
    )(f)
    return f


_REPORT_DIR = output_option(
    "Directory of the report (report.html, figures/, results.json).", default="report", show_default=True
)


def _summary(result, fmt: str | None) -> None:
    """The summary table of a report, in --format (a table on the terminal, as the page shows it)."""
    fmt = fmt or "table"
    frame = result.summary
    if fmt == "table":
        from ..report.fmt import number

        frame = frame.assign(value=[number(v) for v in frame["value"]])
    click.echo(render(frame, fmt).rstrip("\n"))


@click.command()
@_REPORT_DIR
@overwrite_option
@format_option
@_FEM
@_FULL_RAMP
@_SECTOR
@_NO_CACHE
def reproduce(
    output: str,
    overwrite: bool,
    fmt: str | None,
    fem: bool | None,
    fe_full_ramp: bool,
    fe_sector: bool,
    no_cache: bool,
) -> None:
    """Re-run the paper's analysis from its embedded data: report.html, figures/, results.json.

    \b
    Example:
      lssa reproduce -o out/report               # then open out/report/report.html
      lssa reproduce -o out/report --overwrite   # replace an earlier report
    """
    start = time.perf_counter()
    need_matplotlib()
    from ..report import paper_report

    _check_out(output, overwrite)
    flush_notes()
    _announce_fem(fem, fe_full_ramp, fe_sector)
    result = paper_report(
        fem=fem, fem_cache=_cache(no_cache), fem_full_ramp=fe_full_ramp, fem_sector=fe_sector
    )
    result.write(output, overwrite=overwrite)
    _finish(result, output, fmt, start)


def _check_out(out: str, overwrite: bool) -> None:
    """Refuse a report directory before any work (missing parents are fine: the write creates them)."""
    from ..report.build import prepare_output

    prepare_output(out, overwrite=overwrite)


def _free(text: str | None) -> list[str]:
    return [n.strip() for n in (text or "").split(",") if n.strip()]


@click.command()
@click.argument("design")
@click.argument("data", nargs=-1, type=click.Path())
@_data_options
@click.option("--free", help="Parameters to calibrate, NAME,NAME (see 'lssa calibrate').")
@_REPORT_DIR
@overwrite_option
@format_option
@_FEM
@_FULL_RAMP
@_SECTOR
@_NO_CACHE
def report(
    design,
    data,
    case,
    pressure,
    load,
    meta,
    free,
    output,
    overwrite,
    fmt,
    fem,
    fe_full_ramp,
    fe_sector,
    no_cache,
) -> None:
    """The report for DESIGN (a TOML file or a shipped name) and your test DATA files, or of a design
    result directory (lssa sweep, lssa optimize, or lssa tolerance's bands and indices) given as DESIGN.

    \b
    Example:
      lssa report examples/my-sleeve.toml examples/fig5.csv examples/static-3.5kg.csv --free stiffness_scale -o out/my-report
      lssa report out/optimized -o out/optimized-report      # a sweep, optimisation or tolerance result
    """
    start = time.perf_counter()
    need_matplotlib()
    if Path(design).is_dir():
        from ..errors import InputError
        from ..report.results_report import design_result_report

        given = [
            name
            for name, v in (("DATA", data), ("--free", free), ("--fem", fem), ("--fe-sector", fe_sector))
            if v
        ]
        if given:
            raise InputError(f"{', '.join(given)}: not taken with a design result directory", where=design)
        _check_out(output, overwrite)
        result = design_result_report(design)
        result.write(output, overwrite=overwrite)
        _finish(result, output, fmt, start)
        return
    from ..io.design import load_actuator
    from ..report import design_report

    _check_out(output, overwrite)
    actuator = load_actuator(design)
    experiments = _read(data, case, pressure, load, meta)
    flush_notes()
    _announce_fem(fem, fe_full_ramp, fe_sector)
    result = design_report(
        actuator,
        experiments,
        free=_free(free),
        fem=fem,
        fem_cache=_cache(no_cache),
        fem_full_ramp=fe_full_ramp,
        fem_sector=fe_sector,
        design=design,
    )
    result.write(output, overwrite=overwrite)
    _finish(result, output, fmt, start)


@click.command()
@click.argument("design")
@click.argument("data", nargs=-1, required=True, type=click.Path())
@_data_options
@click.option(
    "--contact-extension",
    default="0 mm",
    show_default=True,
    metavar="Y",
    help="Static-load test: where the cap meets the cell.",
)
@format_option
@output_option("Write the table of metrics to PATH (format from --format or the suffix).")
@click.option(
    "--residuals",
    type=click.Path(dir_okay=False),
    metavar="PATH",
    help="Write every point and its residual to this CSV.",
)
@overwrite_option
def compare(
    design, data, case, pressure, load, meta, contact_extension, fmt, output, residuals, overwrite
) -> None:
    """Compare DESIGN's model with test DATA: RMSE, MAE, max error, R², NRMSE.

    \b
    Example:
      lssa compare paper examples/fig5.csv                # '# test:' and '# pressure:' lines in the file
      lssa compare paper points.csv --case prescribed_extension -p 125kPa --residuals out/residuals.csv
    """
    import pandas as pd

    from ..identify.compare import compare as run
    from ..io.design import load_actuator
    from ..io.files import check_writable, write_atomic

    for path in (residuals, output):
        if path:
            check_writable(path, overwrite=overwrite)
    actuator = load_actuator(design)
    y_c = _contact_extension(contact_extension, actuator)
    rows: dict[str, list] = {
        k: [] for k in ("data", "case", "n", "RMSE [N]", "MAE [N]", "max error [N]", "R2", "NRMSE")
    }
    frames = []
    for test in _refuse_cyclic(_read(data, case, pressure, load, meta), "compare"):
        c = run(test, actuator, contact_extension=y_c)
        m = c.metrics
        for key, value in zip(
            rows, (test.label, test.kind, m["n"], m["rmse"], m["mae"], m["max_error"], m["r2"], m["nrmse"])
        ):
            rows[key].append(value)
        frames.append(c.to_frame().assign(data=test.label))
    if residuals:  # files first: a closed pipe on stdout must not lose them
        write_atomic(residuals, pd.concat(frames).to_csv(index=False), overwrite=overwrite)
        click.echo(f"wrote {residuals}", err=True)
    emit_table(rows, fmt, output, overwrite)


def _bounds(items, names) -> dict[str, tuple[float, float]]:
    from ..errors import InputError
    from ..identify.calibrate import _unit
    from ..units import parse

    kinds = {"mm": "length", "rad": "angle"}
    out = {}
    for item in items:
        name, sep, rest = item.partition("=")
        lo, sep2, hi = rest.partition(":")
        name = name.strip()
        if not sep or not sep2:
            raise InputError(f"--bounds {item!r}: expected NAME=LOW:HIGH, e.g. fold_length=6mm:12mm")
        if name not in names:
            raise InputError(f"--bounds {item!r}: {name!r} is not among --free ({', '.join(names)})")
        kind = kinds.get(_unit(name))

        def value(text, end):
            text = text.strip()
            if not text:
                return -math.inf if end == "low" else math.inf
            if kind is None:
                try:
                    return float(text)
                except ValueError:
                    raise InputError(
                        f"--bounds {item!r}: {text!r} is not a number (unit {_unit(name)})"
                    ) from None
            return parse(
                text, kind, where=f"--bounds {name}", default_unit="mm" if kind == "length" else "rad"
            )

        low, high = value(lo, "low"), value(hi, "high")
        if not low < high:
            raise InputError(
                f"--bounds {item!r}: the lower bound {low:g} {_unit(name)} must be below the upper {high:g} {_unit(name)}"
            )
        out[name] = (low, high)
    return out


@click.command()
@click.argument("design")
@click.argument("data", nargs=-1, required=True, type=click.Path())
@click.option(
    "--free",
    required=True,
    help="Parameters to identify, NAME,NAME (geometry fields, k0..kN, stiffness_scale, contact_extension).",
)
@click.option(
    "--bounds",
    multiple=True,
    metavar="NAME=LOW:HIGH",
    help="Bounds with units, e.g. fold_length=6mm:12mm (repeat).",
)
@_data_options
@click.option(
    "--contact-extension",
    default="0 mm",
    show_default=True,
    metavar="Y",
    help="Static-load test's contact extension, when not free.",
)
@output_option("The calibrated design file to write (TOML).", required=True, type=click.Path(dir_okay=False))
@overwrite_option
@format_option
@click.option(
    "--accept-unconverged",
    is_flag=True,
    help="Write the design file even from a fit that did not converge or cannot identify its parameters "
    "(marked as such inside the file).",
)
def calibrate(
    design,
    data,
    free,
    bounds,
    case,
    pressure,
    load,
    meta,
    contact_extension,
    output,
    overwrite,
    fmt,
    accept_unconverged,
) -> None:
    """Identify --free parameters of DESIGN from DATA; write a design file with standard errors.

    \b
    Example:
      lssa calibrate paper examples/fig5.csv examples/static-3.5kg.csv --free cap_outer_radius,stiffness_scale -o out/fitted.toml
      lssa calibrate paper examples/fig5.csv --free fold_length --bounds fold_length=6mm:12mm -o out/fitted.toml
    """
    import warnings

    from ..identify.calibrate import CalibrationWarning, _parse_free
    from ..identify.calibrate import calibrate as run
    from ..io.design import load_actuator
    from ..io.files import check_writable, write_atomic

    check_writable(output, overwrite=overwrite)
    actuator = load_actuator(design)
    names = _parse_free(free, actuator)
    limits = _bounds(bounds, names)
    experiments = _refuse_cyclic(_read(data, case, pressure, load, meta), "calibrate")
    y_c = _contact_extension(contact_extension, actuator)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CalibrationWarning)  # printed below, from the result
        fit = run(actuator, experiments, names, bounds=limits, contact_extension=y_c)
    write_atomic(
        output, fit.design_toml(accept_unconverged=accept_unconverged), overwrite=overwrite
    )  # files first: a closed pipe must not lose them
    flush_notes()
    fmt = fmt or "table"
    if fmt == "json":
        correlation = fit.correlation_frame().reset_index(names="parameter")
        ident = fit.identifiability
        click.echo(
            to_json(
                {
                    "parameters": _records(fit.to_frame()),
                    "rmse [N]": fit.rmse,
                    "points": fit.dof + len(fit.names),
                    "correlation": _records(correlation),
                    "converged": fit.converged,
                    "identifiable": fit.identifiable,
                    "not identifiable": list(ident.not_identifiable),
                    "not significant": list(ident.not_significant),
                    "warnings": list(fit.warnings),
                }
            ),
            nl=False,
        )
    elif fmt == "csv":
        click.echo(render(fit.to_frame(), "csv"), nl=False)
    else:
        click.echo(format_table(fit.to_frame()), nl=False)
        click.echo(f"RMSE {fit.rmse:.4g} N on {fit.dof + len(fit.names)} points")
        if fit.identifiability.summary():  # lssa.identifiability; the reasons are the warnings below
            click.echo(
                fit.identifiability.summary() + " (see the warnings; docs/materials.md, 'Identifiability')"
            )
        if len(fit.names) > 1:
            click.echo("correlation:")
            click.echo(format_table(fit.correlation_frame().reset_index(names="parameter")), nl=False)
    for message in fit.warnings:
        click.echo(f"lssa: warning: {message}", err=True)
    click.echo(f"wrote {output}", err=True)


def _records(frame) -> list[dict]:
    return [dict(zip(map(str, frame.columns), row)) for row in frame.itertuples(index=False)]


#: What `lssa plot --case` draws: the figure of a test of that kind (with the DATA of that kind, if any).
_PLOT_CASES = ("prescribed_extension", "stiffness", "static_load", "maps")


@click.command()
@click.argument("design")
@click.argument("data", nargs=-1, type=click.Path())
@click.option(
    "--meta", multiple=True, metavar="KEY=VALUE", help="Metadata overriding the file's '# key: value' lines."
)
@load_option("Hung load of a static-load test: '3.5 kg' (x g) or '34 N'; bare numbers in N.", multiple=False)
@pressure_option(
    "Pressure of a prescribed-extension test, e.g. '125 kPa'; bare numbers in kPa.", multiple=False
)
@case_option(
    _PLOT_CASES,
    "The figure: a test of this kind against the model (the DATA files are read as this kind), or "
    "'maps' (force and extension-limit maps). Default: the kind of the first DATA file, else force curves.",
)
@output_option("Figure to write (.png, .pdf or .svg).", default="lssa-plot.png", show_default=True)
@overwrite_option
def plot(design, data, meta, load, pressure, case, output, overwrite) -> None:
    """A quick figure of DESIGN's model, with test DATA if given.

    \b
    Example:
      lssa plot paper examples/fig5.csv -p 125kPa -o out/fig5.png
      lssa plot paper --case maps -o out/maps.pdf
    """
    need_matplotlib()
    from ..io.design import load_actuator
    from ..io.files import check_figure_path, save_figure
    from ..report.figures import (
        experiments_figure,
        maps_figure,
        new_figure,
        static_load_figure,
        stiffness_figure,
    )
    from ..units import STANDARD_GRAVITY

    check_figure_path(output, overwrite=overwrite)
    actuator = load_actuator(design)
    kind = case if case in CASES else None
    tests = _refuse_cyclic(_read(data, kind, pressure, load, meta), "plot")
    flush_notes()
    if case is None and tests:
        case = tests[0].kind
    if case == "stiffness":  # every stiffness file given
        fig = stiffness_figure(actuator, [t for t in tests if t.kind == "stiffness"])
    elif case == "maps":  # up to the tests' highest pressure (200 kPa without data)
        top = max([float(t.data["pressure"].max()) for t in tests if "pressure" in t.data] or [0.2])
        fig = maps_figure(actuator, max_pressure=top)
    elif case == "static_load":  # every static-load file, at its own masses and pressures
        static = [t for t in tests if t.kind == "static_load"]
        masses = sorted({round(float(w) / STANDARD_GRAVITY, 6) for t in static for w in t.data["load"]}) or [
            0.0
        ]
        top = max([float(t.data["pressure"].max()) for t in static] or [0.2])
        fig = static_load_figure(actuator, static, masses=masses, max_pressure=top)
    elif tests:  # every file given: one panel per kind of test
        fig = experiments_figure(tests, actuator)
    else:
        import numpy as np

        fig, (ax,) = new_figure()
        actuator.force(
            np.array([0.05, 0.1, 0.125, 0.15, 0.2])[:, None], np.linspace(0, actuator.geometry.stroke, 101)
        ).plot(ax)
    save_figure(fig, output, overwrite=overwrite)
    click.echo(f"wrote {output}")
