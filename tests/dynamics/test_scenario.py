"""The Scenario: one table of keys, each default stated once, layers each over the one before,
unknown keys with their close matches, bare numbers noted, values refused where they were written."""

from __future__ import annotations

import dataclasses
import warnings

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import lssa
from lssa.dynamics import (
    PWM,
    Chirp,
    Mechanics,
    Pneumatics,
    Ramp,
    Sine,
    Step,
    System,
    Valve,
    parse_command,
    simulate,
)
from lssa.dynamics.inputs import spec
from lssa.dynamics.mechanics import Load, LoadCell
from lssa.dynamics.quantities import CONDUCTANCE, DAMPING, FREQUENCY, UnitNote, parse_derived
from lssa.dynamics.scenario import KEYS, REQUIRED, Layer, Scenario
from lssa.errors import InputError

NEEDED = ["supply=125 kPa", "valve=C=1 dm3/(s*bar), b=0.3"]


def read(*settings_, table=None):
    layers = [Layer.from_table(table, "d.toml: [pneumatics]")] if table else []
    return Scenario.read(*layers, Layer.from_settings([*NEEDED, *settings_]))


def test_the_fields_are_the_keys():
    assert [f.name for f in dataclasses.fields(Scenario)] == [*KEYS, "sources"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        read().mass = 1.0


def test_defaults_are_the_librarys_own():
    # stated once: where Pneumatics, Mechanics, Load, SleeveForce or simulate has a default, the key's is that one
    pn = Pneumatics(0.1, Valve(1e7, 0.3))
    me = Mechanics(1e-3)
    s = read()
    assert (s.valve_kind, s.dead_volume, s.polytropic_index, s.exhaust_valve, s.leakage) == (
        pn.kind,
        pn.dead_volume,
        pn.polytropic_index,
        pn.exhaust_valve,
        pn.leakage,
    )
    assert (s.damping, s.load, s.load_cell) == (me.damping, Load().force, me.load_cell)
    import inspect

    defaults = inspect.signature(simulate).parameters
    assert (s.output_rate, s.method) == (defaults["output_rate"].default, defaults["method"].default)
    assert (
        s.command == Step() and s.mass == 1e-4 and s.duration == 1.0
    )  # lssa's choices: 0.1 kg, a step at 0 s, 1 s


@pytest.mark.parametrize("name", [k for k, key in KEYS.items() if key.default not in (None, REQUIRED)])
def test_each_default_as_shown_reads_back_as_itself(name):
    # the help and the messages show a default ("0.1 kg", "step:0 s"); read as written, it is the default
    key = KEYS[name]
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnitNote)  # a shown default carries its unit
        assert key.reader.read(key.shown_default(), name, None) == key.default


def test_each_layer_over_the_one_before_and_where_each_key_came_from():
    table = {
        "supply": "100 kPa",
        "valve": "C=1 dm3/(s*bar), b=0.3",
        "mass": "0.5 kg",
        "damping": "0.05 N*s/mm",
    }
    design = Layer.from_table(table, "d.toml: [pneumatics]")
    file = Layer({"mass": "1 kg", "duration": "0.2 s"}, {}, "run.toml")
    sets = Layer.from_settings(["duration=0.3 s", "duration=0.4 s"])  # the later --set of one key wins
    s = Scenario.read(design, file, sets)
    assert (s.supply, s.mass, s.damping, s.duration) == (
        0.1,
        1e-3,
        0.05,
        0.4,
    )  # [MPa], [t] (1 kg = 1e-3 t), [N s/mm], [s]
    assert [s.where(k) for k in ("supply", "mass", "duration", "area")] == [
        "d.toml: [pneumatics] supply",
        "run.toml mass",
        "--set duration",
        "area (default paper)",
    ]


def test_none_unsets_an_optional_key():
    s = read(
        "leakage=none",
        table={"supply": "1 bar", "valve": "C=1 dm3/(s*bar), b=0.3", "leakage": "C=0.01 dm3/(s*bar), b=0.5"},
    )
    assert s.leakage is None
    with pytest.raises(InputError, match=r"^--set supply: "):
        read("supply=none")  # a required key has no none


def test_unknown_keys_name_the_close_ones():
    with pytest.raises(
        InputError, match=r"^d.toml: \[pneumatics\]: unknown key 'dead_volum' \(did you mean dead_volume\?\)$"
    ):
        Layer.from_table({"dead_volum": "1 cm^3"}, "d.toml: [pneumatics]")
    with pytest.raises(InputError, match=r"unknown key 'rate' \(did you mean output_rate\?\)"):
        Layer.from_settings(["rate=1kHz"])


def test_a_required_key_not_set():
    with pytest.raises(
        InputError,
        match=r"^valve: not set: give it in a scenario file, the design's \[pneumatics\] table or with --set valve=VALUE$",
    ):
        Scenario.read(Layer.from_settings(["supply=1 bar"]))


