"""
Fitting hyperelastic models to Treloar's data
=============================================

Treloar's (1944) classic tests on vulcanised rubber ship with ``lssa``
(``lssa/data/treloar1944.csv``): nominal stress against stretch in uniaxial, equibiaxial and
planar tension. Here several strain-energy models are fitted to all three load cases at once,
ranked, and checked for Drucker stability, as ``lssa fit-material`` does.
"""

from importlib.resources import files

import matplotlib.pyplot as plt

from lssa.io.tensile import read_tensile_data
from lssa.materials import fit_models

path = files("lssa.data") / "treloar1944.csv"
data = read_tensile_data(path)  # one LoadCaseData per load case
for d in data:
    print(f"{d.loadcase:<12} {d.stretch.size} points, stretch up to {d.stretch.max():.2f}")

# %%
# Several models, ranked
# ----------------------
# Relative error (residuals divided by the measured stress), as ANSYS does by default. The ranking
# puts converged, identifiable and stable fits first, then sorts by the objective.

models = ["neo_hookean", "mooney_rivlin_2", "yeoh_3", "arruda_boyce", "ogden_3"]
comparison = fit_models(models, data, error="relative")
table = comparison.to_frame()
columns = ["status", "objective", "rms uniaxial [MPa]", "rms equibiaxial [MPa]", "rms planar [MPa]"]
print(table[columns].to_string(float_format="{:.4g}".format))

axes = comparison.plot_loadcases()
axes[0].figure.set_size_inches(11, 3.8)
axes[0].figure.suptitle("Treloar (1944): every model, every load case")
plt.show()

# %%
# The best fit, load case by load case
# ------------------------------------
# The first of the ranking, with its constants and their standard errors.

best = comparison.fits[comparison.ranking()[0]]
print(best)
axes = best.plot_loadcases()
for ax in axes:
    ax.set_xlabel("stretch λ [-]")
    ax.set_ylabel("nominal stress [MPa]")
axes[0].figure.set_size_inches(11, 3.6)
axes[0].figure.suptitle(f"{best.model} fitted to all three load cases (relative error)")
plt.show()

# %%
# The lowest error is not enough
# ------------------------------
# The fit with the smallest objective need not be the one to use: its status says whether the data
# determine every constant (``not identifiable`` where two are so correlated that only a
# combination of them is known) and whether the model is stable on the data.

closest = comparison.fits[comparison.by_error()[0]]
print(f"{closest.model}: objective {closest.objective:.4g}, status {closest.status}")
for warning in closest.warnings:
    print(" ", warning)

# %%
# Where is it stable?
# -------------------
# A fit is only trustworthy where the model is Drucker-stable; the report gives the stable stretch
# ranges per load case.

print(best.stability)

# sphinx_gallery_thumbnail_number = 2
