"""``lssa sweep`` and ``lssa tolerance``: design spaces (docs/design.md)."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from ..errors import InputError
from ._common import output_option, overwrite_option, warn


def _progress_bar(total: int, label: str):
    """A click progress bar on stderr (drawn only on a terminal), and its update function."""
    bar = click.progressbar(length=total, label=label, file=sys.stderr)
    return bar, bar.update


@click.command("sweep")
@click.argument("spec", type=click.Path(dir_okay=False))
@output_option("The dataset to write: a directory of Parquet parts (default: SPEC's name with .parquet).")
@overwrite_option
@click.option("--samples", "samples", type=int, default=None, help="Designs (default: the spec's samples).")
@click.option(
    "--chunk",
    "chunk",
    type=int,
    default=None,
    help="Designs a chunk (one Parquet part, one task). Default 65536.",
)
@click.option(
    "--scheduler",
    "scheduler",
    metavar="ADDRESS",
    default=None,
    help="Run the chunks as tasks on a running dask.distributed cluster (tcp://host:8786).",
)
@click.option(
    "--workers",
    "workers",
    type=int,
    default=None,
    help="Run the chunks as tasks on a local Dask cluster of N worker processes (no set-up). "
    "Default: in this process.",
)
@click.option(
    "--plot",
    "plot",
    nargs=2,
    metavar="X Y",
    default=None,
    help="Also draw Y against X, two columns of the result (their names with or without the unit).",
)
@click.option(
    "--figure",
    "figure",
    metavar="PATH",
    default=None,
    help="Where --plot draws (.png, .pdf, .svg; default: the output's name with -X-Y.png).",
)
def sweep(spec, output, overwrite, samples, chunk, scheduler, workers, plot, figure) -> None:
    """Sweep the design space of SPEC (TOML): each design's outputs at the operating point, to Parquet.

    Outputs per design: blocked force, extension limit and stroke at the operating pressure, the
    force at the required extension and the pressure for the required force there, the work
    from rest to the extension limit, chamber volumes and free air per stroke, and the
    constraints' values (docs/design.md). An interrupted sweep resumes where it stopped when run
    again with the same spec and output: finished chunks are kept, never computed again. Chunks
    run in this process, or as Dask tasks (--workers N locally, --scheduler ADDRESS on a cluster).
    """
    from ..design.spec import read_spec
    from ..design.sweep import CHUNK, read_sweep, run_sweep

    space = read_spec(spec)
    out = Path(output) if output else Path(Path(spec).stem + ".parquet")
    if plot is not None and figure is not None and Path(figure).exists() and not overwrite:
        raise InputError("exists; give --overwrite to replace it", where=figure)
    total = space.grid_size if space.method == "grid" else (samples or space.samples)
    if samples is not None and space.method == "grid":
        raise InputError(f"--samples {samples}: a grid sweep has the grid's {space.grid_size} designs")
    if scheduler and workers:
        raise InputError("give --scheduler or --workers, not both")
    client = None
    if scheduler or workers:
        from ..design.distributed import close, connect

        client = connect(scheduler, workers)
    bar, update = _progress_bar(total, "designs")
    try:
        with bar:
            result = run_sweep(
                space,
                out,
                samples=samples,
                chunk=chunk or CHUNK,
                overwrite=overwrite,
                progress=update,
                executor=client,
            )
    finally:
        if client is not None:
            close(client)
    warn(result.stiffness)
    frame = read_sweep(out, columns=["valid", "feasible"])
    click.echo(result.message)
    click.echo(
        f"{int(frame['feasible'].sum())} feasible, {int((~frame['valid']).sum())} without a valid geometry"
    )
    click.echo(f"stiffness: {result.stiffness}")
    if plot is not None:
        from ..design.sweep import column_name

        x, y = (column_name(out, name) for name in plot)
        target = (
            Path(figure) if figure else out.with_name(f"{out.stem}-{_slug(plot[0])}-{_slug(plot[1])}.png")
        )
        if target.exists() and not overwrite:
            raise InputError("exists; give --overwrite to replace it", where=str(target))
        _scatter(read_sweep(out, columns=[x, y, "feasible"]), x, y, target, result.stiffness)
        click.echo(f"figure: {target}")


def _slug(name: str) -> str:
    return "".join(ch if ch.isalnum() else "_" for ch in name.split(" [", 1)[0]).strip("_")


def _scatter(frame, x: str, y: str, path: Path, note: str) -> None:
    """Y against X of the feasible designs (a hexbin past 20,000 points), the others in grey."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    good = frame["feasible"].to_numpy(dtype=bool)
    if len(frame) > 20_000:
        hb = ax.hexbin(frame[x][good], frame[y][good], gridsize=80, bins="log", mincnt=1, cmap="viridis")
        fig.colorbar(hb, ax=ax, label="feasible designs")
    else:
        ax.plot(frame[x][~good], frame[y][~good], ".", color="0.75", ms=3, label="infeasible")
        ax.plot(frame[x][good], frame[y][good], ".", ms=3, label="feasible")
        ax.legend()
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    ax.set_title("FK(y) held fixed (the base design's)" if "held fixed" in note else "", fontsize=9)
    fig.tight_layout()
    tmp = path.with_name(f".{path.name}.tmp{path.suffix}")
    fig.savefig(tmp)
    plt.close(fig)
    tmp.replace(path)


