"""
Force over pressure and extension
=================================

Eq. 14 of the paper on a grid: the net axial force of the paper's sleeve,
:math:`F_y = P\\,(A_1 + A_2 - A_3) - F_K(y)`, for every gauge pressure and extension at once.
The model is vectorised, so one call evaluates the whole grid; outside the stroke it returns NaN.
"""

import matplotlib.pyplot as plt
import numpy as np

import lssa

paper = lssa.load_actuator("paper")  # the shipped design of the paper's actuator
print(f"stroke: {paper.geometry.stroke:.1f} mm")

# %%
# Curves at a few pressures
# -------------------------
# Pressures are in MPa inside the library (0.125 MPa = 125 kPa), extensions in mm, forces in N.
# The result object plots itself, one line per pressure.

extension = np.linspace(0.0, paper.geometry.stroke, 81)  # mm
pressure = np.array([0.050, 0.100, 0.125, 0.150, 0.200])  # MPa
result = paper.force(pressure[:, None], extension[None, :])
ax = result.plot()
ax.set_title("Net force of the paper's sleeve (Eq. 14)")
plt.show()

# %%
# The parts of the force
# ----------------------
# At 125 kPa: the pressure on the cap (:math:`F_1`), on the external and internal folded walls
# (:math:`F_{2y}`, :math:`F_{3y}`), and the stiffness force :math:`F_K` that the walls oppose.

parts = paper.force(0.125, extension)
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(extension, parts.cap_force, label="cap $F_1$")
ax.plot(extension, parts.outer_wall_force, label="external wall $F_{2y}$")
ax.plot(extension, -parts.inner_wall_force, label="internal wall $-F_{3y}$")
ax.plot(extension, -parts.stiffness_force, label="stiffness $-F_K$")
ax.plot(extension, parts.force, "k", lw=2, label="net $F_y$")
ax.axhline(0.0, color="0.6", lw=0.8)
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("force [N]")
ax.set_title("Eq. 14 term by term at 125 kPa")
ax.legend()
plt.show()

# %%
# A map over pressure × extension
# -------------------------------
# The zero contour is the extension limit: where the pressure's push equals the walls' pull.

p = np.linspace(0.0, 0.200, 81)  # MPa
y = np.linspace(0.0, paper.geometry.stroke, 81)  # mm
grid = paper.force(p[:, None], y[None, :]).force  # N, shape (81, 81)
fig, ax = plt.subplots(figsize=(6, 4))
filled = ax.contourf(y, p * 1e3, grid, levels=20, cmap="viridis")
ax.contour(y, p * 1e3, grid, levels=[0.0], colors="w", linewidths=2)
fig.colorbar(filled, ax=ax, label="net force $F_y$ [N]")
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("gauge pressure P [kPa]")
ax.set_title("Force map; white: $F_y = 0$")
plt.show()

# sphinx_gallery_thumbnail_number = 3
