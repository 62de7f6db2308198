"""
The stiffness polynomial
========================

The paper measures the force the unpressurised sleeve resists with while it is pulled
(Fig. 4) and fits a cubic, Eq. 10: :math:`F_K(y) = a y^3 + b y^2 + c y + d`. Its derivative,
Eq. 12, is the axial stiffness :math:`K_{axial} = dF_K/dy`. ``lssa.PAPER_EQ10`` holds the
published coefficients; :func:`lssa.fit_stiffness` fits the same polynomial to your points.
"""

import matplotlib.pyplot as plt
import numpy as np

import lssa

eq10 = lssa.PAPER_EQ10
print(eq10)  # highest power first
y = np.linspace(0.0, 40.0, 201)  # mm

fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(y, eq10.force(y), label="$F_K$ (Eq. 10)")
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("stiffness force $F_K$ [N]")
twin = ax.twinx()
twin.plot(y, eq10.stiffness(y), "--", color="C1", label="$K_{axial}$ (Eq. 12)")
twin.set_ylabel("axial stiffness $K_{axial}$ [N/mm]")
fig.legend(loc="upper left", bbox_to_anchor=(0.12, 0.88))
ax.set_title("The paper's stiffness fit")
plt.show()

# %%
# Fitting a stiffness test
# ------------------------
# The paper's raw Fig. 4 points are not published, so this test is made up: Eq. 10 at 2 mm
# steps with 1.5 N of Gaussian noise, a *synthetic measurement*. The fit returns its
# coefficients with standard errors, R² and the RMS residual; ``.plot()`` draws data and fit.

rng = np.random.default_rng(4)
measured_y = np.arange(0.0, 40.1, 2.0)  # mm
measured_f = eq10.force(measured_y) + rng.normal(0.0, 1.5, measured_y.size)  # N
cubic = lssa.fit_stiffness(measured_y, measured_f, degree=3)
units = ["N", "N/mm", "N/mm²", "N/mm³"]
for power, (value, error) in enumerate(zip(cubic.coefficients[::-1], cubic.standard_errors[::-1])):
    print(
        f"coefficient of y^{power}: {value:+.4g} ± {error:.2g} {units[power]}"
        f"   (Eq. 10: {eq10.coefficients[::-1][power]:+.4g})"
    )
print(f"R² = {cubic.r2:.5f}, RMS = {cubic.rms:.2f} N")
ax = cubic.plot()
ax.set_title("Cubic fit to a synthetic stiffness test")
plt.show()

# %%
# Which degree?
# -------------
# A straight line misses the curvature; beyond the cubic the extra terms fit the noise. The
# residuals tell.

fig, ax = plt.subplots(figsize=(6, 4))
for degree in (1, 2, 3, 5):
    fit = lssa.fit_stiffness(measured_y, measured_f, degree=degree)
    ax.plot(measured_y, fit.residuals, "o-", ms=3, label=f"degree {degree}: RMS {fit.rms:.2f} N")
ax.axhline(0.0, color="0.6", lw=0.8)
ax.set_xlabel("extension y [mm]")
ax.set_ylabel("residual (measured − fit) [N]")
ax.set_title("Residuals by polynomial degree")
ax.legend()
plt.show()
