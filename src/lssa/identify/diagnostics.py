"""A model-free diagnostic of the pressure area, and which hypothesis explains a test.

:func:`area_diagnostic` needs no model of the area at all: from each measured force it computes
the net pressure area the data imply, A_eff(y) = (F + FK(y)) / P, beside the model's A1 + A2 - A3
(Eqs 6-8) and the virtual-work area dV/dy, and finds the best area that does not increase with
extension (what unfolding walls can do, §4) by isotonic least squares.

>>> from lssa import load_actuator
>>> from lssa.io.paper import paper_experiments
>>> d = area_diagnostic(paper_experiments()["fig5"], load_actuator("paper"))
>>> d.effective_area.round(0).tolist()  # [mm²]: the Fig. 5 values with Eq. 10
[894.0, 754.0, 727.0, 831.0, 1041.0]
>>> round(d.monotone_rms, 1)  # [N]: no decreasing area does better with Eq. 10
13.8
>>> round(d.max_consistent_scale, 3)  # a decreasing area fits within 0.5 N RMS if FK is scaled by
0.456
>>> exact = area_diagnostic(paper_experiments()["fig5"], load_actuator("paper"), tolerance=1e-9)
>>> round(exact.max_consistent_scale, 3)  # ... and exactly if by at most 19 / (FK(40) - FK(30))
0.421
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..units import convert
from .calibrate import CalibrationWarning, _unit, calibrate

if TYPE_CHECKING:  # pragma: no cover
    from ..io.experiments import Experiment
    from ..model.actuator import Actuator

__all__ = ["AreaDiagnostic", "area_diagnostic", "isotonic_decreasing", "hypotheses"]


def isotonic_decreasing(values, weights=None) -> np.ndarray:
    """Weighted least-squares non-increasing fit of a sequence (pool adjacent violators).

    Parameters
    ----------
    values : array_like
        The sequence, in order of the variable it must not increase with.
    weights : array_like, optional
        Positive weights (default 1).

    Returns
    -------
    numpy.ndarray
        The non-increasing sequence closest to `values` in the weighted sum of squares.

    Examples
    --------
    >>> isotonic_decreasing([894.2, 754.1, 726.5, 831.4, 1040.5]).round(2).tolist()
    [894.2, 838.12, 838.12, 838.12, 838.12]
    """
    v = np.asarray(values, dtype=float)
    w = np.ones_like(v) if weights is None else np.asarray(weights, dtype=float)
    blocks: list[list[float]] = []  # [weighted mean, weight, count]
    for value, weight in zip(v, w):
        blocks.append([value, weight, 1])
        while len(blocks) > 1 and blocks[-2][0] < blocks[-1][0]:
            m2, w2, c2 = blocks.pop()
            m1, w1, c1 = blocks.pop()
            blocks.append([(m1 * w1 + m2 * w2) / (w1 + w2), w1 + w2, c1 + c2])
    return np.concatenate([np.full(int(c), m) for m, _, c in blocks]) if blocks else v.copy()


def _monotone_fit(y, pressure, force, stiffness_force):
    """Best non-increasing A(y) for force = P A(y) - FK: (area per point, force residual [N])."""
    area = (force + stiffness_force) / pressure
    order = np.argsort(y, kind="stable")
    unique, start = np.unique(y[order], return_index=True)
    groups = np.split(order, start[1:])
    weight = pressure**2  # force residual = P (A_fit - A_eff)
    means = np.array([np.average(area[g], weights=weight[g]) for g in groups])
    totals = np.array([weight[g].sum() for g in groups])
    fitted_groups = isotonic_decreasing(means, totals)
    fitted = np.empty_like(area)
    for g, value in zip(groups, fitted_groups):
        fitted[g] = value
    return fitted, pressure * (fitted - area)


@dataclass(frozen=True)
class AreaDiagnostic:
    """The net pressure area implied by measured forces, beside the model's areas.

    Attributes
    ----------
    extension, pressure, force : numpy.ndarray
        The data points used (P > 0). [mm], [MPa], [N]
    stiffness_force : numpy.ndarray
        FK(y) of the design. [N]
    effective_area : numpy.ndarray
        A_eff = (F + FK(y)) / P. [mm²]
    model_area : numpy.ndarray
        A1 + A2 - A3 of the design (Eqs 6-8). [mm²]
    virtual_work_area : numpy.ndarray
        dV/dy of the design. [mm²]
    monotone_area : numpy.ndarray
        The best non-increasing A(y) (isotonic least squares in force). [mm²]
    monotone_rms : float
        Its RMS force error: no area that decreases with extension does better. [N]
    scales, scale_rms : numpy.ndarray
        Stiffness scale s on FK and the best non-increasing area's RMS error with s FK. [-], [N]
    max_consistent_scale : float
        The largest s for which a non-increasing area fits within `tolerance`. [-]
    tolerance : float
        [N]
    """

    extension: np.ndarray
    pressure: np.ndarray
    force: np.ndarray
    stiffness_force: np.ndarray
    effective_area: np.ndarray
    model_area: np.ndarray
    virtual_work_area: np.ndarray
    monotone_area: np.ndarray
    monotone_rms: float
    scales: np.ndarray = field(repr=False)
    scale_rms: np.ndarray = field(repr=False)
    max_consistent_scale: float
    tolerance: float

    @property
    def increasing(self) -> bool:
        """True when A_eff rises somewhere with extension beyond what `tolerance` explains."""
        return self.monotone_rms > self.tolerance

    def to_frame(self):
        """One row per point: y, P, F, FK, A_eff, A1 + A2 - A3, dV/dy, best non-increasing area."""
        import pandas as pd

        return pd.DataFrame(
            {
                "extension [mm]": self.extension,
                "pressure [kPa]": convert(self.pressure, "pressure", "kPa"),
                "force [N]": self.force,
                "FK [N]": self.stiffness_force,
                "A_eff [mm^2]": self.effective_area,
                "A1+A2-A3 [mm^2]": self.model_area,
                "dV/dy [mm^2]": self.virtual_work_area,
                "best non-increasing [mm^2]": self.monotone_area,
            }
        )

    def plot(self, ax=None):
        """A_eff, the model's areas and the best non-increasing area against extension."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6, 4))
        order = np.argsort(self.extension)
        y = self.extension[order]
        ax.plot(y, self.effective_area[order], "o-", mec="k", label="A_eff = (F + FK)/P, from the data")
        ax.plot(y, self.model_area[order], "-", label="A1 + A2 - A3 (model, Eqs 6-8)")
        finite = np.isfinite(self.virtual_work_area[order]) & (self.virtual_work_area[order] > 0)
        ax.plot(y[finite], self.virtual_work_area[order][finite], "--", label="dV/dy (virtual work)")
        ax.plot(
            y,
            self.monotone_area[order],
            "s-",
            color="C3",
            ms=4,  # one value per measured point
            label=f"best non-increasing area ({self.monotone_rms:.2f} N RMS)",
        )
        ax.set_xlabel("extension y [mm]")
        ax.set_ylabel("net pressure area [mm²]")
        ax.legend(fontsize=7)
        return ax


