"""Test files as instruments write them, made here with known answers (not copies of real files)."""

from __future__ import annotations

import numpy as np


def neo_hookean(mu, stretch):
    """Uniaxial nominal stress of an incompressible neo-Hookean solid, P = μ (λ - λ⁻²) [MPa]."""
    return mu * (stretch - stretch**-2)


#: Specimen of the Bluehill-style file: 6 mm x 3 mm (18 mm²), gauge length 33 mm.
WIDTH, THICKNESS, GAUGE = 6.0, 3.0, 33.0


def bluehill(path, mus=(0.10, 0.12), points=(40, 32), width=True, units_row="(s),(mm),(N)"):
    """Two specimens side by side: a label row, a names row, a units row; load [N] and extension [mm]."""
    lines = ['"Method","ASTM D412 die C"', '"Sample","Silicone A"']
    if width:
        lines += ['"Specimen width","6","mm"', '"Specimen thickness","3","mm"', '"Gauge length","33","mm"']
    lines += [
        "",
        '"Specimen 1",,,"Specimen 2",,',
        "Time,Extension,Load,Time,Extension,Load",
        ",".join([units_row] * 2),
    ]
    columns = []
    for mu, n in zip(mus, points):
        stretch = np.linspace(1.0, 4.0, n)
        force = neo_hookean(mu, stretch) * WIDTH * THICKNESS
        columns.append((np.arange(n) * 0.5, (stretch - 1.0) * GAUGE, force))
    for i in range(max(points)):
        cells = []
        for t, u, f in columns:
            cells += [repr(float(t[i])), repr(float(u[i])), repr(float(f[i]))] if i < len(t) else ["", "", ""]
        lines.append(",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    return path


def testxpert(
    path, forces=((0.0, 1.5, 3.25), (0.0, 1.25, 3.0)), travels=((0.0, 5.5, 11.0), (0.0, 5.0, 10.5))
):
    """Specimens in blocks, semicolons and a decimal comma; 'Standard force' [N], 'Strain' in mm."""
    lines = [
        "Prüfprotokoll;Silicone B",
        "Specimen width;6;mm",
        "Specimen thickness;2;mm",
        "Gauge length;25;mm",
        "",
    ]
    for k, (force, travel) in enumerate(zip(forces, travels), start=1):
        lines += [f"Specimen {k}", "Standard force;Strain", "N;mm"]
        lines += [f"{f:.2f};{u:.2f}".replace(".", ",") for f, u in zip(force, travel)]
        lines.append("")
    path.write_text("\n".join(lines), encoding="latin-1")
    return path


#: The synthetic log: prescribed extensions, forces (the paper's Fig. 5), noise [kPa, mm, N].
LOG_EXTENSIONS = (0.0, 10.0, 20.0, 30.0, 40.0)
LOG_FORCES = (112.0, 72.0, 41.0, 19.0, 0.5)
LOG_PRESSURE = 125.0
LOG_NOISE = {"pressure": 0.3, "extension": 0.02, "force": 0.5}


def daq_log(path, rate=50.0, hold=5.0, ramp=1.0, seed=1, plateau=True):
    """A tab-separated log: 'Time (s)', 'Pressure (kPa)', 'Displacement (mm)', 'Force (N)'.

    Inflation to 125 kPa over `ramp`, then each extension held for `hold` seconds with ramps of
    `ramp` seconds between; Gaussian noise of :data:`LOG_NOISE` on every signal.
    """
    rng = np.random.default_rng(seed)
    knots_t, knots_p, knots_y, knots_f = [0.0], [0.0], [0.0], [0.0]
    t = ramp
    for y, f in zip(LOG_EXTENSIONS, LOG_FORCES):
        knots_t += [t, t + hold]
        knots_p += [LOG_PRESSURE, LOG_PRESSURE]
        knots_y += [y, y]
        knots_f += [f, f]
        t += hold + ramp
    time = np.arange(0.0, knots_t[-1] + 1e-9, 1.0 / rate)
    p = np.interp(time, knots_t, knots_p)
    y = np.interp(time, knots_t, knots_y)
    f = np.interp(time, knots_t, knots_f)
    if not plateau:  # one slow ramp: never steady
        y = time * 2.0
        p = LOG_PRESSURE * time / time[-1]
    p = p + rng.normal(0, LOG_NOISE["pressure"], time.size)
    y = y + rng.normal(0, LOG_NOISE["extension"], time.size)
    f = f + rng.normal(0, LOG_NOISE["force"], time.size)
    lines = ["Time (s)\tPressure (kPa)\tDisplacement (mm)\tForce (N)"]
    lines += [f"{a:.3f}\t{b:.4f}\t{c:.4f}\t{d:.4f}" for a, b, c, d in zip(time, p, y, f)]
    path.write_text("\n".join(lines) + "\n")
    return path
