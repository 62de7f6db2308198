"""The report commands as a user runs them: without matplotlib, with missing parents, the timing."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from lssa.cli import cli

SRC = str(Path(__file__).resolve().parents[1] / "src")
HIDE = "import sys; sys.modules['matplotlib'] = None; from lssa.cli import main; main(sys.argv[1:])"


@pytest.mark.parametrize(
    "args",
    [
        ["plot", "paper", "-o", "{tmp}/x.png"],
        ["reproduce", "-o", "{tmp}/r", "--no-fem"],
        ["report", "paper", "-o", "{tmp}/r", "--no-fem"],
        ["force", "paper", "-p", "125kPa", "--plot", "{tmp}/f.png"],
    ],
)
def test_drawing_without_matplotlib_is_one_clean_line(tmp_path, args):
    # matplotlib hidden in a real process: one line on stderr naming the extra, exit code 2, nothing written
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    done = subprocess.run(
        [sys.executable, "-c", HIDE, *args], capture_output=True, text=True, env=env, timeout=120
    )
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert (
        len(lines) == 1
        and lines[0].startswith("lssa: error:")
        and "matplotlib" in lines[0]
        and "lssa[report]" in lines[0]
    )
    assert list(tmp_path.iterdir()) == []


def test_output_parents_are_created_and_the_time_is_the_commands(tmp_path):
    out = tmp_path / "a" / "b" / "report"
    result = CliRunner().invoke(cli, ["reproduce", "-o", str(out), "--no-fem"])
    assert result.exit_code == 0, result.output
    assert (out / "report.html").is_file()
    timings = [line for line in result.output.splitlines() if " s" in line and "wrote" in line]
    assert len(timings) == 1 and timings[0].startswith(f"wrote {out / 'report.html'} in ")
    again = CliRunner().invoke(cli, ["reproduce", "-o", str(out), "--no-fem"])
    assert again.exit_code == 2 and "pass --overwrite" in again.output


def test_missing_felupe_is_said_on_the_terminal(tmp_path, monkeypatch):
    monkeypatch.setattr(
        "lssa.felupe_compat.felupe_version", lambda: None
    )  # as its metadata reads where it is not installed
    result = CliRunner().invoke(cli, ["report", "paper", "-o", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    assert (
        "lssa: note: finite-element section skipped: felupe is not installed; pip install 'lssa[fem]'"
        in result.output
    )
    assert "Not run: felupe" in (tmp_path / "r" / "report.html").read_text()


def test_plot_draws_every_file(tmp_path):
    fig5 = tmp_path / "a.csv"
    fig5.write_text(
        "# test: prescribed_extension\n# pressure: 125 kPa\nextension [mm],force [N]\n0,112\n10,72\n"
    )
    other = tmp_path / "b.csv"
    other.write_text("# test: static_load\n# load: 1 kg\npressure [kPa],force [N]\n0,0\n100,70\n")
    out = tmp_path / "p.png"
    result = CliRunner().invoke(cli, ["plot", "paper", str(fig5), str(other), "-o", str(out)])
    assert result.exit_code == 0, result.output
    from lssa import load_actuator
    from lssa.io.experiments import read_experiment
    from lssa.report.figures import experiments_figure

    fig = experiments_figure([read_experiment(fig5), read_experiment(other)], load_actuator("paper"))
    assert len(fig.axes) == 2  # one panel per kind of test, each file on it
