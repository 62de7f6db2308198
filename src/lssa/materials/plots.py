"""Figures of material fits: data as markers, the fitted model solid where Drucker-stable and
dashed where not (behind :meth:`MaterialFit.plot` and :meth:`ModelComparison.plot`).

Every ``plot(ax=None)`` returns one matplotlib Axes; ``plot_loadcases(axes=None)`` draws one axes
per load case and returns their list.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from .data import _fit_mask
from .stability import _margin

_MARKERS = {"uniaxial": "o", "equibiaxial": "s", "planar": "^"}


def single_axes(ax):
    """`ax`, or new axes; refuses a sequence (that is ``plot_loadcases``)."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6, 4))
        return ax
    if isinstance(ax, (list, tuple, np.ndarray)):
        raise InputError("plot(ax) takes one axes; plot_loadcases(axes) draws one per load case")
    return ax


def axes_for(ax, loadcases) -> dict:
    """Load case -> axes: new ones side by side, or the given ones (one is shared by all)."""
    loadcases = list(dict.fromkeys(loadcases))
    if ax is None:
        import matplotlib.pyplot as plt

        fig, axs = plt.subplots(1, len(loadcases), figsize=(4.5 * len(loadcases), 4), squeeze=False)
        axs = list(axs[0])
    else:
        axs = list(np.atleast_1d(ax))
        if len(axs) == 1:
            axs = axs * len(loadcases)
        if len(axs) < len(loadcases):
            raise InputError(f"{len(axs)} axes for {len(loadcases)} load cases")
    out = dict(zip(loadcases, axs))
    for lc, a in out.items():
        a.set_xlabel("stretch [-]")
        a.set_ylabel("nominal stress [MPa]")
        a.set_title(lc)
    return out


def _plot_model(ax, result, loadcase, stretch, *, color=None, label=None, style="-"):
    lam = np.linspace(min(stretch.min(), 1.0), stretch.max(), 300)
    model = result.model_object
    p = model.vector(result.parameters)
    P = model._stress(loadcase, lam, p)
    with np.errstate(invalid="ignore"):
        stable = _margin(model, p, loadcase, lam) > 0
    (line,) = ax.plot(lam, np.where(stable, P, np.nan), linestyle=style, color=color, label=label)
    if not stable.all():
        # dashed where unstable, widened by one sample so the pieces join
        unstable = ~stable | np.r_[~stable[1:], False] | np.r_[False, ~stable[:-1]]
        ax.plot(
            lam,
            np.where(unstable, P, np.nan),
            "--",
            color=line.get_color(),
            label=f"{label} (unstable)" if label else "unstable",
        )
    return line


def _label_one(ax):
    ax.set_xlabel("stretch [-]")
    ax.set_ylabel("nominal stress [MPa]")


def plot_fit(result, axes, *, color=None, label=None, data=True, one=False):
    """Draw a MaterialFit on one axes (`one`) or on a load case -> axes mapping."""
    for i, d in enumerate(result.data):
        a = axes if one else axes[d.loadcase]
        m = _fit_mask(d, result.strain_range)
        c = color if color is not None or not one else f"C{i}"
        name = label or result.model
        if data:
            a.plot(
                d.stretch[m],
                d.stress[m],
                _MARKERS.get(d.loadcase, "o"),
                ms=4,
                mfc="none",
                color=c if one else "k",
                label=f"{d.loadcase} data",
            )
        _plot_model(
            a, result, d.loadcase, d.stretch[m], color=c, label=f"{name}, {d.loadcase}" if one else name
        )
    if one:
        _label_one(axes)
        axes.set_title(result.model)
        axes.legend(fontsize="small")
        return axes
    return list(dict.fromkeys(axes.values()))


def plot_comparison(comparison, axes, *, one=False):
    """Draw a ModelComparison on one axes (`one`) or on a load case -> axes mapping."""
    import matplotlib

    colours = matplotlib.colormaps["tab20"].colors
    styles = ["-", "-.", ":", (0, (5, 1))]
    for k, name in enumerate(comparison.ranking()):
        f = comparison.fits[name]
        colour = colours[(2 * k) % 20 + ((2 * k) // 20) % 2]  # dark shades first, then light
        for d in f.data:
            a = axes if one else axes[d.loadcase]
            m = _fit_mask(d, f.strain_range)
            if k == 0:
                a.plot(
                    d.stretch[m],
                    d.stress[m],
                    _MARKERS.get(d.loadcase, "o") if one else "o",
                    ms=4,
                    mfc="none",
                    color="k",
                    label=f"{d.loadcase} data" if one else "data",
                )
            style = styles[(k // 20) % len(styles)]  # one per model; load cases differ by their data markers
            _plot_model(a, f, d.loadcase, d.stretch[m], color=colour, label=name, style=style)
    unique = [axes] if one else list(dict.fromkeys(axes.values()))
    handles = {}
    for a in unique:
        for h, lab in zip(*a.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    unique[-1].legend(
        list(handles.values()),
        list(handles),
        fontsize="small",
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        borderaxespad=0.0,
    )
    if one:
        _label_one(axes)
        return axes
    return unique
