"""``lssa surrogate``: bad input is one line and exit code 2; one small real-FE run end to end."""

from __future__ import annotations

import json
import re
import textwrap
from importlib.resources import files

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import cli

pytest.importorskip("sklearn")

SPEC = """
[space]
base = "{base}"
seed = 1

[vary]
"geometry.fold_angle" = {{ min = "24 deg", max = "26 deg" }}

[operating]
pressure = "125 kPa"
"""


def _spec(tmp_path, base="paper"):
    path = tmp_path / "spec.toml"
    path.write_text(textwrap.dedent(SPEC.format(base=base)), encoding="utf-8")
    return path


@pytest.mark.parametrize(
    "args, message",
    [
        (["--samples", "1"], "--samples: 1: at least 2"),
        (["--held-out", "-1"], "--held-out: -1"),
        (["--workers", "2", "--scheduler", "tcp://x:1"], "not both"),
    ],
)
def test_bad_options_are_one_line_and_exit_2(tmp_path, args, message):
    result = CliRunner().invoke(cli, ["surrogate", str(_spec(tmp_path)), "-o", str(tmp_path / "m"), *args])
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not (tmp_path / "m").exists()


def test_an_existing_model_is_kept_without_overwrite(tmp_path):
    (tmp_path / "m").mkdir()
    (tmp_path / "m" / "model.json").write_text("{}")
    result = CliRunner().invoke(cli, ["surrogate", str(_spec(tmp_path)), "-o", str(tmp_path / "m")])
    assert result.exit_code == 2 and "--overwrite" in result.output
    assert (tmp_path / "m" / "model.json").read_text() == "{}"


def test_real_fe_end_to_end_on_a_coarse_section(tmp_path):
    """Three FE designs (two to train, one held out) on a coarse mesh: the pipeline runs through the
    FE, writes one sample a design and the model file, and a second run solves nothing."""
    pytest.importorskip("felupe")
    text = (files("lssa.data") / "paper.toml").read_text(encoding="utf-8")
    text = re.sub(r'element_size = "[^"]*"', 'element_size = "1.0 mm"', text)
    text = re.sub(r"elements_through_wall = \d+", "elements_through_wall = 2", text)
    (tmp_path / "coarse.toml").write_text(text, encoding="utf-8")
    spec = _spec(tmp_path, base="coarse.toml")
    out = tmp_path / "m"
    result = CliRunner().invoke(
        cli, ["surrogate", str(spec), "-o", str(out), "--samples", "2", "--held-out", "1"]
    )
    assert result.exit_code == 0, result.output
    samples = sorted((out / "samples").glob("*.json"))
    assert len(samples) == 3
    fe = json.loads(samples[0].read_text())
    # Eq. 10 (the paper's stiffness test, which the shipped section was identified from) gives
    # FK(20 mm) = 4.1481e-4 * 8000 + 1.2865e-2 * 400 + 2.0789 * 20 - 0.2246 = 49.82 N; a coarse mesh
    # (1 mm elements, 2 through the wall) of a fold angle within 1 deg of the paper's is stiffer by
    # its discretisation, within a third of it (measured ~50-60 N)
    assert fe["complete"] and 40.0 < fe["stiffness"][4] < 70.0
    model = json.loads((out / "model.json").read_text())
    assert model["held_out"]["designs"] == 1
    assert "held-out error over 1 FE designs" in result.output
    again = CliRunner().invoke(
        cli, ["surrogate", str(spec), "-o", str(out), "--samples", "2", "--held-out", "1", "--overwrite"]
    )
    assert again.exit_code == 0 and "(0 solved, 3 from the sample directory" in again.output
    assert np.isfinite(model["held_out"]["rms [%]"][0])


def test_adaptive_designs_are_added_and_the_error_measured_again(tmp_path, monkeypatch):
    """The command's --adaptive path, on the FE's closed-form stand-in (tests/design/test_surrogate.py)."""
    from test_surrogate import (
        stand_in,
        stand_in_key,
    )  # tests/design is on the path (rootdir-relative imports)

    from lssa.design import surrogate as S

    monkeypatch.setattr(S, "fe_stiffness", stand_in)
    monkeypatch.setattr(S, "sample_key", stand_in_key)
    spec = tmp_path / "spec.toml"
    spec.write_text(
        textwrap.dedent(SPEC.format(base="paper")).replace(
            '"geometry.fold_angle" = { min = "24 deg", max = "26 deg" }',
            '"geometry.fold_angle" = { min = "22 deg", max = "28 deg" }\n'
            '"geometry.fold_length" = { min = "4.2 mm", max = "4.8 mm" }\n'
            '"fem.wall_thickness" = { min = "0.72 mm", max = "0.86 mm" }',
        )
    )
    out = tmp_path / "m"
    args = ["surrogate", str(spec), "-o", str(out), "--samples", "6", "--held-out", "4", "--adaptive", "2"]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert "before the 2 adaptive FE designs: held-out error" in result.output
    assert len(list((out / "samples").glob("*.json"))) == 12  # 6 + 4 + 2
    model = json.loads((out / "model.json").read_text())
    assert len(model["x"]) == 8 and model["metadata"]["adaptive"] == 2
    bad = CliRunner().invoke(cli, ["surrogate", str(spec), "-o", str(tmp_path / "n"), "--adaptive", "-1"])
    assert bad.exit_code == 2 and "--adaptive: -1" in bad.output
