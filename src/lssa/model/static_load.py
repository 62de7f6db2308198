"""The static-load test (§2.3, Fig. 2b; results §3.2, Fig. 6): what the load cell reads.

The setup, as the paper describes it: the actuator is fixed at one end; a steel cable carries a
hung mass m to the actuator's free (proximal) end "through a coupling unit connected to the force
measurement assembly"; the force is recorded while the pressure rises from 0 to 200 kPa. The
paper gives no drawing we can read, so this is the model (ours), stated so that it can be wrong
in a visible way:

1. The hung mass is a constant external load W = m g that opposes extension.
2. The load cell is the stop in front of the cap: the cap travels a **contact extension** y_c
   (0 when the cap rests on the cell; more if there is slack in the cable, coupling and fixture)
   and is then held there, like the blocked-force test.
3. The cell reads what the actuator pushes with beyond the load:

       F_cell(P) = Fy(P, y_c) - W = P (A1 + A2 - A3)(y_c) - FK(y_c) - W      (Eq. 14 minus W)

   once the actuator reaches the cell, and **zero before**: while P is too low, the actuator
   stalls where Fy(P, y) = W (or never leaves rest), nothing touches the cell, and no force is
   measured.
4. The **onset pressure** is the lowest pressure at which the cap reaches the cell against W:
   the pressure must beat the load and the stiffness at every extension on the way,

       P_onset = max over 0 <= y <= y_c of (W + FK(y)) / (A1 + A2 - A3)(y)

   which for y_c = 0 is (W + FK(0)) / A(0).

Consequences that can be checked against §3.2: above the onset, the curves for different loads
are parallel and lower by exactly W (1 kg: 9.8 N, 3.5 kg: 34.3 N); the onset pressure grows
linearly with W. The paper's quoted reductions at 200 kPa are about 5 and 30 N against
W = 9.8 and 34.3 N: half of W for 1 kg, most of it for 3.5 kg; its 3.5 kg onset (≈ 60-70 kPa) is later than the
blocked model's (≈ 43 kPa) and its 2 kg curve "became closer to the lower-load cases at higher
pressures", which parallel curves do not do; see ``docs/experiments.md``.

>>> from lssa import load_actuator
>>> paper = load_actuator("paper")
>>> from lssa.units import convert
>>> round(float(convert(onset_pressure(3.5 * 9.80665, paper), "pressure", "kPa")), 1)  # blocked at y_c = 0
42.7
>>> static_load_force([0.03, 0.2], 3.5 * 9.80665, paper).round(1).tolist()  # [N]
[0.0, 125.7]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..errors import InputError
from ..units import convert
from .force import pressure_area

if TYPE_CHECKING:  # pragma: no cover
    from .actuator import Actuator

__all__ = ["onset_pressure", "static_load_force", "StaticLoadResponse", "static_load_response", "PAPER_LOADS"]

#: The hung masses of §3.2. [kg]
PAPER_LOADS = (0.0, 1.0, 2.0, 3.5)


def _path(actuator: "Actuator", contact_extension: float, samples: int) -> np.ndarray:
    g = actuator.geometry
    if not 0.0 <= contact_extension <= g.stroke:
        raise InputError(
            f"contact_extension = {contact_extension:g} mm: must be in [0, stroke = {g.stroke:.4g} mm]"
        )
    return np.linspace(0.0, contact_extension, samples if contact_extension > 0 else 1)


def onset_pressure(
    load: ArrayLike, actuator: "Actuator", *, contact_extension: float = 0.0, samples: int = 129
) -> np.ndarray:
    """Lowest pressure at which the actuator reaches the load cell against a load. [MPa]

    ``max over 0 <= y <= y_c of (W + FK(y)) / (A1 + A2 - A3)(y)``; below it the cell reads zero.

    Parameters
    ----------
    load : array_like
        W, the hung load opposing extension (m g). [N]
    actuator : Actuator
    contact_extension : float
        y_c, where the cap meets the cell. [mm]
    samples : int
        Points on ``[0, y_c]`` where the maximum is taken.

    Returns
    -------
    numpy.ndarray
        P_onset, of the shape of `load`; 0 where even no pressure is needed. [MPa]
    """
    y = _path(actuator, contact_extension, samples)
    w = np.asarray(load, dtype=float)
    needed = (w[..., None] + actuator.stiffness.force(y)) / pressure_area(y, actuator.geometry)
    return np.maximum(np.max(needed, axis=-1), 0.0)


def static_load_force(
    pressure: ArrayLike,
    load: ArrayLike,
    actuator: "Actuator",
    *,
    contact_extension: float = 0.0,
    samples: int = 129,
) -> np.ndarray:
    """What the load cell reads in the static-load test (Fig. 2b): max(Fy(P, y_c) - W, 0). [N]

    Zero below :func:`onset_pressure` (the actuator has not reached the cell).

    Parameters
    ----------
    pressure : array_like
        P. [MPa]
    load : array_like
        W = m g, broadcast against `pressure`. [N]
    actuator : Actuator
    contact_extension : float
        y_c, where the cap meets the cell. [mm]
    samples : int
        See :func:`onset_pressure`.

    Returns
    -------
    numpy.ndarray
        F_cell. [N]
    """
    p, w = np.broadcast_arrays(np.asarray(pressure, dtype=float), np.asarray(load, dtype=float))
    y_c = float(contact_extension)
    onset = onset_pressure(w, actuator, contact_extension=y_c, samples=samples)
    pushed = p * pressure_area(y_c, actuator.geometry) - actuator.stiffness.force(y_c) - w
    return np.where(p >= onset, np.maximum(pushed, 0.0), 0.0)


@dataclass(frozen=True)
class StaticLoadResponse:
    """Predicted load-cell force over pressure for several hung loads (Fig. 6).

    Attributes
    ----------
    pressure : numpy.ndarray
        P, shape (n,). [MPa]
    load : numpy.ndarray
        W, shape (m,). [N]
    force : numpy.ndarray
        F_cell, shape (m, n). [N]
    onset : numpy.ndarray
        P_onset per load, shape (m,). [MPa]
    contact_extension : float
        y_c. [mm]
    """

    pressure: np.ndarray
    load: np.ndarray
    force: np.ndarray = field(repr=False)
    onset: np.ndarray
    contact_extension: float = 0.0

    @property
    def mass(self) -> np.ndarray:
        """The hung masses, W / g. [kg]"""
        from ..units import STANDARD_GRAVITY

        return self.load / STANDARD_GRAVITY

    def to_frame(self):
        """One row per (load, pressure), as a pandas DataFrame with units in the headers."""
        import pandas as pd

        m, p = np.meshgrid(self.mass, self.pressure, indexing="ij")
        w = np.broadcast_to(self.load[:, None], m.shape)
        return pd.DataFrame(
            {
                "mass [kg]": m.ravel(),
                "load [N]": w.ravel(),
                "pressure [kPa]": convert(p.ravel(), "pressure", "kPa"),
                "force [N]": self.force.ravel(),
            }
        )

    def plot(self, ax=None, *, data=None):
        """Force against pressure, one line per load; `data` an optional static-load Experiment."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6, 4))
        for i, (m, curve) in enumerate(zip(self.mass, self.force)):
            ax.plot(
                convert(self.pressure, "pressure", "kPa"),
                curve,
                color=f"C{i}",
                label=f"model, {m:g} kg (onset {convert(self.onset[i], 'pressure', 'kPa'):.0f} kPa)",
            )
        if data is not None:
            from ..units import STANDARD_GRAVITY

            for i, m in enumerate(self.mass):
                rows = np.isclose(data.data["load"].to_numpy() / STANDARD_GRAVITY, m)
                if rows.any():
                    ax.plot(
                        convert(data.data["pressure"][rows].to_numpy(), "pressure", "kPa"),
                        data.data["force"][rows],
                        "o",
                        color=f"C{i}",
                        mec="k",
                        label=f"{data.label}, {m:g} kg",
                    )
        ax.set_xlabel("pressure P [kPa]")
        ax.set_ylabel("load-cell force [N]")
        ax.legend(fontsize=7)
        return ax


