"""``lssa simulate DESIGN [SCENARIO.toml] [--set KEY=VALUE]...``: a run written as CSV with its
figure; the keys from the design's [pneumatics] table, the scenario file and --set, each over the
one before; bad input one line, exit 2, nothing written; the options of earlier releases hidden
and deprecated, each a --set in disguise."""

from __future__ import annotations

import json
from pathlib import Path

import click
import pandas as pd
import pytest
from dyn_helpers import run_cli

ROOT = Path(__file__).resolve().parents[2]
STEP = str(ROOT / "examples" / "step-125kPa.toml")
VALVE = "C=1.5 dm3/(s*bar), b=0.3"
#: The settings of a short run, with units: no notes on stderr.
BASE = ["--set", "supply=200kPa", "--set", f"valve={VALVE}", "--set", "mass=1kg", "--set", "duration=0.1s"]


def paper_toml() -> str:
    from importlib import resources

    return resources.files("lssa.data").joinpath("paper.toml").read_text(encoding="utf-8")


def test_simulate_writes_the_run_and_prints_the_figures(tmp_path):
    out, fig = tmp_path / "run.csv", tmp_path / "run.png"
    r = run_cli(
        "simulate",
        "paper",
        STEP,
        "--set",
        "mass=1kg",
        "--set",
        "command=step:0.1s",
        "-o",
        str(out),
        "--plot",
        str(fig),
        "--linearize",
    )
    assert r.returncode == 0, r.stderr
    comment = out.read_text(encoding="utf-8").splitlines()[0]
    # the valve by its ISO 6358 names: "m" is the subsonic index, not a mass
    assert comment == (
        "# lssa simulate paper: done; supply 125 kPa; valve: sonic conductance C = 1 dm3/(s*bar), "
        "critical pressure ratio b = 0.3, subsonic index m = 0.5"
    )
    frame = pd.read_csv(out, comment="#")
    for column in (
        "time [s]",
        "pressure [kPa]",
        "extension [mm]",
        "velocity [mm/s]",
        "force [N]",
        "mass flow [g/s]",
    ):
        assert column in frame.columns
    assert len(frame) == 501  # 0.5 s at 1 kHz, both ends
    # the chamber settles at the supply: 125 kPa (0.5 kPa: the run is 0.4 s after the step)
    assert frame["pressure [kPa]"].iloc[-1] == pytest.approx(125.0, abs=0.5)
    assert "extension rise time 10-90% [s]" in r.stdout and "air used (ANR) [l]" in r.stdout
    assert "natural frequency [Hz]" in r.stdout
    assert fig.stat().st_size > 1000


def test_design_file_with_a_pneumatics_table(tmp_path):
    design = tmp_path / "sleeve.toml"
    design.write_text(
        paper_toml()
        + '\n[pneumatics]\nsupply = "100 kPa"\nvalve = "C=1 dm3/(s*bar), b=0.3"\nmass = "0.5 kg"\n'
        'damping = "0.05 N*s/mm"\ncommand = "step:0.05s"\nduration = "0.3 s"\n',
        encoding="utf-8",
    )
    r = run_cli("simulate", str(design), "--format", "json")
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["final pressure [kPa]"] == pytest.approx(100.0, abs=0.5)  # settled at the 100 kPa supply
    assert summary["simulated time [s]"] == pytest.approx(0.3)


def test_design_table_then_scenario_file_then_set(tmp_path):
    # The same key in the three places: the last wins. The chamber settles at the supply pressure
    # (0.5 kPa after 0.5 s), so the final pressure says which supply ran.
    design = tmp_path / "sleeve.toml"
    design.write_text(
        paper_toml() + '\n[pneumatics]\nsupply = "100 kPa"\nvalve = "C=1 dm3/(s*bar), b=0.3"\n'
        'damping = "0.05 N*s/mm"\nduration = "0.5 s"\n',
        encoding="utf-8",
    )
    scenario = tmp_path / "run.toml"
    scenario.write_text('supply = "150 kPa"\n', encoding="utf-8")

    def final(*args):
        r = run_cli("simulate", str(design), *args, "--format", "json")
        assert r.returncode == 0, r.stderr
        return json.loads(r.stdout)["final pressure [kPa]"]

    assert final() == pytest.approx(100.0, abs=0.5)
    assert final(str(scenario)) == pytest.approx(150.0, abs=0.5)
    assert final(str(scenario), "--set", "supply=180kPa") == pytest.approx(180.0, abs=0.5)


