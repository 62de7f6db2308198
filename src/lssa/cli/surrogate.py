"""``lssa surrogate SPEC.toml -o DIR``: FE samples over a design space -> a stiffness surrogate (docs/surrogate.md)."""

from __future__ import annotations

import sys
from dataclasses import replace
from pathlib import Path

import click

from ..errors import InputError
from ._common import output_option, overwrite_option, warn


@click.command("surrogate")
@click.argument("spec", type=click.Path(dir_okay=False))
@output_option(
    "The model's directory: model.json (the model file) and samples/ (one JSON a FE design, "
    "kept: a second run solves only what is missing). Default: SPEC's name with -surrogate.",
)
@overwrite_option
@click.option(
    "--samples", "samples", type=int, default=30, show_default=True, help="Training FE designs (Sobol)."
)
@click.option(
    "--held-out",
    "held_out",
    type=int,
    default=8,
    show_default=True,
    help="FE designs the model is not trained on (an independent Latin hypercube): its error is measured there.",
)
@click.option(
    "--scheduler",
    "scheduler",
    metavar="ADDRESS",
    default=None,
    help="Solve the FE designs as tasks on a running dask.distributed cluster (tcp://host:8786).",
)
@click.option(
    "--workers",
    "workers",
    type=int,
    default=None,
    help="Solve them on a local Dask cluster of N worker processes. Default: one after the other here.",
)
@click.option(
    "--adaptive",
    "adaptive",
    type=int,
    default=0,
    show_default=True,
    help="After the fixed sample, add N FE designs where the surrogate is least sure (its largest "
    "relative std), two at a time, refitting after each pair; the held-out error is measured again.",
)
def surrogate(spec, output, overwrite, samples, held_out, scheduler, workers, adaptive) -> None:
    """Train a stiffness surrogate over the design space of SPEC: the FE stiffness case of each
    sampled design (one design a task), a Gaussian process of FK at 0, 5, ..., 40 mm, its error
    on held-out FE designs, written to DIR/model.json (JSON: the GPs' hyperparameters and training
    data, refitted on load; no pickle).

    A finished FE design is never solved again (its result is kept by its hash in DIR/samples).

    \b
    Example:
      lssa surrogate examples/surrogate.toml -o out/surrogate --samples 30 --held-out 8 --workers 2
    """
    from ..design import surrogate as sur
    from ..design.spec import read_spec

    space = read_spec(spec)
    sur._sklearn()
    out = Path(output) if output else Path(Path(spec).stem + "-surrogate")
    model_path = out / "model.json"
    if out.exists() and not out.is_dir():
        raise InputError("exists and is not a directory", where=str(out))
    if model_path.exists() and not overwrite:
        raise InputError("exists; give --overwrite to replace it", where=str(model_path))
    if samples < 2:
        raise InputError(f"{samples}: at least 2 training designs", where="--samples")
    if held_out < 0:
        raise InputError(f"{held_out}: must be >= 0", where="--held-out")
    if adaptive < 0:
        raise InputError(f"{adaptive}: must be >= 0", where="--adaptive")
    if scheduler and workers:
        raise InputError("give --scheduler or --workers, not both")
    client = None
    if scheduler or workers:
        from ..design.distributed import close, connect

        client = connect(scheduler, workers)
    bar = click.progressbar(length=samples + held_out + adaptive, label="FE designs", file=sys.stderr)
    try:
        with bar:
            run = sur.train(
                space,
                out,
                samples=samples,
                held_out=held_out,
                client=client,
                progress=lambda s: bar.update(1),
            )
            before = run.model.held_out
            if adaptive:
                model, _ = sur.adapt(
                    space, run.model, out, add=adaptive, client=client, progress=lambda s: bar.update(1)
                )
                if run.test:
                    model = replace(model, held_out=sur.held_out_error(model, run.test))
                run = replace(run, model=model)
    finally:
        if client is not None:
            close(client)
    run.model.save(model_path, overwrite=True)
    if adaptive and before is not None:
        click.echo(f"before the {adaptive} adaptive FE designs: {before.message}")
    click.echo(
        run.message + (f"; {adaptive} adaptive FE designs added before it was measured" if adaptive else "")
    )
    click.echo(f"wrote {model_path}")
    if run.model.held_out is None:
        warn("no held-out FE designs: the surrogate's error is not measured (give --held-out N)")
    else:
        worst = max(max(run.model.held_out.max_percent), max(run.model.held_out.rms_percent))
        if worst > 5.0:
            warn(f"held-out error up to {worst:.1f} % of FK: above 5 %; more samples or a smaller space")
    left = run.model.metadata.get("left_out") or {}
    if left:
        warn(
            f"{len(left)} FE designs did not converge and were left out: "
            + "; ".join(sorted(set(left.values())))[:300]
        )
