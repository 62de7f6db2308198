"""The report's finite-element section: what the FE model assumes, what it agrees with, where it
disagrees, by how much and the likely reason, with its stability and contact flags in view.

This module is the builder; :mod:`.findings` (which points are results, the agreement, the
record), :mod:`.tables` and :mod:`.figures` make its parts.

It consumes :mod:`lssa.fem` through :func:`lssa.fem.model.solve_case` and
:class:`lssa.fem.comparison.FemComparison` (the three load cases: stiffness, blocked, extension),
at the report's reference pressure and at extensions from a quarter of the design's stroke to the
stroke. Whatever per-point flags a :class:`~lssa.fem.model.FemCurve` frame carries (``stable``,
``penetration [mm]``, ``Drucker-unstable points [-]``) are shown; a flagged point is drawn hollow and never
quoted as a result. The cases are solved by :mod:`lssa.fem.runner`: in parallel processes, and,
with a cache directory, kept on disk keyed by the design, the mesh, the material, the lssa version,
lssa.fem's source and the numerical packages' versions (``--no-cache`` solves afresh).
"""

from __future__ import annotations

import numpy as np

from ....units import convert
from ...blocks import Bullets, Note, Section, SectionResult
from ...context import Context
from ...fmt import number
from ..names import MODEL_NAMES as _MODEL_NAMES
from . import figures, sector, tables
from .findings import FemRun, find

__all__ = ["fem_section", "prepare", "finish", "fem_available", "fem_unavailable", "HOW_TO_GET_FEM"]

HOW_TO_GET_FEM = "pip install 'lssa[fem]' (or `make demo`, which installs it)"


def fem_available() -> bool:
    """Whether a felupe the FE supports (the ``fem`` extra) is installed, so that the report can add
    its FE section (:func:`lssa.felupe_compat.check_felupe`)."""
    return fem_unavailable() is None


def fem_unavailable() -> str | None:
    """Why the FE section cannot be run here (felupe missing, or a version the FE does not
    support), or None where it can."""
    from ....felupe_compat import felupe_problem

    return felupe_problem()


def _material_of(actuator) -> tuple[tuple[str, dict], str]:
    """(model name, constants) the FE uses (:func:`lssa.fem.model.fem_material`), and where they come from."""
    from ....fem.model import fem_material

    material = fem_material(actuator)
    origin = (
        "the design's [material]"
        if actuator.material is not None
        else "Table 1's five-parameter Mooney-Rivlin (TPU 85A of the paper): the design has no [material], so lssa.fem falls back to it"
    )
    return (material.model, dict(material.parameters)), origin


def _jobs(ctx: Context):
    g = ctx.actuator.geometry
    pressure, _ = ctx.reference_pressure
    # the stroke in four steps, within it whatever the rounding; where all four lie within 2 µm of the
    # 0.01 mm grid they are put on it (the paper's identified stroke, 40.001 mm, gives 10, 20, 30, 40 mm:
    # its Fig. 5 points)
    exact = np.linspace(0.0, g.stroke, 5)[1:]
    grid = np.round(exact, 2)
    on_grid = bool(np.all(grid <= g.stroke) and np.all(np.abs(grid - exact) <= 2e-3))  # all of them or none
    extension = grid if on_grid else np.floor(exact * 1e6) / 1e6
    # and every extension where a prescribed-extension test quotes a force (the paper's Fig. 5: 10, 20,
    # 30, 40 mm), so that the FE is compared there: with only quarters of the stroke (16.9, 33.8 mm
    # since the paper design's stroke is 67.55 mm) Fig. 5's "FE RMSE" was its y = 0 point alone. The
    # paper's FE starts before its data are read (paper_report): its Fig. 5 is read here for that.
    tests = ctx.of_kind("prescribed_extension")
    if not tests and ctx.paper:
        from ....io.paper import paper_experiments

        tests = [paper_experiments()["fig5"]]
    measured = [float(v) for e in tests for v in e.data["extension"]]
    extension = np.unique(np.concatenate([extension, [v for v in measured if 0.0 < v <= g.stroke]]))
    # the blocked and the extension case share their pressure ramp: one job, two curves
    jobs = {
        "stiffness": ("stiffness", 0.0, extension),
        "pressure": ("pressure", pressure, extension),
        # the material bracket (issue 25): the same ramp with the Drucker-stable counterpart
        "bracket": ("pressure, stable material", pressure, extension),
        **sector.jobs(ctx, pressure, extension),  # the discrete-tie study (--fe-sector)
    }
    top, _ = ctx.max_pressure
    if ctx.fem_full_ramp and top > pressure * (
        1 + 1e-9
    ):  # the blocked ramp on to the top pressure, in the same steps
        from ....fem.model import PRESSURE_STEPS

        jobs["ramp"] = ("ramp", top, np.array([pressure / PRESSURE_STEPS]))
    return extension, jobs


