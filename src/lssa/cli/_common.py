"""What the CLI commands share: the conventions of every command (README, "Command-line conventions").

* ``-o/--output PATH``: what the command writes (a file; the directory of a report). ``--overwrite``
  replaces an existing one; ``--force`` is refused with one line saying so.
* ``-p/--pressure`` (gauge pressure, bare numbers kPa), ``-y/--extension`` (mm), ``-L/--load``
  (an axial load opposing extension: N, or a hung mass in kg): one meaning each, lists ``a,b,c``
  and ranges ``START:STOP:STEP`` wherever several values make sense. A bare number is read in the
  documented unit and a note on stderr says so.
* data files are positional arguments; ``--case`` names the kind of test or load case.
* ``--format table|csv|json`` wherever a table is printed: a table on the terminal without ``-o``;
  with ``-o`` the format follows the file's suffix (.csv, .json) unless given.
* ``--plot PATH`` for a figure.
* notes ("read 125 as 125 kPa") and warnings (an answer outside what the model or the data cover)
  go to stderr and never change stdout; bad input is one line ``lssa: error: <where>: <what>``,
  exit code 2, nothing written.

Nothing here imports pandas, the unit registry (:mod:`lssa.units`) or matplotlib: a table is a mapping of column name to values.
"""

from __future__ import annotations

import contextlib
import math
import sys
from collections.abc import Mapping, Sequence

import click

from ..errors import InputError
from ..json_format import dumps
from ..units import convert

__all__ = [
    "FORMATS",
    "parse_values",
    "parse_range",
    "parse_ranges",
    "parse_loads",
    "check_stroke",
    "emit_table",
    "format_table",
    "to_json",
    "need_matplotlib",
    "note",
    "warn",
    "flush_notes",
    "output_option",
    "overwrite_option",
    "format_option",
    "plot_option",
    "pressure_option",
    "extension_option",
    "load_option",
    "case_option",
]

FORMATS = ("table", "csv", "json")
#: Kinds whose values must not be negative on the command line, and why.
#: (A pressure is judged by lssa.model.limits.check_pressure, as the Python API judges it.)
NON_NEGATIVE = {
    "length": "an extension must not be negative (the folds cannot close beyond rest)",
}
#: Bare numbers are read in these units (README, "Command-line conventions").
BARE_UNITS = {"pressure": "kPa", "length": "mm", "force": "N", "load": "N"}

_NOTES: list[str] = []


# -- notes and warnings ----------------------------------------------------------------------------


def note(message: str) -> None:
    """A note for stderr, printed once the input has been read (dropped if the command fails)."""
    if message not in _NOTES:
        _NOTES.append(message)


def flush_notes() -> None:
    """Print the pending notes on stderr (``lssa: note: ...``)."""
    while _NOTES:
        click.echo(f"lssa: note: {_NOTES.pop(0)}", err=True)


def discard_notes() -> None:
    _NOTES.clear()


def warn(message: str) -> None:
    """A warning on stderr: the answer is outside what the model or the data cover."""
    flush_notes()
    click.echo(f"lssa: warning: {message}", err=True)


@contextlib.contextmanager
def relayed(*notes: type[Warning]):
    """Read one file: its :class:`~lssa.errors.InputWarning` become warnings on stderr, the kinds in
    `notes` notes; any other warning is re-emitted as it was."""
    import warnings

    from ..errors import InputWarning

    with warnings.catch_warnings(record=True) as caught:
        for kind in (InputWarning, *notes):
            warnings.simplefilter("always", kind)
        yield
    for w in caught:
        if issubclass(w.category, InputWarning):
            warn(str(w.message))
        elif issubclass(w.category, notes):
            note(str(w.message))
        else:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)


def warn_untested_pressure(values_mpa, what: str) -> None:
    """Warn when a pressure is beyond the paper's tests (:data:`lssa.model.limits.TESTED_PRESSURE`)."""
    from ..model.limits import TESTED_PRESSURE, untested_pressure

    top = untested_pressure([v for v in values_mpa if math.isfinite(v)])
    if top is not None:
        warn(
            f"{what} {convert(top, 'pressure', 'kPa'):.4g} kPa is beyond the 0-{convert(TESTED_PRESSURE, 'pressure', 'kPa'):.0f} kPa of the paper's tests "
            "(Fig. 5, Fig. 6): the model has not been compared with measurements there"
        )


