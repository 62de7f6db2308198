"""``lssa fem``: one load case of the finite-element model of a design; ``lssa fem-calibrate``:
identify section parameters of the FE model from a measured stiffness curve."""

from __future__ import annotations

import sys

import click
import numpy as np

from ._common import (
    case_option,
    extension_option,
    flush_notes,
    format_option,
    output_option,
    overwrite_option,
    plot_option,
    pressure_option,
    render,
)
from ._reader import stored_reader_options

#: --case: the FE load cases, named as the tests they model (lssa.io.experiments.KINDS) where there is one.
CASES = {"stiffness": "stiffness", "blocked": "blocked", "prescribed_extension": "extension"}


def _need_felupe():
    """One line naming the installed and the supported felupe where the FE cannot run (exit 2)."""
    from ..felupe_compat import check_felupe, felupe_untested
    from ._common import warn

    check_felupe()
    if (untested := felupe_untested()) is not None:
        warn(untested)


@click.command("fem")
@click.argument("design", metavar="DESIGN")
@case_option(
    list(CASES),
    default="stiffness",
    help="stiffness: prescribed extension at zero pressure (Fig. 4); blocked: pressure ramp with the cap held "
    "(Fig. 6, no load); prescribed_extension: prescribed extension at a pressure (Fig. 5).",
)
@pressure_option(
    "End pressure (blocked) or held pressure (prescribed_extension); bare numbers in kPa. Default 125 kPa.",
    multiple=False,
)
@extension_option(
    "Extensions: START:STOP:STEP or a,b,c, with a unit; bare numbers in mm. Default: the design's stroke "
    "in 8 steps. Not used by --case blocked."
)
@click.option(
    "--pressure-step",
    metavar="PRESSURE",
    help="A fixed step of the pressure ramp (blocked, prescribed_extension), e.g. '12.5 kPa'; bare numbers in kPa. "
    "Default: the adaptive ramp, the end pressure in 10 steps, solved again from rest in 2 and then 4 substeps a "
    "step (pressure and extension) where a point does not converge to a result.",
)
@click.option(
    "--follow",
    is_flag=True,
    help="Blocked case: where the pressure ramp stops at a limit point, go on under volume control (the chamber's "
    "volume prescribed, the pressure solved for) until the end pressure is reached again.",
)
@click.option(
    "--model",
    "fe_model",
    type=click.Choice(["axisymmetric", "sector"]),
    default="axisymmetric",
    show_default=True,
    help="axisymmetric: the section with its ties as rings and self-contact (lssa.fem.model). sector: EXPERIMENTAL "
    "3D sector over half a tie period, the [ties] (webs or springs) as discrete strips, no contact (a point where the section "
    "passes through itself is not trusted), no relaxation past snaps (lssa.fem.sector); far slower.",
)
@click.option(
    "--material-bracket",
    is_flag=True,
    help="Solve the case twice: with the design's material (the paper: Table 1's MR5) and with a Drucker-stable "
    "Yeoh fitted to its uniaxial curve at 0-100 % strain (lssa.fem.bracket); the table gives both forces and the "
    "band between them. Uniaxial data do not fix the walls' multiaxial response: the band is that uncertainty.",
)
@format_option
@output_option(
    "Write the curve to PATH (format from --format or the suffix); without it, a table on the terminal.",
    type=click.Path(dir_okay=False),
)
@plot_option
@overwrite_option
def fem(
    design,
    case,
    pressure,
    pressure_step,
    extension,
    follow,
    fe_model,
    material_bracket,
    fmt,
    output,
    plot,
    overwrite,
):
    """Solve one FE load case of DESIGN (a design file or a shipped name) with felupe.

    Every point carries its checks: `trusted` (a result: stable and not passing through
    itself), `stable` (the tangent on the free DOFs is positive definite), `min eigenvalue
    [N/mm]`, `penetration [mm]` (self-penetration of the deformed section) and `chamber volume
    [mm^3]`. A step that does not converge ends the table there,
    with a warning naming the step.

    \b
    Example:
      lssa fem paper --case stiffness -y 5:40:5mm -o out/fk.csv --plot out/fk.png
      lssa fem paper --case prescribed_extension -p 75kPa -y 10,20,30
      lssa fem paper --case blocked -p 200kPa --pressure-step 12.5kPa
    """
    from ..errors import InputError
    from ..io.design import load_actuator
    from ..io.files import check_figure_path, check_writable, save_figure, write_atomic
    from ._common import check_stroke, parse_range, parse_values

    if follow and fe_model == "sector":
        raise InputError(
            "volume control is the axisymmetric model's only (--model axisymmetric)", where="--follow"
        )
    if follow and case != "blocked":
        raise InputError(
            "volume control follows the pressure ramp of the blocked case only", where="--follow"
        )
    if material_bracket and (follow or fe_model == "sector"):
        raise InputError(
            "the material bracket solves the axisymmetric model's cases without --follow",
            where="--material-bracket",
        )
    actuator = load_actuator(design)
    solver_case = CASES[case]
    if pressure is None:
        pressure = "0 kPa" if case == "stiffness" else "125 kPa"
    elif case == "stiffness":
        raise InputError(
            "the stiffness case is solved at zero pressure; --pressure applies to blocked and prescribed_extension",
            where="--pressure",
        )
    (p,) = parse_values((pressure,), "pressure", "kPa", "--pressure")
    if pressure_step is not None:
        if case == "stiffness":
            raise InputError(
                "the stiffness case is solved at zero pressure; --pressure-step applies to blocked and prescribed_extension",
                where="--pressure-step",
            )
        (dp,) = parse_values((pressure_step,), "pressure", "kPa", "--pressure-step")
        if not 0 < dp <= p:
            raise InputError(
                f"{pressure_step}: the step must be positive and at most the end pressure",
                where="--pressure-step",
            )
    if case == "blocked":
        if extension is not None:
            raise InputError(
                "the blocked case holds the cap at y = 0; --extension applies to stiffness and prescribed_extension",
                where="--extension",
            )
        y = None
    elif extension is None:
        from ..fem.model import default_extension

        y = default_extension(actuator.geometry)
    else:
        y = np.array(parse_range(extension, "length", "mm", "--extension"))
        check_stroke(y, actuator)
    if output:
        check_writable(output, overwrite=overwrite)
    if plot:
        check_figure_path(plot, overwrite=overwrite)
    _need_felupe()
    from ..fem import solve_case
    from ..fem.model import PRESSURE_STEPS, fem_material
    from ..fem.section import build_section, section_settings
    from ..fem.ties import tie_settings

    settings = section_settings(actuator.fem, where=f"{design}: [fem]")
    tie_settings(actuator.ties, where=f"{design}: [ties]")
    fem_material(actuator)
    try:  # a bad section fails before the progress bar, naming the design's [fem] table
        build_section(actuator.geometry, settings)
    except InputError as exc:
        raise InputError(str(exc), where=f"{design}: [fem]") from None
    if fe_model == "sector" and settings.element_order != 1:
        raise InputError(
            f"element_order = {settings.element_order}: the sector model meshes linear hexahedra only",
            where=f"{design}: [fem]",
        )
    if fe_model == "sector":
        _sector_size_note(actuator, settings)
    g = actuator.geometry
    reach = g.inner_fold_reach
    if (
        reach > g.outer_wall_radius
    ):  # allowed where the gap between them is more than a wall (docs/fem.md), but say so
        click.echo(
            f"lssa: note: the walls nest: the internal wall's folds reach R3i + S cos θ0 = {reach:.4g} mm, past the "
            f"external wall at R2i = {g.outer_wall_radius:.4g} mm (watch the penetration column)",
            err=True,
        )
    flush_notes()
    ramp = PRESSURE_STEPS if pressure_step is None else int(np.ceil(p / dp - 1e-9))
    steps = {"stiffness": 0, "blocked": ramp + 1, "extension": ramp + 1}[solver_case] + (
        0 if y is None else len(y) + 1
    )
    if material_bracket:
        _bracket(
            actuator,
            design,
            case,
            solver_case,
            p,
            y,
            settings,
            pressure_step,
            ramp,
            steps,
            fmt,
            output,
            plot,
            overwrite,
        )
        return
    with click.progressbar(
        length=steps, label=f"FE {case} ({design})", file=sys.stderr, show_pos=True
    ) as bar:
        if fe_model == "sector":
            from ..fem.sector import solve_sector_case

            curve = solve_sector_case(
                actuator,
                solver_case,
                pressure=p,
                extension=y,
                settings=settings,
                progress=bar.update,
                pressure_steps=ramp,
            )
        else:
            curve = solve_case(
                actuator,
                solver_case,
                pressure=p,
                extension=y,
                settings=settings,
                progress=bar.update,
                follow=follow,
                pressure_steps=None if pressure_step is None else ramp,
            )
    frame = curve.to_frame()
    bad = int(np.count_nonzero(~curve.trusted))
    flagged = f"; {bad} of {len(frame)} points not results (column trusted)" if bad else ""
    header = f"lssa fem {case}{' (sector, experimental)' if fe_model == 'sector' else ''}: {curve.message}{flagged}; {curve.dofs} dofs, {curve.newton_iterations} Newton iterations"
    if fmt is None:  # a CSV file unless the suffix says JSON; a table on the terminal
        fmt = "json" if output and output.lower().endswith(".json") else "csv" if output else "table"
    if output:
        text = f"# {header}\n" + frame.to_csv(index=False) if fmt == "csv" else render(frame, fmt)
        write_atomic(output, text, overwrite=overwrite)
    else:
        sys.stdout.write(render(frame, fmt))
        sys.stdout.flush()
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        curve.plot(ax[0])
        curve.plot_shape(ax[1])
        save_figure(fig, plot, overwrite=overwrite, dpi=120)
    if not curve.complete:
        hint = ""
        on_ramp = not curve.pressure.size or curve.pressure[-1] < p * (
            1 - 1e-9
        )  # the pressure ramp stopped: its steps may be too long
        if solver_case != "stiffness" and on_ramp and (pressure_step is not None or fe_model == "sector"):
            hint = f" (smaller pressure steps may go further: --pressure-step, now {p / ramp * 1000:.4g} kPa)"
        elif solver_case != "stiffness" and on_ramp:
            from ..fem.model import REFINEMENTS

            finest = p / ramp / 2**REFINEMENTS * 1000
            hint = f" (the default ramp was tried down to {finest:.4g} kPa substeps; --pressure-step sets a fixed step)"
        click.echo(f"lssa: warning: {curve.message}{hint}", err=True)
    if bad:
        click.echo(
            f"lssa: warning: {bad} point(s) unstable or self-penetrating (columns trusted, stable, penetration [mm]): not results",
            err=True,
        )
    summary = f"{case}: {len(frame)} points, {curve.dofs} dofs, {curve.newton_iterations} Newton iterations (failed attempts included)"
    click.echo(f"{summary}; wrote {output}" if output else summary, err=True)