def prepare(ctx: Context) -> None:
    """Start the FE cases before the other sections are built, so that they overlap (build_report);
    they are kept in ``ctx.started`` for the FE section."""
    if ctx.fem is False or not fem_available() or ctx.started is not None:
        return
    from ....fem.model import fem_material
    from ....fem.runner import start_cases
    from ....fem.section import build_section, section_settings

    try:
        build_section(
            ctx.actuator.geometry,
            section_settings(ctx.actuator.fem, where=f"{ctx.actuator.name or 'design'}: [fem]"),
        )
        fem_material(ctx.actuator)
        _, jobs = _jobs(ctx)
    except Exception:  # noqa: BLE001 - the section itself reports a bad [fem] table or a section that cannot exist
        return
    ctx.started = start_cases(ctx.actuator, jobs, cache=ctx.fem_cache)


def finish(ctx: Context) -> None:
    """Stop FE workers a failed build left running (at once: their results are not wanted); after
    the FE section has its results this does nothing."""
    if ctx.started is not None:
        ctx.started.close(terminate=True)


def _skipped(why: str, notes: list[str]) -> SectionResult:
    text = f"Not run: {why} (felupe is the finite-element package). To add this section: {HOW_TO_GET_FEM}, then run the command again."
    return SectionResult(
        Section("Finite-element model", [Note(text, "skipped")], anchor="fem"),
        results={"fem": {"skipped": why, "how to get it": HOW_TO_GET_FEM}},
        notes=[*notes, f"finite-element section skipped: {why}; {HOW_TO_GET_FEM}"],
    )


def _ties_line(actuator) -> str:
    """What the tie-restraining layers of the FE model are, in one line."""
    from ....fem.ties import tie_levels, tie_settings

    ties = tie_settings(getattr(actuator, "ties", None), where="[ties]")
    levels = len(tie_levels(actuator.geometry.fold_walls, ties))
    if not ties.enabled or not levels:
        return "Ties: none (the design has no [ties] table, or levels = 'none'): the walls are joined only at the cap and the base."
    where = f"at {levels} fold level{'s' if levels != 1 else ''} ({ties.levels})"
    if ties.representation == "web":
        return (
            f"Ties: meshed webs, TPU rings {number(ties.thickness)} mm thick joining the walls {where}, of the walls' "
            "material; the pressure pushes their faces (the design's [ties] table)."
        )
    return (
        f"Ties: axial springs between the paired fold tips {where}, each level the ring of {ties.count} strips "
        f"{number(ties.thickness)} × {number(ties.width)} mm (the design's [ties] table)."
    )