def check_pressures(values: Sequence[float], text: str, option: str) -> None:
    """Pressures given on the command line [MPa], judged as the Python API judges them
    (:func:`lssa.model.limits.check_pressure`: not negative, not above 10 MPa)."""
    from ..model.limits import NEGATIVE_PRESSURE, check_pressure

    if values and min(values) < 0:
        raise InputError(f"{text!r}: {NEGATIVE_PRESSURE}", where=option)
    try:
        check_pressure(values, where=option)
    except InputError as exc:
        raise InputError(f"{text!r}: {str(exc).removeprefix(f'{option}: ')}", where=option) from None


# -- options ---------------------------------------------------------------------------------------


def _force_renamed(ctx, param, value):
    if value:
        raise click.UsageError(
            "--force is now --overwrite: pass --overwrite to replace an existing output", ctx=ctx
        )
    return value


def output_option(help: str = "Write to PATH instead of the terminal.", **kwargs):
    """``-o/--output PATH``: what the command writes."""
    kwargs.setdefault("metavar", "PATH")
    return click.option("-o", "--output", "output", help=help, **kwargs)


def overwrite_option(f):
    """``--overwrite``, and a hidden ``--force`` that says it is now ``--overwrite``."""
    f = click.option(
        "--force", is_flag=True, hidden=True, expose_value=False, callback=_force_renamed, is_eager=True
    )(f)
    return click.option("--overwrite", "overwrite", is_flag=True, help="Replace existing output.")(f)


def format_option(f):
    return click.option(
        "--format",
        "fmt",
        type=click.Choice(FORMATS),
        default=None,
        help="table, csv or json. Default: a table on the terminal; with -o, from its suffix (.csv, .json).",
    )(f)


def need_matplotlib() -> None:
    """One clean line, not a traceback, when a drawing command runs without matplotlib."""
    import importlib.util

    from ..errors import InputError

    try:  # found, not imported: the report starts its FE workers before it imports matplotlib
        found = importlib.util.find_spec("matplotlib") is not None
    except ValueError:  # set to None in sys.modules: hidden
        found = False
    if not found:
        raise InputError(
            "this command draws figures and needs matplotlib: pip install 'lssa[report]' (or `make demo`)"
        ) from None


def plot_option(f):
    return click.option("--plot", "plot", metavar="PATH", help="Also draw a figure (.png, .pdf or .svg).")(f)


def pressure_option(help: str, *, multiple: bool = True, required: bool = False, default=None):
    return click.option(
        "-p",
        "--pressure",
        "pressures" if multiple else "pressure",
        multiple=multiple,
        required=required,
        default=default,
        metavar="P",
        help=help,
    )


def extension_option(help: str, *, default=None):
    return click.option("-y", "--extension", "extension", default=default, metavar="Y", help=help)


def load_option(help: str, *, multiple: bool = True):
    return click.option(
        "-L", "--load", "loads" if multiple else "load", multiple=multiple, metavar="W", help=help
    )


def case_option(choices: Sequence[str], help: str, *, default=None):
    return click.option(
        "--case",
        "case",
        type=click.Choice(list(choices)),
        default=default,
        show_default=default is not None,
        help=help,
    )


# -- values with units ----------------------------------------------------------------------------


def _bare_note(text: str, kind: str, default_unit: str, option: str) -> None:
    note(f"{option}: read {text.strip()} as {text.strip()} {default_unit} (give a unit to say otherwise)")


def parse_values(
    texts: tuple[str, ...] | list[str], kind: str, default_unit: str, option: str
) -> list[float]:
    """Values from one or more options, each a comma-separated list ("125 kPa", "50,100 kPa")."""
    from ..units import parse

    values: list[float] = []
    for text in texts:
        if ":" in text:
            raise InputError(
                f"{text!r}: a single value or a comma-separated list here, not a range", where=option
            )
        parts = [p.strip() for p in text.split(",")]
        if not all(parts):
            raise InputError(f"{text!r}: an empty item in the list", where=option)
        unit = _trailing_unit(parts[-1])
        for part in parts:
            item = part if _trailing_unit(part) or not unit else f"{part} {unit}"
            values.append(parse(item, kind, where=option, default_unit=default_unit))
        if not unit and not any(_trailing_unit(p) for p in parts) and kind != "dimensionless":
            _bare_note(text, kind, default_unit, option)
    if not values:
        raise InputError("no value given", where=option)
    shown = texts[0] if len(texts) == 1 else ", ".join(texts)
    if kind in NON_NEGATIVE and min(values) < 0:
        raise InputError(f"{shown!r}: {NON_NEGATIVE[kind]}", where=option)
    if kind == "pressure":
        check_pressures(values, shown, option)
    return values