@click.command("tolerance")
@click.argument("design")
@click.argument("spec", type=click.Path(dir_okay=False))
@output_option("Write the force-curve bands to PATH (.csv or .json).")
@overwrite_option
@click.option(
    "--sensitivity",
    "sensitivity",
    metavar="PATH",
    default=None,
    help="Write the Sobol indices and their intervals to PATH (.csv or .json).",
)
@click.option("--plot", "plot", metavar="PATH", help="Also draw the bands (.png, .pdf or .svg).")
def tolerance(design, spec, output, overwrite, sensitivity, plot) -> None:
    """Printing scatter of DESIGN (a design file or a shipped design) from SPEC (TOML): Monte Carlo
    percentile bands of the force curve, and Sobol first-order and total indices (with 95 %
    bootstrap intervals) of the blocked force, the force at the required extension and the
    extension limit to each scattered value (docs/design.md)."""
    from ..design.tolerance import read_tolerance
    from ..design.tolerance import tolerance as run
    from ..io.design import load_actuator
    from ..io.files import check_figure_path, check_writable
    from ._common import render, resolve_format

    actuator = load_actuator(design)
    settings = read_tolerance(spec)
    for path in (output, sensitivity):
        if path:
            check_writable(path, overwrite=overwrite)
    if plot:
        check_figure_path(plot, overwrite=overwrite)
    if output and sensitivity and Path(output).resolve() == Path(sensitivity).resolve():
        raise InputError("-o and --sensitivity name the same file", where=output)
    result = run(actuator, settings)
    warn(result.stiffness)
    bands = result.band_frame()
    indices = result.sensitivity.to_frame()
    from ..io.files import write_atomic

    for frame, path in ((bands, output), (indices, sensitivity)):
        if path:
            write_atomic(path, render(frame, resolve_format(None, path)), overwrite=overwrite)
    click.echo(
        f"{result.samples} printed sleeves (Monte Carlo), {result.sensitivity.n} x "
        f"{len(result.sensitivity.inputs) + 2} evaluations for the Sobol indices; stiffness: {result.stiffness}"
    )
    if not output:
        click.echo(render(bands, "table", floatfmt="{:.4g}"))
    if not sensitivity:
        click.echo(render(indices, "table", floatfmt="{:.3f}"))
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        ax = result.plot()
        ax.set_title(f"{actuator.name}: printing scatter, {settings.samples} sleeves", fontsize=9)
        ax.figure.tight_layout()
        target = Path(plot)
        tmp = target.with_name(f".{target.name}.tmp{target.suffix}")  # whole or absent
        ax.figure.savefig(tmp)
        plt.close(ax.figure)
        tmp.replace(target)
        click.echo(f"figure: {plot}")
