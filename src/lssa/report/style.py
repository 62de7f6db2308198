"""One figure style for the report: a colour-blind-safe palette, fonts legible at the page width.

Figures are :class:`matplotlib.figure.Figure` objects made without pyplot (no GUI backend, no
global state). :func:`new_figure` and :func:`to_png` apply :data:`RC` while the figure is made and
rendered, so every figure of the report reads the same. :func:`robust_limits` chooses an axis
range from the bulk of the values, so that one singular or off-scale value (dV/dy at the stroke,
a collapsing FE point) is clipped and marked (:func:`mark_off_scale`), not allowed to flatten the
other curves.
"""

from __future__ import annotations

import io
from collections.abc import Iterable
from contextlib import contextmanager
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["PALETTE", "RC", "style", "new_figure", "to_png", "robust_limits", "mark_off_scale", "PAGE_WIDTH"]

#: Okabe & Ito (2008), safe for the common colour-vision deficiencies: blue, vermillion, bluish
#: green, orange, reddish purple, sky blue, yellow, black.
PALETTE = ("#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#56B4E9", "#F0E442", "#000000")
#: Width of a full-width figure [in]: the page's text width at print size (A4, 15 mm margins).
PAGE_WIDTH = 7.0
RC = {
    "axes.prop_cycle": None,  # set in style(), cycler is matplotlib's
    "font.size": 9.0,
    "axes.titlesize": 9.5,
    "axes.labelsize": 9.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.85,
    "lines.linewidth": 1.6,
    "lines.markersize": 5.0,
    "axes.grid": True,
    "grid.color": "0.88",
    "grid.linewidth": 0.6,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "image.cmap": "viridis",
}


@contextmanager
def style():
    """Matplotlib's settings of the report, for the duration of a ``with`` block."""
    import matplotlib as mpl
    from cycler import cycler

    rc = dict(RC, **{"axes.prop_cycle": cycler(color=PALETTE)})
    with mpl.rc_context(rc):
        yield


def new_figure(ncols: int = 1, *, width: float | None = None, height: float = 3.2, nrows: int = 1):
    """A figure with `nrows` × `ncols` axes (no pyplot), in the report's style.

    Returns (figure, flat list of axes). `width` [in] defaults to the page width.
    """
    from matplotlib.figure import Figure

    with style():
        fig = Figure(figsize=(width or PAGE_WIDTH, height * nrows), layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    return fig, list(axes)


def to_png(fig: "Figure", *, dpi: int = 150) -> bytes:
    """The figure as PNG bytes (in the report's style)."""
    buffer = io.BytesIO()
    with style():
        fig.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


def robust_limits(values: Iterable, *, include: Iterable[float] = (), pad: float = 0.08, spread: float = 4.0):
    """An axis range that holds the bulk of `values` and clips outliers. Returns (low, high).

    The range spans the values between the 5th and 95th percentiles widened by `spread` times
    that interquartile-like span on each side, then shrunk to the actual extremes if those lie
    inside it; `include` values (e.g. 0) are always inside.
    """
    flat = np.concatenate([np.ravel(np.asarray(v, dtype=float)) for v in values] + [np.zeros(0)])
    flat = flat[np.isfinite(flat)]
    extra = np.asarray(list(include), dtype=float)
    if flat.size == 0:
        return (-1.0, 1.0) if extra.size == 0 else (float(extra.min()) - 1, float(extra.max()) + 1)
    q_lo, q_hi = np.percentile(flat, [5, 95])
    width = max(q_hi - q_lo, 1e-12 + 1e-6 * max(abs(q_lo), abs(q_hi)))
    lo = max(flat.min(), q_lo - spread * width)
    hi = min(flat.max(), q_hi + spread * width)
    if extra.size:
        lo, hi = min(lo, extra.min()), max(hi, extra.max())
    span = hi - lo or 1.0
    return float(lo - pad * span), float(hi + pad * span)


def mark_off_scale(
    ax: "Axes", x, y, *, color="0.2", label: str = "", unit: str = "", x_unit: str = "mm"
) -> int:
    """Clip the points of (x, y) outside the axes' y range: a triangle at the edge for each, and one
    note per edge listing their values. Returns the number of points marked. Call after the y limits are set."""
    from .fmt import number

    lo, hi = ax.get_ylim()
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    outside = np.isfinite(y) & ((y > hi) | (y < lo))
    for top in (True, False):
        rows = outside & ((y > hi) if top else (y < lo))
        if not rows.any():
            continue
        edge = hi if top else lo
        ax.plot(
            x[rows],
            np.full(rows.sum(), edge),
            ls="none",
            marker="^" if top else "v",
            color=color,
            ms=7,
            clip_on=False,
            zorder=5,
        )
        values = ", ".join(
            f"{number(v)}{(' ' + unit) if unit else ''} at {number(u)} {x_unit}"
            for u, v in zip(x[rows], y[rows])
        )
        ax.text(
            0.98,
            0.97 if top else 0.03,
            f"{label}off scale: {values}",
            transform=ax.transAxes,
            ha="right",
            va="top" if top else "bottom",
            fontsize=7,
            color=color,
            bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.85),
        )
    return int(outside.sum())
