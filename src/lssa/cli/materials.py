"""``lssa fit-material``: fit hyperelastic models to tensile test data."""

from __future__ import annotations

import io

import click

from ..errors import InputError
from ._common import (
    emit_text,
    format_option,
    format_table,
    output_option,
    overwrite_option,
    render,
    resolve_format,
    to_json,
)
from ._reader import stored_reader_kwargs, stored_reader_options


def _strain_range(text: str | None):
    if text is None:
        return None
    parts = [p.strip() for p in text.split(":")]
    if len(parts) != 2 or not all(parts):
        raise InputError(
            f"{text!r}: expected LOW:HIGH engineering strain, e.g. 0:6.6 or 0:660%", where="--strain-range"
        )
    values = []
    for part in parts:
        try:
            values.append(float(part[:-1]) / 100.0 if part.endswith("%") else float(part))
        except ValueError:
            raise InputError(f"{part!r} is not a number", where="--strain-range") from None
    lo, hi = values
    if not lo < hi:
        raise InputError(f"{text!r}: LOW must be below HIGH", where="--strain-range")
    return lo, hi


def _rank_rows(comparison):
    from ..materials import LOADCASES

    fits = comparison.fits
    cases = [lc for lc in LOADCASES if any(lc in f.rms for f in fits.values())]
    rows = []
    for rank, name in enumerate(comparison.ranking(), 1):
        f = fits[name]
        status = "ok*" if f.status == "ok" and f.unstable_beyond_data else f.status
        rows.append(
            {
                "rank": str(rank),
                "model": name,
                "status": status,
                "objective": f"{f.objective:.5g}",
                **{f"rms {lc} [MPa]": f"{f.rms[lc]:.4g}" if lc in f.rms else "-" for lc in cases},
                "r2": f"{f.r2:.5f}",
                **{f"stable {lc}": f.stability.summary(lc) for lc in LOADCASES},
            }
        )
    return rows


def _table(results) -> str:
    """One ranking table for every file (a 'data' column when there are several), then each fit."""
    many = len(results) > 1
    rows = [
        ({"data": label} if many else {}) | row
        for label, comparison, _ in results
        for row in _rank_rows(comparison)
    ]
    head = list(dict.fromkeys(k for row in rows for k in row))
    out = io.StringIO()
    out.write(
        format_table({h: [row.get(h, "-") for row in rows] for h in head})
    )  # cells are text: left-aligned
    error = next(iter(results[0][1].fits.values())).error
    out.write(
        f"\nranked: converged, identifiable, not degenerate, Drucker-stable over the data, then by objective "
        f"({error} residuals); stable = Drucker-stable stretch ranges within 0.1-10; only status 'ok' is a "
        "trustworthy fit; ok* = ok on the data, Drucker-unstable beyond it (see the warnings); a parameter is NOT "
        "IDENTIFIABLE when its standard error exceeds 10 times its value and 10 times the initial shear modulus (1 for "
        "an exponent), is not finite, or it is correlated beyond 0.99 with another (docs/materials.md), and not "
        "significant when its standard error merely exceeds its value\n"
    )
    for label, comparison, export_text in results:
        fits = comparison.fits
        for name in comparison.ranking():
            f = fits[name]
            out.write(f"\n{label + ': ' if many else ''}{name}: {f.status}; {f.message}\n")
            for w in f.warnings:
                out.write(f"  warning: {w.split(': ', 1)[1]}\n")
            verdicts = f.identifiability.verdicts
            for k, v in f.parameters.items():
                unit = " MPa" if f.model_object.parameter_unit(k) == "MPa" else ""
                flag = {"not identifiable": "  NOT IDENTIFIABLE", "not significant": "  not significant"}.get(
                    verdicts[k], ""
                )
                out.write(f"  {k:<9} = {v: .8g}{unit}  (standard error {f.standard_errors[k]:.3g}){flag}\n")
            if name in export_text:
                out.write(export_text[name] + "\n")
    return out.getvalue()