def _solve(ctx: Context, settings) -> FemRun:
    """The FE cases: those :func:`prepare` started, or started now; waits for them."""
    from ....fem.comparison import FemComparison
    from ....fem.runner import start_cases
    from ...render import prerender

    a = ctx.actuator
    pressure, origin = ctx.reference_pressure
    material, material_origin = _material_of(a)
    extension, jobs = _jobs(ctx)
    pending = ctx.started or start_cases(a, jobs, cache=ctx.fem_cache)
    if pending.waiting():  # draw the figures of the sections built so far on the core the FE leaves idle
        prerender([f for done in ctx.done if done.section is not None for f in done.section.figures])
    curves, cached = pending.results()
    curves["blocked"], curves["extension"] = curves.pop("pressure")
    cached["blocked"] = cached["extension"] = cached.pop("pressure")
    bracket = curves.pop("bracket", None)
    if bracket is not None:
        cached["material bracket"] = cached.pop("bracket")
    study = None
    if all(name in curves for name in sector.JOBS):
        # each job: the sector's (blocked, extension, stiffness); the study takes the last two
        study = tuple(curves.pop(name)[1:] for name in sector.JOBS)
        for name in sector.JOBS:
            cached[f"the 3D sector ({name.removeprefix('sector, ')})"] = cached.pop(name)
    ramp = curves.pop("ramp", None)  # the blocked ramp on to the top pressure (fem_full_ramp)
    ramp_top = f"{number(convert(ctx.max_pressure[0], 'pressure', 'kPa'))} kPa"
    if ramp is not None:
        cached[f"blocked to {ramp_top}"] = cached.pop("ramp")
    return FemRun(
        comparison=FemComparison(a, pressure, curves["stiffness"], curves["extension"], ctx.paper),
        blocked=curves["blocked"],
        ramp=ramp,
        bracket=bracket,
        cached=cached,
        settings=settings,
        material=material,
        material_origin=material_origin,
        extension=extension,
        pressure=pressure,
        origin=origin,
        ramp_top=ramp_top,
        sector=study,
    )


def _assumptions(ctx: Context, run: FemRun) -> list:
    """The section's opening: what the FE model is, what it assumes, and whether results came from the cache."""
    from ....fem.model import CONTACT_OVERLAP

    a = ctx.actuator
    settings, material, material_origin, comparison = (
        run.settings,
        run.material,
        run.material_origin,
        run.comparison,
    )
    kpa, extension, origin, ramp, ramp_top, cached = (
        run.kpa,
        run.extension,
        run.origin,
        run.ramp,
        run.ramp_top,
        run.cached,
    )
    blocks: list = []
    blocks.append(
        "An axisymmetric finite-element model of the same sleeve (lssa.fem, with felupe) solves what the analytical "
        "model assumes away: walls that bend and stretch instead of hinged, inextensible segments, and a chamber "
        "that changes shape under pressure. It runs the three tests (stiffness, blocked force, force at prescribed extension) on the design's section."
    )
    blocks.append(
        Bullets(
            [
                f"Material: {_MODEL_NAMES.get(material[0], material[0])}, from {material_origin}; nearly incompressible "
                f"(bulk modulus {number(settings.bulk_ratio)} × the initial shear modulus).",
                f"Section: walls {number(settings.wall_thickness)} mm thick, cap {number(settings.cap_thickness)} mm, base "
                f"{number(settings.base_thickness)} mm, fold fillets {number(settings.fold_fillet)} mm "
                f"({'from the design file where it gives them, else lssa defaults' if a.fem else 'lssa defaults'}; the Design section lists each "
                "value and its origin).",
                f"Mesh: {settings.elements_through_wall} elements through the wall, {number(settings.element_size)} mm along it, "
                f"{comparison.extension.dofs} degrees of freedom.",
                _ties_line(a),
                "Loads: the base's outer face clamped; the cap's outer face held radially and moved axially; the pressure acts on "
                "the chamber faces and follows them as they deform.",
                (
                    f"Contact: the section's surfaces touch without friction where folds close (a penalty of "
                    f"{number(settings.contact_penalty)} μ0/t; overlaps up to {number(100 * CONTACT_OVERLAP)} % of the wall are contact, deeper "
                    "ones are flagged). Where a fold snaps shut the pressure ramp is relaxed to the next stable equilibrium, and an "
                    "unstable point is pushed along its falling mode to look for a stable one at the same load."
                    if settings.contact_penalty > 0
                    else "Contact: off (contact_penalty = 0): surfaces that meet pass through each other, and such points are flagged."
                ),
                f"Cases: stiffness (extension at 0 kPa), blocked (0 → {kpa} kPa at $y$ = 0) and extension (at {kpa} kPa, "
                f"$y$ = {', '.join(number(v) for v in extension)} mm); {kpa} kPa is {origin}"
                + (
                    f"; and the blocked ramp on in the same steps to {ramp_top}, the top of the tests' pressures, for the "
                    "static-load tests (--fe-full-ramp)."
                    if ramp is not None
                    else "."
                ),
            ],
            "What the FE model assumes:",
            "assumption",
        )
    )
    if any(cached.values()):
        blocks.append(
            Note(
                "Results of " + ", ".join(n for n, c in cached.items() if c) + " read from the FE cache "
                "(same design, mesh, material and lssa version); the option --no-cache solves afresh.",
                "info",
            )
        )
    return blocks