def static_load_response(
    pressure: ArrayLike, masses: ArrayLike, actuator: "Actuator", *, contact_extension: float = 0.0
) -> StaticLoadResponse:
    """Predicted Fig. 6: load-cell force against pressure for hung masses.

    Parameters
    ----------
    pressure : array_like
        P, shape (n,). [MPa]
    masses : array_like
        Hung masses m, shape (m,). [kg] (not tonnes: this is what the user hangs)
    actuator : Actuator
    contact_extension : float
        y_c. [mm]

    Examples
    --------
    >>> from lssa import load_actuator
    >>> r = static_load_response([0.0, 0.1, 0.2], [0, 1, 2, 3.5], load_actuator("paper"))
    >>> r.force[:, -1].round(1).tolist()  # at 200 kPa [N]; §3.2 quotes ≈ 160, 155, -, 130
    [160.0, 150.2, 140.4, 125.7]
    """
    from ..units import STANDARD_GRAVITY

    p = np.atleast_1d(np.asarray(pressure, dtype=float))
    w = np.atleast_1d(np.asarray(masses, dtype=float)) * STANDARD_GRAVITY
    force = static_load_force(p[None, :], w[:, None], actuator, contact_extension=contact_extension)
    onset = onset_pressure(w, actuator, contact_extension=contact_extension)
    return StaticLoadResponse(p, w, force, onset, float(contact_extension))
