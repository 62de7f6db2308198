"""
The static-load test (Fig. 6)
=============================

The paper's second experiment (§2.3, §3.2): a mass hung on the cap through a cable, the load
cell as a stop in front of it, and the pressure raised from 0 to 200 kPa. ``lssa``'s model of
that setup says the cell reads :math:`F_y(P, y_c) - W` once the cap gets there, and nothing
before; :math:`y_c` is the *contact extension*, the slack the cap travels before it touches.
"""

import matplotlib.pyplot as plt
import numpy as np

import lssa
from lssa.io.paper import paper_experiments
from lssa.model.static_load import onset_pressure, static_load_response

paper = lssa.load_actuator("paper")
fig6 = paper_experiments()["fig6"]  # the points §3.2 quotes
print(
    fig6.data.assign(pressure=fig6.data["pressure"] * 1e3)
    .rename(columns={"pressure": "pressure [kPa]", "load": "load [N]", "force": "force [N]"})
    .to_string()
)

pressure = np.linspace(0.0, 0.200, 201)  # MPa
masses = [0.0, 1.0, 2.0, 3.5]  # kg, as hung in the paper
response = static_load_response(pressure, masses, paper)
ax = response.plot(data=fig6)
ax.set_title("Fig. 6: the cell touching at rest ($y_c$ = 0)")
plt.show()

# %%
# Slack before contact
# --------------------
# The 3.5 kg curve starts later in the paper (about 60–70 kPa) than with the cell touching the cap
# at rest. A contact extension moves the onset: the cap must first lift the load through
# :math:`y_c`.

contact = np.linspace(0.0, 20.0, 41)  # mm
load = lssa.units.parse_load("3.5 kg")  # N
onset = [float(onset_pressure(load, paper, contact_extension=y_c)) for y_c in contact]
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(contact, np.array(onset) * 1e3)
ax.axhspan(60.0, 70.0, color="C1", alpha=0.2, label="the paper's onset, 3.5 kg")
ax.set_xlabel("contact extension $y_c$ [mm]")
ax.set_ylabel("onset pressure [kPa]")
ax.set_title("When the 3.5 kg load reaches the cell")
ax.legend()
plt.show()

# %%
# The same with 10 mm of slack
# ----------------------------

slack = static_load_response(pressure, masses, paper, contact_extension=10.0)
ax = slack.plot(data=fig6)
ax.set_title("Fig. 6 with $y_c$ = 10 mm")
plt.show()