def _read_stiffness(path):
    """The stiffness test as lssa fit-stiffness reads it (lssa.fem.identify.read_stiffness_csv), by extension."""
    from ..fem.identify import read_stiffness_csv
    from ._reader import stored_reader_kwargs

    return read_stiffness_csv(path, **stored_reader_kwargs())


def _bracket(
    actuator,
    design,
    case,
    solver_case,
    p,
    y,
    settings,
    pressure_step,
    ramp,
    steps,
    fmt,
    output,
    plot,
    overwrite,
):
    """``lssa fem --material-bracket``: the case with both materials, the band between them."""
    from ..fem.bracket import material_bracket, wall_was_identified
    from ..io.files import save_figure, write_atomic

    if wall_was_identified(actuator):
        click.echo(
            f"lssa: {design}'s wall was identified from its stiffness force: identifying the stable Yeoh's from the "
            "same force first (FE stiffness runs, about a minute)",
            err=True,
        )
    with click.progressbar(
        length=2 * steps, label=f"FE {case} ({design}), material bracket", file=sys.stderr, show_pos=True
    ) as bar:
        bracket = material_bracket(
            actuator,
            solver_case,
            pressure=p,
            extension=y,
            settings=settings,
            progress=bar.update,
            pressure_steps=None if pressure_step is None else ramp,
        )
    frame = bracket.to_frame()
    stable = bracket.materials[1]
    constants = ", ".join(f"{k} = {v:.5g} MPa" for k, v in stable.parameters.items())
    header = f"lssa fem {case}, material bracket ({bracket.labels[1]}: {constants}; {bracket.note}): {bracket.message}"
    if fmt is None:
        fmt = "json" if output and output.lower().endswith(".json") else "csv" if output else "table"
    if output:
        text = f"# {header}\n" + frame.to_csv(index=False) if fmt == "csv" else render(frame, fmt)
        write_atomic(output, text, overwrite=overwrite)
    else:
        sys.stdout.write(render(frame, fmt))
        sys.stdout.flush()
    if plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6, 4))
        bracket.plot(ax)
        save_figure(fig, plot, overwrite=overwrite, dpi=120)
    click.echo(
        f"lssa: note: {bracket.labels[1]} ({constants}) fits the same uniaxial curve; uniaxial data cannot fix the "
        "walls' multiaxial response, so the band is part of the prediction's uncertainty",
        err=True,
    )
    click.echo(f"lssa: note: {bracket.note}", err=True)
    for label, curve in zip(bracket.labels, bracket.curves):
        if not curve.complete:
            click.echo(f"lssa: warning: {label}: {curve.message}", err=True)
    width = frame["band width [N]"].abs().max()
    summary = f"{case}, material bracket: {len(frame)} points, widest band {width:.4g} N"
    click.echo(f"{summary}; wrote {output}" if output else summary, err=True)


