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
        # springs: the quicker sector (the shipped design meshes its ties as webs)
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


def test_the_sector_takes_the_shipped_webs_as_strips(tmp_path, small_design, monkeypatch):
    # the shipped design's ties are webs: the sector sweeps them as its 8 strips (lssa.fem.sector)
    webbed = tmp_path / "webbed.toml"
    webbed.write_text(
        small_design.read_text(encoding="utf-8").replace(
            'representation = "springs"', 'representation = "web"'
        ),
        encoding="utf-8",
    )
    out = tmp_path / "sector.csv"
    # a sector larger than this says so before it starts (the shipped section's has 226,000 DOFs)
    monkeypatch.setattr("lssa.cli.fem.SECTOR_LARGE", 1000)
    result = CliRunner().invoke(
        cli, ["fem", str(webbed), "--model", "sector", "--case", "stiffness", "-y", "2mm", "-o", str(out)]
    )
    assert result.exit_code == 0, result.output
    curve = pd.read_csv(out, comment="#")
    assert curve["trusted"].all() and curve["force [N]"].iloc[1] < 0  # the sleeve pulls back
    note = next(line for line in result.output.splitlines() if "displacement DOFs" in line)
    assert re.search(r"the sector has \d{1,3}(,\d{3})* displacement DOFs", note)
    assert "coarser" not in note  # 1 mm x 2 is already the study's section: nothing to suggest


def test_the_shipped_sections_sector_says_it_is_large_and_what_is_coarser(capsys):
    # the shipped section (0.25 mm x 4) swept over 9 planes: 3 x 75,330 nodes
    from lssa import load_actuator
    from lssa.cli.fem import _sector_size_note
    from lssa.fem.section import section_settings

    paper = load_actuator("paper")
    _sector_size_note(paper, section_settings(paper.fem))
    note = capsys.readouterr().err
    assert "the sector has 225,990 displacement DOFs" in note
    assert 'element_size = "0.6 mm" and elements_through_wall = 2, as lssa report --fe-sector uses' in note
