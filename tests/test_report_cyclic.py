"""The report's cyclic section: a '# test: cyclic' file gets "Cyclic loading and hysteresis" (its
loops drawn, a Bouc–Wen fit with standard errors, the energy per cycle; in results.json too); data
without one have no such section; compare, calibrate and plot refuse a cyclic test in one line."""

import json

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import cli
from lssa.dynamics.hysteresis import bouc_wen, cycles, loop_energy
from lssa.io.experiments import read_experiment
from report_check import check_report

TITLE = "Cyclic loading and hysteresis"
# the model that makes the data (the units of lssa.report.cyclic_section.BOUC_WEN_UNITS)
TRUE = {"k": 2.0, "h": 3.0, "beta": 0.15, "gamma": 0.05, "offset": 1.0}
UNITS = {"k": "N/mm", "h": "N/mm", "beta": "1/mm", "gamma": "1/mm", "offset": "N"}


@pytest.fixture(scope="module")
def cyclic_file(tmp_path_factory):
    # 5 cycles of 0-30 mm (1 - cos), 200 samples each, 1 % noise of the force range, seed fixed
    t = np.linspace(0, 5, 5 * 200 + 1)
    x = 15.0 * (1 - np.cos(2 * np.pi * t))
    f = bouc_wen(x, **TRUE)
    f = f + 0.01 * np.ptp(f) * np.random.default_rng(0).standard_normal(len(f))
    path = tmp_path_factory.mktemp("cyclic") / "cyclic.csv"
    path.write_text(
        "# test: cyclic\n# specimen: sleeve C1\ntime [s],extension [mm],force [N]\n"
        + "".join(f"{a:.6g},{b:.8g},{c:.8g}\n" for a, b, c in zip(t, x, f)),
        encoding="utf-8",
    )
    return path, x, f


@pytest.fixture(scope="module")
def written(cyclic_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "r"
    result = CliRunner().invoke(cli, ["report", "paper", str(cyclic_file[0]), "-o", str(out), "--no-fem"])
    assert result.exit_code == 0, result.output
    return out


def _section(page_html: str) -> str:
    start = page_html.index('<section id="cyclic"')
    return page_html[start : page_html.index("</section>", start)]


def test_a_cyclic_file_is_read_as_one(cyclic_file):
    test = read_experiment(cyclic_file[0])
    assert test.kind == "cyclic" and test.label == "sleeve C1" and len(test) == 1001
    assert list(test.data.columns) == ["time", "extension", "force"]


def test_the_report_has_the_section_its_figure_and_the_fit(written, cyclic_file):
    page, results = check_report(written)
    assert ("h2", TITLE) in page.headings and "cyclic" in page.links
    assert "fig-cyclic_1" in page.figures and (written / "figures" / "cyclic_1.png").is_file()
    part = _section((written / "report.html").read_text(encoding="utf-8"))
    assert "data:image/png;base64," in part and "Bouc–Wen" in part and "did not converge" not in part
    (record,) = results["cyclic"]
    assert record["success"] is True and record["label"] == "sleeve C1" and record["model"] == "bouc_wen"
    assert record["cycles"] == 5 and record["cycles left out"] == 1
    for name, value in TRUE.items():
        key = f"{name} [{UNITS[name]}]"
        got, se = record["parameters"][key], record["standard errors"][key]
        assert se > 0 and abs(got - value) < 2 * se, (name, got, se)
    # the energy per cycle is the data's ∮ F dx, the RMS about the noise (1 % of the range)
    _, x, f = cyclic_file
    np.testing.assert_allclose(record["energy per cycle [N·mm]"], loop_energy(x, f, cycles(x)), rtol=1e-6)
    assert record["model energy per cycle [N·mm]"][0] is None and all(
        e is not None for e in record["model energy per cycle [N·mm]"][1:]
    )
    assert 0.5 * 0.01 * np.ptp(f) < record["rms [N]"] < 2 * 0.01 * np.ptp(f)


def test_a_report_without_a_cyclic_file_has_no_such_section(tmp_path):
    from lssa import load_actuator
    from lssa.report import build_report

    report = build_report(load_actuator("paper"), [], fem=False)
    assert TITLE not in [s.title for s in report.sections] and "cyclic" not in report.results
    assert 'id="cyclic"' not in report.to_html()


def test_a_fit_that_did_not_converge_is_said_not_quoted(cyclic_file, monkeypatch, tmp_path):
    from dataclasses import replace

    import lssa.dynamics.hysteresis as hysteresis
    from lssa import load_actuator
    from lssa.report import build_report

    real = hysteresis.fit_hysteresis
    monkeypatch.setattr(
        hysteresis,
        "fit_hysteresis",
        lambda *a, **k: replace(real(*a, **k), success=False, message="the iteration limit was reached"),
    )
    report = build_report(load_actuator("paper"), [read_experiment(cyclic_file[0])], fem=False)
    (record,) = report.results["cyclic"]
    assert record["success"] is False and record["parameters"] == {} and "rms [N]" not in record
    section = next(s for s in report.sections if s.title == TITLE)
    assert "the iteration limit was reached" in " ".join(section.paragraphs)
    out = report.write(tmp_path / "r")
    check_report(out)
    part = _section((out / "report.html").read_text(encoding="utf-8"))
    assert "Bouc–Wen parameters" not in part
    json.loads((out / "results.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize(
    "command",
    [
        ["compare", "paper"],
        ["calibrate", "paper", "--free", "cap_outer_radius", "-o", "x.toml"],
        ["plot", "paper", "-o", "x.png"],
    ],
)
def test_compare_calibrate_and_plot_refuse_a_cyclic_test(cyclic_file, command, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(cli, [*command, str(cyclic_file[0])])
    assert result.exit_code == 2, result.output
    assert "cyclic test" in result.output and "fit-hysteresis" in result.output
    assert len([line for line in result.output.splitlines() if line.strip()]) == 1
    assert not any(tmp_path.iterdir())  # nothing written
