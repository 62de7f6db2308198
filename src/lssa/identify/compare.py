"""Model against measurement: residuals and the usual metrics (RMSE, MAE, max error, R², NRMSE).

:func:`compare` predicts each point of an :class:`~lssa.io.experiments.Experiment` with an actuator's
model and returns a :class:`Comparison`:

- ``stiffness``: FK(y) (Eq. 10);
- ``prescribed_extension``: Fy(P, y) (Eq. 14);
- ``static_load``: the load-cell force of :mod:`lssa.model.static_load`.

>>> from lssa import load_actuator
>>> from lssa.io.paper import paper_experiments
>>> c = compare(paper_experiments()["fig5"], load_actuator("paper"))
>>> round(c.rmse, 1), round(c.max_error, 1)  # [N]: Fig. 5 against the shipped design
(17.1, 34.6)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..units import convert

if TYPE_CHECKING:  # pragma: no cover
    from ..io.experiments import Experiment
    from ..model.actuator import Actuator

__all__ = ["metrics", "Comparison", "compare", "predict", "model_curve"]


def metrics(measured: ArrayLike, predicted: ArrayLike) -> dict[str, float]:
    """Error metrics of a prediction.

    Parameters
    ----------
    measured, predicted : array_like
        Same shape, same unit (e.g. [N]).

    Returns
    -------
    dict
        ``n``; ``rmse`` sqrt(mean(r²)), ``mae`` ``mean(|r|)``, ``max_error`` ``max(|r|)``, ``bias``
        mean(r) with r = predicted - measured (same unit as the data); ``r2`` = 1 - Σr²/Σ(m - m̄)²
        [-] (NaN when the data do not vary); ``nrmse`` = rmse / (max(m) - min(m)) [-].

    Examples
    --------
    >>> m = metrics([1.0, 2.0, 3.0], [1.0, 2.0, 4.0])
    >>> round(m["rmse"], 4), m["max_error"], round(m["r2"], 2), round(m["nrmse"], 4)
    (0.5774, 1.0, 0.5, 0.2887)
    """
    m = np.asarray(measured, dtype=float).ravel()
    p = np.asarray(predicted, dtype=float).ravel()
    if m.shape != p.shape:
        raise InputError(f"{m.size} measured values but {p.size} predicted")
    if m.size == 0:
        raise InputError("no data points to compare")
    r = p - m
    total = float(np.sum((m - m.mean()) ** 2))
    spread = float(m.max() - m.min())
    rmse = float(np.sqrt(np.mean(r**2)))
    return {
        "n": int(m.size),
        "rmse": rmse,
        "mae": float(np.mean(np.abs(r))),
        "max_error": float(np.max(np.abs(r))),
        "bias": float(np.mean(r)),
        "r2": 1.0 - float(r @ r) / total if total > 0 else math.nan,
        "nrmse": rmse / spread if spread > 0 else math.nan,
    }


def predict(experiment: "Experiment", actuator: "Actuator", *, contact_extension: float = 0.0) -> np.ndarray:
    """The model's value of each measured point of `experiment`. [N]

    Parameters
    ----------
    experiment : Experiment
        Of kind ``stiffness``, ``prescribed_extension`` or ``static_load``.
    actuator : Actuator
    contact_extension : float
        y_c of the static-load test (:mod:`lssa.model.static_load`). [mm]
    """
    from ..model.force import net_force
    from ..model.static_load import static_load_force

    d = experiment.data
    if experiment.kind == "stiffness":
        return actuator.stiffness.force(d["extension"].to_numpy())
    if experiment.kind == "prescribed_extension":
        y = d["extension"].to_numpy()
        out = net_force(d["pressure"].to_numpy(), y, actuator.geometry, actuator.stiffness)
        beyond = np.flatnonzero(~np.isfinite(out))
        if beyond.size:
            i = int(beyond[0])
            raise InputError(
                f"extension {y[i]:g} mm is beyond the design's stroke ({actuator.geometry.stroke:.4g} mm)",
                where=experiment.where(i, "extension"),
            )
        return out
    if experiment.kind == "static_load":
        return static_load_force(
            d["pressure"].to_numpy(), d["load"].to_numpy(), actuator, contact_extension=contact_extension
        )
    raise InputError(
        f"a {experiment.kind} test is compared with a material model, not with an actuator (see lssa.materials)",
        where=experiment.source,
    )


def model_curve(
    experiment: "Experiment", actuator: "Actuator", *, contact_extension: float = 0.0, points: int = 201
) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """The model along a test's independent variable, finely sampled, to draw as a smooth curve.

    Parameters
    ----------
    experiment : Experiment
        Of kind ``stiffness``, ``prescribed_extension`` (curves over extension, one per pressure) or
        ``static_load`` (curves over pressure, one per load).
    actuator : Actuator
    contact_extension : float
        As :func:`predict`. [mm]
    points : int
        Samples of each curve, evenly spaced from the test's smallest to its largest value.

    Returns
    -------
    list of (float, numpy.ndarray, numpy.ndarray)
        One ``(held, x, force)`` per held value (pressure [MPa], load [N]; NaN for a stiffness
        test): `x` in the unit of :attr:`Comparison.x` (mm, or kPa for a static-load test) and the
        model's force there [N].
    """
    import dataclasses

    import pandas as pd

    d = experiment.data
    held, free = {"prescribed_extension": ("pressure", "extension"), "static_load": ("load", "pressure")}.get(
        experiment.kind, (None, "extension")
    )
    values = list(dict.fromkeys(d[held].to_numpy().tolist())) if held else [math.nan]
    out = []
    for value in values:
        part = d[free].to_numpy() if held is None else d.loc[d[held] == value, free].to_numpy()
        grid = np.linspace(float(part.min()), float(part.max()), points)
        dense = pd.DataFrame({free: grid} if held is None else {held: np.full(points, value), free: grid})
        force = predict(
            dataclasses.replace(experiment, data=dense, lines=()),
            actuator,
            contact_extension=contact_extension,
        )
        x = convert(grid, "pressure", "kPa") if free == "pressure" else grid
        out.append((float(value), x, np.asarray(force, dtype=float)))
    return out


@dataclass(frozen=True)
class Comparison:
    """Model against measurement for one test.

    Attributes
    ----------
    experiment : Experiment
    predicted : numpy.ndarray
        The model's value at each measured point. [N]
    model : str
        What predicted it (for legends).
    """

    experiment: "Experiment" = field(repr=False)
    predicted: np.ndarray = field(repr=False)
    model: str = "model"

    @property
    def measured(self) -> np.ndarray:
        """The measured force. [N]"""
        return self.experiment.data["force"].to_numpy()

    @property
    def residuals(self) -> np.ndarray:
        """Predicted minus measured, per point. [N]"""
        return self.predicted - self.measured

    @property
    def metrics(self) -> dict[str, float]:
        """See :func:`metrics`."""
        return metrics(self.measured, self.predicted)

    rmse = property(lambda self: self.metrics["rmse"], doc="Root-mean-square error. [N]")
    mae = property(lambda self: self.metrics["mae"], doc="Mean absolute error. [N]")
    max_error = property(lambda self: self.metrics["max_error"], doc="Largest absolute error. [N]")
    r2 = property(lambda self: self.metrics["r2"], doc="Coefficient of determination. [-]")
    nrmse = property(lambda self: self.metrics["nrmse"], doc="RMSE over the measured range. [-]")

    @property
    def x(self) -> tuple[str, np.ndarray]:
        """The independent variable of the test, (name with unit, values in that unit)."""
        d = self.experiment.data
        if self.experiment.kind == "static_load":
            return "pressure [kPa]", convert(d["pressure"].to_numpy(), "pressure", "kPa")
        return "extension [mm]", d["extension"].to_numpy()

    def to_frame(self):
        """The inputs, measured and predicted force and residual of every point (pandas)."""
        import pandas as pd

        d = self.experiment.data
        frame = pd.DataFrame()
        if "extension" in d:
            frame["extension [mm]"] = d["extension"].to_numpy()
        if "pressure" in d:
            frame["pressure [kPa]"] = convert(d["pressure"].to_numpy(), "pressure", "kPa")
        if "load" in d:
            frame["load [N]"] = d["load"].to_numpy()
        frame["measured [N]"] = self.measured
        frame["predicted [N]"] = self.predicted
        frame["residual [N]"] = self.residuals
        return frame

    def plot(self, ax=None):
        """Measured points, predicted points and residual bars against the test's variable."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6, 4))
        name, x = self.x
        ax.plot(x, self.measured, "o", mec="k", label=self.experiment.label or "measured")
        ax.plot(x, self.predicted, "s", mfc="none", label=f"{self.model} (RMSE {self.rmse:.1f} N)")
        ax.vlines(x, self.measured, self.predicted, color="0.5", lw=0.8)
        ax.set_xlabel(name)
        ax.set_ylabel("force [N]")
        ax.legend(fontsize=8)
        return ax


def compare(
    experiment: "Experiment",
    actuator: "Actuator",
    *,
    contact_extension: float = 0.0,
    model: str | None = None,
) -> Comparison:
    """Predict every point of `experiment` with `actuator` and compare (see :func:`predict`).

    Parameters
    ----------
    experiment : Experiment
    actuator : Actuator
    contact_extension : float
        y_c of the static-load test. [mm]
    model : str, optional
        Name for legends (default: the actuator's name).
    """
    predicted = predict(experiment, actuator, contact_extension=contact_extension)
    return Comparison(experiment, np.asarray(predicted, dtype=float), model or actuator.name or "model")