def parse_ranges(
    texts: tuple[str, ...] | list[str], kind: str, default_unit: str, option: str
) -> list[float]:
    """:func:`parse_range` of each of several options, in order."""
    return [value for text in texts for value in parse_range(text, kind, default_unit, option)]


def parse_range(text: str, kind: str, default_unit: str, option: str) -> list[float]:
    """``START:STOP:STEP[ unit]`` (STOP included) or a comma-separated list, into the unit system."""
    from ..units import parse

    if ":" not in text:
        return parse_values((text,), kind, default_unit, option)
    parts = [p.strip() for p in text.split(":")]
    if len(parts) != 3 or not all(parts):
        raise InputError(f"{text!r}: expected START:STOP:STEP, e.g. '0:40:5 mm'", where=option)
    unit = _trailing_unit(parts[-1])
    start, stop, step = (
        parse(
            p if _trailing_unit(p) or not unit else f"{p} {unit}",
            kind,
            where=option,
            default_unit=default_unit,
        )
        for p in parts
    )
    if not unit and not any(_trailing_unit(p) for p in parts):
        _bare_note(text, kind, default_unit, option)
    values = [start, stop]
    if kind in NON_NEGATIVE and min(values) < 0:
        raise InputError(f"{text!r}: {NON_NEGATIVE[kind]}", where=option)
    if kind == "pressure":
        check_pressures(values, text, option)
    return _expand(text, start, stop, step, option, 1_000_000, "points")


def _expand(
    text: str, start: float, stop: float, step: float, option: str, most: int, what: str
) -> list[float]:
    """START:STOP:STEP as its values (STOP included where it falls on a step), at most `most` of them."""
    if not step > 0:
        raise InputError(f"{text!r}: STEP must be positive", where=option)
    if stop < start:
        raise InputError(f"{text!r}: STOP is below START", where=option)
    count = math.floor((stop - start) / step + 1e-9) + 1
    if count > most:
        raise InputError(f"{text!r}: {count} {what}; at most {most}", where=option)
    return [start + i * step for i in range(count)]


def parse_load(text: str, option: str = "--load") -> float:
    """One axial load: a force ('34 N'), a hung mass ('3.5 kg', weighed with g) or a bare number in N."""
    return parse_loads((text,), option)[0]


def parse_loads(texts: tuple[str, ...] | list[str], option: str = "--load") -> list[float]:
    """Loads from one or more options, each a value, a list '1,3.5 kg' or a range '0:5:1 kg'. [N]

    A bare number is a force in N (a note says so); a mass is weighed with g = 9.80665 m/s².
    """
    from ..units import parse_load as read

    values: list[float] = []
    for text in texts:
        separator = ":" if ":" in text else ","
        parts = [p.strip() for p in text.split(separator)]
        if not all(parts):
            raise InputError(f"{text!r}: an empty item in the list", where=option)
        unit = _trailing_unit(parts[-1])
        if not unit and not any(_trailing_unit(p) for p in parts) and all(map(_is_number, parts)):
            unit = "N"
            _bare_note(text, "force", "N", option)
        items = [p if _trailing_unit(p) or not unit else f"{p} {unit}" for p in parts]
        read_items = [read(item, where=option) for item in items]
        if separator == ":":
            if len(items) != 3:
                raise InputError(f"{text!r}: expected START:STOP:STEP, e.g. '0:5:1 kg'", where=option)
            read_items = _expand(text, *read_items, option, 10_000, "loads")
        for item, value in zip(items, read_items):
            if value < 0:
                raise InputError(f"{text!r}: a hung load opposes extension and is not negative", where=option)
        values += read_items
    return values


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def check_stroke(y, actuator, option: str = "--extension") -> None:
    """Refuse extensions outside the design's geometric stroke [0, n S (1 - sin θ0)]."""
    stroke = actuator.geometry.stroke
    bad = [v for v in y if v < 0 or v > stroke * (1 + 1e-12)]
    if bad:
        raise InputError(
            f"{bad[0]:.6g} mm is outside the geometric stroke 0 to {stroke:.4g} mm of design {actuator.name!r}",
            where=option,
        )


