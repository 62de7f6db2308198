"""FE against the analytical model (Eq. 14) and the paper's measurements.

The FE model's effective pressure area at an extension is what the pressure adds to the force,
per unit pressure: ``(F_FE(P, y) - F_FE(0, y)) / P``. The analytical model has two: the paper's
projected area ``A1 + A2 - A3`` (Eqs 6-8) and the virtual-work area ``dV/dy``
(:func:`lssa.model.force.virtual_work_area`). Their difference is what the analytical assumptions
(rigid, hinged, inextensible folds; no ballooning) miss.

Every FE point carries its checks (:class:`~lssa.fem.model.FemCurve`): a point that is unstable
or passes through itself is flagged in the frames (``stable``, ``trusted``) and drawn as a cross,
never quoted as a result (:func:`report_section` gives the flags with every table).

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator", §3.1 (Fig. 5) and §3.2 (Fig. 6).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..units import convert
from .model import MAX_CUTBACKS, FemCurve, solve_case, solve_pressure_cases
from .section import SectionSettings
from .ties import NO_TIES, TieSettings

__all__ = ["FemComparison", "TieEffect", "compare", "tie_effect", "report_section", "static_load_force"]


def _paper_fig5(pressure: float, extension: np.ndarray) -> np.ndarray:
    """§3.1 of [1] (Fig. 5) at the given extensions [mm], NaN where the paper quotes none. [N]"""
    from ..io.paper import paper_experiments

    data = paper_experiments()["fig5"].data
    ys, forces = data["extension"].to_numpy(dtype=float), data["force"].to_numpy(dtype=float)
    on_paper = np.isclose(pressure, data["pressure"].iloc[0])
    out = np.full(np.shape(extension), np.nan)
    if on_paper:
        # the paper's extensions are read off to 0.01 mm: a grid from the identified stroke
        # (40.001 mm) lands within that of them
        for k, v in enumerate(np.asarray(extension, dtype=float)):
            near = np.flatnonzero(np.abs(ys - v) <= 0.01)
            if near.size:
                out[k] = forces[near[0]]
    return out


def static_load_force(blocked: FemCurve, pressure: ArrayLike, load: ArrayLike) -> np.ndarray:
    """The FE's static-load test (§2.3, Fig. 6): what the load cell reads under a hung weight.

    The model of :mod:`lssa.model.static_load` with the cap on the cell (contact extension 0),
    its blocked force from the FE instead of Eq. 14: ``F_cell = max(F_blocked(P) - W, 0)``, with
    ``F_blocked`` interpolated linearly between the FE's trusted points of the pressure ramp.

    Parameters
    ----------
    blocked : FemCurve
        The FE blocked case (a pressure ramp at y = 0).
    pressure : array_like
        [MPa]
    load : array_like
        W = m g of the hung mass, broadcast against `pressure`. [N]

    Returns
    -------
    numpy.ndarray
        [N]; NaN outside the trusted part of the ramp (never extrapolated).
    """
    p, w = np.broadcast_arrays(np.asarray(pressure, dtype=float), np.asarray(load, dtype=float))
    ok = np.asarray(blocked.trusted, dtype=bool)
    # the ramp's trusted points up to its first untrusted one: no interpolation across a flag
    n = int(np.argmin(ok)) if not ok.all() else ok.size
    bp, bf = np.asarray(blocked.pressure, dtype=float)[:n], np.asarray(blocked.force, dtype=float)[:n]
    out = np.full(p.shape, np.nan)
    if n < 2:
        return out
    inside = (p >= bp[0]) & (p <= bp[-1])
    out[inside] = np.maximum(np.interp(p[inside], bp, bf) - w[inside], 0.0)
    return out


def _flags(curve: FemCurve, y: np.ndarray) -> dict:
    at = np.isin(curve.extension, y)
    return {
        "stable": curve.stable[at],
        "trusted": curve.trusted[at],
        "penetration [mm]": curve.penetration[at],
    }


@dataclass(frozen=True)
class FemComparison:
    """FE stiffness and extension curves at one pressure, with the analytical model beside them.

    Attributes
    ----------
    actuator : Actuator
    pressure : float
        P. [MPa]
    stiffness, extension : FemCurve
        The FE curves at zero pressure and at P.
    paper : bool
        The actuator is the paper's: show §3.1's forces beside (NaN otherwise).
    blocked : FemCurve or None
        The pressure ramp at y = 0 of the same run as ``extension``.
    """

    actuator: object
    pressure: float
    stiffness: FemCurve
    extension: FemCurve
    paper: bool = False
    blocked: FemCurve | None = None

    def to_frame(self):
        """One row per extension where both FE curves converged; units in the column names.

        ``trusted`` is False where either FE point is unstable or self-penetrating: the FE
        columns of such a row are not a result.
        """
        import pandas as pd

        y = np.intersect1d(self.stiffness.extension, self.extension.extension)
        fk = -self.stiffness.force[np.isin(self.stiffness.extension, y)]
        f = self.extension.force[np.isin(self.extension.extension, y)]
        a = self.actuator
        analytical = a.force(self.pressure, y).force
        paper = _paper_fig5(self.pressure, y) if self.paper else np.full(y.shape, np.nan)
        s, e = _flags(self.stiffness, y), _flags(self.extension, y)
        return pd.DataFrame(
            {
                "extension [mm]": y,
                "fe_force [N]": f,
                "analytical_force [N]": analytical,
                "paper_force [N]": paper,
                "fe_stiffness_force [N]": fk,
                "design_stiffness_force [N]": a.stiffness.force(y),
                "fe_pressure_area [mm^2]": (f + fk) / self.pressure,
                "projected_area [mm^2]": a.pressure_area(y),
                "virtual_work_area [mm^2]": a.virtual_work_area(y),
                "stable": s["stable"] & e["stable"],
                "penetration [mm]": np.maximum(s["penetration [mm]"], e["penetration [mm]"]),
                "trusted": s["trusted"] & e["trusted"],
            }
        )

    def rmse(self) -> dict:
        """RMS differences from the paper's forces (§3.1), on the extensions where the FE is trusted.

        The FE is not fitted to these forces (its section is identified from Fig. 4 at most):
        this is its blind prediction, beside the analytical model's on the same points. Two
        numbers each, side by side: the signed force as the model gives it, and ``max(F, 0)``,
        what a load cell that the cap only pushes on reads (§2.3: the cap bears on the cell, which
        registers no tension; past the extension limit the model's negative force would be a
        pull the test cannot show, the paper's ≈ 0 N at 40 mm).

        Returns
        -------
        dict
            ``{"points": n, "fe [N]": ..., "fe max(F,0) [N]": ..., "analytical [N]": ...,
            "analytical max(F,0) [N]": ...}``; NaN where no point is common.
        """
        frame = self.to_frame()
        ok = frame["trusted"].to_numpy() & frame["paper_force [N]"].notna().to_numpy()
        paper = frame["paper_force [N]"].to_numpy()[ok]

        def rms(column, clip=False):
            f = frame[column].to_numpy()[ok]
            d = (np.maximum(f, 0.0) if clip else f) - paper
            return float(np.sqrt(np.mean(d**2))) if d.size else float("nan")

        return {
            "points": int(ok.sum()),
            "fe [N]": rms("fe_force [N]"),
            "fe max(F,0) [N]": rms("fe_force [N]", clip=True),
            "analytical [N]": rms("analytical_force [N]"),
            "analytical max(F,0) [N]": rms("analytical_force [N]", clip=True),
        }

    def plot(self, ax=None):
        """Two panels: forces (FE, Eq. 14, paper) and pressure areas. Returns the two axes.

        Untrusted FE points (unstable or self-penetrating) are red crosses, not part of the line.
        """
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(1, 2, figsize=(10, 4))
        frame = self.to_frame()
        y = frame["extension [mm]"]
        ok = frame["trusted"].to_numpy()
        fe = frame["fe_force [N]"].where(ok)
        ax[0].plot(y, fe, "o-", label="FE")
        if (~ok).any():
            ax[0].plot(
                y[~ok], frame["fe_force [N]"][~ok], "x", color="tab:red", label="FE: unstable or penetrating"
            )
        ax[0].plot(y, frame["analytical_force [N]"], "s--", label="analytical (Eq. 14)")
        if frame["paper_force [N]"].notna().any():
            ax[0].plot(y, frame["paper_force [N]"], "k^", label="paper (§3.1)")
        ax[0].set(
            xlabel="extension y [mm]",
            ylabel="net force $F_y$ [N]",
            title=f"{convert(self.pressure, 'pressure', 'kPa'):g} kPa",
        )
        ax[0].legend()
        ax[1].plot(y, frame["fe_pressure_area [mm^2]"].where(ok), "o-", label="FE: (F(P) - F(0)) / P")
        ax[1].plot(y, frame["projected_area [mm^2]"], "s--", label="$A_1 + A_2 - A_3$")
        ax[1].plot(y, frame["virtual_work_area [mm^2]"], "d:", label="dV/dy")
        ax[1].set(xlabel="extension y [mm]", ylabel="pressure area [mm²]")
        ax[1].legend()
        return ax


def compare(
    actuator,
    pressure: float = 0.125,
    extension: Sequence[float] | None = None,
    *,
    settings: SectionSettings | None = None,
    ties: TieSettings | None = None,
    progress: Callable[[int], None] | None = None,
    paper: bool = False,
    max_cutbacks: int = MAX_CUTBACKS,
) -> FemComparison:
    """Solve the FE stiffness case and, in one run, the blocked and extension cases; set them beside Eq. 14.

    Parameters
    ----------
    actuator : Actuator
    pressure : float
        P. [MPa]
    extension : sequence of float, optional
        Extensions, increasing, within the stroke (default: the stroke in 4 equal steps). [mm]
    settings : SectionSettings, optional
        Overrides the design's ``[fem]`` table.
    ties : TieSettings, optional
        Overrides the design's ``[ties]`` table.
    progress : callable, optional
        Called with the number of finished substeps.
    paper : bool
        The actuator is the paper's: set §3.1's forces beside.
    max_cutbacks : int
        Halvings of a failing increment before a curve ends there. [-]
    """
    if extension is None:
        extension = np.linspace(0.0, actuator.geometry.stroke, 5)[1:]
    stiffness = solve_case(
        actuator,
        "stiffness",
        extension=extension,
        settings=settings,
        ties=ties,
        progress=progress,
        max_cutbacks=max_cutbacks,
    )
    blocked, curve = solve_pressure_cases(
        actuator,
        pressure,
        extension,
        settings=settings,
        ties=ties,
        progress=progress,
        max_cutbacks=max_cutbacks,
    )
    return FemComparison(actuator, pressure, stiffness, curve, paper, blocked)


@dataclass(frozen=True)
class TieEffect:
    """FK(y) and the blocked force of the FE model with and without the tie-restraining layers.

    Attributes
    ----------
    with_ties, without_ties : dict
        ``{"stiffness": FemCurve, "blocked": FemCurve}`` each.
    ties : TieSettings
        The ties of the "with" model.
    """

    with_ties: dict
    without_ties: dict
    ties: TieSettings

    def to_frame(self):
        """FK(y) with and without ties (rows: extensions), and the blocked force (rows: pressures)."""
        import pandas as pd

        rows = []
        for label, curves in (("with ties", self.with_ties), ("without ties", self.without_ties)):
            st, bl = curves["stiffness"], curves["blocked"]
            for y, f, ok in zip(st.extension, -st.force, st.trusted):
                rows.append(
                    {
                        "model": label,
                        "case": "stiffness",
                        "extension [mm]": y,
                        "pressure [kPa]": 0.0,
                        "value [N]": f,
                        "trusted": ok,
                    }
                )
            for p, f, ok in zip(bl.pressure, bl.force, bl.trusted):
                rows.append(
                    {
                        "model": label,
                        "case": "blocked",
                        "extension [mm]": 0.0,
                        "pressure [kPa]": convert(p, "pressure", "kPa"),
                        "value [N]": f,
                        "trusted": ok,
                    }
                )
        return pd.DataFrame(rows)

    def plot(self, ax=None):
        """Two panels: FK(y) and the blocked force, with and without ties. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(1, 2, figsize=(10, 4))
        for label, curves, style in (
            ("with ties", self.with_ties, "o-"),
            ("without ties", self.without_ties, "s--"),
        ):
            st, bl = curves["stiffness"], curves["blocked"]
            ax[0].plot(st.extension, np.where(st.trusted, -st.force, np.nan), style, label=f"FE {label}")
            ax[1].plot(
                convert(bl.pressure, "pressure", "kPa"),
                np.where(bl.trusted, bl.force, np.nan),
                style,
                label=f"FE {label}",
            )
        ax[0].set(xlabel="extension y [mm]", ylabel="stiffness force $F_K$ [N]")
        ax[1].set(xlabel="pressure P [kPa]", ylabel="blocked force [N]")
        ax[0].legend()
        ax[1].legend()
        return ax


def tie_effect(
    actuator,
    pressure: float = 0.125,
    extension: Sequence[float] | None = None,
    *,
    settings: SectionSettings | None = None,
    ties: TieSettings | None = None,
    pressure_steps: int = 5,
) -> TieEffect:
    """FK(y) and the blocked force with the design's ties (or `ties`) and without any.

    Parameters
    ----------
    actuator : Actuator
    pressure : float
        End pressure of the blocked case. [MPa]
    extension : sequence of float, optional
        Extensions of the stiffness case (default: the stroke in 8 steps). [mm]
    settings : SectionSettings, optional
    ties : TieSettings, optional
        The ties of the "with" model (default: the design's ``[ties]``; if it has none, the
        defaults of :class:`~lssa.fem.ties.TieSettings`).
    pressure_steps : int
        Substeps of the pressure ramp. [-]
    """
    from .ties import tie_settings

    if ties is None:
        ties = tie_settings(actuator.ties) if actuator.ties is not None else TieSettings()
    out = {}
    for label, t in (("with", ties), ("without", NO_TIES)):
        out[label] = {
            "stiffness": solve_case(actuator, "stiffness", extension=extension, settings=settings, ties=t),
            "blocked": solve_case(
                actuator,
                "blocked",
                pressure=pressure,
                settings=settings,
                ties=t,
                pressure_steps=pressure_steps,
            ),
        }
    return TieEffect(out["with"], out["without"], ties)


def _note(curve: FemCurve) -> str:
    notes = []
    if not curve.complete:
        notes.append(f"ends early: {curve.message}")
    bad = int(np.count_nonzero(~curve.trusted))
    if bad:
        notes.append(f"{bad} point(s) unstable or self-penetrating, not results")
    return f" ({'; '.join(notes)})" if notes else ""


def report_section(
    actuator,
    pressure: float = 0.125,
    *,
    settings: SectionSettings | None = None,
    ties: TieSettings | None = None,
    paper: bool = False,
    with_tie_effect: bool = False,
):
    """The FE section of the report: a list of ``(title, matplotlib Figure, DataFrame)``.

    Every frame carries the FE checks (``stable``, ``trusted``, ``penetration [mm]``); the titles
    say where a curve ends early or holds untrusted points; untrusted points are drawn as
    crosses. With `with_tie_effect`, a design with ties gets a fifth entry: FK(y) and the blocked
    force with and without them (:func:`tie_effect`, to at most 100 kPa; about 20 s more).

    Parameters
    ----------
    actuator : Actuator
    pressure : float
        P of the extension and blocked cases. [MPa]
    settings : SectionSettings, optional
        Overrides the design's ``[fem]`` table.
    ties : TieSettings, optional
        Overrides the design's ``[ties]`` table.
    paper : bool
        The actuator is the paper's (its values and Eq. 10 named beside the FE results).
    with_tie_effect : bool
        Add FK(y) and the blocked force with and without the ties.
    """
    import matplotlib.pyplot as plt

    out = []
    comparison = compare(actuator, pressure, settings=settings, ties=ties, paper=paper)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    comparison.plot(ax)
    against = "analytical vs paper" if paper else "analytical"
    out.append(
        (
            f"FE vs {against}, prescribed extension at {convert(pressure, 'pressure', 'kPa'):g} kPa{_note(comparison.extension)}",
            fig,
            comparison.to_frame(),
        )
    )

    fig, ax = plt.subplots(figsize=(6, 4))
    st = comparison.stiffness
    ax.plot(st.extension, np.where(st.trusted, -st.force, np.nan), "o-", label="FE")
    if (~st.trusted).any():
        ax.plot(
            st.extension[~st.trusted],
            -st.force[~st.trusted],
            "x",
            color="tab:red",
            label="FE: unstable or penetrating",
        )
    ax.set(xlabel="extension y [mm]")
    ax.plot(
        st.extension,
        actuator.stiffness.force(st.extension),
        "s--",
        label="Eq. 10 (measured)" if paper else "the design's FK",
    )
    ax.set(ylabel="stiffness force $F_K$ [N]")
    ax.legend()
    frame = st.to_frame()
    frame["fe_stiffness_force [N]"] = -st.force
    frame["design_stiffness_force [N]"] = actuator.stiffness.force(st.extension)
    frame["trusted"] = st.trusted
    title = "FE stiffness force vs Eq. 10 (Fig. 4)" if paper else "FE stiffness force vs the design's FK"
    out.append((title + _note(st), fig, frame))

    blocked = comparison.blocked
    fig, ax = plt.subplots(figsize=(6, 4))
    blocked.plot(ax)
    ax.plot(
        convert(blocked.pressure, "pressure", "kPa"),
        actuator.blocked_force(blocked.pressure).force,
        "s--",
        label="analytical (Eq. 14, y = 0)",
    )
    ax.legend()
    frame = blocked.to_frame()
    frame["analytical_force [N]"] = actuator.blocked_force(blocked.pressure).force
    frame["trusted"] = blocked.trusted
    section = blocked.section
    frame.attrs["cap areas [mm^2]"] = {
        # what the FE's pressure pushes the cap with, measured on its mesh (section.cap_area),
        # beside the design's Eq. 6: never the analytical annulus under the FE's name
        "FE (meshed chamber top)": section.cap_area,
        "analytical A1": float(
            np.pi * (actuator.geometry.cap_outer_radius**2 - actuator.geometry.cap_inner_radius**2)
        ),
    }
    out.append((f"FE blocked force vs pressure (Fig. 6, no load){_note(blocked)}", fig, frame))

    fig, ax = plt.subplots(figsize=(5, 6))
    curve = comparison.extension if comparison.extension.extension.size else blocked
    curve.plot_shape(ax)
    where = (
        f"y = {curve.extension[-1]:g} mm, {convert(curve.pressure[-1], 'pressure', 'kPa'):g} kPa"
        if curve.extension.size
        else "rest"
    )
    ax.set_title(f"deformed section at {where}")
    frame = curve.to_frame()
    frame["trusted"] = curve.trusted
    out.append(("FE deformed section", fig, frame))

    if with_tie_effect and (actuator.ties is not None or ties is not None):  # what the ties do
        p_ties = min(pressure, 0.1)  # below the limit point of the shipped section's ramp
        effect = tie_effect(actuator, p_ties, settings=settings, ties=ties, pressure_steps=4)
        fig, ax = plt.subplots(1, 2, figsize=(10, 4))
        effect.plot(ax)
        out.append(
            (
                f"FE with and without the tie-restraining layers: FK(y) and blocked force to {convert(p_ties, 'pressure', 'kPa'):g} kPa",
                fig,
                effect.to_frame(),
            )
        )
    return out
