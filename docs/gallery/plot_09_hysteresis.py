"""
Fitting a hysteresis loop
=========================

Cyclic tests of a TPU sleeve load and unload along different curves, and the first cycle is
softer than the next (Mullins-type softening). ``lssa.dynamics.fit_hysteresis`` fits a
Bouc–Wen, a Prandtl–Ishlinskii or a Prony model to such a record, as
``lssa fit-hysteresis DATA.csv`` does. The paper has no cyclic data, so this record is made up:
five 0–30 mm cycles of a known Bouc–Wen model with 0.5 N of noise, a *synthetic measurement*.
"""

import matplotlib.pyplot as plt
import numpy as np

from lssa.dynamics import bouc_wen, fit_hysteresis

rng = np.random.default_rng(1)
time = np.linspace(0.0, 5.0, 1001)  # s
extension = 15.0 * (1.0 - np.cos(2.0 * np.pi * time))  # mm, five cycles at 1 Hz
true = dict(k=2.0, h=3.0, beta=0.15, gamma=0.05, offset=1.0)  # N/mm, N/mm, 1/mm, 1/mm, N
force = bouc_wen(extension, **true) + rng.normal(0.0, 0.5, time.size)  # N

fit = fit_hysteresis(extension, force, model="bouc_wen", time=time)
print(fit.message)
for name, value in fit.parameters.items():
    print(f"{name:<7} {value:8.4f} ± {fit.standard_errors[name]:.4f}   (made with {true[name]})")
print(f"RMS {fit.rms:.3f} N, R² {fit.r2:.5f}")
print(f"energy per cycle (loop area): {np.round(fit.cycles.energy, 1)} N·mm")

# %%
# The loops
# ---------
# The first cycle is left out of the fit (grey); the model is drawn over the others.

ax = fit.plot()
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("force F [N]")
ax.set_title("Bouc–Wen fit to five synthetic cycles")
plt.show()

# %%
# Residuals in time
# -----------------
# What is left should be the noise put in: 0.5 N, with no pattern along the cycles.

frame = fit.to_frame()
fitted = frame[frame["fitted"]]
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(fitted["time [s]"], fitted["residual"], ".", ms=2)
ax.axhline(0.0, color="0.5", lw=0.8)
ax.set_xlabel("time t [s]")
ax.set_ylabel("residual (data − model) [N]")
ax.set_title("Residuals of the fitted cycles")
plt.show()
