"""``lssa optimize SPEC.toml``: constrained optimisation over a design space (:mod:`lssa.design.optimize`)."""

from __future__ import annotations

import importlib.util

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
def optimize(spec, objectives, output, overwrite, population, generations, seed, count) -> None:
    """Optimise the design space of SPEC (TOML, docs/design.md) for one or more objectives under its
    constraints; write the Pareto front and the chosen designs as design files (for lssa report
    and lssa fem).

    FK(y) is the base design's for every design with the spec's stiffness = "fixed", or each
    design's own from a trained surrogate with stiffness = "surrogate" (lssa surrogate); no chosen
    design is checked by the FE model here.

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
    from ..design.optimize import optimize as run
    from ..design.optimize import write_result

    # the output checked before the run (the same checks write_result makes again at the end)
    if out.exists() and not overwrite:
        from ..errors import InputError

        raise InputError("exists; pass --overwrite to replace it", where=str(out))
    if count < 1:
        from ..errors import InputError

        raise InputError(f"{count}: must be a whole number >= 1", where="--designs")
    result = run(space, parsed, population=population, generations=generations, seed=seed)
    written = write_result(result, out, count=count, overwrite=overwrite)
    table = result.table()
    rows = list(written["chosen"])
    shown = {"file": [f"designs/design-{k:02d}.toml" for k in range(1, len(rows) + 1)]}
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
    warn(result.notes[0])
