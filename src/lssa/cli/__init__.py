"""The ``lssa`` command line.

The group is thin and starts fast: each command lives in a module of this package that is
imported only when that command runs (``lssa --help`` imports neither the unit registry, scipy nor
pandas). Any :class:`lssa.InputError` becomes one line on stderr and exit code 2, with no traceback.
"""

from __future__ import annotations

import importlib
import os
import sys

import click

# name -> (module:function, one-line help). The help is here so that `lssa --help` imports nothing.
COMMANDS: dict[str, tuple[str, str]] = {
    "reproduce": (
        "lssa.cli.experiments:reproduce",
        "Re-run the paper's analysis from its embedded data (the main job).",
    ),
    "report": ("lssa.cli.experiments:report", "The same report for your design and test data."),
    "compare": (
        "lssa.cli.experiments:compare",
        "Compare a design's model with test data (RMSE, MAE, R², ...).",
    ),
    "calibrate": (
        "lssa.cli.experiments:calibrate",
        "Identify design parameters from test data, with standard errors.",
    ),
    "optimize": (
        "lssa.cli.optimize:optimize",
        "Optimise a design space (TOML spec) for one or more objectives: the Pareto front, design files.",
    ),
    "plot": ("lssa.cli.experiments:plot", "A quick figure of a design's model and test data."),
    "force": ("lssa.cli.core:force", "Net force and its components over pressure x extension (Eq. 14)."),
    "pressure": ("lssa.cli.core:pressure", "Pressure needed for a net force at an extension (Eq. 14 for P)."),
    "limits": ("lssa.cli.core:limits", "Blocked force, extension limit and stroke at each pressure."),
    "fit-stiffness": (
        "lssa.cli.core:fit_stiffness",
        "Fit the stiffness polynomial FK(y) to test data (Eq. 9).",
    ),
    "fem": (
        "lssa.cli.fem:fem",
        "Finite-element model of the sleeve (felupe): stiffness, blocked or prescribed_extension case.",
    ),
    "fem-calibrate": (
        "lssa.cli.fem:fem_calibrate",
        "Identify FE section parameters from a measured stiffness curve.",
    ),
    "fit-material": ("lssa.cli.materials:fit_material", "Fit hyperelastic models to tensile test data."),
    "extract": (
        "lssa.cli.extract:extract",
        "Test points from an actuator log: its steady plateaus, averaged.",
    ),
    "simulate": (
        "lssa.cli.dynamics:simulate",
        "The sleeve in time through a valve: pressure, extension, force, air use.",
    ),
    "explore": (
        "lssa.cli.explore:explore",
        "A local browser page over a design: sliders, the force curve and section live, a save button.",
    ),
    "fit-hysteresis": (
        "lssa.cli.dynamics:fit_hysteresis",
        "Fit a hysteresis model (Bouc-Wen, Prandtl-Ishlinskii, Prony) to cyclic data.",
    ),
    "sweep": (
        "lssa.cli.design:sweep",
        "Sweep a design space (TOML spec): each design's outputs, to Parquet.",
    ),
    "surrogate": (
        "lssa.cli.surrogate:surrogate",
        "Train a stiffness surrogate (a GP of FE samples of FK) over a design space.",
    ),
    "tolerance": (
        "lssa.cli.design:tolerance",
        "Printing scatter of a design: force-curve bands and Sobol sensitivity indices.",
    ),
}


class LazyGroup(click.Group):
    """A click group whose commands are imported on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name not in COMMANDS:
            return None
        target, _ = COMMANDS[name]
        module, attr = target.split(":")
        return getattr(importlib.import_module(module), attr)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, COMMANDS[name][1]) for name in self.list_commands(ctx)]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        """Click's main, with usage errors as one line ``lssa: error: ...`` and exit code 2."""
        try:
            code = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except BrokenPipeError:  # `lssa ... | head`: stop quietly, as other tools do
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - Python flushes stdout at exit
            sys.exit(1)
        except click.exceptions.Abort:
            if not standalone_mode:
                raise
            click.echo("lssa: aborted", err=True)
            sys.exit(1)
        except click.ClickException as exc:
            if not standalone_mode:
                raise
            path = exc.ctx.command_path.split()[1:] if getattr(exc, "ctx", None) is not None else []
            command = " ".join(["lssa", *path])
            hint = f" (see '{command} --help')" if isinstance(exc, click.UsageError) else ""
            click.echo(f"lssa: error: {' '.join(exc.format_message().split())}{hint}", err=True)
            sys.exit(2)
        if standalone_mode:
            sys.exit(code if isinstance(code, int) else 0)
        return code

    def invoke(self, ctx: click.Context):
        from ..errors import InputError
        from ._common import discard_notes, flush_notes

        try:
            result = super().invoke(ctx)
        except InputError as exc:
            discard_notes()  # the one error line alone: notes on input that was not used are noise
            click.echo(f"lssa: error: {exc}", err=True)
            ctx.exit(2)
        except (
            ModuleNotFoundError
        ) as exc:  # an optional extra that is not installed: one line, not a traceback
            extra = {"matplotlib": "report", "felupe": "fem", "tensortrax": "fem"}.get(
                (exc.name or "").split(".")[0]
            )
            discard_notes()
            if extra is None:
                raise
            click.echo(
                f"lssa: error: this needs {exc.name.split('.')[0]}: pip install 'lssa[{extra}]' (or `make demo`)",
                err=True,
            )
            ctx.exit(2)
        except BaseException:
            discard_notes()
            raise
        flush_notes()
        return result


def _print_versions(ctx: click.Context, param: click.Parameter, value: bool) -> None:
    """``lssa --version``: lssa's version, then Python's and each dependency's, one a line."""
    if not value or ctx.resilient_parsing:
        return
    from ..provenance import provenance  # read from the packages' metadata: nothing heavy is imported

    click.echo("\n".join(provenance().lines()))
    ctx.exit()


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option(
    "--version",
    is_flag=True,
    expose_value=False,
    is_eager=True,
    callback=_print_versions,
    help="Show the versions of lssa, Python and the packages it runs with, and exit.",
)
def cli() -> None:
    """Force analysis of soft pneumatic actuators (units: mm, N, MPa, s inside; any unit at the edges)."""


def main(argv: list[str] | None = None) -> None:
    """Entry point of the console script; exits with 0 on success, 2 on bad input."""
    import gc

    try:
        cli.main(args=argv, prog_name="lssa")
    finally:
        # the process ends here: the interpreter's last garbage collections would walk every object
        # the command left (0.3 s after `lssa reproduce`); frozen, they are freed without the walk
        gc.freeze()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
