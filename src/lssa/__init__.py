"""lssa: force analysis of soft pneumatic actuators.

The linear soft sleeve actuator (LSSA) of Abboodi, "Analytical and Experimental Force Analysis
of a Soft Linear Pneumatic Actuator": its analytical force model (Eqs 2-14), its material, its
experiments, and what the paper leaves as future work.

Units everywhere inside: mm, N, MPa, s, rad (see :mod:`lssa.units`).
"""

from __future__ import annotations

__version__ = "0.1.0"

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # what the names below are, for readers and type checkers
    from .errors import InputError
    from .io.design import design_toml, load_actuator, shipped_designs
    from .io.reader import TestData, read_test
    from .materials.material import Material
    from .model.actuator import Actuator
    from .model.force import (
        ForceResult,
        cap_area,
        chamber_volume,
        force_response,
        inner_wall_area,
        net_force,
        outer_wall_area,
        pressure_area,
        virtual_work_area,
    )
    from .model.geometry import SleeveGeometry, fold_angle_at, fold_cosine, stroke
    from .model.solvers import (
        BlockedForce,
        Equilibrium,
        PressureForForce,
        SolverResult,
        blocked_force,
        equilibrium_extension,
        extension_limit,
        pressure_for_force,
    )
    from .model.stiffness import PAPER_EQ10, StiffnessFit, StiffnessPolynomial, fit_stiffness

# The flat API is imported on first use (PEP 562), so that `lssa --help` and the commands that
# need only the force model do not pay for the materials, the readers or the solvers' friends.
_EXPORTS = {
    "Material": ".materials.material",
    "Actuator": ".model.actuator",
    "design_toml": ".io.design",
    "load_actuator": ".io.design",
    "shipped_designs": ".io.design",
    "InputError": ".errors",
    "TestData": ".io.reader",
    "read_test": ".io.reader",
    "ForceResult": ".model.force",
    "cap_area": ".model.force",
    "chamber_volume": ".model.force",
    "force_response": ".model.force",
    "inner_wall_area": ".model.force",
    "net_force": ".model.force",
    "outer_wall_area": ".model.force",
    "pressure_area": ".model.force",
    "virtual_work_area": ".model.force",
    "SleeveGeometry": ".model.geometry",
    "fold_angle_at": ".model.geometry",
    "fold_cosine": ".model.geometry",
    "stroke": ".model.geometry",
    "BlockedForce": ".model.solvers",
    "Equilibrium": ".model.solvers",
    "PressureForForce": ".model.solvers",
    "SolverResult": ".model.solvers",
    "blocked_force": ".model.solvers",
    "equilibrium_extension": ".model.solvers",
    "extension_limit": ".model.solvers",
    "pressure_for_force": ".model.solvers",
    "PAPER_EQ10": ".model.stiffness",
    "StiffnessFit": ".model.stiffness",
    "StiffnessPolynomial": ".model.stiffness",
    "fit_stiffness": ".model.stiffness",
}
#: Sub-packages reachable as attributes after a bare ``import lssa`` (``lssa.units.parse``).
_SUBMODULES = {
    "cli",
    "data",
    "dynamics",
    "errors",
    "fem",
    "identify",
    "io",
    "materials",
    "model",
    "report",
    "units",
}


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name], __name__), name)
        globals()[name] = value
        return value
    if name in _SUBMODULES:
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'lssa' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__, *_SUBMODULES})


__all__ = [
    "Actuator",
    "BlockedForce",
    "Equilibrium",
    "ForceResult",
    "InputError",
    "Material",
    "PAPER_EQ10",
    "PressureForForce",
    "SleeveGeometry",
    "SolverResult",
    "StiffnessFit",
    "StiffnessPolynomial",
    "TestData",
    "__version__",
    "blocked_force",
    "cap_area",
    "chamber_volume",
    "design_toml",
    "equilibrium_extension",
    "extension_limit",
    "fit_stiffness",
    "fold_angle_at",
    "fold_cosine",
    "force_response",
    "inner_wall_area",
    "load_actuator",
    "net_force",
    "outer_wall_area",
    "pressure_area",
    "pressure_for_force",
    "read_test",
    "shipped_designs",
    "stroke",
    "virtual_work_area",
]
