"""A design file's ``[pneumatics]`` table: the keys of a :class:`~lssa.dynamics.scenario.Scenario`.

A design file may hold a ``[pneumatics]`` table of the scenario's keys (:data:`PNEUMATICS_KEYS`;
all optional but ``supply`` and ``valve``; their defaults and units in
:data:`lssa.dynamics.scenario.KEYS`)::

    [pneumatics]
    supply = "200 kPa"                     # gauge
    valve = "C=1.5 dm3/(s*bar), b=0.3"
    valve_kind = "3/2"                     # 3/2, 5/3, proportional
    dead_volume = "2 cm^3"
    polytropic_index = 1.2                 # or [1.4, 1.0] (charging, discharging)
    mass = "0.1 kg"                        # moving mass
    damping = "0.02 N*s/mm"
    load = "1 kg"                          # a force or a hung mass (weighed with g)
    command = "step:0.05s"
    duration = "1 s"

:func:`read_pneumatics` takes the parsed TOML (the dict of that table) and returns a
:class:`PneumaticsConfig`, what the report runs. The valve and damping readers live in
:mod:`lssa.dynamics.readers` (:func:`parse_valve`, :func:`parse_damping`, also here).

>>> config = read_pneumatics({"supply": "200 kPa", "valve": "C=1.5 dm3/(s*bar), b=0.3"})
>>> config.pneumatics.supply_pressure, config.mechanics.mass, config.duration    # [MPa], [t], [s]
(0.2, 0.0001, 1.0)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .chamber import Pneumatics
from .inputs import Command
from .mechanics import Mechanics
from .readers import parse_damping, parse_valve
from .scenario import KEYS, Layer, Scenario

__all__ = ["parse_valve", "parse_damping", "PneumaticsConfig", "read_pneumatics", "PNEUMATICS_KEYS"]

#: The keys a ``[pneumatics]`` table may set: those of a scenario.
PNEUMATICS_KEYS = tuple(KEYS)


@dataclass(frozen=True)
class PneumaticsConfig:
    """What a ``[pneumatics]`` table sets: the pneumatics, the mechanics, the run.

    Attributes
    ----------
    pneumatics : Pneumatics
    mechanics : Mechanics
    area : str
        ``"paper"`` or ``"virtual_work"``.
    command : Command
    duration : float
        [s]
    scenario : Scenario
        All of the table's settings.
    """

    pneumatics: Pneumatics
    mechanics: Mechanics
    area: str
    command: Command
    duration: float
    scenario: Any = None


def read_pneumatics(table: Mapping[str, Any], *, where: str = "[pneumatics]") -> PneumaticsConfig:
    """A :class:`PneumaticsConfig` from a design file's parsed ``[pneumatics]`` table.

    Parameters
    ----------
    table : mapping
        The table as :mod:`tomllib` gives it (values with units as strings).
    where : str
        The file and table, for error messages ("sleeve.toml: [pneumatics]").
    """
    scenario = Scenario.read(Layer.from_table(table, where))
    return PneumaticsConfig(
        scenario.pneumatics(),
        scenario.mechanics(),
        scenario.area,
        scenario.command,
        scenario.duration,
        scenario,
    )
