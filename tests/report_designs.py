"""Two made-up designs that are not the paper's, and test files for them (for the report tests).

"short": stroke 18.5 mm (under 30 mm), a neo-Hookean wall; "wide": stroke 41.3 mm, eight
fold walls, no [material] (the FE model must say it falls back to Table 1). Neither nests its
walls (R3i + S cos θ0 < R2i, with room for the FE's rounded folds, which reach further). The data are the model's own forces with a small deterministic
offset, so that every file is drawn and compared; pressures and masses differ from the paper's
(125 kPa; 0, 1, 2, 3.5 kg) so that a paper value leaking into these reports shows.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

SHORT = """
[metadata]
name = "short-sleeve"
description = "a made-up short sleeve for the report tests"
[geometry]
cap_outer_radius = "16 mm"
cap_inner_radius = "10 mm"
outer_wall_radius = "16 mm"
inner_wall_radius = "10 mm"
fold_length = "5 mm"
fold_angle = "15 deg"
fold_walls = 5
[stiffness]
coefficients = [2e-3, 0.05, 1.5, 0.1]
extension_unit = "mm"
force_unit = "N"
source = "made up for the tests"
[material]
model = "neo_hookean"
mu = "4 MPa"
[fem]
wall_thickness = "0.6 mm"
cap_thickness = "1 mm"
base_thickness = "1 mm"
element_size = "1 mm"
elements_through_wall = 2
"""

WIDE = """
[metadata]
name = "wide-sleeve"
[geometry]
cap_outer_radius = "31 mm"
cap_inner_radius = "22 mm"
outer_wall_radius = "31 mm"
inner_wall_radius = "22 mm"
fold_length = "7.85 mm"
fold_angle = "20 deg"
fold_walls = 8
[stiffness]
coefficients = [1e-4, 0.02, 1.2, 0.0]
extension_unit = "mm"
force_unit = "N"
[fem]
wall_thickness = "0.5 mm"
element_size = "1 mm"
"""


def write_design(folder: Path, name: str) -> Path:
    path = Path(folder) / f"{name}.toml"
    path.write_text({"short": SHORT, "wide": WIDE}[name])
    return path


def _offset(n: int, size: float) -> np.ndarray:
    return size * np.sin(np.arange(n) * 1.7 + 0.3)


def write_data(folder: Path, name: str) -> list[Path]:
    """Two stiffness, two prescribed-extension, two static-load and (wide) two tensile files."""
    from lssa import load_actuator

    folder = Path(folder)
    a = load_actuator(write_design(folder, name))
    stroke = a.geometry.stroke
    files = []
    y = np.round(np.linspace(0.0, 0.9 * stroke, 7), 3)
    for i, scale in enumerate((1.0, 1.05)):
        f = scale * a.stiffness.force(y) + _offset(y.size, 0.3)
        path = folder / f"{name}-stiffness-{i + 1}.csv"
        path.write_text(
            f"# test: stiffness\n# specimen: {name} stiffness {i + 1}\nextension [mm],force [N]\n"
            + "".join(f"{u:g},{v:.4f}\n" for u, v in zip(y, f))
        )
        files.append(path)
    pressures = (60.0, 90.0) if name == "short" else (70.0, 150.0)
    for i, kpa in enumerate(pressures):
        f = a.force(kpa / 1000.0, y).force * 0.95 + _offset(y.size, 1.0)
        path = folder / f"{name}-prescribed-{int(kpa)}kPa.csv"
        path.write_text(
            f"# test: prescribed_extension\n# pressure: {kpa:g} kPa\n# specimen: {name} at {kpa:g} kPa\n"
            "extension [mm],force [N]\n" + "".join(f"{u:g},{v:.4f}\n" for u, v in zip(y, f))
        )
        files.append(path)
    masses = (0.5, 1.5) if name == "short" else (2.5, 4.0)
    top = max(pressures)
    p = np.linspace(0.0, top, 6)
    from lssa.model.static_load import static_load_force
    from lssa.units import STANDARD_GRAVITY

    for m in masses:
        f = static_load_force(p / 1000.0, m * STANDARD_GRAVITY, a) * 0.97 + np.abs(_offset(p.size, 0.5))
        path = folder / f"{name}-static-{m:g}kg.csv"
        path.write_text(
            f"# test: static_load\n# load: {m:g} kg\n# specimen: {name} with {m:g} kg\npressure [kPa],force [N]\n"
            + "".join(f"{u:g},{v:.4f}\n" for u, v in zip(p, f))
        )
        files.append(path)
    if name == "wide":
        for i, mu in enumerate((3.0, 3.3)):
            stretch = np.linspace(1.0, 3.0, 9)
            stress = mu * (stretch - stretch**-2)  # neo-Hookean uniaxial nominal stress
            path = folder / f"{name}-tensile-{i + 1}.csv"
            path.write_text(
                f"# test: tensile\n# specimen: coupon {i + 1}\nstretch [-],nominal stress [MPa]\n"
                + "".join(f"{u:g},{v:.5f}\n" for u, v in zip(stretch, stress))
            )
            files.append(path)
    return files