def area_diagnostic(
    experiment: "Experiment", actuator: "Actuator", *, tolerance: float = 0.5
) -> AreaDiagnostic:
    """Model-free check of the pressure area: A_eff(y) = (F + FK(y)) / P from the data.

    Parameters
    ----------
    experiment : Experiment
        A prescribed-extension test; points at P = 0 carry no area and are left out.
    actuator : Actuator
        Gives FK(y) and the model's areas.
    tolerance : float
        RMS force error [N] under which a non-increasing area counts as fitting (for
        :attr:`AreaDiagnostic.max_consistent_scale`); 0.5 N is half the load cell's 1 %
        accuracy at the Fig. 5 forces (§2.3).

    Returns
    -------
    AreaDiagnostic
    """
    if experiment.kind != "prescribed_extension":
        raise InputError(
            f"the area diagnostic needs a prescribed-extension test, not {experiment.kind}",
            where=experiment.source,
        )
    d = experiment.data
    keep = d["pressure"].to_numpy() > 0
    if not keep.any():
        raise InputError("no point with a pressure above zero", where=experiment.source)
    y = d["extension"].to_numpy()[keep]
    p = d["pressure"].to_numpy()[keep]
    f = d["force"].to_numpy()[keep]
    fk = actuator.stiffness.force(y)
    area = (f + fk) / p
    monotone, residual = _monotone_fit(y, p, f, fk)
    scales = np.linspace(0.0, 1.5, 301)
    scale_rms = np.array([np.sqrt(np.mean(_monotone_fit(y, p, f, s * fk)[1] ** 2)) for s in scales])

    def rms_at(s: float) -> float:
        return float(np.sqrt(np.mean(_monotone_fit(y, p, f, s * fk)[1] ** 2)))

    ok = np.flatnonzero(scale_rms <= tolerance)
    if ok.size == 0:
        best = math.nan
    elif ok[-1] == scales.size - 1:
        best = float(scales[-1])
    else:  # bisect between the last grid point that fits and the next
        lo, hi = float(scales[ok[-1]]), float(scales[ok[-1] + 1])
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if rms_at(mid) <= tolerance else (lo, mid)
        best = lo
    return AreaDiagnostic(
        extension=y,
        pressure=p,
        force=f,
        stiffness_force=fk,
        effective_area=area,
        model_area=actuator.pressure_area(y),
        virtual_work_area=actuator.virtual_work_area(y),
        monotone_area=monotone,
        monotone_rms=float(np.sqrt(np.mean(residual**2))),
        scales=scales,
        scale_rms=scale_rms,
        max_consistent_scale=best,
        tolerance=float(tolerance),
    )