def test_bare_numbers_are_noted_with_the_unit_they_are_read_in():
    with pytest.warns(UnitNote) as caught:
        s = Scenario.read(
            Layer.from_table(
                {"supply": 125, "valve": "d=1.2, Cd=0.8", "load_cell": "10, 1e4", "output_rate": 500},
                "d.toml: [pneumatics]",
            )
        )
    assert [str(w.message) for w in caught] == [
        "d.toml: [pneumatics] supply: read 125 as 125 kPa (give a unit to say otherwise)",
        "d.toml: [pneumatics] valve: read d=1.2 as d=1.2 mm (give a unit to say otherwise)",
        "d.toml: [pneumatics] load_cell: read 10, 1e4 as 10 mm, 1e4 N/mm (give a unit to say otherwise)",
        "d.toml: [pneumatics] output_rate: read 500 as 500 Hz (give a unit to say otherwise)",
    ]
    assert (s.supply, s.load_cell, s.output_rate) == (0.125, LoadCell(10.0, 1e4), 500.0)
    # an orifice of 1.2 mm, Cd 0.8: C = 0.199 dm3/(s bar) per mm² of Cd A (docs/dynamics.md), A = π 0.6² mm²
    assert s.valve.conductance_dm3_s_bar == pytest.approx(0.199 * 0.8 * 3.14159265 * 0.36, rel=2e-3)


def test_units_that_lssa_units_has_no_kind_for():
    # 1 dm³/(s·bar) = 1e6 mm³ / (1 s × 0.1 MPa) = 1e7 mm³/(s·MPa); 1 l = 1 dm³; 20 N·s/m = 0.02 N·s/mm; 1 kHz = 1000 Hz
    assert parse_derived("1.5 dm3/(s*bar)", CONDUCTANCE) == 1.5e7
    assert parse_derived("1.5 l/(s bar)", CONDUCTANCE) == pytest.approx(1.5e7, rel=1e-15)
    assert parse_derived("20 N*s/m", DAMPING) == pytest.approx(0.02, rel=1e-15)
    assert parse_derived("1 kHz", FREQUENCY) == 1000.0
    with pytest.raises(InputError, match=r"^x: '5 mm' is not a frequency \(e.g. '5 Hz'\)$"):
        parse_derived("5 mm", FREQUENCY, where="x")
    with pytest.raises(
        InputError,
        match=r"^x: '1.5 dm3/\(s\*Bar\)' is not a sonic conductance \(e.g. '1.5 dm3/\(s\*bar\)'; Bar: did you mean bar\?\)$",
    ):
        parse_derived("1.5 dm3/(s*Bar)", CONDUCTANCE, where="x")


def test_a_scenario_file_runs_as_the_system_made_by_hand(paper, tmp_path):
    # examples/step-125kPa.toml is docs/dynamics.md's Python example: the same System, the same run
    from pathlib import Path

    step = Path(__file__).resolve().parents[2] / "examples" / "step-125kPa.toml"
    s = Scenario.read(Layer.from_file(step))
    by_hand = System.from_actuator(
        paper, Pneumatics(0.125, Valve(1e7, 0.3), dead_volume=1885.0), Mechanics(1e-4, damping=0.05)
    )
    a, b = s.run(paper), simulate(by_hand, Step(0.05), 0.5)
    assert a.success and (a.extension == b.extension).all() and (a.pressure == b.pressure).all()


def test_a_value_the_library_refuses_is_named_where_it_was_written():
    with pytest.raises(
        InputError, match=r"^--set polytropic_index: polytropic index 0.9: must be in \[1, 1.67\]"
    ):
        read("polytropic_index=1.4, 0.9")
    with pytest.raises(InputError, match=r"^--set load_cell: load cell position -1 mm must be >= 0"):
        read("load_cell=-1 mm")
    s = read("polytropic_index=1.4, 1.0")
    assert s.polytropic_index == (1.4, 1.0)


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(["step", "ramp", "sine", "chirp", "pwm"]),
    st.lists(st.floats(0.01, 50.0), min_size=3, max_size=3, unique=True),
)
def test_a_commands_spelling_reads_back_as_itself(kind, values):
    a, b, c = sorted(values)
    command = {
        "step": Step(a, b),
        "ramp": Ramp(a, c, b),
        "sine": Sine(c, a),
        "chirp": Chirp(a, c, b),
        "pwm": PWM(c, min(a / c, 1.0), b),
    }[kind]
    assert parse_command(spec(command)) == command


def test_the_shipped_examples_read(paper):
    from pathlib import Path

    examples = Path(__file__).resolve().parents[2] / "examples"
    for name in ("step-125kPa.toml", "pwm.toml"):
        with warnings.catch_warnings():
            warnings.simplefilter("error", UnitNote)  # written with units: no note
            s = Scenario.read(Layer.from_file(examples / name))
        assert s.supply == 0.125 and s.valve.conductance == 1e7
    assert isinstance(Scenario.read(Layer.from_file(examples / "pwm.toml")).command, PWM)
    assert (
        lssa.load_actuator(examples / "my-sleeve.toml").pneumatics is None
    )  # the design example has no [pneumatics]
