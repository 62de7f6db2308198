"""
A step through a valve
======================

The sleeve in time, as ``lssa simulate`` runs it: a 3/2 solenoid valve (ISO 6358 sonic
conductance :math:`C` and critical pressure ratio :math:`b`) fills the chamber from a 125 kPa
supply, the cap moves a 0.1 kg mass against the walls' stiffness, and the run reports the rise
and settling times and the air used. This is the Python equivalent of::

    lssa simulate paper --supply 125kPa --valve "C=1.0 dm3/(s*bar), b=0.3" --mass 0.1kg \\
        --dead-volume 1885mm^3 --damping "0.05 N*s/mm" --command step:0.05s --duration 0.5s

Units inside: mm, N, MPa, s, and **mass in tonne** (0.1 kg = 1e-4 t).
"""

import matplotlib.pyplot as plt

import lssa
from lssa.dynamics import Mechanics, Pneumatics, Step, System, Valve, conductance, simulate

paper = lssa.load_actuator("paper")
valve = Valve(conductance("1 dm3/(s*bar)"), 0.3)  # C, b
pneumatics = Pneumatics(0.125, valve, dead_volume=1885.0)  # supply [MPa], 150 mm of 4 mm tube [mm³]
mechanics = Mechanics(1e-4, damping=0.05)  # 0.1 kg [t], 0.05 N·s/mm (assumed: the paper has no dynamic data)
system = System.from_actuator(paper, pneumatics, mechanics)

run = simulate(system, Step(0.05), 0.5)  # the valve opens at 50 ms; 0.5 s simulated
print(run.message)
metrics = run.step_metrics("extension", 0.05)
print(f"rise time (10-90 %): {metrics.rise_time * 1e3:.0f} ms")
print(f"settling time (2 %): {metrics.settling_time * 1e3:.0f} ms")
print(f"final extension: {run.extension[-1]:.2f} mm (the extension limit at 125 kPa)")
print(f"air used: {run.air_used * 1e3:.1f} ml (ANR)")

# %%
# Pressure and extension
# ----------------------

ax = run.plot()
ax.set_title("Step at 50 ms: chamber pressure and cap extension")
plt.show()

# %%
# Every signal
# ------------
# Pressure, extension, the net force on the cap and the mass flow through the valve.

fig = run.plot_panels()
fig.suptitle("The same run, four signals")
plt.show()

# %%
# Two supply pressures
# --------------------
# The cap comes to rest at each pressure's extension limit; at 200 kPa that is the stroke itself,
# where the end stop holds it.

fig, ax = plt.subplots(figsize=(6, 4))
for supply in (0.075, 0.125, 0.200):  # MPa
    other = System.from_actuator(paper, Pneumatics(supply, valve, dead_volume=1885.0), mechanics)
    result = simulate(other, Step(0.05), 0.5)
    rise = result.step_metrics("extension", 0.05).rise_time
    ax.plot(result.time * 1e3, result.extension, label=f"{supply * 1e3:.0f} kPa, rise {rise * 1e3:.0f} ms")
ax.set_xlabel("time t [ms]")
ax.set_ylabel("extension y [mm]")
ax.set_title("Step responses by supply pressure")
ax.legend(title="supply")
plt.show()
