"""A labelled drawing of the design's half-section, at rest and at full stroke, from its numbers.

The sleeve (Fig. 3 of the paper, which lssa does not have) as lssa models it: an annular cap
(R1i to R1o) on two folded walls, the internal one at R3i and the external one at R2i, each made
of n segments of length S inclined at θ from the horizontal and folding outwards in phase
(:mod:`lssa.model.geometry`); at full stroke θ = 90° and the walls stand vertical, n S tall. Ties (the
tie-restraining layers), where the design has them, join paired fold tips of the two walls.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

__all__ = ["wall_points", "ties_of", "schematic_figure"]


def wall_points(radius: float, fold_length: float, angle: float, walls: int) -> np.ndarray:
    """Centre-line points (r, z) of one folded wall from the base up. [mm]"""
    dr, dz = fold_length * math.cos(angle), fold_length * math.sin(angle)
    r = radius + dr * (np.arange(walls + 1) % 2)
    z = dz * np.arange(walls + 1)
    return np.column_stack([r, z])


def ties_of(actuator) -> Any:
    """The design's tie-restraining layers as given (an ``actuator.ties`` attribute or a
    ``[fem] ties`` entry), or None."""
    ties = getattr(actuator, "ties", None)
    if ties is None:
        ties = dict(actuator.fem).get("ties") if getattr(actuator, "fem", None) else None
    return ties or None


def _draw(ax, g, angle: float, ties: bool, labels: bool) -> None:
    from .fmt import number
    from .style import PALETTE

    inner = wall_points(g.inner_wall_radius, g.fold_length, angle, g.fold_walls)
    outer = wall_points(g.outer_wall_radius, g.fold_length, angle, g.fold_walls)
    top = inner[-1, 1]
    scale = max(g.outer_wall_radius + g.fold_length - min(g.inner_wall_radius, g.cap_inner_radius), 5.0)
    cap = 0.05 * scale
    ax.fill_between([g.cap_inner_radius, g.cap_outer_radius], top, top + cap, color="0.55", lw=0)
    low = min(g.inner_wall_radius, g.cap_inner_radius)
    high = max(g.outer_wall_radius, g.cap_outer_radius) + g.fold_length * math.cos(angle)
    ax.fill_between([low, high], -cap, 0, color="0.8", lw=0)
    if ties:
        for k in range(1, g.fold_walls):  # paired folds of the two walls, level by level
            ax.plot([inner[k, 0], outer[k, 0]], [inner[k, 1], outer[k, 1]], ":", color=PALETTE[2], lw=1.5)
    ax.plot(*inner.T, "-o", color=PALETTE[0], lw=2.0, ms=2.5)
    ax.plot(*outer.T, "-o", color=PALETTE[1], lw=2.0, ms=2.5)
    if not labels:
        return
    # the four radii: dotted guides, labelled below (walls) and above (cap); equal radii share a label
    groups: dict[float, list[str]] = {}
    for name, r in (
        ("R₃ᵢ", g.inner_wall_radius),
        ("R₂ᵢ", g.outer_wall_radius),
        ("R₁ᵢ", g.cap_inner_radius),
        ("R₁ₒ", g.cap_outer_radius),
    ):
        groups.setdefault(round(r, 9), []).append(name)
    order = sorted(groups)
    for i, r in enumerate(order):
        names = groups[r]
        ax.axvline(r, color="0.45", lw=0.6, ls=":", zorder=0)
        above = i % 2 == 1
        y = top + cap * (2.6 + 2.6 * (i // 2)) if above else -cap * (1.8 + 2.6 * (i // 2))
        ax.text(
            r,
            y,
            f"{' = '.join(names)} = {number(r)} mm",
            ha="center",
            va="bottom" if above else "top",
            fontsize=7,
            bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.9),
        )
    (r0, z0), (r1, z1) = outer[0], outer[1]
    ax.annotate(
        f"S = {number(g.fold_length)} mm",
        ((r0 + r1) / 2, (z0 + z1) / 2),
        xytext=(14, -4),
        textcoords="offset points",
        fontsize=7,
        va="top",
        arrowprops=dict(arrowstyle="-", lw=0.6, color="0.3"),
    )
    if angle < math.pi / 2 - 1e-9:
        radius = 0.5 * g.fold_length
        (q0, p0), (_q1, _p1) = inner[0], inner[1]
        arc = np.linspace(0.0, angle, 20)
        ax.plot(q0 + radius * np.cos(arc), p0 + radius * np.sin(arc), color="0.2", lw=0.8)
        ax.plot([q0, q0 + 1.15 * radius], [p0, p0], color="0.2", lw=0.6)
        ax.annotate(
            f"θ₀ = {number(math.degrees(angle))}°",
            (q0 + radius * math.cos(angle / 2), p0 + radius * math.sin(angle / 2)),
            xytext=(-14, 12),
            textcoords="offset points",
            fontsize=7,
            ha="right",
            va="bottom",
            arrowprops=dict(arrowstyle="-", lw=0.5, color="0.3"),
        )


def schematic_figure(actuator) -> "Figure":
    """Half-section of the design at rest (θ0) and at full stroke (θ = 90°), each to scale, labelled."""
    from matplotlib.figure import Figure

    from .fmt import number
    from .style import PAGE_WIDTH, PALETTE, style

    g = actuator.geometry
    ties = ties_of(actuator) is not None
    height = g.fold_walls * g.fold_length
    rest_height = height * math.sin(g.fold_angle)
    low = min(g.inner_wall_radius, g.cap_inner_radius)
    high = max(g.outer_wall_radius, g.cap_outer_radius) + g.fold_length * math.cos(g.fold_angle)
    span = high - low
    with style():
        fig = Figure(figsize=(PAGE_WIDTH, 4.0), layout="constrained")
        rest, full = fig.subplots(1, 2, gridspec_kw={"width_ratios": [2.3, 1.0]})
        _draw(rest, g, g.fold_angle, ties, True)
        _draw(full, g, math.pi / 2, ties, False)
        margin = 0.12 * span
        rest.set_xlim(low - 4 * margin, high + margin)  # room on the left for the angle's label
        cap = 0.05 * max(g.outer_wall_radius + g.fold_length - low, 5.0)
        rest.set_ylim(-cap * 8.5, rest_height + cap * 8.5)
        full.set_xlim(low - margin, high + margin)
        full.set_ylim(-0.08 * height, 1.08 * height)
        for ax in (rest, full):
            ax.set_aspect("equal", adjustable="box")
            ax.set_xlabel("radius r [mm]")
            ax.grid(False)
        rest.set_ylabel("height z [mm]")
        rest.set_title(
            f"at rest: θ₀ = {number(math.degrees(g.fold_angle))}°, n = {g.fold_walls} fold walls, "
            f"{number(rest_height)} mm tall"
        )
        full.set_title(f"full stroke y = {number(g.stroke)} mm")
        full.annotate(
            f"n S =\n{number(height)} mm",
            (g.outer_wall_radius, height / 2),
            xytext=(6, 0),
            textcoords="offset points",
            fontsize=7,
            va="center",
        )
        handles = [
            rest.plot([], [], "-", color=PALETTE[0], lw=2.0, label="internal wall (R₃ᵢ)")[0],
            rest.plot([], [], "-", color=PALETTE[1], lw=2.0, label="external wall (R₂ᵢ)")[0],
        ]
        if ties:
            handles.append(
                rest.plot([], [], ":", color=PALETTE[2], lw=1.5, label="tie-restraining layers")[0]
            )
        handles.append(rest.fill_between([], [], color="0.55", label="cap (R₁ᵢ to R₁ₒ)"))
        handles.append(rest.fill_between([], [], color="0.8", label="base"))
        fig.legend(handles=handles, loc="outside lower center", ncols=len(handles), frameon=False, fontsize=7)
    return fig