@pytest.mark.parametrize(
    "args, message",
    [
        (
            ["--set", "valve=C=1.5 dm3/(s*bar), b=1.2"],
            "--set valve: critical pressure ratio b = 1.2: must be in (0, 1)",
        ),
        (
            ["--set", "valve=C=-1 dm3/(s*bar), b=0.3"],
            "--set valve: sonic conductance C = '-1 dm3/(s*bar)': must not be negative",
        ),
        (
            ["--set", "valve=C=1.5 mm, b=0.3"],
            "--set valve: '1.5 mm' is not a sonic conductance (e.g. '1.5 dm3/(s*bar)')",
        ),
        (["--set", "mass=-1kg"], "--set mass: moving mass -1 kg: must be positive"),
        (["--set", "supply=-10kPa"], "--set supply: supply pressure -10 kPa (gauge): must not be negative"),
        (["--set", "dead_volume=-2 cm^3"], "--set dead_volume: dead volume -2000 mm3: must not be negative"),
        (
            ["--set", "polytropic_index=1.8"],
            "--set polytropic_index: polytropic index 1.8: must be in [1, 1.67] (1 isothermal, 1.4 adiabatic air)",
        ),
        (["--set", "valve_kind=4/2"], "--set valve_kind: '4/2': expected one of 3/2, 5/3, proportional"),
        (["--set", "duration=0s"], "--set duration: 0 s: must be positive"),
        (
            ["--set", "duration=1s", "--set", "output_rate=10MHz"],
            "--set output_rate: 1 s at 1e+07 Hz: 1e+07 output samples, at most 5e+06",
        ),
        (["--set", "command=pwm:5Hz,1.5"], "--set command: 'pwm:5Hz,1.5': pwm: duty 1.5 must be in [0, 1]"),
        (["--set", "suply=3bar"], "--set: unknown key 'suply' (did you mean supply?)"),
        (
            ["--set", "colour=red"],
            "--set: unknown key 'colour' (the keys are supply, valve, exhaust_valve, valve_kind, dead_volume, "
            "polytropic_index, leakage, mass, damping, load, load_cell, area, hysteresis, command, duration, "
            "output_rate, method)",
        ),
        (["--set", "mass"], "--set: 'mass': expected KEY=VALUE, e.g. 'supply=125 kPa'"),
    ],
)
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, args, message):
    out = tmp_path / "run.csv"
    r = run_cli("simulate", "paper", *BASE, *args, "-o", str(out))
    assert r.returncode == 2
    assert r.stderr.strip() == f"lssa: error: {message}"
    assert not out.exists()


def test_a_misspelt_key_in_a_scenario_file_names_the_file_and_the_key(tmp_path):
    scenario = tmp_path / "run.toml"
    scenario.write_text(
        'supply = "125 kPa"\nvalve = "C=1 dm3/(s*bar), b=0.3"\ndampng = "0.05 N*s/mm"\n', encoding="utf-8"
    )
    r = run_cli("simulate", "paper", str(scenario))
    assert r.returncode == 2
    assert r.stderr.strip() == f"lssa: error: {scenario}: unknown key 'dampng' (did you mean damping?)"
    scenario.write_text(
        'supply = "125 kPa"\nvalve = "C=1 dm3/(s*bar), b=0.3"\nmass = "-1 kg"\n', encoding="utf-8"
    )
    r = run_cli("simulate", "paper", str(scenario))
    assert r.stderr.strip() == f"lssa: error: {scenario}: mass: moving mass -1 kg: must be positive"


