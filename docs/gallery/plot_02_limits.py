"""
Blocked force, extension limit and stroke
=========================================

What a designer asks first: how hard does the sleeve push when held at rest (the blocked
force), how far does it extend with nothing to push against (the extension limit, where
:math:`F_y = 0`), and how much of the geometric stroke is that? Then the same under a hung load,
and the pressure needed for a force at a given extension.
"""

import matplotlib.pyplot as plt
import numpy as np

import lssa

paper = lssa.load_actuator("paper")
pressure = np.linspace(0.0, 0.200, 41)  # MPa, 0-200 kPa: the range of the paper's tests

blocked = paper.blocked_force(pressure)  # Fy(P, 0)
free = paper.extension_limit(pressure)  # where Fy(P, y) = 0
print(
    f"blocked force at 125 kPa: {float(paper.blocked_force(0.125).force):.1f} N (Fig. 5 measured about 112 N)"
)
print(f"extension limit at 125 kPa: {float(paper.extension_limit(0.125).extension):.2f} mm")
print(free.message)

# %%
# Both against pressure
# ---------------------
# Each solver result carries ``success``, ``status`` and ``message``; where the limit is the
# geometric stroke itself (the walls stand vertical) ``limited_by`` says ``"stroke"``.

fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.8), constrained_layout=True)
left.plot(pressure * 1e3, blocked.force)
left.set_xlabel("gauge pressure P [kPa]")
left.set_ylabel("blocked force $F_y(P, 0)$ [N]")
right.plot(pressure * 1e3, free.extension, label="extension limit")
right.axhline(paper.geometry.stroke, color="0.5", ls="--", label="geometric stroke")
right.set_xlabel("gauge pressure P [kPa]")
right.set_ylabel("extension y [mm]")
right.legend(loc="lower right")
fig.suptitle("The paper's sleeve held at rest, and free")
plt.show()

# %%
# Under a hung load
# -----------------
# A mass hung on the cap is a constant load against extension (``lssa.units.parse_load`` weighs
# it with standard gravity). Below the pressure that lifts it, the sleeve stays at rest.

fig, ax = plt.subplots(figsize=(6, 4))
for mass in ["0 kg", "1 kg", "2 kg", "3.5 kg"]:
    load = lssa.units.parse_load(mass)  # N
    at = paper.equilibrium_extension(pressure, load)
    ax.plot(pressure * 1e3, at.extension, label=f"{mass} ({load:.1f} N)")
ax.set_xlabel("gauge pressure P [kPa]")
ax.set_ylabel("equilibrium extension y [mm]")
ax.set_title("Where $F_y(P, y)$ equals the load")
ax.legend(title="hung mass")
plt.show()

# %%
# The pressure for a force
# ------------------------
# Eq. 14 solved for P: the gauge pressure that gives a net force at an extension.

extension = np.linspace(0.0, 30.0, 31)  # mm
fig, ax = plt.subplots(figsize=(6, 4))
for force in [25.0, 50.0, 100.0]:  # N
    needed = paper.pressure_for_force(force, extension)
    ax.plot(extension, needed.pressure * 1e3, label=f"{force:g} N")
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("gauge pressure needed P [kPa]")
ax.set_title("Pressure for a net force (Eq. 14 for P)")
ax.legend(title="net force")
plt.show()
