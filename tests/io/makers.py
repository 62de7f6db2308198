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


def grouped(path, mu=5.0, width=20.0, thickness=4.0, gauge=50.0, points=41, delimiter=",", decimal="."):
    """Numbers with thousands separators, as Bluehill and Excel write them: ``"1,013.441"`` (quoted where
    the delimiter is a comma) or ``1.013,441`` with a decimal comma. A slow pull of a neo-Hookean coupon:
    time [s] and force [N] pass 1000; width x thickness = 80 mm², gauge length 50 mm; six decimals."""
    thousands = "," if decimal == "." else "."
    quote = '"' if delimiter == "," else ""

    def cell(x):
        text = f"{x:,.6f}"  # 1,013.441000
        if decimal == ",":
            text = text.replace(",", "\0").replace(".", ",").replace("\0", thousands)
        return f"{quote}{text}{quote}"

    stretch = np.linspace(1.0, 4.0, points)
    force = neo_hookean(mu, stretch) * width * thickness
    lines = [
        delimiter.join([f"{quote}Specimen width (mm){quote}", cell(width)]),
        delimiter.join([f"{quote}Specimen thickness (mm){quote}", cell(thickness)]),
        delimiter.join([f"{quote}Gauge length (mm){quote}", cell(gauge)]),
        "",
        delimiter.join(f"{quote}{n}{quote}" for n in ("Time (s)", "Extension (mm)", "Load (N)")),
    ]
    for t, u, f in zip(np.linspace(0.0, 1500.0, points), (stretch - 1.0) * gauge, force):
        lines.append(delimiter.join(cell(x) for x in (t, u, f)))
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path, stretch, neo_hookean(mu, stretch)


def testxpert_german(path, mu=0.4, points=21, sizes=("b0", "a0", "S0", "L0")):
    """A testXpert II export in German: semicolons, decimal commas, latin-1, the specimen in its header
    (``Probenbreite b0;4,00;mm``, ``Probendicke a0``, ``Anfangsquerschnitt S0`` [mm²], ``Anfangsmesslänge
    L0``; `sizes` says which are written), then ``Prüfzeit;Dehnung;Standardkraft`` over ``s;%;N``: the
    nominal strain in % and the force of a neo-Hookean coupon, b0 x a0 = 4 mm x 2 mm = 8 mm²."""
    header = {
        "b0": "Probenbreite b0;4,00;mm",
        "a0": "Probendicke a0;2,00;mm",
        "S0": "Anfangsquerschnitt S0;8,00;mm²",
        "L0": "Anfangsmesslänge L0;20,00;mm",
    }
    stretch = np.linspace(1.0, 3.0, points)
    force = neo_hookean(mu, stretch) * 8.0
    lines = ["Prüfvorschrift;DIN 53504 S2", "Prüfer;Muster", "Werkstoff;Silikon D"]
    lines += [header[k] for k in sizes]
    lines += ["Prüfgeschwindigkeit;200;mm/min", "", "Prüfzeit;Dehnung;Standardkraft", "s;%;N"]
    for t, e, f in zip(np.arange(points) * 0.5, (stretch - 1.0) * 100.0, force):
        lines.append(";".join(repr(float(x)).replace(".", ",") for x in (t, e, f)))
    path.write_text("\n".join(lines) + "\n", encoding="latin-1")
    return path, stretch, neo_hookean(mu, stretch)


