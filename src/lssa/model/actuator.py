"""An actuator = sleeve geometry + stiffness polynomial (+ material): what Eq. 14 needs.

Design files (TOML) are read and written by :mod:`lssa.io.design`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..materials.material import Material, as_material
from . import solvers
from .force import ForceResult, pressure_area, virtual_work_area
from .geometry import SleeveGeometry
from .limits import check_pressure
from .stiffness import StiffnessPolynomial

__all__ = ["Material", "Actuator"]


@dataclass(frozen=True)
class Actuator:
    """A linear soft sleeve actuator: what the force model (Eq. 14) needs.

    Parameters
    ----------
    geometry : SleeveGeometry
    stiffness : StiffnessPolynomial
        FK(y) (Eq. 9).
    material : Material, optional
        The wall material (:class:`lssa.materials.Material`: a model with its constants), for
        the finite-element model and the report; a ``(name, constants)`` pair is converted.
    name : str
        A short name.
    metadata : mapping
        Free text from the design file (source, assumptions, print settings).
    fem : mapping
        The design file's ``[fem]`` table, read by :mod:`lssa.fem`.
    ties : mapping or None
        The design file's ``[ties]`` table (tie-restraining layers), read by :mod:`lssa.fem.ties`;
        None where the design has none.
    pneumatics : mapping or None
        The design file's ``[pneumatics]`` table (valve, supply, moving mass), as written (values
        with units), read by :func:`lssa.dynamics.config.read_pneumatics`; None where the design
        has none.
    """

    geometry: SleeveGeometry
    stiffness: StiffnessPolynomial
    material: Material | None = None
    name: str = ""
    metadata: Mapping[str, Any] = field(default_factory=dict, compare=False)
    fem: Mapping[str, Any] = field(default_factory=dict, compare=False)
    ties: Mapping[str, Any] | None = field(default=None, compare=False)
    pneumatics: Mapping[str, Any] | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if self.material is not None and not isinstance(self.material, Material):
            object.__setattr__(self, "material", as_material(self.material))

    def force(self, pressure: ArrayLike, extension: ArrayLike) -> ForceResult:
        """Net force and its components (Eqs 2-5, 14); P [MPa], y [mm] broadcast.

        A negative pressure or one above 10 MPa is refused (:func:`lssa.model.limits.check_pressure`).
        """
        return ForceResult(check_pressure(pressure), extension, self.geometry, self.stiffness)

    def pressure_area(self, extension: ArrayLike) -> np.ndarray:
        """A1 + A2 - A3 at `extension` [mm]. [mm²]"""
        return pressure_area(extension, self.geometry)

    def virtual_work_area(self, extension: ArrayLike) -> np.ndarray:
        """dV/dy at `extension` [mm]. [mm²]"""
        return virtual_work_area(extension, self.geometry)

    def blocked_force(self, pressure: ArrayLike) -> solvers.BlockedForce:
        """Fy(P, 0) [N], as a result with ``.force``; see :func:`lssa.model.solvers.blocked_force`."""
        return solvers.blocked_force(pressure, self)

    def extension_limit(self, pressure: ArrayLike) -> solvers.Equilibrium:
        """Where Fy(P, y) = 0; see :func:`lssa.model.solvers.extension_limit`."""
        return solvers.extension_limit(pressure, self)

    def equilibrium_extension(self, pressure: ArrayLike, load: ArrayLike) -> solvers.Equilibrium:
        """Where Fy(P, y) = W; see :func:`lssa.model.solvers.equilibrium_extension`."""
        return solvers.equilibrium_extension(pressure, load, self)

    def pressure_for_force(self, force: ArrayLike, extension: ArrayLike) -> solvers.PressureForForce:
        """P [MPa] for a net force at an extension, as a result with ``.pressure``."""
        return solvers.pressure_for_force(force, extension, self)

    def replace(self, **changes: Any) -> "Actuator":
        """A copy with geometry fields (by name), ``stiffness`` or other fields changed."""
        geometry_names = {f.name for f in fields(SleeveGeometry)}
        geometry = {k: changes.pop(k) for k in list(changes) if k in geometry_names}
        if geometry:
            changes["geometry"] = replace(changes.get("geometry", self.geometry), **geometry)
        return replace(self, **changes)