def _long_rows(results) -> dict[str, list]:
    """One row per (file, model, parameter): the CSV form."""
    columns: dict[str, list] = {
        k: []
        for k in (
            "data",
            "rank",
            "model",
            "status",
            "converged",
            "r2",
            "parameter",
            "value",
            "standard error",
            "identifiability",
        )
    }
    for label, comparison, _ in results:
        for rank, name in enumerate(comparison.ranking(), 1):
            f = comparison.fits[name]
            verdicts = f.identifiability.verdicts
            for k, v in f.parameters.items():
                for key, value in zip(
                    columns,
                    (label, rank, name, f.status, f.converged, f.r2, k, v, f.standard_errors[k], verdicts[k]),
                ):
                    columns[key].append(value)
    return columns


@click.command("fit-material")
@stored_reader_options(log=False)
@click.argument("data", nargs=-1, required=True, type=click.Path(dir_okay=False), metavar="DATA.csv...")
@click.option(
    "--model",
    "models",
    multiple=True,
    default=("mooney_rivlin_5",),
    show_default=True,
    help="Model name (repeatable), or 'all'. polynomial_N, reduced_polynomial_N, ogden_N too.",
)
@click.option(
    "--case",
    "loadcase",
    default=None,
    metavar="CASE",
    help="Load case of a file without a loadcase column: uniaxial, equibiaxial or planar.",
)
@click.option(
    "--error",
    "error",
    type=click.Choice(["relative", "absolute"]),
    default="relative",
    show_default=True,
    help="Residuals divided by the measured stress, or not.",
)
@click.option(
    "--strain-range", default=None, help="Engineering strain range fitted, LOW:HIGH (e.g. 0:6.6 or 0:660%)."
)
@format_option
@output_option("Write the results to PATH (format from --format or the suffix) instead of the terminal.")
@click.option(
    "--export",
    "solver",
    type=click.Choice(["ansys", "abaqus", "felupe"]),
    default=None,
    help="Also write the constants for a solver (with the results, or to --export-file).",
)
@click.option(
    "--export-file",
    default=None,
    type=click.Path(dir_okay=False),
    metavar="PATH",
    help="Write the export here.",
)
@click.option(
    "--plot",
    "plot_file",
    default=None,
    type=click.Path(dir_okay=False),
    metavar="PATH",
    help="Figure of data and fits per load case (png, pdf, svg); dashed where unstable. One DATA file.",
)
@click.option(
    "--material-name",
    default=None,
    help="Material name in the export (Abaqus *MATERIAL, NAME=; ANSYS comment). Default: the data file's stem.",
)
@click.option(
    "--alpha-bound",
    type=float,
    default=None,
    help="Bound Ogden exponents to |alpha| <= this (default: unbounded least-squares optimum).",
)
@overwrite_option
def fit_material(
    data,
    models,
    loadcase,
    error,
    strain_range,
    fmt,
    output,
    solver,
    export_file,
    plot_file,
    material_name,
    alpha_bound,
    overwrite,
):
    """Fit hyperelastic models to tensile test DATA (CSV: stretch, nominal stress [, loadcase]).

    Or a tensile machine's export as it is (semicolons, decimal comma, a metadata block, a units
    row, several specimens: each fitted, and their mean), or an .xlsx (docs/materials.md).

    Units are in the column headers ('nominal stress [kPa]'); the constants are printed in MPa
    with standard errors, RMS per load case, R² and the Drucker-stable stretch ranges. Several
    files: each is fitted on its own, in one start and one table (a 'data' column).

    \b
    Example:
      lssa fit-material src/lssa/data/treloar1944.csv --model all --plot out/fits.png
      lssa fit-material examples/coupon.csv --case uniaxial --model mooney_rivlin_5 --export ansys
    """
    from ..io.files import check_writable, save_figure, write_atomic
    from ..io.tensile import read_tensile_data
    from ..materials import MODELS, Ogden, export, fit, get_model
    from ..materials.exporters import check_material_name, material_name_from_path
    from ..materials.fitting import ModelComparison

    many = len(data) > 1
    if many and plot_file:
        raise InputError(f"draws the fits of one DATA file, not {len(data)}", where="--plot")
    if many and material_name:
        raise InputError(
            f"names one material: give one DATA file, not {len(data)} (the default names each by its file)",
            where="--material-name",
        )
    if material_name is not None:
        material_name = check_material_name(material_name, "--material-name")
    if alpha_bound is not None and not (alpha_bound > 0 and alpha_bound < float("inf")):
        raise InputError(f"must be a positive number, got {alpha_bound:g}", where="--alpha-bound")

    rng = _strain_range(strain_range)
    names = []
    for m in models:
        names += [k for k in MODELS if k != "yeoh"] if m.strip().lower() == "all" else [get_model(m).name]
    names = list(dict.fromkeys(names))
    explicit = not any(m.strip().lower() == "all" for m in models)
    if solver and explicit:  # a model the solver lacks, asked for by name: say so before fitting
        for name in names:
            model = get_model(name)
            export(name, {k: 1.0 for k in model.parameter_names}, solver)
    if export_file and not solver:
        raise InputError("needs --export ansys|abaqus|felupe", where="--export-file")
    for path in (export_file, plot_file, output):
        if path:
            check_writable(path, overwrite=overwrite)
    if plot_file and not plot_file.lower().endswith((".png", ".pdf", ".svg")):
        raise InputError("the figure must be .png, .pdf or .svg", where=f"--plot {plot_file}")

    from ..io.reader import is_plain
    from ..io.tensile import ReadingNote, SpecimenDefaultsWarning, _mean_of, read_tensile_specimens
    from ._common import relayed

    options = stored_reader_kwargs()

    def fit_all(sets):
        out = {}
        for name in names:
            model = get_model(name)
            bounds = None
            if alpha_bound is not None and isinstance(model, Ogden):
                bounds = {f"alpha{p}": (-alpha_bound, alpha_bound) for p in range(1, model.n + 1)}
            out[name] = fit(name, sets, error=error, strain_range=rng, bounds=bounds)
        return out

    results = []  # (file, comparison, export text per model)
    specimens_of, each_of = {}, {}  # per file: the specimens read, and each specimen's fits (several only)
    for path in data:
        specimens = {}
        with relayed(SpecimenDefaultsWarning, ReadingNote):  # per file, lssa's own warnings only
            if options or not is_plain(path):
                specimens = read_tensile_specimens(path, loadcase, **options)
                datasets = (
                    next(iter(specimens.values())) if len(specimens) == 1 else _mean_of(path, specimens)
                )
            else:
                datasets = read_tensile_data(path, loadcase)
        comparison = ModelComparison(fit_all(datasets))
        specimens_of[path] = specimens
        if len(specimens) > 1:
            each_of[path] = {label: fit_all(sets) for label, sets in specimens.items()}
        export_text = {}
        if solver:
            stem = material_name or material_name_from_path(path)
            for name in comparison.ranking():
                f = comparison.fits[name]
                comment = {"ansys": "!", "abaqus": "**", "felupe": "#"}[solver]
                try:
                    kw = {} if solver == "felupe" else {"name": stem}
                    export_text[name] = export(name, f.parameters, solver, **kw)
                except InputError as exc:  # only with --model all: note it and go on
                    export_text[name] = f"{comment} {exc}"
                if not f.trustworthy:
                    export_text[name] = (
                        f"{comment} WARNING: the {name} fit is {f.status}, not a trustworthy fit\n"
                        + export_text[name]
                    )
        results.append((path, comparison, export_text))

    fmt = resolve_format(fmt, output)
    if fmt == "json":
        per_file = {}
        for path, comparison, export_text in results:
            result = {name: comparison.fits[name].to_dict() for name in comparison.ranking()}
            for name in result:  # an unidentifiable parameter's standard error: "NaN"/"inf", never null
                result[name]["standard errors"] = dict(comparison.fits[name].standard_errors)
            for name in result if path in each_of else ():
                result[name]["specimens"] = {
                    label: fits_[name].to_dict() for label, fits_ in each_of[path].items()
                }
            if solver and not export_file:
                for name, text in export_text.items():
                    result[name]["export"] = {solver: text}
            per_file[path] = result
        text = to_json(per_file if many else per_file[data[0]])
    elif fmt == "csv":
        text = render(_long_rows(results), "csv")
    else:
        text = _table([(p, c, {} if export_file else e) for p, c, e in results])
        for path, each in each_of.items():  # the fits of a file of several specimens are of their mean curve
            head = f"the mean curve of {len(each)} specimens ({', '.join(each)})"
            text = (
                f"{head}:\n" + text if not many else text + f"\n{path}: {head} is what the table fits\n"
            ) + _specimen_table(each)

    if plot_file:
        import matplotlib

        matplotlib.use("Agg")

        axes = results[0][1].plot_loadcases()
        if data[0] in each_of:
            _plot_specimens(axes, data[0], specimens_of[data[0]])
        fig = axes[0].figure
        fig.tight_layout()
        save_figure(
            fig, plot_file, overwrite=overwrite
        )  # bbox_inches="tight": the legend outside the axes is kept
        click.echo(f"wrote {plot_file}", err=True)
    if export_file:
        cards = [t for _, _, e in results for t in e.values()]
        write_atomic(export_file, "\n\n".join(cards) + "\n", overwrite=overwrite)
        click.echo(f"wrote {export_file}", err=True)
    emit_text(text, output, overwrite)
    for path, comparison, _ in results:
        for name in comparison.ranking():
            f = comparison.fits[name]
            for w in f.warnings:
                if "unstable beyond the data" in w and f.trustworthy and not solver:
                    continue  # shown in the table; on stderr only when a card is written
                click.echo(f"lssa: warning: {path + ': ' if many else ''}{w}", err=True)
            if solver and not f.trustworthy:
                click.echo(
                    f"lssa: warning: the {solver} export of {name} is of a fit that is {f.status}: "
                    "check it before use",
                    err=True,
                )


