"""Dynamics of the sleeve: valve, chamber and cap in time; hysteresis; a linear model.

The paper's future work (§5): "dynamic operation, cyclic loading, material hysteresis". This
package depends only on the analytical model (geometry, force, stiffness): the chamber's volume
and dV/dy come from :func:`lssa.chamber_volume` and :func:`lssa.virtual_work_area`, the force on
the cap from Eq. 14 (or a calibrated design, or an FE curve).

Modules, one job each: :mod:`~lssa.dynamics.valve` (ISO 6358 flow), :mod:`~lssa.dynamics.chamber`
(polytropic control volume, valve arrangements), :mod:`~lssa.dynamics.mechanics` (mass, load,
stops), :mod:`~lssa.dynamics.inputs` (commands), :mod:`~lssa.dynamics.simulate` (the ODE and
its result).

Units: mm, N, MPa, s inside; mass in tonne (1 kg = 1e-3 t) and mass flow in t/s
(1 g/s = 1e-6 t/s); pressures gauge except inside the chamber's ODE.
"""

from __future__ import annotations

from .chamber import VALVE_KINDS, Pneumatics, openings
from .inputs import PWM, Chirp, Command, Ramp, Sine, Step, Table, parse_command, read_commands
from .mechanics import ForceTable, Load, LoadCell, Mechanics, SleeveForce
from .simulate import SimulationResult, StepMetrics, System, simulate, step_metrics
from .valve import Valve, conductance, flow_function, mass_flow

__all__ = [
    "Chirp",
    "Command",
    "ForceTable",
    "Load",
    "LoadCell",
    "Mechanics",
    "PWM",
    "Pneumatics",
    "Ramp",
    "SimulationResult",
    "Sine",
    "SleeveForce",
    "Step",
    "StepMetrics",
    "System",
    "Table",
    "VALVE_KINDS",
    "Valve",
    "conductance",
    "flow_function",
    "mass_flow",
    "openings",
    "parse_command",
    "read_commands",
    "simulate",
    "step_metrics",
]

from .linearize import LinearModel, linearize  # noqa: E402

__all__ += ["LinearModel", "linearize"]

from .hysteresis import HysteresisFit, PrandtlIshlinskii, bouc_wen, fit_hysteresis, loop_energy, prony  # noqa: E402
from .response import FrequencySweep, PneumaticSummary, bandwidth, pneumatic_summary  # noqa: E402

__all__ += [
    "FrequencySweep",
    "HysteresisFit",
    "PneumaticSummary",
    "PrandtlIshlinskii",
    "bandwidth",
    "bouc_wen",
    "fit_hysteresis",
    "loop_energy",
    "pneumatic_summary",
    "prony",
]

from .hysteresis_forces import BoucWenForce, PronyForce  # noqa: E402

__all__ += ["BoucWenForce", "PronyForce"]
