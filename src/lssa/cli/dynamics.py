"""``lssa simulate`` and ``lssa fit-hysteresis``: the sleeve in time, and loops fitted to cyclic data."""

from __future__ import annotations

import math
import sys

import click
import numpy as np

from ..units import convert
from ._common import overwrite_option
from ._reader import stored_reader_options

#: Options of earlier releases, each a --set KEY=VALUE in disguise: hidden, deprecated, kept for one
#: release. (option names, metavar, scenario key)
_ALIASES = (
    (("--supply",), "P", "supply"),
    (("--valve",), "SPEC", "valve"),
    (("--exhaust-valve",), "SPEC", "exhaust_valve"),
    (("--valve-kind",), "KIND", "valve_kind"),
    (("--mass",), "M", "mass"),
    (("-L", "--load"), "F", "load"),
    (("--damping",), "C", "damping"),
    (("--dead-volume",), "V", "dead_volume"),
    (("--polytropic",), "N", "polytropic_index"),
    (("--leak",), "SPEC", "leakage"),
    (("--load-cell",), "Y[,K]", "load_cell"),
    (("--area",), "AREA", "area"),
    (("--hysteresis",), "FIT.toml", "hysteresis"),
    (("--command",), "CMD", "command"),
    (("--duration",), "T", "duration"),
    (("--rate",), "F", "output_rate"),
    (("--method",), "METHOD", "method"),
)


def _aliases(f):
    for names, metavar, key in reversed(_ALIASES):
        f = click.option(
            *names, f"alias_{key}", metavar=metavar, hidden=True, help=f"Deprecated: --set {key}=VALUE."
        )(f)
    return f


def _keys_epilog() -> str:
    """The scenario's keys for --help: name, default (with its unit), meaning; from the one table."""
    import textwrap

    from ..dynamics.scenario import KEYS

    width = max(len(k) for k in KEYS)
    defaults = {k: key.shown_default() for k, key in KEYS.items()}
    dwidth = max(len(d) for d in defaults.values())
    indent = " " * (2 + width + 2 + dwidth + 2)
    lines = ["\b", "Keys and defaults (a bare number is read in the default's unit, with a note):"]
    for k, key in KEYS.items():
        lines += textwrap.wrap(
            key.help,
            78,
            initial_indent=f"  {k:<{width}}  {defaults[k]:<{dwidth}}  ",
            subsequent_indent=indent,
        )
    return "\n".join(lines)


@click.command("simulate", epilog=_keys_epilog())
@click.argument("design", metavar="DESIGN")
@click.argument("scenario", metavar="[SCENARIO.toml]", required=False)
@click.option(
    "--set",
    "settings",
    multiple=True,
    metavar="KEY=VALUE",
    help="Set one key (below), over the scenario file and the design's [pneumatics] table; repeat for several.",
)
@click.option(
    "--linearize",
    "linear",
    is_flag=True,
    help="Add the linear model's poles about the final command's steady state to the summary.",
)
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "csv", "json"]),
    default="table",
    show_default=True,
    help="Format of the summary on stdout.",
)
@click.option(
    "-o",
    "--output",
    metavar="FILE.csv",
    help="Write the run as CSV (time [s], pressure [kPa], extension [mm], velocity [mm/s], force [N], mass flow [g/s], ...).",
)
@click.option(
    "--plot", metavar="FILE.png", help="A figure of pressure, extension, force and mass flow against time."
)
@overwrite_option
@_aliases
def simulate(design, scenario, settings, linear, fmt, output, plot, overwrite, **aliases):
    """Simulate DESIGN driven through a valve: pressure, extension, force and air use in time.

    DESIGN is a design file or a shipped design ('paper'). The run's settings are the keys below:
    from the design's [pneumatics] table, then SCENARIO.toml (a TOML file of keys), then --set, each
    over the one before.

    \b
    Example:
      lssa simulate paper examples/step-125kPa.toml -o run.csv --plot run.png
      lssa simulate paper examples/step-125kPa.toml --set supply=200kPa --set mass=1kg
    """
    import os
    import shlex

    from ..dynamics.quantities import UnitNote
    from ..dynamics.scenario import Layer, Scenario
    from ..io.design import load_actuator
    from ..io.files import check_figure_path, check_writable, save_figure, write_atomic
    from ._common import note, relayed

    if output:
        check_writable(output, overwrite=overwrite)
    if plot:
        check_figure_path(plot, overwrite=overwrite)
    actuator = load_actuator(design)
    given = [
        (key, aliases[f"alias_{key}"], names[-1])
        for names, _, key in _ALIASES
        if aliases[f"alias_{key}"] is not None
    ]
    for key, value, option in given:
        note(
            f"{option} is deprecated: write --set {shlex.quote(f'{key}={value}')} (or the key in a scenario file)"
        )
    with relayed(UnitNote):
        layers = []
        if actuator.pneumatics is not None:
            base = os.path.dirname(os.path.abspath(design)) if os.path.isfile(design) else None
            layers.append(Layer.from_table(actuator.pneumatics, f"{design}: [pneumatics]", base=base))
        if scenario is not None:
            layers.append(Layer.from_file(scenario))
        if given:
            layers.append(Layer.from_options(given))
        layers.append(Layer.from_settings(settings))
        run = Scenario.read(*layers)
        system = run.system(actuator)
    command, t_end = run.command, run.duration
    long_run = t_end > 2.0 or (command.period is not None and t_end / command.period > 20)
    if long_run:
        with click.progressbar(length=1000, label="simulating", file=sys.stderr) as bar:
            state = {"done": 0}

            def progress(fraction):
                n = int(fraction * 1000)
                bar.update(n - state["done"])
                state["done"] = n

            result = run.run(actuator, progress=progress)
    else:
        result = run.run(actuator)
    if not result.success:
        click.echo(
            f"lssa: error: simulation of {actuator.name!r} did not finish: {result.message}; nothing written",
            err=True,
        )
        sys.exit(1)

    summary = _summary(result, system, command)
    if linear:
        from ..dynamics import linearize
        from ..errors import InputError

        try:
            final = float(command(result.time[-1]))
            lin = linearize(system, opening=final)
            fz = lin.oscillatory()
            summary["poles [1/s]"] = [f"{p.real:.5g}{p.imag:+.5g}j" for p in lin.poles]
            summary["natural frequency [Hz]"] = fz[0]
            summary["damping ratio [-]"] = fz[1]
            summary["linear model stable"] = lin.stable
        except InputError as exc:
            summary["linear model"] = f"not available: {exc}"
    supply = f"supply {convert(run.supply, 'pressure', 'kPa'):g} kPa"
    if output:
        header = f"# lssa simulate {actuator.name}: {result.message}; {supply}; {run.valve}\n"
        write_atomic(
            output,
            header + result.to_frame().to_csv(index=False, float_format="%.8g", lineterminator="\n"),
            overwrite=overwrite,
        )
        click.echo(f"wrote {output}", err=True)
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        fig = result.plot_panels()
        fig.suptitle(f"{actuator.name}: {supply}\n{run.valve}", fontsize=9)
        save_figure(fig, plot, overwrite=overwrite)
        click.echo(f"wrote {plot}", err=True)
    _print_summary(summary, fmt)