def _specimen_table(each: dict) -> str:
    """Each specimen's fit of each model: status, RMS and constants."""
    columns: dict[str, list[str]] = {"specimen": [], "model": [], "status": [], "rms": [], "constants": []}
    for label, fits in each.items():
        for name, f in fits.items():
            for key, value in zip(
                columns,
                (
                    label,
                    name,
                    f.status,
                    ", ".join(f"{lc} {v:.4g} MPa" for lc, v in f.rms.items()),
                    ", ".join(f"{k} = {v:.6g}" for k, v in f.parameters.items()),
                ),
            ):
                columns[key].append(value)
    return "\neach specimen:\n" + "".join(f"  {line}\n" for line in format_table(columns).splitlines())


def _plot_specimens(axes, data, specimens) -> None:
    """Each specimen as a thin line, and the mean ± one standard deviation shaded (the scatter)."""
    import pandas as pd

    from ..io.reader import TestData, mean_curve

    ax = axes[0]
    frames = []
    for k, (label, sets) in enumerate(specimens.items()):
        for d in sets:
            ax.plot(
                d.stretch,
                d.stress,
                lw=0.8,
                color="0.55",
                ls="--" if k % 2 else "-",
                label=label if str(label).lower().startswith("specimen") else f"specimen {label}",
            )
            frames.append(pd.DataFrame({"stretch": d.stretch, "nominal stress": d.stress, "specimen": label}))
    mean = mean_curve(TestData("tensile", pd.concat(frames, ignore_index=True), source=str(data)))
    ax.fill_between(
        mean["stretch"],
        mean["nominal stress"] - mean["std"],
        mean["nominal stress"] + mean["std"],
        color="0.8",
        alpha=0.6,
        lw=0,
        label="mean ± 1 std of the specimens",
    )
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
