"""What one command reads, all read (issue 26): the same numbers written in each layout instruments use
(tests/io/layouts.py) give each command that reads a test the same answer as lssa's own CSV does.

The commands: fit-stiffness, fem-calibrate (its FE fit replaced by a recorder: the reading is tested,
not felupe), compare, calibrate, extract, fit-hysteresis, fit-material, and lssa.read_test. Every
layout holds the numbers exactly (six decimals; no unit conversion), so the answers must agree to the
bit, up to the file's name in the output.
"""

from __future__ import annotations

import json
import warnings

import layouts
import makers
import numpy as np
import pytest
from click.testing import CliRunner

import lssa
from lssa.cli import cli

LAYOUTS = list(layouts.OPTIONS)


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def answer(args, path):
    """The command's stdout with `path` replaced by FILE (exit code 0 asserted)."""
    result = run(*args)
    assert result.exit_code == 0, result.output
    return result.stdout.replace(str(path), "FILE")


def files(tmp_path, name, columns, test=None):
    """`columns` written in every layout: layout -> path."""
    if "xlsx" in LAYOUTS:
        pytest.importorskip("openpyxl")
    columns = layouts.rounded(columns)
    out = {}
    for layout in LAYOUTS:
        folder = tmp_path / layout
        folder.mkdir(exist_ok=True)
        out[layout] = layouts.write(layout, folder / f"{name}{layouts.suffix(layout)}", columns, test)
    return out, columns


def same_for_every_layout(paths, command, written=None):
    """Run `command(path, options)` (a list of CLI arguments) on each layout's file; all answers equal.

    `written`: a file name the command writes (``-o`` beside the data), whose text is compared too."""
    answers = {}
    for layout, path in paths.items():
        extra = ["-o", path.parent / written] if written else []
        answers[layout] = answer([*command(path, layouts.OPTIONS[layout]), *extra], path)
        if written:
            answers[layout] += (path.parent / written).read_text().replace(str(path), "FILE")
    reference = answers["lssa"]
    for layout, text in answers.items():
        assert text == reference, f"{layout} differs from lssa's CSV"
    return reference


def read_every_layout(paths, kind, columns):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the reader's notes (columns taken, latin-1) are tested elsewhere
        for layout, path in paths.items():
            test = lssa.read_test(path, kind, sheet="Data" if layout == "xlsx" else None)
            for quantity, values in columns.items():
                name = {"strain": "stretch", "stress": "nominal stress"}.get(quantity, quantity)
                expected = {"pressure": values / 1000.0, "strain": 1.0 + values / 100.0}.get(quantity, values)
                assert test.data[name].to_numpy() == pytest.approx(expected, rel=1e-15, abs=0), (
                    layout,
                    quantity,
                )


def test_a_stiffness_test_in_every_layout(tmp_path, monkeypatch):
    # Eq. 10 (FK = 4.1481e-4 y³ + 1.2865e-2 y² + 2.0789 y - 0.2246 [N]) at 2 mm steps
    y = np.arange(0.0, 41.0, 2.0)
    paths, columns = files(
        tmp_path, "fk", {"extension": y, "force": 4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246}
    )
    read_every_layout(paths, "stiffness", columns)
    fit = json.loads(same_for_every_layout(paths, lambda p, o: ["fit-stiffness", p, *o, "--format", "json"]))
    # the cubic through Eq. 10's points rounded to 1e-6 N: its coefficients to ~1e-9 of Eq. 10's
    values = {row["power"]: row["coefficient"] for row in fit["coefficients"]}
    assert values == pytest.approx({3: 4.1481e-4, 2: 1.2865e-2, 1: 2.0789, 0: -0.2246}, rel=1e-6, abs=1e-6)
    same_for_every_layout(
        paths, lambda p, o: ["compare", "paper", p, *o, "--case", "stiffness", "--format", "json"]
    )
    same_for_every_layout(
        paths,
        lambda p, o: [
            "calibrate",
            "paper",
            p,
            *o,
            "--case",
            "stiffness",
            "--free",
            "stiffness_scale",
            "--accept-unconverged",  # Eq. 10 is the design's own FK: a perfect fit, its scale's error 0
            "--format",
            "json",
        ],
        "fitted.toml",
    )
    # fem-calibrate: what it would fit, recorded
    import lssa.fem.identify

    given = []

    def record(actuator, extension, force, **kwargs):
        given.append((np.asarray(extension), np.asarray(force)))
        raise SystemExit(0)

    monkeypatch.setattr(lssa.fem.identify, "fem_calibrate", record)
    monkeypatch.setattr("lssa.cli.fem._need_felupe", lambda: None)
    for layout, path in paths.items():
        answer(["fem-calibrate", "paper", path, *layouts.OPTIONS[layout]], path)
    for extension, force in given:
        assert (
            extension.tolist() == columns["extension"].tolist()
            and force.tolist() == columns["force"].tolist()
        )
    assert len(given) == len(LAYOUTS)


