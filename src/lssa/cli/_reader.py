"""Options of the data reader shared by the commands that take test data (issue 11)."""

from __future__ import annotations

import click

__all__ = ["reader_options", "reader_kwargs", "log_options", "log_kwargs"]

_DELIMITERS = {",": ",", "comma": ",", ";": ";", "semicolon": ";", "tab": "\t", "\\t": "\t", "\t": "\t"}


def reader_options(f):
    """--column, --specimen, --delimiter, --decimal, --sheet."""
    f = click.option(
        "--sheet",
        default=None,
        help="The sheet of an .xlsx workbook (name or 0-based number; default the first).",
    )(f)
    f = click.option(
        "--decimal",
        default=None,
        type=click.Choice([".", ","]),
        help="Decimal mark of the file (default: detected).",
    )(f)
    f = click.option(
        "--delimiter",
        default=None,
        metavar="comma|semicolon|tab",
        help="Column separator of the file (default: detected).",
    )(f)
    f = click.option(
        "--specimen",
        default=None,
        metavar="SIZES",
        help="Tensile specimen for load/extension columns, e.g. 'width=6 mm, thickness=3 mm, gauge=33 mm' (or area=18 mm^2).",
    )(f)
    f = click.option(
        "--column",
        "column",
        multiple=True,
        metavar='KEY="HEADER"',
        help='Which file column is which, e.g. stress="Engineering Stress (MPa)" (repeat). '
        "KEY: time, extension, force, pressure, strain, true_strain, stress, true_stress, stretch, mass, external_load.",
    )(f)
    return f


def reader_kwargs(column, specimen, delimiter, decimal, sheet) -> dict:
    """The options as keyword arguments of :func:`lssa.io.reader.read_test` (only those given)."""
    from ..errors import InputError
    from ..io.reader import parse_columns, parse_specimen

    out = {}
    if column:
        out["columns"] = parse_columns(column)
    if specimen:
        parse_specimen(specimen)  # errors name --specimen
        out["specimen"] = specimen
    if delimiter:
        if delimiter.strip().lower() not in _DELIMITERS and delimiter not in _DELIMITERS:
            raise InputError(f"{delimiter!r}: expected comma, semicolon or tab", where="--delimiter")
        out["delimiter"] = _DELIMITERS.get(delimiter, _DELIMITERS.get(delimiter.strip().lower()))
    if decimal:
        out["decimal"] = decimal
    if sheet is not None:
        out["sheet"] = int(sheet) if str(sheet).isdigit() else sheet
    return out


def log_options(f):
    """--tolerance, --min-duration: how a log's plateaus are found."""
    f = click.option(
        "--min-duration",
        default=None,
        metavar="TIME",
        help="A log's shortest plateau, e.g. '2 s' (bare numbers in s; default 1 s).",
    )(f)
    f = click.option(
        "--tolerance",
        default=None,
        metavar="BANDS",
        help="A log's plateau bands, e.g. 'pressure=2 kPa, extension=0.2 mm' (default: 4 x the noise).",
    )(f)
    return f


def log_kwargs(tolerance, min_duration) -> dict:
    from ..errors import InputError
    from ..io.reader import parse_tolerance
    from ..units import parse

    out = {}
    if tolerance:
        out["tolerance"] = parse_tolerance(tolerance)
    if min_duration:
        value = parse(min_duration, "time", where="--min-duration", default_unit="s")
        if not value > 0:
            raise InputError(f"{min_duration!r} must be positive", where="--min-duration")
        out["min_duration"] = value
    return out


_KEY = "lssa.reader"


def _store(ctx, param, value):
    ctx.meta.setdefault(_KEY, {})[param.name] = value
    return value


def stored_reader_options(f=None, *, log: bool = True):
    """The reader's (and a log's) options, kept on the click context (the command's signature is unchanged).

    :func:`stored_reader_kwargs` gives them to the reader, so that every command taking test data
    accepts an instrument's export or an actuator log as it is. ``log=False`` leaves out
    --tolerance and --min-duration (a tensile command).
    """
    if f is None:
        return lambda g: stored_reader_options(g, log=log)
    options = (
        click.option(
            "--min-duration",
            default=None,
            metavar="TIME",
            expose_value=False,
            callback=_store,
            help="A log's shortest plateau, e.g. '2 s' (bare numbers in s; default 1 s).",
        ),
        click.option(
            "--tolerance",
            default=None,
            metavar="BANDS",
            expose_value=False,
            callback=_store,
            help="A log's plateau bands, e.g. 'pressure=2 kPa, extension=0.2 mm' (default: 4 x the noise).",
        ),
        click.option(
            "--sheet",
            default=None,
            expose_value=False,
            callback=_store,
            help="The sheet of an .xlsx workbook (name or 0-based number; default the first).",
        ),
        click.option(
            "--decimal",
            default=None,
            type=click.Choice([".", ","]),
            expose_value=False,
            callback=_store,
            help="Decimal mark of the data files (default: detected).",
        ),
        click.option(
            "--delimiter",
            default=None,
            metavar="comma|semicolon|tab",
            expose_value=False,
            callback=_store,
            help="Column separator of the data files (default: detected).",
        ),
        click.option(
            "--specimen",
            default=None,
            metavar="SIZES",
            expose_value=False,
            callback=_store,
            help="Tensile specimen for load/extension columns, e.g. 'width=6 mm, thickness=3 mm, gauge=33 mm'.",
        ),
        click.option(
            "--column",
            "column",
            multiple=True,
            metavar='KEY="HEADER"',
            expose_value=False,
            callback=_store,
            help='Which file column is which, e.g. force="Standard force (N)" (repeat). KEY: time, extension, '
            "force, pressure, strain, true_strain, stress, true_stress, stretch, mass, external_load.",
        ),
    )
    for option in options[0 if log else 2 :]:
        f = option(f)
    return f


def stored_reader_kwargs() -> dict:
    """The options :func:`stored_reader_options` kept, as keyword arguments of the reader."""
    ctx = click.get_current_context(silent=True)
    values = ctx.meta.get(_KEY, {}) if ctx is not None else {}
    out = reader_kwargs(
        values.get("column"),
        values.get("specimen"),
        values.get("delimiter"),
        values.get("decimal"),
        values.get("sheet"),
    )
    out.update(log_kwargs(values.get("tolerance"), values.get("min_duration")))
    return out
