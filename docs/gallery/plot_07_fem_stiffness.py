"""
Finite-element stiffness curve
==============================

The paper's future work, a numerical model: ``lssa.fem`` meshes the sleeve's axisymmetric
section from the same design and solves it with felupe (the ``fem`` extra). Here the stiffness
case, the unpressurised sleeve pulled from 0 to 40 mm, on a coarse mesh and on the design's own
mesh, beside the paper's measured fit, Eq. 10.
"""

from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np

import lssa
from lssa.fem import section_settings, solve_case

paper = lssa.load_actuator("paper")
design_mesh = section_settings(paper.fem)  # the design's [fem] table: 0.25 mm cells, 4 through the wall
coarse_mesh = replace(design_mesh, element_size=0.5, elements_through_wall=2)
extension = np.arange(0.0, 40.1, 5.0)  # mm

coarse = solve_case(paper, "stiffness", extension=extension, settings=coarse_mesh)
fine = solve_case(paper, "stiffness", extension=extension, settings=design_mesh)
print(coarse.to_frame()[["extension [mm]", "force [N]", "stable", "Newton iterations [-]"]].to_string())

# %%
# Against Eq. 10
# --------------
# The FE reports the force on the cap (negative: the walls pull it back); :math:`F_K` is its
# opposite. Every point carries its checks (``stable``, the lowest eigenvalue, penetration).

y = np.linspace(0.0, 40.0, 161)  # mm
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(y, lssa.PAPER_EQ10.force(y), "k", label="Eq. 10 (fit to the measured Fig. 4)")
ax.plot(fine.extension, -fine.force, "o-", label="FE, design mesh (0.25 mm, 4 through the wall)")
ax.plot(
    coarse.extension, -coarse.force, "s--", mfc="none", label="FE, coarse mesh (0.5 mm, 2 through the wall)"
)
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("stiffness force $F_K$ [N]")
ax.set_title("The unpressurised sleeve pulled (stiffness case)")
ax.legend(fontsize=8)
plt.show()

# %%
# The deformed section
# --------------------
# The half-section in the (r, z) plane at rest (grey) and at the last point, 40 mm: the folds have
# opened out.

ax = fine.plot_shape()
ax.set_title("Section at rest and at 40 mm")
plt.show()
