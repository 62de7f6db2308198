"""The FE section's findings: which FE points are results, and where the FE agrees with the analytical
model, by how much and the likely reason (the arithmetic, and the sentences that say it).

:func:`find` turns the solved cases (:class:`FemRun`) into :class:`FemFindings`: the per-point
trust masks, the stability and contact flags, the findings, the summary rows and the record for
``results.json``. A point is a result only where it is stable, does not pass through itself beyond
the contact's overlap and keeps every material point Drucker-stable (:func:`trusted`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ....units import convert
from ...blocks import SummaryRow
from ...context import Context
from ...fmt import number

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ....fem.comparison import FemComparison
    from ....fem.model import FemCurve
    from ....fem.section import SectionSettings

__all__ = [
    "FemRun",
    "FemFindings",
    "find",
    "trusted",
    "flag_columns",
    "static_data",
    "static_load",
    "ballooning",
]


@dataclass(frozen=True)
class FemRun:
    """The solved FE cases of one report and what they were solved with.

    Attributes
    ----------
    comparison : FemComparison
        The stiffness and extension cases beside the analytical model.
    blocked : FemCurve
        The blocked case to the reference pressure.
    ramp : FemCurve or None
        The blocked case on to the report's top pressure (``fem_full_ramp``), else None.
    bracket : (FemCurve, FemCurve) or None
        The blocked and extension cases with the material's Drucker-stable counterpart (the
        material bracket, :mod:`lssa.fem.bracket`), else None.
    cached : dict
        Case -> whether it was read from the FE cache.
    settings : SectionSettings
    material : (str, dict)
        The FE material's model and constants. [MPa]
    material_origin : str
    extension : ndarray
        The extensions of the extension and stiffness cases. [mm]
    pressure : float
        The reference pressure. [MPa]
    origin : str
        Where the reference pressure comes from.
    ramp_top : str
        The top pressure of the static-load tests, as the page writes it.
    sector : ((FemCurve, FemCurve), (FemCurve, FemCurve)) or None
        The discrete-tie study (``--fe-sector``): the 3D sector's (extension, stiffness) cases with
        the ties as a ring and as strips, else None.
    """

    comparison: "FemComparison"
    blocked: "FemCurve"
    ramp: "FemCurve | None"
    bracket: "tuple[FemCurve, FemCurve] | None"
    cached: dict[str, bool]
    settings: "SectionSettings"
    material: tuple[str, dict]
    material_origin: str
    extension: np.ndarray
    pressure: float
    origin: str
    ramp_top: str
    sector: "tuple[tuple[FemCurve, FemCurve], tuple[FemCurve, FemCurve]] | None" = None

    @property
    def longest(self) -> "FemCurve":
        """The longest blocked ramp: what the static-load tests, the blocked table and figure use."""
        return self.ramp if self.ramp is not None else self.blocked

    @property
    def kpa(self) -> str:
        """The reference pressure as the page writes it, in kPa."""
        return number(convert(self.pressure, "pressure", "kPa"))

    @property
    def ramp_name(self) -> str:
        return f"blocked to {self.ramp_top}"


@dataclass(frozen=True)
class FemFindings:
    """What the FE section found (:func:`find`); arrays at the extension case's extensions [mm], forces [N],
    areas [mm²]; ``ok``: FE points that are results (both cases), ``ok_stf``: of the stiffness case."""

    frame: "pd.DataFrame"
    y: np.ndarray
    f_fe: np.ndarray
    f_an: np.ndarray
    fk_fe: np.ndarray
    fk: np.ndarray
    area_fe: np.ndarray
    area_an: np.ndarray
    ok: np.ndarray
    ok_stf: np.ndarray
    y_st: np.ndarray
    fk_fe_st: np.ndarray
    fk_st: np.ndarray
    flags: tuple[str, ...]
    flags_kind: str
    lines: tuple[str, ...]
    record: dict[str, Any]
    summary: tuple[SummaryRow, ...]
    static: tuple[str, dict] | None

    @property
    def extended(self) -> bool:
        """Whether the extension case has points to draw against extension."""
        return self.y.size >= 2


def overlap(curve) -> float:
    """The penetration depth that is contact, not a crossing (the penalty's overlap), of a curve. [mm]"""
    return float(getattr(curve, "penetration_tolerance", 1e-9))


def trusted(curve) -> "np.ndarray":
    """Per point: True where the point is a result (stable, no penetration, Drucker-stable)."""
    frame = curve.to_frame()
    ok = np.ones(len(frame), dtype=bool)
    if "stable" in frame:
        ok &= frame["stable"].astype(bool).to_numpy()
    for column in frame.columns:
        if column.startswith("penetration"):
            ok &= ~(frame[column].to_numpy(dtype=float) > overlap(curve))
    if "Drucker-unstable points [-]" in frame:
        ok &= frame["Drucker-unstable points [-]"].to_numpy() == 0
    return ok


def flag_columns(curve) -> "dict[str, np.ndarray]":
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


def static_data(ctx: Context):
    """The static-load tests' points in one frame (pressure, load, force), or None without such tests."""
    import pandas as pd

    tests = ctx.of_kind("static_load")
    return (
        pd.concat([t.data[["pressure", "load", "force"]] for t in tests], ignore_index=True)
        if tests
        else None
    )


def static_load(ctx: Context, blocked):
    """The static-load tests predicted by the FE blocked ramp (model of §2.3, cap on the cell):
    a finding and its record, or None without such tests."""
    from ....fem.comparison import static_load_force as fe_static
    from ....model.static_load import static_load_force

    data = static_data(ctx)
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


def two_tests_at_rest(ctx: Context, blocked) -> tuple[str, dict] | None:
    """At y = 0, the pressure areas the prescribed-extension test and the no-load static test imply,
    beside the FE's at the same pressures (a finding and its record), or None where the data lack
    either point or the FE ramp does not reach both pressures.

    The area of a test point is (F + F_K(0)) / P with the design's F_K (Eq. 14 at y = 0)."""
    data = static_data(ctx)
    extension = ctx.of_kind("prescribed_extension")
    if data is None or not extension:
        return None
    rest = [t.data for t in extension]
    rest = [d[(d["extension"].abs() < 1e-9) & (d["pressure"] > 0)] for d in rest]
    rest = [d for d in rest if len(d)]
    unloaded = data[(data["load"].abs() < 1e-12) & (data["pressure"] > 0)]
    if not rest or unloaded.empty:
        return None
    p1, f1 = float(rest[0]["pressure"].iloc[0]), float(rest[0]["force"].iloc[0])
    top = unloaded.loc[unloaded["pressure"].idxmax()]
    p2, f2 = float(top["pressure"]), float(top["force"])
    good = trusted(blocked) & (blocked.pressure > 0)
    pf = blocked.pressure[good]
    if abs(p2 - p1) < 1e-9 or not pf.size or min(p1, p2) < pf.min() or max(p1, p2) > pf.max():
        return None
    fk0 = float(ctx.actuator.stiffness.force(0.0))
    measured = [(f + fk0) / p for f, p in ((f1, p1), (f2, p2))]
    fe = [float(np.interp(p, pf, blocked.force[good] / pf)) for p in (p1, p2)]
    k1, k2 = (number(convert(p, "pressure", "kPa")) for p in (p1, p2))
    change = measured[1] / measured[0] - 1
    fe_change = fe[1] / fe[0] - 1
    text = (
        f"At $y$ = 0 the tests imply pressure areas (F + $F_K$(0)) / P of {measured[0]:.0f} mm² (the "
        f"prescribed-extension test at {k1} kPa) and {measured[1]:.0f} mm² (the static test without load at "
        f"{k2} kPa): an area that {'falls' if change < 0 else 'rises'} by {abs(change) * 100:.0f} % with the "
        f"pressure. The FE's is {fe[0]:.0f} and {fe[1]:.0f} mm² there ({fe_change * 100:+.1f} %)"
    )
    if change < 0 <= fe_change:
        text += (
            ": an area that does not fall with the pressure cannot meet both tests, so where the FE meets "
            "one it misses the other."
        )
    else:
        text += "."
    record = {
        "measured areas [mm^2]": measured,
        "fe areas [mm^2]": fe,
        "pressures [kPa]": [p1 * 1000, p2 * 1000],
    }
    return text, record


def material_bracket(run: FemRun, pressure_kpa: str, identified: bool) -> tuple[str, dict] | None:
    """The FE forces with the design's material and with its Drucker-stable counterpart (a Yeoh
    fitted to the same uniaxial curve, :func:`lssa.fem.bracket.stable_counterpart`) on the same
    section, as a band: a finding and its record, or None without the bracket's run. `identified`:
    the design's wall was identified from its stiffness force (with its own material only)."""
    if run.bracket is None:
        return None
    blocked, extension = run.bracket

    def results(curve) -> dict[float, float]:  # y -> the force of the last trusted point there
        return {float(y): float(f) for y, f, ok in zip(curve.extension, curve.force, trusted(curve)) if ok}

    mine, other = results(run.comparison.extension), results(extension)
    ys = sorted(set(mine) & set(other))  # the same target extensions: equal floats
    if not ys:
        return None
    first = [mine[y] for y in ys]
    second = [other[y] for y in ys]
    width = [abs(a - b) for a, b in zip(first, second)]
    pairs = ", ".join(f"{number(y)} mm: {number(a)} / {number(b)} N" for y, a, b in zip(ys, first, second))
    ended = next((c for c in (blocked, extension) if not c.complete), None)
    text = (
        f"Material bracket at {pressure_kpa} kPa (uniaxial data cannot fix the multiaxial response; "
        f"the design's material against a Drucker-stable Yeoh fitted to its uniaxial curve, on the same "
        f"section): {pairs}; the band is {number(min(width))}–{number(max(width))} N wide."
        + (
            " The wall was identified with the design's material; at that wall the Yeoh's stiffness force is "
            "not the design's, so where the stiffness force dominates this band is the material's share alone, "
            "not a blind prediction with the Yeoh (the option --material-bracket of lssa fem identifies the Yeoh's "
            "own wall from the same stiffness force first)."
            if identified
            else ""
        )
        + (
            f" The Yeoh's run ended early ({ended.message}); the band is given where both are results."
            if ended is not None
            else ""
        )
    )
    record = {
        "extension [mm]": ys,
        "force, design material [N]": first,
        "force, stable Yeoh [N]": second,
        "band width [N]": width,
        "trusted": bool(trusted(blocked).all() and trusted(extension).all()),
        "wall [mm]": run.settings.wall_thickness,
        "wall identified for the stable Yeoh": False,
    }
    return text, record


def ballooning(blocked, actuator) -> str:
    """Why a blocked ramp ended early, where its last trusted point says: the walls balloon (the FE
    pressure area, F/P at y = 0, has grown well past the analytical one), or '' if it does not."""
    ok = trusted(blocked) & (blocked.pressure > 0)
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


def find(ctx: Context, run: FemRun) -> FemFindings:
    """The flags, the findings, the summary rows and the record of the FE section."""
    from ....fem.bracket import wall_was_identified

    a, g = ctx.actuator, ctx.actuator.geometry
    identified = wall_was_identified(a)  # the design's wall, from its stiffness force
    comparison, blocked, ramp, longest = run.comparison, run.blocked, run.ramp, run.longest
    settings, material, material_origin = run.settings, run.material, run.material_origin
    pressure, kpa, extension, cached, ramp_name = (
        run.pressure,
        run.kpa,
        run.extension,
        run.cached,
        run.ramp_name,
    )
    frame = comparison.to_frame()
    y = frame["extension [mm]"].to_numpy()
    f_fe = frame["fe_force [N]"].to_numpy()
    f_an = frame["analytical_force [N]"].to_numpy()
    fk_fe = frame["fe_stiffness_force [N]"].to_numpy()
    fk = frame["design_stiffness_force [N]"].to_numpy()
    area_fe = frame["fe_pressure_area [mm^2]"].to_numpy()
    area_an = frame["projected_area [mm^2]"].to_numpy()
    ok_ext = trusted(comparison.extension)
    ok_stf = trusted(comparison.stiffness)
    ok_ext = ok_ext[np.isin(comparison.extension.extension, y)]
    ok_stf = ok_stf[np.isin(comparison.stiffness.extension, y)]
    ok = ok_ext & ok_stf
    ok_blocked = trusted(blocked)

    # -- flags -------------------------------------------------------------------------------------
    flags = []
    cases = [
        ("stiffness", comparison.stiffness, trusted(comparison.stiffness)),
        ("extension", comparison.extension, ok_ext),
        ("blocked", blocked, ok_blocked),
    ]
    if ramp is not None:
        cases.append((ramp_name, ramp, trusted(ramp)))
    for name, curve, good in cases:
        if name == "extension" and not blocked.complete:  # its ramp is the blocked case's: said there
            flags.append("extension case not run: its pressure ramp (the blocked case) ends early")
        elif not curve.complete:
            flags.append(f"{name} case ends early: {curve.message}")
        columns = flag_columns(curve)
        bad = int((~trusted(curve)).sum())
        if bad:
            what = []
            if "stable" in columns:
                what.append(f"{int((~columns['stable']).sum())} unstable (negative tangent eigenvalue)")
            if "penetration [mm]" in columns:
                what.append(
                    f"{int((columns['penetration [mm]'] > overlap(curve)).sum())} with the section passing through itself"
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
    flags_kind = "warning" if len(flags) > 1 or not checks[0] else "plain"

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
        reason = ballooning(blocked, a)
        if reason:
            findings.append(reason)
    # the stiffness case over its own extensions (whether or not the extension case reached them)
    st = comparison.stiffness
    y_st, fk_fe_st, fk_st, ok_st = st.extension, -st.force, a.stiffness.force(st.extension), trusted(st)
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
            if identified and ratio.min() < 0.8 and ratio.max() > 1.2:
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
                    f"{rms['points']} extensions where the paper quotes a force and the FE point is unflagged; "
                    f"read as the load cell reads it, max(F, 0) (the cap only pushes on the cell, §2.3, so a "
                    f"negative force past the extension limit shows as 0): FE {number(rms['fe max(F,0) [N]'])} "
                    f"N RMS, Eq. 14 {number(rms['analytical max(F,0) [N]'])} N RMS."
                )
                record["fig5 rmse [N]"] = {
                    "fe": rms["fe [N]"],
                    "analytical": rms["analytical [N]"],
                    "fe max(F,0)": rms["fe max(F,0) [N]"],
                    "analytical max(F,0)": rms["analytical max(F,0) [N]"],
                    "points": rms["points"],
                }
                summary.append(("paper, Fig. 5 (§3.1): FE blind prediction RMSE", rms["fe [N]"], "N"))
                summary.append(
                    (
                        "paper, Fig. 5 (§3.1): FE blind prediction RMSE of max(F, 0)",
                        rms["fe max(F,0) [N]"],
                        "N",
                    )
                )
    elif y.size:
        findings.append(
            "No extension point of the FE is unflagged: the FE force curve is shown but not compared."
        )
    static = static_load(ctx, longest)
    if static is not None:
        findings.append(static[0])
        record["static load"] = static[1]
        if (
            ctx.paper and static[1].get("points") and not static[1]["points beyond the FE ramp"]
        ):  # all of Fig. 6 predicted
            summary.append(("paper, Fig. 6 (§3.2): FE blind prediction RMSE", static[1]["fe [N]"], "N"))
    for key, found in (
        ("material bracket", material_bracket(run, kpa, identified)),
        ("the two tests at rest", two_tests_at_rest(ctx, longest)),
    ):
        if found is not None:
            findings.append(found[0])
            record[key] = found[1]
    checked = "stable" in comparison.extension.to_frame()
    note = "" if checked else ", stability not checked"
    if findings:
        record["finding"] = f"Finite elements{note}: {findings[0]}"
    record["summary"] = summary
    return FemFindings(
        frame=frame,
        y=y,
        f_fe=f_fe,
        f_an=f_an,
        fk_fe=fk_fe,
        fk=fk,
        area_fe=area_fe,
        area_an=area_an,
        ok=ok,
        ok_stf=ok_stf,
        y_st=y_st,
        fk_fe_st=fk_fe_st,
        fk_st=fk_st,
        flags=tuple(flags),
        flags_kind=flags_kind,
        lines=tuple(findings),
        record=record,
        summary=tuple(SummaryRow(*row) for row in summary),
        static=static,
    )
