"""fit-stiffness reads a stiffness test as an instrument wrote it (issue 11: every command that takes test data)."""

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import cli


def test_semicolon_export_with_decimal_commas_and_a_metadata_block(tmp_path):
    # FK = 4e-4 y³ + 0.01 y² + 2 y - 0.2 [N, y in mm], written as a testing machine would: a
    # key;value block, units in parentheses, semicolons, decimal commas, extension in cm. A cubic
    # through exact points is recovered to rounding (the values are written with 9 digits).
    y = np.linspace(0.0, 40.0, 9)
    force = 4e-4 * y**3 + 0.01 * y**2 + 2.0 * y - 0.2
    lines = ["Machine;Instron 5569", "Speed (mm/min);100", "", "Extension (cm);Load (N)"]
    lines += [f"{v / 10:.9g};{f:.9g}".replace(".", ",") for v, f in zip(y, force)]
    path = tmp_path / "stiffness.csv"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    result = CliRunner().invoke(cli, ["fit-stiffness", str(path), "--format", "json"])
    assert result.exit_code == 0, result.output
    import json

    fit = json.loads(result.stdout)
    values = {row["power"]: row["coefficient"] for row in fit["coefficients"]}
    assert values == pytest.approx({3: 4e-4, 2: 0.01, 1: 2.0, 0: -0.2}, rel=1e-6, abs=1e-7)
    assert fit["points"] == 9


def test_fem_calibrate_reads_the_file_fit_stiffness_reads(tmp_path, monkeypatch):
    # examples/stiffness.csv ('Displacement (mm)', 'Load (N)': Eq. 10 at 2 mm steps) was refused by
    # fem-calibrate ("needs columns 'extension [mm]' and 'force [N]'"); it must get the same points
    # fit-stiffness fits. The FE fit is replaced by one that records what it was given (no felupe run).
    from pathlib import Path

    import lssa.fem.identify

    example = Path(__file__).parents[2] / "examples" / "stiffness.csv"
    given = {}

    def record(actuator, y, force, **kwargs):
        given["y"], given["force"] = np.asarray(y), np.asarray(force)
        raise SystemExit(0)

    monkeypatch.setattr(lssa.fem.identify, "fem_calibrate", record)
    monkeypatch.setattr("lssa.cli.fem._need_felupe", lambda: None)
    result = CliRunner().invoke(cli, ["fem-calibrate", "paper", str(example)])
    assert result.exit_code == 0, result.output
    # Eq. 10, FK = 4.1481e-4 y^3 + 1.2865e-2 y^2 + 2.0789 y - 0.2246 [N], at y = 0, 2, ..., 40 mm; the file
    # has 4 decimals, so 5e-5 N is its rounding
    y = np.arange(0.0, 41.0, 2.0)
    assert given["y"].tolist() == y.tolist()
    assert given["force"] == pytest.approx(
        4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246, abs=5e-5
    )