def _text(value, floatfmt: str) -> str:
    """A value of the summary as text: floats to `floatfmt`, NaN and infinities spelt as in JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return floatfmt.format(value) if isinstance(value, float) else str(value)


def _print_summary(summary: dict, fmt: str) -> None:
    """The summary on stdout: a table, CSV or JSON (NaN and infinities spelt out, as everywhere)."""
    from ._common import to_json

    if fmt == "json":
        click.echo(to_json(summary), nl=False)
    elif fmt == "csv":
        import csv
        import io

        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(["quantity", "value"])
        for key, value in summary.items():
            writer.writerow([key, "; ".join(value) if isinstance(value, list) else _text(value, "{:.10g}")])
        click.echo(buffer.getvalue(), nl=False)
    else:
        width = max(len(k) for k in summary)
        for key, value in summary.items():
            text = ", ".join(value) if isinstance(value, list) else _text(value, "{:.4g}")
            click.echo(f"{key:<{width}}  {text}")


def _summary(result, system, command) -> dict:
    """The run's summary: the final state, the response measures its command has (a step's rise,
    settling and overshoot; a periodic command's last full cycle and air per cycle; none for a ramp,
    chirp or table, where they mean nothing), and the air and energy used."""
    from ..dynamics.inputs import PWM, Sine, Step

    out = {
        "status": result.message,
        "simulated time [s]": float(result.time[-1]),
        "final pressure [kPa]": float(convert(result.pressure[-1], "pressure", "kPa")),
        "final extension [mm]": float(result.extension[-1]),
        "final force [N]": float(result.force[-1]),
    }
    if isinstance(command, Step):
        ext = result.step_metrics("extension", command.time)
        prs = result.step_metrics("pressure", command.time)
        out |= {
            "pressure rise time 10-90% [s]": prs.rise_time,
            "extension rise time 10-90% [s]": ext.rise_time,
            "extension settling time 2% [s]": ext.settling_time,
            "extension overshoot [%]": ext.overshoot,
        }
    elif isinstance(command, (PWM, Sine)):
        period = command.period
        first = max(getattr(command, "start", 0.0), 0.0)
        if result.time[-1] - first >= period:
            # the last full period of the command's own phase, so that it is one whole cycle
            cycles = np.floor((result.time[-1] - first) / period)
            tail = result.time >= first + (cycles - 1) * period
            pressure = convert(result.pressure[tail], "pressure", "kPa")
            out |= {
                "last cycle's extension swing [mm]": float(np.ptp(result.extension[tail])),
                "last cycle's mean extension [mm]": float(np.mean(result.extension[tail])),
                "last cycle's pressure swing [kPa]": float(np.ptp(pressure)),
            }
        else:
            out["last cycle"] = "not reached: the run is shorter than one period"
    out |= {
        "air used (ANR) [l]": result.air_used,
        "supply energy (air power) [J]": result.supply_energy,
        "stop and contact events": len(result.events),
    }
    if isinstance(command, PWM):
        out["air per cycle (ANR) [l]"] = result.air_per_cycle(command.period)
    return out


@click.command("fit-hysteresis")
@stored_reader_options(log=False)
@click.argument("data", metavar="DATA.csv")
@click.option(
    "--model",
    type=click.Choice(["bouc_wen", "prandtl_ishlinskii", "prony"]),
    default="bouc_wen",
    show_default=True,
    help="The hysteresis model.",
)
@click.option(
    "--input",
    "input_name",
    type=click.Choice(["extension", "pressure"]),
    default="extension",
    show_default=True,
    help="The loop's input column.",
)
@click.option(
    "--output-column",
    "output_name",
    type=click.Choice(["force", "extension"]),
    default="force",
    show_default=True,
    help="The loop's output column.",
)
@click.option(
    "--skip-cycles",
    type=int,
    default=None,
    help="First cycles left out of the fit (Mullins softening); default 1 with 3 or more cycles.",
)
@click.option(
    "--thresholds",
    type=click.IntRange(1, 100),
    default=8,
    show_default=True,
    help="Play operators (Prandtl-Ishlinskii).",
)
@click.option("--terms", type=click.IntRange(1, 6), default=2, show_default=True, help="Prony terms.")
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["table", "csv", "json"]),
    default="table",
    show_default=True,
    help="Format of the summary on stdout.",
)
@click.option(
    "-o",
    "--output",
    metavar="FIT.toml",
    help="Write the fit (parameters, standard errors, loop energies) as TOML.",
)
@click.option("--plot", metavar="FILE.png", help="A figure of the loops, data and model.")
@overwrite_option
def fit_hysteresis(
    data, model, input_name, output_name, skip_cycles, thresholds, terms, fmt, output, plot, overwrite
):
    """Fit a hysteresis model to cyclic test data (loading and unloading, several cycles).

    DATA.csv has columns with units, e.g. 'time [s]', 'extension [mm]', 'force [N]' (or
    'pressure [kPa]'); the Prony model needs time.

    \b
    Example:
      lssa fit-hysteresis examples/cyclic.csv --model bouc_wen -o fit.toml --plot loops.png
    """
    from ..dynamics.hysteresis import fit_hysteresis as fit
    from ..errors import InputError
    from ..io.experiments import read_cyclic
    from ..io.files import check_figure_path, check_writable, save_figure, write_atomic
    from ..io.reader import ReadingNote
    from ._common import relayed
    from ._reader import stored_reader_kwargs

    if output:
        check_writable(output, overwrite=overwrite)
    if plot:
        check_figure_path(plot, overwrite=overwrite)
    if input_name == output_name:
        raise InputError(f"--input and --output-column are both {input_name!r}", where="--output-column")
    with relayed(ReadingNote):  # the one reader, as every command reads a test (its notes as warnings)
        frame = read_cyclic(data, (input_name, output_name), **stored_reader_kwargs()).data
    if model == "prony" and "time" not in frame:
        raise InputError("the Prony model needs a 'time [s]' column", where=data)
    try:
        result = fit(
            frame[input_name].to_numpy(),
            frame[output_name].to_numpy(),
            model=model,
            time=frame["time"].to_numpy() if "time" in frame else None,
            skip_cycles=skip_cycles,
            thresholds=thresholds,
            terms=terms,
        )
    except InputError as exc:
        raise InputError(str(exc), where=data) from None
    if not result.success:
        click.echo(
            f"lssa: error: the {model} fit did not converge: {result.message}; nothing written", err=True
        )
        sys.exit(1)
    if output:
        write_atomic(output, f"# lssa fit-hysteresis {data}\n" + result.toml(), overwrite=overwrite)
        click.echo(f"wrote {output}", err=True)
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        ax = result.plot()
        unit = {"extension": "mm", "force": "N", "pressure": "MPa"}
        ax.set_xlabel(f"{input_name} [{unit[input_name]}]")
        ax.set_ylabel(f"{output_name} [{unit[output_name]}]")
        save_figure(ax.figure, plot, overwrite=overwrite)
        click.echo(f"wrote {plot}", err=True)
    c = result.cycles
    summary = {
        "model": model,
        "status": result.message,
        "cycles": len(c.energy),
        "left out (first cycles)": c.skipped,
        "first-cycle softening [%]": c.softening,
        "RMS residual": result.rms,
        "R2": result.r2,
        "energy per cycle, data, fitted cycles [N*mm]": float(np.mean(c.energy[c.skipped :]))
        if len(c.energy) > c.skipped
        else math.nan,
        "energy per cycle, model [N*mm]": float(np.nanmean(c.model_energy))
        if np.any(np.isfinite(c.model_energy))
        else math.nan,
    }
    for key, value in result.parameters.items():
        se = result.standard_errors.get(key)
        if np.ndim(value):
            summary[key] = [f"{v:.5g} ± {s:.2g}" for v, s in zip(np.atleast_1d(value), np.atleast_1d(se))]
        else:
            summary[key] = f"{value:.6g} ± {se:.2g}"
    _print_summary(summary, fmt)
