"""What a designer quotes: step response, bandwidth, air use; and the summary the report shows.

:func:`bandwidth` drives the system at a series of frequencies (a sine of the opening for a
proportional valve, a 50 % PWM for an on/off valve) and finds where the extension's swing falls
to 1/√2 (-3 dB) of its swing at the lowest frequency. :func:`pneumatic_summary` runs the design's
``[pneumatics]`` table (:mod:`lssa.dynamics.config`): a step, the bandwidth, the air per cycle,
and returns a :class:`PneumaticSummary` with ``to_frame()`` and ``plot()``, for the report.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..units import convert
from .inputs import PWM, Sine, Step
from .simulate import SimulationResult, StepMetrics, System, simulate

__all__ = ["FrequencySweep", "bandwidth", "PneumaticSummary", "pneumatic_summary"]


@dataclass(frozen=True)
class FrequencySweep:
    """Extension swing against drive frequency.

    Attributes
    ----------
    frequency : numpy.ndarray
        [Hz]
    swing : numpy.ndarray
        Peak-to-peak extension over the last periods. [mm]
    bandwidth : float
        Where swing / swing[0] = 1/√2 (log-interpolated); NaN if not reached. [Hz]
    success : bool
    message : str
    """

    frequency: np.ndarray
    swing: np.ndarray
    bandwidth: float
    success: bool
    message: str

    def to_frame(self):
        """Frequency, swing and gain in dB."""
        import pandas as pd

        return pd.DataFrame(
            {
                "frequency [Hz]": self.frequency,
                "swing [mm]": self.swing,
                "gain [dB]": 20 * np.log10(self.swing / self.swing[0]),
            }
        )

    def plot(self, ax=None):
        """Gain [dB] against frequency, log axis. Returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6, 4))
        ax.semilogx(self.frequency, 20 * np.log10(self.swing / self.swing[0]), "o-")
        ax.axhline(-3.0, color="0.6", lw=0.8, ls="--")
        if math.isfinite(self.bandwidth):
            ax.axvline(self.bandwidth, color="C3", lw=0.8)
        ax.set_xlabel("drive frequency [Hz]")
        ax.set_ylabel("extension swing [dB]")
        return ax


def bandwidth(
    system: System, frequencies: Sequence[float] | None = None, *, periods: int = 6, amplitude: float = 0.5
) -> FrequencySweep:
    """The -3 dB bandwidth of the extension from a sine sweep (proportional) or a PWM sweep (on/off).

    Parameters
    ----------
    system : System
    frequencies : sequence of float, optional
        Drive frequencies [Hz], increasing; default 0.5 to 50 Hz, 12 points.
    periods : int
        Periods simulated at each frequency; the swing is read over the last two.
    amplitude : float
        Amplitude of the opening's sine about 0.5 (proportional valves). [-]
    """
    f = np.asarray(frequencies if frequencies is not None else np.geomspace(0.5, 50.0, 12), dtype=float)
    swings = np.full(len(f), np.nan)
    message = "done"
    for i, fi in enumerate(f):
        command = Sine(fi, amplitude, 0.5) if system.pneumatics.kind == "proportional" else PWM(fi, 0.5)
        run = simulate(system, command, periods / fi, output_rate=max(200.0 * fi, 1000.0))
        if not run.success:
            message = f"at {fi:g} Hz: {run.message}"
            break
        tail = run.time >= (periods - 2) / fi
        swings[i] = float(np.ptp(run.extension[tail]))
    ok = np.isfinite(swings)
    bw = math.nan
    if ok.sum() >= 2 and swings[0] > 0:
        gain = swings[ok] / swings[0]
        below = np.nonzero(gain < 1 / math.sqrt(2))[0]
        if len(below):
            j = int(below[0])
            lf = np.log(f[ok])
            g0, g1 = gain[j - 1], gain[j]
            bw = float(np.exp(lf[j - 1] + (1 / math.sqrt(2) - g0) / (g1 - g0) * (lf[j] - lf[j - 1])))
    success = bool(np.all(ok))
    if success and not math.isfinite(bw):
        message = f"the swing did not fall by 3 dB up to {f[-1]:g} Hz"
    return FrequencySweep(f, swings, bw, success, message)