def hypotheses(
    experiment: "Experiment",
    actuator: "Actuator",
    *,
    geometry: Sequence[str] = ("cap_outer_radius", "outer_wall_radius", "fold_length"),
):
    """Which explanation of a prescribed-extension test holds, and by how much (a table).

    Rows: the design as it is; its `geometry` calibrated with its FK (a projected area that
    decreases with extension, Eqs 6-8); the best non-increasing area of any shape with FK (the
    lower bound of every such model); the geometry calibrated with a stiffness scale s (the
    stiffness under pressure differs from the zero-pressure test); and any non-increasing area
    with s FK, for the largest s that fits (:func:`area_diagnostic`).

    Returns
    -------
    pandas.DataFrame
        Columns ``hypothesis``, ``free parameters``, ``RMSE [N]``, ``max error [N]``, ``values``
        (a fitted row's values end with the warnings its fit raised). ``frame.attrs["fits"]``: per
        row, None, or for a fitted row its values without the warnings and its fit's
        :attr:`~lssa.identify.calibrate.Calibration.flags` (what each warning says, structured).
    """
    import pandas as pd

    from .compare import compare

    diag = area_diagnostic(experiment, actuator)
    rows = []
    base = compare(experiment, actuator)
    rows.append(("the design as given (Eq. 14 with FK)", "-", base.rmse, base.max_error, ""))
    fits: list = [None]

    def fitted(free, title):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", CalibrationWarning)
            fit = calibrate(actuator, experiment, free)
        values = "; ".join(
            f"{n} = {fit.values[n]:.4g} ± {fit.standard_errors[n]:.2g} {_unit(n)}" for n in fit.names
        )
        fits.append((values, fit.flags))
        if caught:
            values += " (warnings: " + " | ".join(str(w.message) for w in caught) + ")"
        c = fit.comparisons()[0]
        rows.append((title, ", ".join(free), c.rmse, c.max_error, values))

    fitted(list(geometry), "geometry calibrated, FK as measured at 0 kPa")
    fits.append(None)
    rows.append(
        (
            "any area non-increasing with y, FK as measured (lower bound of the two above)",
            "A(y) at every y",
            diag.monotone_rms,
            float(np.max(np.abs(diag.pressure * (diag.monotone_area - diag.effective_area)))),
            "",
        )
    )
    fitted([*geometry, "stiffness_scale"], "geometry calibrated, stiffness under pressure = s × FK")
    fits.append(None)
    rows.append(
        (
            f"any non-increasing area, stiffness under pressure <= {diag.max_consistent_scale:.3f} × FK",
            "A(y), s",
            float(np.interp(diag.max_consistent_scale, diag.scales, diag.scale_rms)),
            math.nan,
            f"s <= {diag.max_consistent_scale:.3f} (largest s fitting within {diag.tolerance:g} N RMS)",
        )
    )
    frame = pd.DataFrame(
        rows, columns=["hypothesis", "free parameters", "RMSE [N]", "max error [N]", "values"]
    )
    frame.attrs["fits"] = fits
    return frame
