"""The report's sections, in the order a reader needs them, each derived from the design and data.

One module a section; each builder reads the :class:`~lssa.report.context.Context` and returns a
:class:`~lssa.report.blocks.SectionResult` (its section, its summary rows, its ``results.json``
entries, its lines of the closing note), or None where it has nothing to show. No builder reads
another's results except the closing note, which gathers the findings of those before it.

Every pressure, extension, load and range a section shows comes from the design (its stroke) and
the tests given (their pressures and loads); the paper's own values, remarks and titles appear
only in the paper's report (``Context.paper``). Each data file given is drawn and tabulated.
The calibration is explained before any calibrated value is used; a value from a fit whose
parameters are not all identified carries a dagger (†) wherever it appears.
"""

from __future__ import annotations

from collections.abc import Callable

from ..blocks import SectionResult
from ..context import Context
from .calibration import calibration_section
from .closing import closing_section
from .cyclic import cyclic_section
from .design import design_inputs, design_section, headline, intro
from .dynamics import dynamics_section
from .fem import fem_section
from .maps import maps_section
from .material import material_section
from .paper_values import paper_comparison_table, paper_values_section
from .prescribed import prescribed_section
from .static import static_section
from .stiffness import stiffness_section

__all__ = [
    "SECTIONS",
    "design_inputs",
    "headline",
    "intro",
    "paper_comparison_table",
    "design_section",
    "material_section",
    "stiffness_section",
    "calibration_section",
    "prescribed_section",
    "static_section",
    "maps_section",
    "dynamics_section",
    "cyclic_section",
    "fem_section",
    "paper_values_section",
    "closing_section",
]

#: The builders of a report, in order. Append yours (``builder(context) -> SectionResult | None``;
#: a bare Section is taken as a section with no summary rows, results or findings).
SECTIONS: list[Callable[[Context], SectionResult | None]] = [
    design_section,
    material_section,
    stiffness_section,
    calibration_section,
    prescribed_section,
    static_section,
    maps_section,
    dynamics_section,
    cyclic_section,
    fem_section,
    paper_values_section,
    closing_section,
]
