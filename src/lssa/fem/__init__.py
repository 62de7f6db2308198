"""Axisymmetric finite-element model of the sleeve (felupe; the ``fem`` extra).

The paper's future work (§5 of [1]_): a numerical model of the LSSA, compared with the analytical
model (Eq. 14) and the measurements. :mod:`lssa.fem.section` builds and meshes the section from the
design, :mod:`lssa.fem.material` turns the wall material into a nearly-incompressible felupe
material (Drucker checks are the material's own, :meth:`lssa.materials.Material.drucker_stable_at`), :mod:`lssa.fem.model` solves the three load cases,
:mod:`lssa.fem.ties` adds the tie-restraining layers between the walls, :mod:`lssa.fem.checks`
checks every converged point (stability, self-penetration, chamber volume), and
:mod:`lssa.fem.comparison` puts FE, analytical model and paper side by side. felupe is imported only
when a model is solved.

References
----------
.. [1] M. Abboodi, "Analytical and Experimental Force Analysis of a Soft Linear Pneumatic
   Actuator".
"""

from __future__ import annotations

from .checks import Stability, penetration, revolved_volume, stability
from .material import felupe_material
from .model import CASES, FemCurve, SleeveModel, default_extension, solve_case, solve_pressure_cases
from .section import MeshedSection, SectionSettings, build_section, section_settings
from .ties import TieSettings, tie_settings

__all__ = [
    "CASES",
    "FemCurve",
    "MeshedSection",
    "SectionSettings",
    "SleeveModel",
    "Stability",
    "TieSettings",
    "build_section",
    "default_extension",
    "felupe_material",
    "penetration",
    "revolved_volume",
    "section_settings",
    "solve_case",
    "solve_pressure_cases",
    "stability",
    "tie_settings",
]