def test_a_chamber_with_no_volume_is_one_line_naming_the_dead_volume(tmp_path):
    # Issue 26: flat folds at rest (θ0 = 0) hold V(0) = 0 mm³ (lssa.chamber_volume); without a dead
    # volume the run failed with "float division by zero" (exit 1). Now: refused before it runs.
    design = tmp_path / "flat.toml"
    design.write_text(paper_toml().replace('fold_angle = "25 deg"', 'fold_angle = "0 deg"'), encoding="utf-8")
    assert 'fold_angle = "0 deg"' in design.read_text(encoding="utf-8")
    out = tmp_path / "run.csv"
    tail = "chamber volume 0 mm3 at y = 0 mm (sleeve 0 mm3 + dead volume 0 mm3): must be positive (give a dead volume: the tube and ports)"
    r = run_cli("simulate", str(design), *BASE, "--set", "load=1kg", "-o", str(out))
    assert (r.returncode, r.stderr.strip()) == (2, f"lssa: error: dead_volume (default 0 mm^3): {tail}")
    r = run_cli(
        "simulate", str(design), *BASE, "--set", "load=1kg", "--set", "dead_volume=0 mm^3", "-o", str(out)
    )
    assert (r.returncode, r.stderr.strip()) == (2, f"lssa: error: --set dead_volume: {tail}")
    assert not out.exists()


def test_bare_numbers_get_a_note_and_the_same_run():
    with_units = run_cli(
        "simulate",
        "paper",
        "--set",
        "supply=125kPa",
        "--set",
        "valve=C=1.0 dm3/(s*bar), b=0.3",
        "--set",
        "mass=0.1kg",
        "--set",
        "damping=0.05 N*s/mm",
        "--set",
        "command=pwm:20Hz,0.5",
        "--set",
        "duration=0.2s",
    )
    bare = run_cli(
        "simulate",
        "paper",
        "--set",
        "supply=125",
        "--set",
        "valve=C=1.0, b=0.3",
        "--set",
        "mass=0.1",
        "--set",
        "damping=0.05",
        "--set",
        "command=pwm:20,0.5",
        "--set",
        "duration=0.2",
    )
    assert with_units.returncode == bare.returncode == 0, bare.stderr
    assert bare.stdout == with_units.stdout and with_units.stderr == ""
    assert bare.stderr.splitlines() == [
        "lssa: note: --set supply: read 125 as 125 kPa (give a unit to say otherwise)",
        "lssa: note: --set valve: read C=1.0 as C=1.0 dm3/(s*bar) (give a unit to say otherwise)",
        "lssa: note: --set mass: read 0.1 as 0.1 kg (give a unit to say otherwise)",
        "lssa: note: --set damping: read 0.05 as 0.05 N*s/mm (give a unit to say otherwise)",
        "lssa: note: --set command: read pwm:20,0.5 as pwm:20 Hz,0.5 (give a unit to say otherwise)",
        "lssa: note: --set duration: read 0.2 as 0.2 s (give a unit to say otherwise)",
    ]


def test_options_of_earlier_releases_are_hidden_deprecated_sets():
    from lssa.cli import cli
    from lssa.cli.dynamics import _ALIASES
    from lssa.dynamics.scenario import KEYS

    command = cli.get_command(click.Context(cli), "simulate")
    visible = [p for p in command.params if isinstance(p, click.Option) and not p.hidden]
    assert [p.opts for p in visible] == [
        ["--set"],
        ["--linearize"],
        ["--format"],
        ["-o", "--output"],
        ["--plot"],
        ["--overwrite"],
    ]
    assert all(key in KEYS for _, _, key in _ALIASES)
    helped = run_cli("simulate", "--help").stdout
    for names, _, _ in _ALIASES:
        assert not any(f"{n} " in helped for n in names)
    for name, key in KEYS.items():  # every key in the help, with its default
        assert any(
            line.split()[:2] == [name, key.shown_default().split()[0]]
            for line in helped.splitlines()
            if line.strip()
        ), name
    # the same run spelt both ways
    old = run_cli(
        "simulate",
        "paper",
        "--supply",
        "200kPa",
        "--valve",
        VALVE,
        "--mass",
        "1kg",
        "--duration",
        "0.1s",
        "--format",
        "json",
    )
    new = run_cli("simulate", "paper", *BASE, "--format", "json")
    assert old.returncode == new.returncode == 0, old.stderr
    assert old.stdout == new.stdout
    assert old.stderr.splitlines() == [
        "lssa: note: --supply is deprecated: write --set supply=200kPa (or the key in a scenario file)",
        "lssa: note: --valve is deprecated: write --set 'valve=C=1.5 dm3/(s*bar), b=0.3' (or the key in a scenario file)",
        "lssa: note: --mass is deprecated: write --set mass=1kg (or the key in a scenario file)",
        "lssa: note: --duration is deprecated: write --set duration=0.1s (or the key in a scenario file)",
    ]
    bad = run_cli(
        "simulate", "paper", *BASE[:4], "--mass", "-1kg"
    )  # (an alias is under --set: BASE's mass would win)
    assert (bad.returncode, bad.stderr.strip()) == (
        2,
        "lssa: error: --mass: moving mass -1 kg: must be positive",
    )


