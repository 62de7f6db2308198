"""``lssa fit-material`` through click and through a real subprocess."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from lssa.cli import cli

ROOT = Path(__file__).resolve().parents[2]
TRELOAR = ROOT / "src" / "lssa" / "data" / "treloar1944.csv"


def run(*args):
    return CliRunner().invoke(cli, ["fit-material", *map(str, args)])


def test_table_with_export(tmp_path):
    result = run(TRELOAR, "--model", "mooney_rivlin_5", "--model", "yeoh_3", "--export", "ansys")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0].split()[:3] == ["rank", "model", "status"]
    assert lines[1].split()[1:3] in (["yeoh_3", "ok"], ["yeoh_3", "ok*"]) and lines[2].split()[1:3] == [
        "mooney_rivlin_5",
        "unstable",
    ]
    assert "TB,HYPER,1,1,5,MOONEY" in result.output and "TB,HYPER,1,1,3,YEOH" in result.output


def test_json(tmp_path):
    result = run(
        TRELOAR, "--model", "neo_hookean", "--case", "uniaxial", "--error", "absolute", "--format", "json"
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    # issue 4: mu = 0.5706 MPa on this file (neo-Hookean, uniaxial, absolute)
    assert data["neo_hookean"]["parameters"]["mu"] == pytest.approx(0.5706, abs=5e-5)
    assert set(data["neo_hookean"]) >= {"parameters", "rms [MPa]", "r2", "stable"}
    assert list(data["neo_hookean"]["rms [MPa]"]) == ["uniaxial"]


def test_all_models_plot_and_export_file(tmp_path):
    plot, exported = tmp_path / "fits.png", tmp_path / "abaqus.inp"
    result = run(
        TRELOAR,
        "--model",
        "all",
        "--strain-range",
        "0:660%",
        "--export",
        "abaqus",
        "--export-file",
        exported,
        "--plot",
        plot,
    )
    assert result.exit_code == 0, result.output
    assert plot.read_bytes()[:4] == b"\x89PNG"
    text = exported.read_text()
    assert "*HYPERELASTIC, OGDEN, N=3" in text and "Abaqus has no built-in gent model" in text
    assert run(TRELOAR, "--plot", plot).exit_code == 2  # exists: needs --overwrite
    assert run(TRELOAR, "--plot", plot, "--overwrite").exit_code == 0


def _csv(tmp_path, body, header="stretch [-],nominal stress [MPa]"):
    path = tmp_path / "data.csv"
    path.write_text(header + "\n" + body)
    return path


GOOD = "1.0,0\n1.5,0.3\n2.0,0.5\n3.0,0.8\n4.0,1.2\n5.0,1.7\n"


@pytest.mark.parametrize(
    "body,args,message",
    [
        ("1.0,0\n-1.5,0.3\n2.0,0.5\n", ["--case", "uniaxial"], "line 3: stretch must be > 0, got -1.5"),
        (
            "1.0,0\n1.5,-0.3\n2.0,0.5\n",
            ["--case", "uniaxial"],
            "line 3: stress -0.3 MPa at stretch 1.5 has the wrong sign",
        ),
        (
            "1.0,0\n1.5,nan\n2.0,0.5\n",
            ["--case", "uniaxial"],
            "line 3, column 'nominal stress .MPa.': 'nan' is not a finite number",
        ),
        (
            "1.5,0.3\n2.0,0.5\n",
            ["--case", "uniaxial"],
            "2 data points to fit .* mooney_rivlin_5 has 5 parameters",
        ),
        (GOOD, ["--case", "uniaxial", "--model", "mooney"], "unknown model 'mooney'"),
        (GOOD, ["--case", "torsion"], "unknown load case 'torsion'"),
        (GOOD, [], "no 'loadcase' column; give the load case"),
        (
            GOOD,
            ["--case", "uniaxial", "--model", "gent", "--export", "abaqus"],
            "Abaqus has no built-in gent model",
        ),
        (GOOD, ["--case", "uniaxial", "--strain-range", "3:1"], "LOW must be below HIGH"),
    ],
)
def test_bad_input(tmp_path, body, args, message):
    path = _csv(tmp_path, body)
    plot = tmp_path / "out.png"
    result = run(path, *args, "--plot", plot)
    assert result.exit_code == 2, result.output
    assert len(result.output.strip().splitlines()) == 1 and "Traceback" not in result.output
    import re

    assert re.search(message, result.output), result.output
    assert not plot.exists()


def test_unit_that_is_not_a_stress(tmp_path):
    path = _csv(tmp_path, GOOD, header="stretch [-],nominal stress [mm]")
    result = run(path, "--case", "uniaxial")
    assert result.exit_code == 2 and "'mm' is not a unit of stress (e.g. MPa)" in result.output
    # and a stress unit is converted: the same data in kPa give the same mu [MPa]
    mpa = json.loads(
        run(_csv(tmp_path, GOOD), "--case", "uniaxial", "--model", "neo_hookean", "--format", "json").stdout
    )
    path = _csv(
        tmp_path,
        "1.0,0\n1.5,300\n2.0,500\n3.0,800\n4.0,1200\n5.0,1700\n",
        header="stretch [-],nominal stress [kPa]",
    )
    result = run(path, "--case", "uniaxial", "--model", "neo_hookean", "--format", "json")
    mu = json.loads(result.stdout)["neo_hookean"]["parameters"]["mu"]
    assert mu == pytest.approx(mpa["neo_hookean"]["parameters"]["mu"], rel=1e-12)


def test_strain_and_coupon_columns(tmp_path):
    path = _csv(
        tmp_path,
        "0,0\n50,0.3\n100,0.5\n200,0.8\n300,1.2\n400,1.7\n",
        header="strain [%],nominal stress [MPa]",
    )
    a = json.loads(run(path, "--case", "uniaxial", "--model", "neo_hookean", "--format", "json").stdout)
    path2 = tmp_path / "coupon.csv"
    # ASTM D638 type IV (25 mm gauge, 6 x 3.2 mm): force = stress * 19.2 N, extension = strain * 25 mm
    path2.write_text(
        "# specimen: TPU 85A\nextension [mm],force [N]\n"
        + "".join(
            f"{e * 25},{s * 19.2}\n" for e, s in ((0, 0), (0.5, 0.3), (1, 0.5), (2, 0.8), (3, 1.2), (4, 1.7))
        )
    )
    b = json.loads(run(path2, "--case", "uniaxial", "--model", "neo_hookean", "--format", "json").stdout)
    assert a["neo_hookean"]["parameters"]["mu"] == pytest.approx(
        b["neo_hookean"]["parameters"]["mu"], rel=1e-12
    )


def test_subprocess_exit_code_and_one_line(tmp_path):
    path = _csv(tmp_path, "1.0,0\n1.5,-0.3\n2.0,0.5\n")
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run(
        [sys.executable, "-m", "lssa.cli", "fit-material", str(path), "--case", "uniaxial"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.count("\n") == 1 and "wrong sign for uniaxial tension" in proc.stderr
    ok = subprocess.run(
        [sys.executable, "-m", "lssa.cli", "fit-material", str(TRELOAR), "--model", "ogden_3"],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )
    assert ok.returncode == 0 and "ogden_3" in ok.stdout and "12 starts" in ok.stdout


def test_readme_materials_command(tmp_path, monkeypatch):
    # the README's Materials command, as written (path relative to the repository root)
    import re

    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"## Materials.*?```sh\n(.*?)```", readme, re.S).group(1).strip()
    args = block.split()[1:]
    assert args[0] == "fit-material"
    monkeypatch.chdir(ROOT)
    (tmp_path / "out").mkdir()  # the README writes under out/ (git ignores it)
    args = [str(tmp_path / a) if a.endswith(".png") else a for a in args]
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out" / "fits.png").exists()


def test_plot_keeps_the_legend_outside_the_axes(tmp_path):
    # fit-material --plot writes through lssa.io.files.save_figure, whose bbox_inches="tight" widens the
    # image to take in the legend placed right of the axes.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image
    import matplotlib.pyplot as plt

    from lssa.io.files import save_figure

    fig, ax = plt.subplots(figsize=(4, 3))
    ax.plot([0, 1], [0, 1], label="a long legend entry, outside the axes")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    path = save_figure(fig, tmp_path / "f.png", dpi=100)
    height, width = matplotlib.image.imread(path).shape[:2]
    assert width > 4 * 100 and height < width