def fem_section(ctx: Context) -> SectionResult | None:
    """The FE section (None with ``fem=False``; a note saying how to get it when felupe is missing
    or of a version the FE does not support)."""
    if ctx.fem is False:
        return None
    from ....errors import InputError

    why = fem_unavailable()
    notes: list[str] = []
    if why is not None:
        if ctx.fem is None:
            return _skipped(why, notes)
        raise InputError(f"the finite-element section needs felupe ({why}): {HOW_TO_GET_FEM}")
    from ....felupe_compat import felupe_untested
    from ....fem.model import fem_material
    from ....fem.section import build_section, section_settings

    if (untested := felupe_untested()) is not None:
        notes.append(untested)
    a = ctx.actuator
    settings = section_settings(a.fem, where=f"{a.name or 'design'}: [fem]")
    try:  # a section that cannot exist (walls crossing, a fillet that does not fit), a material it cannot use: said, not solved
        build_section(a.geometry, settings)
        fem_material(a)
    except InputError as exc:
        return SectionResult(
            Section(
                "Finite-element model",
                [
                    Note(
                        f"Not solved: the FE model cannot take this design ({exc}). The analytical sections above do "
                        "not need it; change the geometry, the [fem] table or the [material] (docs/fem.md) to add this section.",
                        "skipped",
                    )
                ],
                anchor="fem",
            ),
            results={"fem": {"skipped": str(exc)}},
            notes=[*notes, f"finite-element section not solved: {exc}"],
        )
    run = _solve(ctx, settings)
    section = Section("Finite-element model (felupe)", anchor="fem")
    section.add(*_assumptions(ctx, run))
    found = find(ctx, run)
    section.add(Bullets(list(found.flags), "Stability and contact flags:", found.flags_kind))
    static_figure = (
        figures.static_load_figure(ctx, run.longest)
        if found.static is not None and found.static[1].get("points")
        else None
    )
    study_blocks, study_record, study_lines = sector.study(ctx, run, found)
    section.add(
        Bullets([*found.lines, *study_lines], "Where the FE agrees with the analytical model, and where not:")
    )
    section.add(*tables.tables(ctx, run, found))
    record = found.record | {"points": tables.points(run, found), "discrete ties": study_record}
    if found.extended:
        section.add(figures.forces_figure(ctx, run, found))
    section.add(figures.blocked_figure(ctx, run))
    if static_figure is not None:
        section.add(static_figure)
    section.add(figures.shape_figure(run))
    section.add(*study_blocks)
    return SectionResult(
        section,
        summary=found.summary,
        results={"fem": record},
        findings=[record["finding"]] if record.get("finding") else [],
        notes=notes,
    )
