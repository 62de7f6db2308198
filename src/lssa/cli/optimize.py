"""``lssa optimize SPEC.toml``: constrained optimisation over a design space (:mod:`lssa.design.optimize`)."""

from __future__ import annotations

import importlib.util
import sys

import click

from ._common import format_table, output_option, overwrite_option, warn

_MISSING = "lssa: error: lssa optimize needs pymoo: pip install 'lssa[optimize]'"


@click.command("optimize")
@click.argument("spec", type=click.Path(dir_okay=False))
@click.option(
    "--objective",
    "objectives",
    multiple=True,
    required=True,
    metavar="'max|min NAME'",
    help="An objective, repeatable: 'max force_at_extension', 'max extension_limit', 'min outer_radius', ... "
    "(the outputs of lssa sweep, without their unit). One: a genetic algorithm; more: NSGA-II.",
)
@output_option(
    "The result directory: front.csv (and .parquet), front.png, designs/design-NN.toml. "
    "Default: SPEC's name with -optimized.",
    default=None,
)
@overwrite_option
@click.option("--population", type=int, default=64, show_default=True, help="Designs a generation.")
@click.option("--generations", type=int, default=60, show_default=True, help="Generations (the budget).")
@click.option("--seed", type=int, default=None, help="The random seed (default: the spec's).")
@click.option(
    "--designs",
    "count",
    type=int,
    default=5,
    show_default=True,
    help="Design files to write, spread along the front (its ends included; one objective: the optimum).",
)
@click.option(
    "--fe-check/--no-fe-check",
    "fe",
    default=None,
    help="Re-run the chosen designs in the FE stiffness case and set its FK(y) beside the one they were "
    'chosen with (fe_check.csv, .png). Default: on with stiffness = "surrogate", off with "fixed".',
)
@click.option(
    "--workers",
    type=int,
    default=None,
    help="The FE check on a local Dask cluster of N workers (default: one design after the other here).",
)
def optimize(spec, objectives, output, overwrite, population, generations, seed, count, fe, workers) -> None:
    """Optimise the design space of SPEC (TOML, docs/design.md) for one or more objectives under its
    constraints; write the Pareto front and the chosen designs as design files (for lssa report
    and lssa fem).

    FK(y) is the base design's for every design with the spec's stiffness = "fixed", or each
    design's own from a trained surrogate with stiffness = "surrogate" (lssa surrogate). With a
    surrogate the chosen designs are re-run in the FE stiffness case (--no-fe-check skips it), and
    each one's FE FK(y) is set beside the surrogate's, within 2 sd or not.

    \b
    Example:
      lssa optimize examples/optimize.toml --objective "max force_at_extension" --objective "min outer_radius" -o out/optimized
    """
    from pathlib import Path

    from ..design.optimize import parse_objective
    from ..design.spec import read_spec

    parsed = [parse_objective(text) for text in objectives]
    space = read_spec(spec)
    out = Path(output) if output else Path(Path(spec).stem + "-optimized")
    if importlib.util.find_spec("pymoo") is None:
        click.echo(_MISSING, err=True)
        raise SystemExit(2)
    from ..design.optimize import chosen_file, write_result
    from ..design.optimize import optimize as run

    # the output checked before the run (the same checks write_result makes again at the end)
    from ..errors import InputError

    if out.exists() and not overwrite:
        raise InputError("exists; pass --overwrite to replace it", where=str(out))
    if count < 1:
        raise InputError(f"{count}: must be a whole number >= 1", where="--designs")
    if workers is not None and workers < 1:
        raise InputError(f"{workers}: must be a whole number >= 1", where="--workers")
    result = run(space, parsed, population=population, generations=generations, seed=seed)
    checks = None
    if fe if fe is not None else space.stiffness == "surrogate":
        checks = _fe_check(space, result, count, workers)
    written = write_result(result, out, count=count, overwrite=overwrite, checks=checks)
    table = result.table()
    rows = list(written["chosen"])
    shown = {"file": [chosen_file(k) for k in range(1, len(rows) + 1)]}
    for p in space.parameters:
        shown[p.column] = [table[p.column][i] for i in rows]
    for o in result.objectives:
        shown[o.column] = [table[o.column][i] for i in rows]
    click.echo(format_table(shown))
    click.echo(f"{result.message}; wrote {written['directory']}/ (front.csv: all {len(result)} designs)")
    if not result.feasible:
        warn(result.message)
    for name, problem in written["fem_problems"].items():
        warn(f"{name}: lssa fem cannot build its section ({problem})")
    if checks is not None:
        click.echo("FE check of the chosen designs (FK: FE against the FK(y) each was chosen with):")
        for c in checks:
            click.echo(f"  {c.name}: {c.verdict()}")
        if not all(c.within for c in checks):
            warn(written["notes"][0])
        else:
            click.echo(written["notes"][0])
    else:
        warn(written["notes"][0])


def _fe_check(space, result, count, workers):
    """The FE check of the designs write_result will choose (lssa.design.fe_check), with a progress bar."""
    from ..design.fe_check import fe_check
    from ..design.optimize import choose, chosen_file

    chosen = choose(result, count)
    names = [chosen_file(k) for k in range(1, len(chosen) + 1)]
    client = None
    if workers:
        from ..design.distributed import connect

        client = connect(workers=workers)
    try:
        with click.progressbar(length=len(chosen), label="FE check", file=sys.stderr) as bar:
            return fe_check(space, result.x[chosen], names, client=client, progress=lambda s: bar.update(1))
    finally:
        if client is not None:
            from ..design.distributed import close

            close(client)
