"""`lssa fem DESIGN --model sector`: the axisymmetric model's columns from the 3D sector."""

import re
from pathlib import Path

import pandas as pd
import pytest
from click.testing import CliRunner

from lssa.cli import cli


@pytest.fixture()
def small_design(tmp_path):
    """The paper design with 4 fold walls on a coarse section: seconds a point."""
    from lssa.data import __file__ as data

    text = (Path(data).parent / "paper.toml").read_text(encoding="utf-8")
    # whatever the shipped section is now (it is identified and changes): 4 fold walls, coarse
    for pattern, new in (
        (r"(?m)^fold_walls = \d+", "fold_walls = 4"),
        (r'(?m)^element_size = "[^"]*"', 'element_size = "1 mm"'),
        (r"(?m)^elements_through_wall = \d+", "elements_through_wall = 2"),
        # the sector has the ties as discrete strips (springs); the shipped design meshes them as webs
        (r'(?m)^representation = "web"', 'representation = "springs"'),
    ):
        text, count = re.subn(pattern, new, text)
        assert count == 1, pattern  # the design really is changed
    path = tmp_path / "small.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_sector_stiffness_has_the_axisymmetric_columns(tmp_path, small_design):
    out = {}
    for model in ("axisymmetric", "sector"):
        out[model] = tmp_path / f"{model}.csv"
        args = [
            "fem",
            str(small_design),
            "--model",
            model,
            "--case",
            "stiffness",
            "-y",
            "2mm",
            "-o",
            str(out[model]),
        ]
        result = CliRunner().invoke(cli, args)
        assert result.exit_code == 0, result.output
    axi, sector = (pd.read_csv(out[m], comment="#") for m in ("axisymmetric", "sector"))
    assert list(sector.columns) == list(axi.columns)
    assert sector["extension [mm]"].tolist() == [0.0, 2.0]
    # the sector's FK within its hoop discretisation (8 hexahedra round 22.5°: < 1 %) and the
    # axisymmetric model's contact (inactive at 2 mm, the folds open) of the axisymmetric FK
    assert sector["force [N]"].iloc[1] == pytest.approx(axi["force [N]"].iloc[1], rel=0.02)
    assert "(sector, experimental)" in out["sector"].read_text(encoding="utf-8").splitlines()[0]


def test_sector_refuses_volume_control(small_design):
    result = CliRunner().invoke(
        cli, ["fem", str(small_design), "--model", "sector", "--case", "blocked", "--follow"]
    )
    assert result.exit_code == 2
    assert "--follow" in result.output and "axisymmetric model's only" in result.output
    assert "Traceback" not in result.output


def test_the_sector_of_a_design_with_webs_is_one_clear_line(tmp_path):
    # the shipped paper design meshes its ties as webs (rings), which the sector cannot have:
    # refused before any solve, exit 2, naming the key, the value and what the sector takes
    out = tmp_path / "sector.csv"
    result = CliRunner().invoke(
        cli, ["fem", "paper", "--model", "sector", "--case", "stiffness", "-o", str(out)]
    )
    assert result.exit_code == 2, result.output
    line = result.output.strip().splitlines()[-1]
    assert "representation = 'web'" in line and "representation = 'springs'" in line
    assert "Traceback" not in result.output and not out.exists()
