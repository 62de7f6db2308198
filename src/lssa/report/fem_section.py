"""The report's finite-element section: what the FE model assumes, what it agrees with, where it
disagrees, by how much and the likely reason, with its stability and contact flags in view.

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

import math
from typing import Any

import numpy as np

from ..units import convert
from .build import Bullets, Context, Note, ReportFigure, ReportTable, Section, fem_available, fem_unavailable
from .fmt import number
from .sections_names import MODEL_NAMES as _MODEL_NAMES

__all__ = ["fem_section", "prepare", "finish", "HOW_TO_GET_FEM"]

HOW_TO_GET_FEM = "pip install 'lssa[fem]' (or `make demo`, which installs it)"


def _material_of(actuator) -> tuple[tuple[str, dict], str]:
    """(model name, constants) the FE uses (:func:`lssa.fem.model.fem_material`), and where they come from."""
    from ..fem.model import fem_material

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
    # the blocked and the extension case share their pressure ramp: one job, two curves
    jobs = {"stiffness": ("stiffness", 0.0, extension), "pressure": ("pressure", pressure, extension)}
    top, _ = ctx.max_pressure
    if ctx.fem_full_ramp and top > pressure * (
        1 + 1e-9
    ):  # the blocked ramp on to the top pressure, in the same steps
        from ..fem.model import PRESSURE_STEPS

        jobs["ramp"] = ("ramp", top, np.array([pressure / PRESSURE_STEPS]))
    return extension, jobs


def prepare(ctx: Context) -> None:
    """Start the FE cases before the other sections are built, so that they overlap (build_report)."""
    if ctx.fem is False or not fem_available() or "fem_pending" in ctx.cache:
        return
    from ..fem.section import build_section, section_settings

    try:
        build_section(
            ctx.actuator.geometry,
            section_settings(ctx.actuator.fem, where=f"{ctx.actuator.name or 'design'}: [fem]"),
        )
        from ..fem.model import fem_material

        fem_material(ctx.actuator)
        _, jobs = _jobs(ctx)
    except Exception:  # noqa: BLE001 - the section itself reports a bad [fem] table or a section that cannot exist
        return
    from ..fem.runner import start_cases

    ctx.cache["fem_pending"] = start_cases(ctx.actuator, jobs, cache=ctx.fem_cache)


def finish(ctx: Context) -> None:
    """Stop FE workers a failed build left running (at once: their results are not wanted)."""
    pending = ctx.cache.pop("fem_pending", None)
    if pending is not None:
        pending.close(terminate=True)


def _overlap(curve) -> float:
    """The penetration depth that is contact, not a crossing (the penalty's overlap), of a curve. [mm]"""
    return float(getattr(curve, "penetration_tolerance", 1e-9))


def _flags(curve) -> "np.ndarray":
    """Per point: True where the point is a result (stable, no penetration, Drucker-stable)."""
    frame = curve.to_frame()
    ok = np.ones(len(frame), dtype=bool)
    if "stable" in frame:
        ok &= frame["stable"].astype(bool).to_numpy()
    for column in frame.columns:
        if column.startswith("penetration"):
            ok &= ~(frame[column].to_numpy(dtype=float) > _overlap(curve))
    if "Drucker-unstable points [-]" in frame:
        ok &= frame["Drucker-unstable points [-]"].to_numpy() == 0
    return ok


def _flag_columns(curve) -> "dict[str, np.ndarray]":
    frame = curve.to_frame()
    out = {}
    if "stable" in frame:
        out["stable"] = frame["stable"].astype(bool).to_numpy()
    for column in frame.columns:
        if column.startswith("min eigenvalue"):
            out["min eigenvalue [N/mm]"] = frame[column].to_numpy(dtype=float)
        if column.startswith("penetration"):
            out["penetration [mm]"] = frame[column].to_numpy(dtype=float)
    if "Drucker-unstable points [-]" in frame:
        out["Drucker-unstable points [-]"] = frame["Drucker-unstable points [-]"].to_numpy()
    return out


def _static_data(ctx: Context):
    """The static-load tests' points in one frame (pressure, load, force), or None without such tests."""
    import pandas as pd

    tests = ctx.of_kind("static_load")
    return (
        pd.concat([t.data[["pressure", "load", "force"]] for t in tests], ignore_index=True)
        if tests
        else None
    )


def _static_load(ctx: Context, blocked):
    """The static-load tests predicted by the FE blocked ramp (model of §2.3, cap on the cell):
    a finding and its record, or None without such tests."""
    from ..fem.comparison import static_load_force as fe_static
    from ..model.static_load import static_load_force

    data = _static_data(ctx)
    if data is None:
        return None
    tests = ctx.of_kind("static_load")
    p, w, measured = (data[c].to_numpy(dtype=float) for c in ("pressure", "load", "force"))
    fe = fe_static(blocked, p, w)
    analytical = static_load_force(p, w, ctx.actuator)
    inside = np.isfinite(fe) & np.isfinite(measured)
    top = number(convert(float(np.max(blocked.pressure)), "pressure", "kPa"))
    model = "the cell reads the blocked force less the weight, max(F − W, 0)"
    name = (
        f"Blind prediction of Fig. 6 (§3.2, static load; {model})"
        if ctx.paper
        else f"Prediction of the static-load test{'s' if len(tests) > 1 else ''} ({model})"
    )
    rec = {
        "points": int(inside.sum()),
        "points beyond the FE ramp": int((~inside).sum()),
        "model": "max(F_blocked(P) - W, 0), cap on the cell",
    }
    if not inside.any():
        return (
            f"{name}: no measured point lies within the FE's pressure ramp (to {top} kPa), so none is predicted.",
            rec,
        )
    rms_fe = float(np.sqrt(np.mean((fe[inside] - measured[inside]) ** 2)))
    rms_an = float(np.sqrt(np.mean((analytical[inside] - measured[inside]) ** 2)))
    rec |= {"fe [N]": rms_fe, "analytical [N]": rms_an}
    beyond = int((~inside).sum())
    return (
        f"{name}: FE {number(rms_fe)} N RMS, Eq. 14 "
        f"{number(rms_an)} N RMS, on the {int(inside.sum())} measured point{'s' if inside.sum() != 1 else ''} within the FE's "
        f"pressure ramp (to {top} kPa)"
        + (
            f"; {beyond} point{'s' if beyond != 1 else ''} at higher pressures {'are' if beyond != 1 else 'is'} beyond it and not predicted"
            if beyond
            else ""
        )
        + (
            f" (the option --fe-full-ramp takes the FE ramp on to {number(convert(ctx.max_pressure[0], 'pressure', 'kPa'))} kPa)."
            if beyond and not ctx.fem_full_ramp
            else "."
        ),
        rec,
    )


def _static_load_figure(ctx: Context, blocked):
    """Measured static-load forces against pressure, each load's FE prediction max(F_blocked - W, 0)
    over the FE ramp's trusted points and the analytical model's (a ReportFigure, or None)."""
    from ..fem.comparison import static_load_force as fe_static
    from ..model.static_load import static_load_force
    from ..units import STANDARD_GRAVITY
    from .figures import key_legend
    from .style import PALETTE, new_figure, style

    data = _static_data(ctx)
    if data is None or not blocked.force.size:
        return None
    loads = np.unique(data["load"].to_numpy(dtype=float))
    top = float(max(np.max(data["pressure"]), np.max(blocked.pressure)))
    p = np.linspace(0.0, top, 161)
    fig, (ax,) = new_figure(height=3.2, width=5.6)
    with style():
        for k, w in enumerate(loads):
            color = PALETTE[k % len(PALETTE)]
            d = data[data["load"] == w]
            ax.plot(
                convert(d["pressure"].to_numpy(dtype=float), "pressure", "kPa"),
                d["force"],
                "^",
                color=color,
                ms=5,
            )
            fe, an = (
                fe_static(blocked, p, np.full_like(p, w)),
                static_load_force(p, np.full_like(p, w), ctx.actuator),
            )
            ax.plot(convert(p, "pressure", "kPa"), fe, "-", color=color, lw=1.6)
            ax.plot(convert(p, "pressure", "kPa"), an, "--", color=color, lw=0.9)
            end = (
                fe[-1] if np.isfinite(fe[-1]) else an[-1]
            )  # the label at the FE curve's end, or the analytical one's
            ax.annotate(
                f"{number(w / STANDARD_GRAVITY)} kg",
                (convert(top, "pressure", "kPa"), float(end)),
                xytext=(3, 0),
                textcoords="offset points",
                fontsize=7,
                va="center",
                color=color,
            )
        ax.set_xlabel("pressure $P$ [kPa]")
        ax.set_ylabel("load-cell force [N]")
        key_legend(
            ax,
            [],
            [
                ("FE: max($F_{blocked}$ − W, 0)", {"ls": "-", "color": "0.3"}),
                ("Eq. 14, the same model", {"ls": "--", "color": "0.3"}),
                (
                    "measured" if not ctx.paper else "paper (Fig. 6)",
                    {"ls": "none", "marker": "^", "color": "0.3"},
                ),
            ],
            below=True,
        )
    fe_top = number(
        convert(
            float(np.max(blocked.pressure[_flags(blocked)])) if _flags(blocked).any() else 0.0,
            "pressure",
            "kPa",
        )
    )
    what = "Blind prediction of Fig. 6" if ctx.paper else "Prediction of the static-load tests"
    return ReportFigure(
        "fem_static_load",
        fig,
        title=f"{what} by the FE blocked ramp",
        caption=(
            f"{what}: the load cell's force against pressure for each hung load, measured (triangles), predicted by the FE blocked "
            f"force (solid, over its trusted points up to {fe_top} kPa, never extrapolated) and by Eq. 14 (dashed)."
        ),
    )


def _ballooning(blocked, actuator) -> str:
    """Why a blocked ramp ended early, where its last trusted point says: the walls balloon (the FE
    pressure area, F/P at y = 0, has grown well past the analytical one), or '' if it does not."""
    ok = _flags(blocked) & (blocked.pressure > 0)
    if not ok.any():
        return ""
    k = int(np.flatnonzero(ok)[-1])
    area, a0 = float(blocked.force[k] / blocked.pressure[k]), float(actuator.pressure_area(0.0))
    first = float(blocked.force[ok][0] / blocked.pressure[ok][0])
    if area < 1.2 * a0 or area < 1.1 * first:
        return ""
    kpa = number(convert(float(blocked.pressure[k]), "pressure", "kPa"))
    return (
        f"Likely reason: the walls balloon under pressure. At {kpa} kPa, the last trusted point, the FE pressure area "
        f"(F/P at y = 0) is {number(area)} mm², {number(100 * (area / a0 - 1))} % above Eqs 6–8's {number(a0)} mm² and "
        f"{number(100 * (area / first - 1))} % above its own at the first step; a section that keeps bulging has no "
        "equilibrium nearby. Tie-restraining layers at more fold levels (the design's [ties]) hold the walls together."
    )


def _skipped(ctx: Context, why: str) -> Section:
    text = f"Not run: {why} (felupe is the finite-element package). To add this section: {HOW_TO_GET_FEM}, then run the command again."
    ctx.notes.append(f"finite-element section skipped: {why}; {HOW_TO_GET_FEM}")
    ctx.results["fem"] = {"skipped": why, "how to get it": HOW_TO_GET_FEM}
    return Section("Finite-element model", [Note(text, "skipped")], anchor="fem")


def fem_section(ctx: Context) -> Section | None:
    """The FE section (None with ``fem=False``; a note saying how to get it when felupe is missing
    or of a version the FE does not support)."""
    if ctx.fem is False:
        return None
    why = fem_unavailable()
    if why is not None:
        if ctx.fem is None:
            return _skipped(ctx, why)
        from ..errors import InputError

        raise InputError(f"the finite-element section needs felupe ({why}): {HOW_TO_GET_FEM}")
    from ..felupe_compat import felupe_untested

    if (untested := felupe_untested()) is not None:
        ctx.notes.append(untested)
    import pandas as pd

    from ..fem.comparison import FemComparison
    from ..fem.model import CONTACT_OVERLAP, fem_material
    from ..fem.section import section_settings
    from .figures import key_legend
    from .style import PALETTE, mark_off_scale, new_figure, robust_limits, style

    a = ctx.actuator
    g = a.geometry
    pressure, origin = ctx.reference_pressure
    kpa = number(convert(pressure, "pressure", "kPa"))
    settings = section_settings(a.fem, where=f"{a.name or 'design'}: [fem]")
    from ..errors import InputError
    from ..fem.section import build_section

    try:  # a section that cannot exist (walls crossing, a fillet that does not fit), a material it cannot use: said, not solved
        build_section(g, settings)
        fem_material(a)
    except InputError as exc:
        ctx.notes.append(f"finite-element section not solved: {exc}")
        ctx.results["fem"] = {"skipped": str(exc)}
        return Section(
            "Finite-element model",
            [
                Note(
                    f"Not solved: the FE model cannot take this design ({exc}). The analytical sections above do "
                    "not need it; change the geometry, the [fem] table or the [material] (docs/fem.md) to add this section.",
                    "skipped",
                )
            ],
            anchor="fem",
        )
    material, material_origin = _material_of(a)
    extension, jobs = _jobs(ctx)
    from ..fem.runner import start_cases

    pending = ctx.cache.pop("fem_pending", None) or start_cases(a, jobs, cache=ctx.fem_cache)
    if pending.waiting():  # draw the figures of the sections built so far on the core the FE leaves idle
        from .build import prerender

        prerender([f for built in ctx.cache.get("built", ()) for f in built.figures])
    curves, cached = pending.results()
    curves["blocked"], curves["extension"] = curves.pop("pressure")
    cached["blocked"] = cached["extension"] = cached.pop("pressure")
    comparison = FemComparison(a, pressure, curves["stiffness"], curves["extension"], ctx.paper)
    blocked = curves["blocked"]
    ramp = curves.pop("ramp", None)  # the blocked ramp on to the top pressure (fem_full_ramp)
    ramp_top = f"{number(convert(ctx.max_pressure[0], 'pressure', 'kPa'))} kPa"
    ramp_name = f"blocked to {ramp_top}"
    if ramp is not None:
        cached[ramp_name] = cached.pop("ramp")
    longest = (
        ramp if ramp is not None else blocked
    )  # what the static-load tests, the blocked table and figure use

    section = Section("Finite-element model (felupe)", anchor="fem")
    section.add(
        "An axisymmetric finite-element model of the same sleeve (lssa.fem, with felupe) solves what the analytical "
        "model assumes away: walls that bend and stretch instead of hinged, inextensible segments, and a chamber "
        "that changes shape under pressure. It runs the three tests (stiffness, blocked force, force at prescribed extension) on the design's section."
    )
    section.add(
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
        section.add(
            Note(
                "Results of " + ", ".join(n for n, c in cached.items() if c) + " read from the FE cache "
                "(same design, mesh, material and lssa version); the option --no-cache solves afresh.",
                "info",
            )
        )

    frame = comparison.to_frame()
    y = frame["extension [mm]"].to_numpy()
    f_fe = frame["fe_force [N]"].to_numpy()
    f_an = frame["analytical_force [N]"].to_numpy()
    fk_fe = frame["fe_stiffness_force [N]"].to_numpy()
    fk = frame["design_stiffness_force [N]"].to_numpy()
    area_fe = frame["fe_pressure_area [mm^2]"].to_numpy()
    area_an = frame["projected_area [mm^2]"].to_numpy()
    ok_ext = _flags(comparison.extension)
    ok_stf = _flags(comparison.stiffness)
    ok_ext = ok_ext[np.isin(comparison.extension.extension, y)]
    ok_stf = ok_stf[np.isin(comparison.stiffness.extension, y)]
    ok = ok_ext & ok_stf
    ok_blocked = _flags(blocked)

    # -- flags -------------------------------------------------------------------------------------
    flags = []
    cases = [
        ("stiffness", comparison.stiffness, _flags(comparison.stiffness)),
        ("extension", comparison.extension, ok_ext),
        ("blocked", blocked, ok_blocked),
    ]
    if ramp is not None:
        cases.append((ramp_name, ramp, _flags(ramp)))
    for name, curve, good in cases:
        if name == "extension" and not blocked.complete:  # its ramp is the blocked case's: said there
            flags.append("extension case not run: its pressure ramp (the blocked case) ends early")
        elif not curve.complete:
            flags.append(f"{name} case ends early: {curve.message}")
        columns = _flag_columns(curve)
        bad = int((~_flags(curve)).sum())
        if bad:
            what = []
            if "stable" in columns:
                what.append(f"{int((~columns['stable']).sum())} unstable (negative tangent eigenvalue)")
            if "penetration [mm]" in columns:
                what.append(
                    f"{int((columns['penetration [mm]'] > _overlap(curve)).sum())} with the section passing through itself"
                )
            if "Drucker-unstable points [-]" in columns:
                what.append(
                    f"{int((columns['Drucker-unstable points [-]'] > 0).sum())} with material points outside the "
                    "Drucker-stable range"
                )
            flags.append(
                f"{name} case: {bad} of {len(curve.force)} points flagged ({'; '.join(what)}); they are drawn hollow "
                "and not quoted as results"
            )
    checks = [
        "stable" in comparison.extension.to_frame(),
        any(c.startswith("penetration") for c in comparison.extension.to_frame()),
    ]
    if not flags:
        flags.append(
            "every point converged"
            + (" and is stable" if checks[0] else "")
            + (
                (
                    " with no self-penetration beyond the contact's overlap"
                    if settings.contact_penalty > 0
                    else " with no self-penetration"
                )
                if checks[1]
                else ""
            )
            + ", with every material point inside the Drucker-stable range"
        )
    if not checks[0]:
        flags.append(
            "this version of lssa.fem does not check the stability of the equilibrium (the tangent's eigenvalues) "
            "nor self-contact: a converged point may still be on an unstable branch"
        )
    section.add(
        Bullets(
            flags, "Stability and contact flags:", "warning" if len(flags) > 1 or not checks[0] else "plain"
        )
    )

    # -- agreement ---------------------------------------------------------------------------------
    findings = []
    record: dict[str, Any] = {
        "pressure [kPa]": convert(pressure, "pressure", "kPa"),
        "material": {"model": material[0], "parameters [MPa]": material[1], "origin": material_origin},
        "extensions [mm]": extension.tolist(),
        "cached": cached,
    }
    summary = []
    fe_blocked = (
        float(blocked.force[-1])
        if blocked.force.size and blocked.complete and math.isclose(blocked.pressure[-1], pressure)
        else math.nan
    )
    an_blocked = float(a.blocked_force(pressure).force)
    if math.isfinite(fe_blocked) and ok_blocked[-1]:
        diff = (fe_blocked - an_blocked) / abs(an_blocked) * 100 if an_blocked else math.nan
        findings.append(
            f"Blocked force at {kpa} kPa: FE {number(fe_blocked)} N, analytical {number(an_blocked)} N "
            f"({'+' if diff >= 0 else '−'}{number(abs(diff))} %)."
        )
        checked = "stable" in blocked.to_frame()
        summary.append(
            (
                f"FE blocked force at {kpa} kPa" + ("" if checked else " (stability not checked)"),
                fe_blocked,
                "N",
            )
        )
        record["blocked force [N]"] = {"fe": fe_blocked, "analytical": an_blocked, "difference [%]": diff}
        area0 = fe_blocked / pressure  # (F(P) - F(0)) / P at y = 0, where the FE's own F(0) = -F_K(0) = 0
        a0 = float(a.pressure_area(0.0))
        findings.append(
            f"Pressure area at rest: FE {number(area0)} mm², Eqs 6–8 {number(a0)} mm² "
            f"({'+' if area0 >= a0 else '−'}{number(abs(area0 - a0) / a0 * 100)} %)."
        )
        cap = math.pi * (g.cap_outer_radius**2 - g.cap_inner_radius**2)
        annulus = math.pi * (g.outer_wall_radius**2 - g.inner_wall_radius**2)
        if abs(annulus - cap) > 0.05 * a0:
            findings.append(
                f"Likely reason for part of it: the analytical cap is the annulus $R_{{1i}}$–$R_{{1o}}$ "
                f"({number(cap)} mm²), while a chamber closed between the walls spans $R_{{3i}}$–$R_{{2i}}$ "
                f"({number(annulus)} mm²); docs/fem.md says where the FE section's cap meets the walls."
            )
    else:
        findings.append(
            f"The FE blocked force at {kpa} kPa is not quoted: "
            + (blocked.message if not blocked.complete else "the last point is flagged (see above)")
            + "."
        )
        reason = _ballooning(blocked, a)
        if reason:
            findings.append(reason)
    # the stiffness case over its own extensions (whether or not the extension case reached them)
    st = comparison.stiffness
    y_st, fk_fe_st, fk_st, ok_st = st.extension, -st.force, a.stiffness.force(st.extension), _flags(st)
    if ok_st.any():
        good = ok_st & (y_st > 0) & (np.abs(fk_st) > 1e-9)  # at rest both are ~0: no ratio
        ratio = fk_fe_st[good] / fk_st[good]
        if ratio.size:
            j = int(np.argmax(np.abs(np.log(np.abs(ratio) + 1e-12))))
            findings.append(
                f"Stiffness force: the FE $F_K$ is {number(ratio.min())}–{number(ratio.max())} × the design's "
                f"$F_K$ over {number(y_st[good].min())}–{number(y_st[good].max())} mm (worst at {number(y_st[good][j])} mm: "
                f"{number(fk_fe_st[good][j])} N against {number(fk_st[good][j])} N)."
            )
            reasons = []
            fitted = "wall_thickness" in dict(a.metadata.get("identified_from", {}) or {})
            if fitted and ratio.min() < 0.8 and ratio.max() > 1.2:
                reasons.append(
                    f"the FE $F_K$ has another shape than the design's: {'softer' if ratio[0] < 1 else 'stiffer'} at small "
                    f"extensions, {'stiffer' if ratio[-1] > 1 else 'softer'} near the stroke, so the wall thickness identified "
                    f"from it ({number(settings.wall_thickness)} mm) matches it on average and at neither end (no single "
                    "thickness does: bending walls of true fold length against hinged, inextensible segments)"
                )
            elif ratio[0] > 1.5 or ratio[0] < 0.67:
                reasons.append(
                    f"already at {number(y_st[good][0])} mm the FE walls are {'stiffer' if ratio[0] > 1 else 'softer'} than the "
                    f"sleeve the design's $F_K$ describes: the wall thickness ({number(settings.wall_thickness)} mm, "
                    "bending stiffness grows with its cube) or the material do not match that sleeve"
                    + (
                        " — and the FE uses Table 1's material, not one of this design"
                        if a.material is None
                        else ""
                    )
                )
            if ratio.size > 1 and ratio[-1] > 2 * max(ratio[0], 1e-9):
                reasons.append(
                    "the ratio rises steeply toward the stroke: there the FE walls straighten and then stretch, which "
                    "inextensible hinged segments cannot (the sooner, the shorter the FE walls' centre line against $n S$)"
                )
            if reasons:
                findings.append("Likely reason: " + "; ".join(reasons) + ".")
            record["stiffness force ratio FE/design"] = dict(zip(y_st[good].tolist(), ratio.tolist()))
    if ok.any() and y.size < 2:  # the extension case ends at y = 0: one point, no RMS
        findings.append(
            f"Force at {kpa} kPa, at $y$ = 0 only (the extension case got no further): FE {number(f_fe[0])} N, "
            f"Eq. 14 {number(f_an[0])} N."
        )
    elif ok.any():
        diff = f_fe[ok] - f_an[ok]
        j = int(np.argmax(np.abs(diff)))
        findings.append(
            f"Force at {kpa} kPa: FE and Eq. 14 differ by {number(float(np.sqrt(np.mean(diff**2))))} N RMS over "
            f"the unflagged extensions, most at {number(y[ok][j])} mm ({number(f_fe[ok][j])} N against "
            f"{number(f_an[ok][j])} N)."
        )
        record["force difference RMS [N]"] = float(np.sqrt(np.mean(diff**2)))
        if ctx.paper:  # the FE's section is identified from Fig. 4 at most: Fig. 5 is a blind prediction
            rms = comparison.rmse()
            if rms["points"]:
                findings.append(
                    f"Blind prediction of Fig. 5 (§3.1, {kpa} kPa; the FE is not fitted to it): FE "
                    f"{number(rms['fe [N]'])} N RMS, Eq. 14 {number(rms['analytical [N]'])} N RMS, on the "
                    f"{rms['points']} extensions where the paper quotes a force and the FE point is unflagged."
                )
                record["fig5 rmse [N]"] = {
                    "fe": rms["fe [N]"],
                    "analytical": rms["analytical [N]"],
                    "points": rms["points"],
                }
                summary.append(("paper, Fig. 5 (§3.1): FE blind prediction RMSE", rms["fe [N]"], "N"))
    elif y.size:
        findings.append(
            "No extension point of the FE is unflagged: the FE force curve is shown but not compared."
        )
    static = _static_load(ctx, longest)
    if static is not None:
        findings.append(static[0])
        record["static load"] = static[1]
        if (
            ctx.paper and static[1].get("points") and not static[1]["points beyond the FE ramp"]
        ):  # all of Fig. 6 predicted
            summary.append(("paper, Fig. 6 (§3.2): FE blind prediction RMSE", static[1]["fe [N]"], "N"))
    static_figure = (
        _static_load_figure(ctx, longest) if static is not None and static[1].get("points") else None
    )
    section.add(Bullets(findings, "Where the FE agrees with the analytical model, and where not:"))
    checked = "stable" in comparison.extension.to_frame()
    note = "" if checked else ", stability not checked"
    if findings:
        record["finding"] = f"Finite elements{note}: {findings[0]}"
    record["summary"] = summary
    ctx.results["fem"] = record  # the same dict: the points and tables below are added to it

    # -- tables --------------------------------------------------------------------------------------
    extended = y.size >= 2  # the extension case has points to draw against extension
    if not extended:
        why = comparison.extension.message if not comparison.extension.complete else "no extension given"
        why = why.replace("; the curve ends at the last converged point", "")
        section.add(
            Note(
                f"The FE forces against extension are not drawn: the extension case has no converged point "
                f"beyond $y$ = 0 ({why}).",
                "warning",
            )
        )
        if y_st.size > 1:
            section.add(
                ReportTable(
                    "FE and design stiffness force at 0 kPa over the stiffness case's extensions.",
                    pd.DataFrame(
                        {
                            "extension y [mm]": y_st,
                            "FE $F_K$ [N]": fk_fe_st,
                            "design $F_K$ [N]": fk_st,
                            **_flag_columns(st),
                        }
                    ),
                )
            )
    if extended:
        table = pd.DataFrame({"extension y [mm]": y, "FE F_y [N]": f_fe, "Eq. 14 F_y [N]": f_an})
        table.columns = ["extension y [mm]", "FE $F_y$ [N]", "Eq. 14 $F_y$ [N]"]
        if ctx.paper:
            table["paper $F_y$ [N]"] = frame["paper_force [N]"].to_numpy()
        table["FE $F_K$ [N]"] = fk_fe
        table["design $F_K$ [N]"] = fk
        table["FE area [mm²]"] = area_fe
        table["$A_1 + A_2 - A_3$ [mm²]"] = area_an
        for name, values in _flag_columns(comparison.extension).items():
            if len(values) == len(comparison.extension.extension):
                table[f"{name}"] = values[np.isin(comparison.extension.extension, y)]
        table["quoted"] = ok
        section.add(
            ReportTable(
                f"FE and analytical model: net force at {kpa} kPa, stiffness force at 0 kPa, and the pressure areas (FE: (F(P) − F(0))/P).",
                table,
                missing="no value quoted by the paper at this extension",
            )
        )
    top = number(convert(float(longest.pressure[-1]), "pressure", "kPa")) if longest.pressure.size else kpa
    btable = pd.DataFrame(
        {
            "pressure P [kPa]": convert(longest.pressure, "pressure", "kPa"),
            "FE blocked force [N]": longest.force,
            "Eq. 14 blocked force [N]": a.blocked_force(longest.pressure).force,
            **{k: v for k, v in _flag_columns(longest).items()},
            "Newton iterations": longest.iterations,
        }
    )
    section.add(ReportTable(f"Blocked force over the pressure ramp to {top} kPa.", btable))
    record["points"] = {
        "extension": frame.assign(quoted=ok).to_dict("list"),
        "blocked": blocked.to_frame().to_dict("list"),
        "stiffness": comparison.stiffness.to_frame().to_dict("list"),
    }
    if ramp is not None:
        record["points"]["blocked ramp"] = ramp.to_frame().to_dict("list")

    if extended:
        # -- figures -------------------------------------------------------------------------------------
        fig, (left, right) = new_figure(2, height=3.2)
        with style():
            for ax, fe, an, label in (
                (left, f_fe, f_an, "net force $F_y$ [N]"),
                (right, fk_fe, fk, "stiffness force $F_K$ [N]"),
            ):
                good = ok if ax is left else ok_stf
                ax.plot(y, an, "-", color=PALETTE[0])
                ax.plot(y, fe, "-", color=PALETTE[1], lw=1)
                ax.plot(y[good], fe[good], "o", color=PALETTE[1], mec="0.2", mew=0.4)
                ax.plot(y[~good], fe[~good], "o", mfc="none", color=PALETTE[1])
                lo, hi = robust_limits(
                    [an] + ([frame["paper_force [N]"].to_numpy()] if ctx.paper else []),
                    include=[0.0],
                    pad=0.0,
                )
                span = hi - lo
                # the analytical curve sets the scale; FE points beyond 1.5 times its span are clipped and marked
                fe_lo, fe_hi = np.nanmin(fe), np.nanmax(fe)
                ax.set_ylim(
                    max(lo - 0.75 * span, fe_lo - 0.08 * span), min(hi + 0.75 * span, fe_hi + 0.08 * span)
                )
                ax.set_ylim(min(ax.get_ylim()[0], lo - 0.08 * span), max(ax.get_ylim()[1], hi + 0.08 * span))
                mark_off_scale(ax, y, fe, color=PALETTE[1], unit="N")
                ax.set_xlabel("extension $y$ [mm]")
                ax.set_ylabel(label)
            if ctx.paper and frame["paper_force [N]"].notna().any():
                left.plot(y, frame["paper_force [N]"], "k^", ms=5)
            left.set_title(f"at {kpa} kPa")
            right.set_title("at 0 kPa")
            styles = [
                ("analytical (Eq. 14 / design $F_K$)", {"ls": "-", "color": PALETTE[0]}),
                ("FE", {"ls": "-", "marker": "o", "color": PALETTE[1], "mec": "0.2"}),
            ]
            if not (ok.all() and ok_stf.all()):
                styles.append(
                    (
                        "FE, flagged (not a result)",
                        {"ls": "none", "marker": "o", "mfc": "none", "color": PALETTE[1]},
                    )
                )
            if ctx.paper:
                styles.append(("paper (§3.1)", {"ls": "none", "marker": "^", "color": "k"}))
            key_legend(left, [], styles, below=True)
        section.add(
            ReportFigure(
                "fem_forces",
                fig,
                title="FE and analytical forces against extension",
                caption=f"FE against the analytical model: net force at {kpa} kPa (left) and stiffness force at 0 kPa "
                "(right) against extension; hollow points are flagged, off-scale points are marked at the edge.",
            )
        )
    fig, (ax,) = new_figure(height=3.0, width=5.0)
    ok_longest = _flags(longest)
    with style():
        ax.plot(
            convert(longest.pressure, "pressure", "kPa"),
            a.blocked_force(longest.pressure).force,
            "-",
            color=PALETTE[0],
            label="analytical (Eq. 14, $y$ = 0)",
        )
        ax.plot(
            convert(longest.pressure[ok_longest], "pressure", "kPa"),
            longest.force[ok_longest],
            "o-",
            color=PALETTE[1],
            mec="0.2",
            mew=0.4,
            label="FE",
        )
        if (~ok_longest).any():
            ax.plot(
                convert(longest.pressure[~ok_longest], "pressure", "kPa"),
                longest.force[~ok_longest],
                "o",
                mfc="none",
                color=PALETTE[1],
                label="FE, flagged (not a result)",
            )
        if ctx.paper:  # Fig. 6's blocked force without load (§3.2: about 160 N at 200 kPa)
            zero = [t.data[t.data["load"] == 0] for t in ctx.of_kind("static_load")]
            zero = [d for d in zero if len(d)]
            if zero:
                d = pd.concat(zero)
                ax.plot(
                    convert(d["pressure"].to_numpy(dtype=float), "pressure", "kPa"),
                    d["force"],
                    "k^",
                    ms=5,
                    label="paper (Fig. 6, no load)",
                )
        ax.set_xlabel("pressure $P$ [kPa]")
        ax.set_ylabel("blocked force [N]")
        ax.legend()
    section.add(
        ReportFigure(
            "fem_blocked",
            fig,
            title="FE and analytical blocked force",
            caption=f"Blocked force against pressure up to {top} kPa: FE and analytical model.",
        )
    )
    if static_figure is not None:
        section.add(static_figure)
    # the deformed section at the end of the blocked ramp and at the last extension (if it got beyond y = 0)
    shapes = [(longest, "blocked")] + (
        [(comparison.extension, "extension")] if (comparison.extension.extension > 0).any() else []
    )
    fig, axes = new_figure(len(shapes), height=3.6)
    with style():
        for ax, (curve, case) in zip(np.atleast_1d(axes), shapes):
            curve.section.plot(ax, facecolor="none", edgecolor="0.75", linewidth=0.3)
            curve.section.plot(
                ax, points=curve.deformed, facecolor=PALETTE[5], edgecolor="0.25", linewidth=0.2, alpha=0.8
            )
            ax.grid(False)
            at = (
                f"{number(convert(float(curve.pressure[-1]), 'pressure', 'kPa'))} kPa"
                if curve.force.size
                else "at rest"
            )
            title = f"blocked, {at}" if case == "blocked" else f"$y$ = {number(curve.extension[-1])} mm, {at}"
            if curve.force.size and not _flags(curve)[-1]:
                title += " (flagged: not a result)"
            ax.set_title(title)
    where = (
        "at the last converged point of the blocked case (left) and of the extension case (right)"
        if len(shapes) == 2
        else "at the last converged point of the blocked case"
    )
    section.add(
        ReportFigure(
            "fem_shape",
            fig,
            title="the FE section deformed",
            caption=f"The FE section undeformed (grey outline) and deformed (blue) {where}.",
        )
    )
    return section
