"""``lssa extract``: an actuator log (DAQ, LabVIEW) to the test points the other commands use."""

from __future__ import annotations

import sys

import click

from ..units import convert
from ._common import case_option, format_option, output_option, overwrite_option, plot_option, to_json
from ._reader import log_kwargs, log_options, reader_kwargs, reader_options

__all__ = ["extract"]


def points_frame(test):
    """The plateaus' points with units in the headers (pressure in kPa), as written to the CSV."""
    frame = test.data.copy()
    out = {}
    for c in frame.columns:
        base = c.removesuffix(" std")
        if base == "pressure":
            out[f"{c} [kPa]"] = convert(frame[c], "pressure", "kPa")
        elif base == "mass":
            out[f"{c} [kg]"] = convert(frame[c], "mass", "kg")
        elif c in test.units and test.units[c] not in ("-", ""):
            out[f"{c} [{test.units[c]}]"] = frame[c]
        else:
            out[c] = frame[c]
    import pandas as pd

    return pd.DataFrame(out)


@click.command()
@click.argument("log", type=click.Path(dir_okay=False))
@case_option(
    ["prescribed_extension", "static_load"],
    "The test the log is of (default: the file's 'test' metadata, else guessed from its columns).",
)
@output_option(
    "Write the points here (CSV with '# test:' lines, readable by every command).",
    type=click.Path(dir_okay=False),
)
@overwrite_option
@format_option
@plot_option
@log_options
@reader_options
def extract(
    log,
    case,
    output,
    overwrite,
    fmt,
    plot,
    tolerance,
    min_duration,
    column,
    specimen,
    delimiter,
    decimal,
    sheet,
):
    """Find the steady plateaus of an actuator LOG and write one point per plateau.

    A plateau is where the pressure (and the extension) stay within their tolerance for at least
    --min-duration; each point is the plateau's mean, with its standard deviation.

    \b
    Example:
      lssa extract examples/log.tsv --case prescribed_extension -o points.csv --plot log.png
      lssa compare paper points.csv
      lssa compare paper examples/log.tsv --case prescribed_extension     # the log directly
    """
    from ..errors import InputError
    from ..io.files import check_figure_path, check_writable, save_figure, write_atomic
    from ..io.reader import read_test

    if output:
        check_writable(output, overwrite=overwrite)
    if plot:
        check_figure_path(plot, overwrite=overwrite)
    options = {
        **reader_kwargs(column, specimen, delimiter, decimal, sheet),
        **log_kwargs(tolerance, min_duration),
    }
    test = read_test(log, case, **options)
    if test.series is None:
        raise InputError(
            "is not an actuator log: it needs a time and a pressure column (and force, extension); "
            'name them with --column time="..." --column pressure="..."',
            where=log,
        )
    for note in test.notes:
        click.echo(f"lssa: note: {log}: {note}", err=True)
    frame = points_frame(test)
    if output:
        head = f"# test: {test.kind}\n# source: {log} ({len(test.plateaus)} plateaus, lssa extract)\n"
        write_atomic(
            output,
            head + frame.to_csv(index=False, float_format="%.10g", lineterminator="\n"),
            overwrite=overwrite,
        )
    if plot:
        axes = test.plot()
        save_figure(axes[0].figure, plot, overwrite=overwrite)
    if output:
        click.echo(f"wrote {output}", err=True)
    if plot:
        click.echo(f"wrote {plot}", err=True)
    if not output:
        fmt = fmt or "table"
        if fmt == "csv":
            sys.stdout.write(frame.to_csv(index=False, float_format="%.10g", lineterminator="\n"))
        elif fmt == "json":
            sys.stdout.write(to_json(frame.to_dict(orient="records")))
        else:
            sys.stdout.write(frame.to_string(index=False, float_format=lambda v: f"{v:.4g}") + "\n")
