"""
Model against Fig. 5, and a calibration
=======================================

The paper's prescribed-extension test (§3.1, Fig. 5): the cap is held at 0–40 mm while the sleeve
is pressurised to 125 kPa. ``lssa`` ships the forces the text quotes; here the shipped design is
compared with them, the pressure area the data imply is worked out, and two unknowns are
identified by bounded least squares, with standard errors.
"""

import matplotlib.pyplot as plt

import lssa
from lssa.identify.calibrate import calibrate
from lssa.identify.compare import compare
from lssa.identify.diagnostics import area_diagnostic
from lssa.io.paper import paper_experiments

paper = lssa.load_actuator("paper")
fig5 = paper_experiments()["fig5"]
comparison = compare(fig5, paper)
print(comparison.to_frame().to_string(float_format="{:.1f}".format))
print(f"RMSE {comparison.rmse:.1f} N, MAE {comparison.mae:.1f} N, R² {comparison.r2:.3f}")

ax = comparison.plot()
ax.set_title("Fig. 5 at 125 kPa: Eq. 14 with the shipped design")
plt.show()

# %%
# The area the data imply
# -----------------------
# With Eq. 10's stiffness, each measured force gives a net pressure area
# :math:`A_{eff} = (F + F_K(y)) / P`. The model's projected area can only shrink as the walls
# straighten; the data's does not, so no such area fits all five points.

diagnostic = area_diagnostic(fig5, paper)
print(f"best non-increasing area: {diagnostic.monotone_rms:.2f} N RMS")
ax = diagnostic.plot()
ax.set_title("Net pressure area: the data against the model")
plt.show()

# %%
# Calibrating two unknowns
# ------------------------
# The cap's outer radius :math:`R_{1o}` (the paper gives no radii) and a factor on :math:`F_K` (the
# stiffness under pressure need not be the zero-pressure test's) are identified from the five
# points; ``lssa calibrate`` does the same from the command line.

fitted = calibrate(paper, [fig5], ["cap_outer_radius", "stiffness_scale"])
print(fitted.to_frame().to_string())
print(f"RMSE {fitted.rmse:.2f} N, converged: {fitted.converged}")
after = compare(fig5, fitted.actuator, model="calibrated")
fig, ax = plt.subplots(figsize=(6, 4))
comparison.plot(ax)
ax.plot(after.x[1], after.predicted, "^", label=f"calibrated (RMSE {after.rmse:.1f} N)")
ax.legend(fontsize=8)
ax.set_title("Fig. 5: shipped and calibrated design")
plt.show()