def _trailing_unit(text: str) -> str:
    """The unit after the number in `text` ('' for a bare number)."""
    from ..units import split_number

    return split_number(text)[1]


# -- tables ----------------------------------------------------------------------------------------


def _columns(table) -> dict[str, list]:
    """A mapping name -> values, from a mapping of arrays or a pandas DataFrame."""
    if hasattr(table, "columns") and hasattr(table, "to_dict"):  # a DataFrame
        return {str(c): list(table[c].tolist()) for c in table.columns}
    import numpy as np

    arrays = {k: np.ravel(np.asarray(v)) if not isinstance(v, list) else v for k, v in table.items()}
    n = max((len(v) for v in arrays.values()), default=0)
    return {
        k: list(v.tolist() if hasattr(v, "tolist") else v) if len(v) == n else list(v) * n
        for k, v in arrays.items()
    }


def _cell(value, floatfmt: str) -> str:
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "NaN"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return floatfmt.format(value)
    return str(value)


def format_table(table: Mapping[str, Sequence] | object, floatfmt: str = "{:.4g}") -> str:
    """Columns as aligned text: numbers right-aligned to `floatfmt`, words left-aligned; NaN as 'NaN'."""
    columns = _columns(table)
    names = list(columns)
    n = len(next(iter(columns.values()), []))
    cells = {k: [_cell(v, floatfmt) for v in columns[k]] for k in names}
    numeric = {
        k: all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in columns[k]) for k in names
    }
    widths = {k: max([len(k), *map(len, cells[k])]) for k in names}

    def line(values) -> str:
        out = [v.rjust(widths[k]) if numeric[k] else v.ljust(widths[k]) for k, v in zip(names, values)]
        return "  ".join(out).rstrip()

    rows = [line(names)] + [line([cells[k][i] for k in names]) for i in range(n)]
    return "\n".join(rows) + "\n"


def _csv_cell(value) -> str:
    if isinstance(value, float):
        return (
            ""
            if math.isnan(value)
            else ("inf" if value == math.inf else "-inf" if value == -math.inf else f"{value:.10g}")
        )
    text = str(value)
    return f'"{text.replace(chr(34), chr(34) * 2)}"' if any(c in text for c in ',"\n') else text


def format_csv(table) -> str:
    columns = _columns(table)
    names = list(columns)
    n = len(next(iter(columns.values()), []))
    lines = [",".join(_csv_cell(k) for k in names)]
    lines += [",".join(_csv_cell(columns[k][i]) for k in names) for i in range(n)]
    return "\n".join(lines) + "\n"


def to_json(value) -> str:
    """`value` as JSON text with a final newline, by lssa's one policy (:mod:`lssa.json_format`)."""
    return dumps(value, indent=2) + "\n"


def format_records(table) -> str:
    columns = _columns(table)
    names = list(columns)
    n = len(next(iter(columns.values()), []))
    return to_json([{k: columns[k][i] for k in names} for i in range(n)])


def resolve_format(fmt: str | None, output: str | None) -> str:
    """The --format given, else from -o's suffix (.csv, .json), else a table."""
    if fmt:
        return fmt
    if output:
        suffix = output.lower().rsplit(".", 1)[-1] if "." in output else ""
        return {"csv": "csv", "json": "json"}.get(suffix, "table")
    return "table"


def render(table, fmt: str, *, floatfmt: str = "{:.4g}") -> str:
    if fmt == "csv":
        return format_csv(table)
    if fmt == "json":
        return format_records(table)
    return format_table(table, floatfmt)


def emit_text(text: str, output: str | None, overwrite: bool) -> None:
    """Write `text` atomically to `output`, or print it on stdout."""
    flush_notes()
    if output:
        from ..io.files import write_atomic

        write_atomic(output, text, overwrite=overwrite)
        click.echo(f"wrote {output}", err=True)
    else:
        sys.stdout.write(text)
        sys.stdout.flush()


def emit_table(
    table, fmt: str | None, output: str | None, overwrite: bool, *, floatfmt: str = "{:.4g}"
) -> None:
    """Print `table` (a mapping of columns, or a DataFrame) as a table, CSV or JSON, or write it to `output`."""
    if output:
        from ..io.files import check_writable

        check_writable(output, overwrite=overwrite)
    emit_text(render(table, resolve_format(fmt, output), floatfmt=floatfmt), output, overwrite)