def bluehill_raw(path, mu=0.2, points=31, both_extensions=True):
    """A Bluehill raw export: names over a units row in parentheses, the strain named with its channel
    (``Tensile strain (Extension)``); with `both_extensions`, the crosshead's ``Extension`` beside the
    ``Tensile extension`` too (two extension columns). Strain [%] and stress [MPa] are neo-Hookean; the
    load and extensions are of a 6 mm x 3 mm, 33 mm specimen, with an offset the strain and stress do
    not have (so a reader that took them would give other numbers)."""
    stretch = np.linspace(1.0, 4.0, points)
    stress = neo_hookean(mu, stretch)
    names = ["Time", "Extension", "Load", "Tensile strain (Extension)", "Tensile stress"]
    units = ["(s)", "(mm)", "(N)", "(%)", "(MPa)"]
    if both_extensions:
        names = ["Time", "Extension", "Load", "Tensile extension", "Tensile strain", "Tensile stress"]
        units = ["(s)", "(mm)", "(N)", "(mm)", "(%)", "(MPa)"]
    lines = ['"Sample","Silicone E"', '"Specimen label","E-1"', ""]
    lines += [",".join(f'"{n}"' for n in names), ",".join(f'"{u}"' for u in units)]
    for i, (l, p) in enumerate(zip(stretch, stress)):
        u = (l - 1.0) * GAUGE + 1.5
        row = [i * 0.1, u, p * WIDTH * THICKNESS + 0.7]
        row += [u + 0.3] if both_extensions else []
        row += [(l - 1.0) * 100.0, p]
        lines.append(",".join(repr(float(x)) for x in row))
    path.write_text("\n".join(lines) + "\n")
    return path, stretch, stress


#: The Trapezium-style file's batches: (shear modulus [MPa], thickness, width [mm]); gauge length 25 mm.
TRAPEZIUM = {"Batch1": (0.30, 2.0, 6.0), "Batch2": (0.35, 2.1, 6.0), "Batch3": (0.25, 1.9, 6.2)}


def trapezium(path, points=21):
    """A Shimadzu Trapezium-style export: a header, the test-piece table (each batch's thickness, width
    and gauge length over a units row), a results table naming the batches again, then each batch's
    raw data under its name: 'Time', 'Force', 'Stroke' over 'sec', 'N', 'mm' (neo-Hookean coupons)."""
    lines = [
        '"Test name","Tensile ISO 37"',
        '"Date","2026/12/01"',
        '"Operator","K. Sato"',
        "",
        '"Test piece"',
    ]
    lines += ['"Name","Thickness","Width","Gauge length"', '"","mm","mm","mm"']
    lines += [f'"{name}",{t!r},{w!r},25' for name, (_, t, w) in TRAPEZIUM.items()]
    lines += ["", '"Results"', '"Name","Max_Force","Break_Stroke"', '"","N","mm"']
    curves = {}
    for name, (mu, t, w) in TRAPEZIUM.items():
        stretch = np.linspace(1.0, 4.0, points)
        curves[name] = (stretch, neo_hookean(mu, stretch), neo_hookean(mu, stretch) * t * w)
        lines.append(f'"{name}",{float(curves[name][2].max())!r},75')
    lines.append("")
    for name, (stretch, _, force) in curves.items():
        lines += [f'"{name}"', '"Time","Force","Stroke"', '"sec","N","mm"']
        lines += [
            f"{i * 0.5!r},{float(f)!r},{float((l - 1.0) * 25.0)!r}"
            for i, (l, f) in enumerate(zip(stretch, force))
        ]
        lines.append("")
    path.write_text("\n".join(lines) + "\n")
    return path, {name: c[:2] for name, c in curves.items()}


def workbook(path, first="Summary"):
    """A workbook whose data are on its second sheet ('Raw data'): the first sheet (`first`) holds only
    text, the third ('Notes') too. The data: 'Strain (%)' and 'Stress (MPa)' of a neo-Hookean coupon
    (μ = 0.2 MPa). Needs pandas and openpyxl."""
    import pandas as pd

    stretch = np.linspace(1.0, 3.0, 11)
    stress = neo_hookean(0.2, stretch)
    raw = [["Strain (%)", "Stress (MPa)"], *[[100.0 * (l - 1.0), p] for l, p in zip(stretch, stress)]]
    with pd.ExcelWriter(path) as writer:
        pd.DataFrame([["Report", "Silicone F"], ["Operator", "A. N. Other"]]).to_excel(
            writer, sheet_name=first, header=False, index=False
        )
        pd.DataFrame(raw).to_excel(writer, sheet_name="Raw data", header=False, index=False)
        pd.DataFrame([["see the lab book"]]).to_excel(writer, sheet_name="Notes", header=False, index=False)
    return path, stretch, stress