def test_command_file_with_time_going_back(tmp_path):
    commands = tmp_path / "cmd.csv"
    commands.write_text("time [s],command [-]\n0,0\n0.2,1\n0.1,0\n", encoding="utf-8")
    out = tmp_path / "run.csv"
    r = run_cli("simulate", "paper", *BASE, "--set", f"command=csv:{commands}", "-o", str(out))
    assert r.returncode == 2
    assert (
        r.stderr.strip()
        == f"lssa: error: {commands}: command table: time goes back or repeats at row 3: 0.1 s after 0.2 s"
    )
    assert not out.exists()


def test_a_command_file_named_in_a_scenario_file_is_read_from_its_folder(tmp_path):
    # commands.csv beside run.toml, the run started from elsewhere: opened at 0.02 s, shut at
    # 0.06 s, so the valve is open for 40 ms and the air taken is what a 0.02-0.06 s step takes.
    folder = tmp_path / "cases"
    folder.mkdir()
    (folder / "commands.csv").write_text("time [s],command [-]\n0,0\n0.02,1\n0.06,0\n", encoding="utf-8")
    (folder / "run.toml").write_text(
        'supply = "125 kPa"\nvalve = "C=1 dm3/(s*bar), b=0.3"\ncommand = "csv:commands.csv"\n'
        'duration = "0.1 s"\n',
        encoding="utf-8",
    )
    r = run_cli("simulate", "paper", str(folder / "run.toml"), "--format", "json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["simulated time [s]"] == pytest.approx(0.1)


def test_step_measures_only_for_a_step_and_a_pwm_run_its_last_cycle(tmp_path):
    # issue 26: a PWM run's summary printed step measures ("pressure rise time 6.9e-05 s",
    # "overshoot 965 %"), which mean nothing for a periodic command. Now: a step's rise, settling and
    # overshoot only for a step; a periodic command's last full cycle, read here from the written run
    # itself (5 Hz from t = 0 over 1 s: the last whole cycle is 0.8-1.0 s); a ramp neither.
    out = tmp_path / "pwm.csv"
    pwm = ["--set", "command=pwm:5Hz,0.5", "--set", "duration=1s", "--format", "json", "-o", str(out)]
    r = run_cli("simulate", "paper", STEP, *pwm)
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert not any("rise time" in k or "overshoot" in k or "settling" in k for k in summary)
    run = pd.read_csv(out, comment="#")
    last = run[run["time [s]"] >= 0.8 - 1e-9]
    swing = last["extension [mm]"].max() - last["extension [mm]"].min()
    # rel 1e-7: the CSV keeps 10 significant digits of the extension; the summary the full float
    assert summary["last cycle's extension swing [mm]"] == pytest.approx(swing, rel=1e-7)
    assert swing > 1.0  # the valve opens and exhausts every 200 ms: the cap moves
    assert summary["air per cycle (ANR) [l]"] > 0
    ramp = run_cli("simulate", "paper", STEP, "--set", "command=ramp:0.05s,0.3s", "--format", "json")
    assert ramp.returncode == 0, ramp.stderr
    keys = json.loads(ramp.stdout)
    assert not any("rise time" in k or "last cycle" in k for k in keys)
    step = json.loads(run_cli("simulate", "paper", STEP, "--format", "json").stdout)
    assert step["extension rise time 10-90% [s]"] > 0 and "last cycle's extension swing [mm]" not in step