@dataclass(frozen=True)
class PneumaticSummary:
    """The dynamics section of a design: a step response, its figures, the bandwidth, the air use.

    Attributes
    ----------
    step : SimulationResult
        The response to the table's command (a step by default).
    extension_metrics, pressure_metrics : StepMetrics
    sweep : FrequencySweep or None
    air_per_cycle : float
        ANR air per fill-and-exhaust cycle at the lowest sweep frequency. [dm³]
    success : bool
    message : str
    """

    step: SimulationResult
    extension_metrics: StepMetrics
    pressure_metrics: StepMetrics
    sweep: FrequencySweep | None
    air_per_cycle: float
    success: bool
    message: str
    settings: Mapping[str, Any] = field(default_factory=dict)

    def rows(self) -> list[tuple[str, float, str]]:
        """(what, value, unit) for a table."""
        e, p = self.extension_metrics, self.pressure_metrics
        return [
            ("pressure rise time 10-90 %", convert(p.rise_time, "time", "ms"), "ms"),
            ("extension rise time 10-90 %", convert(e.rise_time, "time", "ms"), "ms"),
            ("extension settling time 2 %", convert(e.settling_time, "time", "ms"), "ms"),
            ("extension overshoot", e.overshoot, "%"),
            ("final extension", e.final, "mm"),
            ("final pressure", float(convert(self.step.pressure[-1], "pressure", "kPa")), "kPa"),
            ("air per step (ANR)", self.step.air_used, "l"),
            ("air per fill-and-exhaust cycle (ANR)", self.air_per_cycle, "l"),
            (
                "bandwidth (-3 dB of the extension swing)",
                self.sweep.bandwidth if self.sweep else math.nan,
                "Hz",
            ),
        ]

    def to_frame(self):
        """The figures as a table."""
        import pandas as pd

        return pd.DataFrame(self.rows(), columns=["quantity", "value", "unit"])

    def plot(self, ax=None):
        """The step response (pressure and extension against time). Returns the axes."""
        return self.step.plot(ax)

    def figure(self):
        """Step response and bandwidth side by side (a matplotlib Figure)."""
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        self.step.plot(axes[0])
        axes[0].set_title("step response")
        if self.sweep is not None:
            self.sweep.plot(axes[1])
            axes[1].set_title(f"bandwidth {self.sweep.bandwidth:.3g} Hz")
        else:
            axes[1].set_axis_off()
        return fig


def pneumatic_summary(
    actuator, table: Mapping[str, Any], *, where: str = "[pneumatics]", sweep: bool = True
) -> PneumaticSummary:
    """Run a design's ``[pneumatics]`` table: step response, bandwidth and air use.

    Parameters
    ----------
    actuator : lssa.Actuator
        The design (its geometry and stiffness).
    table : mapping
        The parsed ``[pneumatics]`` table (see :mod:`lssa.dynamics.config`).
    where : str
        The file and table, for error messages.
    sweep : bool
        Also run the frequency sweep for the bandwidth (a dozen short runs).

    Returns
    -------
    PneumaticSummary
        ``success`` False, with the reason, when a run did not finish.
    """
    from .config import read_pneumatics

    config = read_pneumatics(table, where=where)
    system = System.from_actuator(actuator, config.pneumatics, config.mechanics, area=config.area)
    command = config.command
    run = simulate(system, command, config.duration)
    t_step = command.time if isinstance(command, Step) else 0.0
    em = run.step_metrics("extension", t_step)
    pm = run.step_metrics("pressure", t_step)
    swept = bandwidth(system) if sweep and run.success else None
    # one fill and one exhaust at the lowest sweep frequency
    cycle = simulate(system, PWM(0.5, 0.5), 6.0) if run.success else None
    air = cycle.air_per_cycle(2.0) if cycle is not None and cycle.success else math.nan
    messages = [
        m
        for m in (
            None if run.success else f"step: {run.message}",
            None if swept is None or swept.success else f"sweep: {swept.message}",
        )
        if m
    ]
    success = run.success and (swept is None or swept.success)
    return PneumaticSummary(run, em, pm, swept, air, success, "; ".join(messages) or "done", dict(table))