def test_a_prescribed_extension_test_in_every_layout(tmp_path):
    # Fig. 5's forces at 125 kPa, as in tests/io/makers.py
    paths, columns = files(
        tmp_path,
        "fig5",
        {"extension": makers.LOG_EXTENSIONS, "pressure": [125.0] * 5, "force": makers.LOG_FORCES},
    )
    read_every_layout(paths, "prescribed_extension", columns)
    same_for_every_layout(
        paths, lambda p, o: ["compare", "paper", p, *o, "--case", "prescribed_extension", "--format", "json"]
    )
    same_for_every_layout(
        paths,
        lambda p, o: [
            "calibrate",
            "paper",
            p,
            *o,
            "--case",
            "prescribed_extension",
            "--free",
            "cap_outer_radius",
            "--format",
            "json",
        ],
        "fitted.toml",
    )


def test_an_actuator_log_in_every_layout(tmp_path):
    # the synthetic log of tests/io/makers.py (five plateaus at 125 kPa), its numbers in every layout
    source = makers.daq_log(tmp_path / "source.tsv", rate=20.0)
    t, p, y, f = np.loadtxt(source, skiprows=1, unpack=True)
    paths, _ = files(tmp_path, "log", {"time": t, "pressure": p, "extension": y, "force": f})
    points = {}
    for layout, path in paths.items():
        out = tmp_path / layout / "points.csv"
        answer(["extract", path, *layouts.OPTIONS[layout], "--case", "prescribed_extension", "-o", out], path)
        points[layout] = out.read_text().replace(str(path), "FILE")
    assert all(text == points["lssa"] for text in points.values())
    assert points["lssa"].count("\n") > 5  # five plateaus and the header
    same_for_every_layout(
        paths, lambda p, o: ["compare", "paper", p, *o, "--case", "prescribed_extension", "--format", "json"]
    )


def test_a_cyclic_test_in_every_layout(tmp_path):
    # a slow Bouc-Wen loop (k = 2, h = 3, beta = 0.15, gamma = 0.05, offset 1): time to 1,600 s, so that the
    # Bluehill layout writes thousands separators
    from lssa.dynamics.hysteresis import bouc_wen

    t = np.linspace(0.0, 1600.0, 401)
    x = 15.0 * (1.0 - np.cos(np.pi * t / 200.0))
    paths, _ = files(
        tmp_path, "cyclic", {"time": t, "extension": x, "force": bouc_wen(x, 2.0, 3.0, 0.15, 0.05, 1.0)}
    )
    assert '"1,600.000000"' in paths["bluehill"].read_text()
    fit = json.loads(same_for_every_layout(paths, lambda p, o: ["fit-hysteresis", p, *o, "--format", "json"]))
    # data rounded to 1e-6: the parameters to ~1e-6 of those that made them
    assert float(fit["k"].split(" ± ")[0]) == pytest.approx(2.0, rel=1e-5)


def test_a_tensile_test_in_every_layout(tmp_path):
    # a neo-Hookean coupon (μ = 0.1 MPa) to 1,100 % strain (λ = 12), strain in % and stress in MPa
    stretch = np.linspace(1.0, 12.0, 45)
    paths, columns = files(
        tmp_path, "coupon", {"strain": 100.0 * (stretch - 1.0), "stress": makers.neo_hookean(0.1, stretch)}
    )
    assert '"1,100.000000"' in paths["bluehill"].read_text()
    read_every_layout(paths, "tensile", columns)
    fit = json.loads(
        same_for_every_layout(
            paths,
            lambda p, o: [
                "fit-material",
                p,
                *o,
                "--case",
                "uniaxial",
                "--model",
                "neo_hookean",
                "--format",
                "json",
            ],
        )
    )
    # stress rounded to 1e-6 MPa: μ to ~1e-6
    assert fit["neo_hookean"]["parameters"]["mu"] == pytest.approx(0.1, rel=1e-5)
