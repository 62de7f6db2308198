"""The report's dynamics section: a design with a [pneumatics] table gets "Dynamics through the
valve" (its figure embedded, its numbers those of lssa.dynamics.pneumatic_summary, in results.json
too); a design without one has no such section; a run that did not finish is said, not quoted."""

from dataclasses import replace

import pytest
from click.testing import CliRunner

import lssa.dynamics
from lssa import load_actuator
from lssa.cli import cli
from lssa.io.design import design_toml
from lssa.report import build_report
from lssa.report.fmt import number
from report_check import check_report
from report_designs import SHORT

TITLE = "Dynamics through the valve"
RISE = "extension rise time, 10–90 % [ms]"
# a made-up valve and cap for the short design (stroke 18.5 mm): a short run, so that the test takes seconds
PNEUMATICS = """
[pneumatics]
supply = "150 kPa"
valve = "C=1.5 dm3/(s*bar), b=0.3"
dead_volume = "2 cm^3"
mass = "0.1 kg"
damping = "0.05 N*s/mm"
command = "step:0.05s"
duration = "0.5 s"
"""


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    path = tmp_path_factory.mktemp("dyn") / "short.toml"
    path.write_text(SHORT + PNEUMATICS, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def direct(design):
    actuator = load_actuator(design)
    return lssa.dynamics.pneumatic_summary(actuator, actuator.pneumatics)


def _section(page_html: str) -> str:
    start = page_html.index('<section id="dynamics"')
    return page_html[start : page_html.index("</section>", start)]


def test_the_design_keeps_its_pneumatics_table_and_writes_it_back(design, tmp_path):
    actuator = load_actuator(design)
    assert dict(actuator.pneumatics)["supply"] == "150 kPa" and len(actuator.pneumatics) == 7
    again = tmp_path / "again.toml"
    again.write_text(design_toml(actuator), encoding="utf-8")
    assert dict(load_actuator(again).pneumatics) == dict(actuator.pneumatics)
    assert load_actuator("paper").pneumatics is None


def test_build_report_has_the_section_with_the_summarys_numbers(design, direct, tmp_path):
    assert direct.success  # the design is made to run: a failed run would make this test check nothing
    report = build_report(load_actuator(design), [], fem=False)
    titles = [s.title for s in report.sections]
    assert TITLE in titles
    # after the static sections (the force map), before the FE and closing sections
    assert (
        titles.index(TITLE)
        == titles.index(next(t for t in titles if t.startswith("Force and extension limit"))) + 1
    )
    section = report.sections[titles.index(TITLE)]
    assert [f.name for f in section.figures] == ["dynamics_step"]
    values = report.results["dynamics"]["values"]
    assert values[RISE] == pytest.approx(direct.extension_metrics.rise_time * 1e3, rel=1e-9)
    assert values["bandwidth (−3 dB of the extension swing) [Hz]"] == pytest.approx(
        direct.sweep.bandwidth, rel=1e-9
    )
    assert values["air per fill-and-exhaust cycle (ANR, 0.5 Hz) [l]"] == pytest.approx(
        direct.air_per_cycle, rel=1e-9
    )
    assert report.results["dynamics"]["success"] is True
    out = report.write(tmp_path / "r")
    page, results = check_report(out)
    html = (out / "report.html").read_text(encoding="utf-8")
    part = _section(html)
    assert (
        "data:image/png;base64," in part
        and 'id="fig-dynamics_step"' in part
        and "fig-dynamics_step" in page.links
    )
    # the table quotes the rise time as the summary gives it, to the page's precision
    rise = number(direct.extension_metrics.rise_time * 1e3)
    assert f'<td class="num">{rise}</td>' in part
    for what in ("valve", "supply", "150 kPa", "dm³/(s·bar)", "0.1 kg", "0.05 N·s/mm"):
        assert what in part, what
    summary = {r["quantity"]: r["value"] for r in results["summary"]}
    assert number(summary["valve step: extension rise time (10–90 %)"]) == rise


def test_the_cli_report_holds_the_section_and_results_json_its_rise_time(design, direct, tmp_path):
    out = tmp_path / "cli"
    result = CliRunner().invoke(cli, ["report", str(design), "-o", str(out), "--no-fem"])
    assert result.exit_code == 0, result.output
    page, results = check_report(out)
    assert ("h2", TITLE) in page.headings and "dynamics" in page.links
    assert "fig-dynamics_step" in page.figures and (out / "figures" / "dynamics_step.png").is_file()
    quoted = results["dynamics"]["values"][RISE]
    assert number(quoted) == number(direct.extension_metrics.rise_time * 1e3)
    assert results["dynamics"]["inputs"]["valve"] == "C=1.5 dm3/(s*bar), b=0.3"


def test_a_design_without_pneumatics_has_no_dynamics_section(tmp_path):
    path = tmp_path / "plain.toml"
    path.write_text(SHORT, encoding="utf-8")
    report = build_report(load_actuator(path), [], fem=False)
    assert TITLE not in [s.title for s in report.sections] and "dynamics" not in report.results
    assert 'id="dynamics"' not in report.to_html()


def test_a_run_that_did_not_finish_is_said_and_not_quoted(design, direct, monkeypatch, tmp_path):
    why = "the integrator stopped at t = 0.07 s (step size too small)"
    failed = replace(
        direct,
        step=replace(direct.step, success=False, message=why),
        sweep=None,
        success=False,
        message=f"step: {why}",
    )
    monkeypatch.setattr(lssa.dynamics, "pneumatic_summary", lambda *args, **kwargs: failed)
    report = build_report(load_actuator(design), [], fem=False)
    record = report.results["dynamics"]
    assert record["success"] is False and record["values"] == {} and record["summary"] == []
    assert not any(r["quantity"].startswith("valve") for r in report.results["summary"])
    section = next(s for s in report.sections if s.title == TITLE)
    assert not section.tables and why in " ".join(section.paragraphs)
    assert any(why in n for n in report.notes)
    out = report.write(tmp_path / "r")
    check_report(out)
    part = _section((out / "report.html").read_text(encoding="utf-8"))
    assert "<table" not in part and why in part


def test_a_bad_pneumatics_table_is_one_clear_error(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(SHORT + PNEUMATICS.replace('valve = "C', 'valv = "C'), encoding="utf-8")
    result = CliRunner().invoke(cli, ["report", str(path), "-o", str(tmp_path / "r"), "--no-fem"])
    assert result.exit_code == 2
    assert "[pneumatics]" in result.output and "valv" in result.output
    assert not (tmp_path / "r").exists()