@click.command("fem-calibrate")
@stored_reader_options
@click.argument("design", metavar="DESIGN")
@click.argument("stiffness_csv", metavar="STIFFNESS.csv")
@click.option(
    "--free",
    default="wall_thickness",
    show_default=True,
    metavar="NAMES",
    help="Comma-separated section parameters to fit: fold_walls (profiled over whole numbers of the design's "
    "parity), fold_length, fold_angle, wall_thickness (the fold fillet follows it), fold_fillet, cap_thickness, "
    "base_thickness, tie_stiffness.",
)
@click.option(
    "--accept-unconverged",
    is_flag=True,
    help="Write the design file even from a fit that did not converge, ends on a bound or cannot identify its "
    "parameters (marked as such inside the file).",
)
@output_option(
    "Write the design with the fitted values (marked as identified), a TOML file.",
    type=click.Path(dir_okay=False),
)
@format_option
@overwrite_option
def fem_calibrate(design, stiffness_csv, free, accept_unconverged, output, fmt, overwrite):
    """Fit FE section parameters of DESIGN so that its stiffness case reproduces STIFFNESS.csv.

    STIFFNESS.csv is a stiffness test (Fig. 4), read as lssa fit-stiffness reads it: 'extension [mm]'
    and 'force [N]', or an instrument's export or a log as it is (docs/experiments.md). The
    table gives each fitted value with its standard error, its identifiability (lssa.identifiability)
    and the RMS residual; stderr the correlations and, with fold_walls free, the profile over n. A fit
    that is not identifiable (or not converged, or on a bound) writes no design file unless
    --accept-unconverged.

    \b
    Example:
      lssa fem-calibrate paper fk.csv --free fold_walls,wall_thickness -o out/fitted.toml
    """
    from ..errors import InputError
    from ..io.design import load_actuator
    from ..io.files import check_writable, write_atomic

    actuator = load_actuator(design)
    names = tuple(n.strip() for n in free.split(",") if n.strip())
    if output:
        check_writable(output, overwrite=overwrite)
    from ..fem.identify import FREE_PARAMETERS

    unknown = [n for n in names if n not in FREE_PARAMETERS]
    if unknown or not names:
        raise InputError(
            f"{unknown[0] if unknown else free!r}: not a section parameter (one of {', '.join(FREE_PARAMETERS)})",
            where="--free",
        )
    y, force = _read_stiffness(stiffness_csv)
    _need_felupe()
    from ..fem.identify import fem_calibrate as fit

    with click.progressbar(
        length=1000, label=f"FE identification ({', '.join(names)})", file=sys.stderr
    ) as bar:
        result = fit(actuator, y, force, free=names, progress=lambda: bar.update(1))
        bar.update(1000)
    refused = None
    if output:
        try:  # an unsuccessful fit writes no file unless accepted; its table is still shown
            text = result.design_toml(accept_unconverged=accept_unconverged)
        except InputError as exc:
            refused = exc
        else:
            write_atomic(output, text, overwrite=overwrite)
    flush_notes()
    sys.stdout.write(render(result.to_frame(), fmt or "table"))
    if len(names) > 1:
        click.echo("correlations:\n" + render(result.correlation_frame().round(4), "table"), err=True)
    if result.profile:
        click.echo("profile over fold_walls:\n" + render(result.profile_frame(), "table"), err=True)
    if not result.success:
        click.echo(f"lssa: warning: {result.message}", err=True)
    click.echo(
        f"RMS residual {result.rmse:.4g} N over {len(y)} points; {result.evaluations} FE runs, "
        f"{result.wall_time:.3g} s",
        err=True,
    )
    if refused is not None:
        raise refused
    if output:
        click.echo(f"wrote {output}", err=True)


#: Displacement DOFs of a sector above which `lssa fem --model sector` says it will be slow. [-]
SECTOR_LARGE = 60_000


def _sector_size_note(actuator, settings) -> None:
    """One line when the sector is large (the shipped paper section, 8 hexahedra round: 226,000 DOFs)."""
    from ..fem.sector import sector_mesh, study_settings

    dofs = 3 * len(sector_mesh(actuator, settings).points)
    if dofs > SECTOR_LARGE:
        coarse = study_settings(settings)
        hint = (
            f' (a coarser [fem], e.g. element_size = "{coarse.element_size:g} mm" and elements_through_wall = '
            f"{coarse.elements_through_wall}, as lssa report --fe-sector uses)"
            if coarse != settings
            else ""
        )
        click.echo(
            f"lssa: note: the sector has {dofs:,} displacement DOFs: each Newton step factorizes that many, which can "
            f"take minutes{hint}",
            err=True,
        )
