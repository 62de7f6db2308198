"""The report: figures and tables, escaping, results.json, outputs; number and formula typesetting."""

import json
import math

import numpy as np
import pandas as pd
import pytest

from conftest import paper_before_25
from lssa import InputError, load_actuator
from lssa.io.experiments import Experiment
from lssa.report import SECTIONS, Section, build_report, paper_report
from lssa.report.fmt import number, unit
from lssa.report.html import render_html
from lssa.report.math import mathml

FIGURES = {"design", "material", "stiffness", "fig5", "fig5_hypothesis", "fig6", "maps"}


@pytest.fixture(scope="module")
def paper():
    return paper_report(fem=False)


def test_paper_report_has_every_figure_and_the_values_table(paper, tmp_path):
    names = {f.name for s in paper.sections for f in s.figures}
    assert FIGURES <= names
    titles = [s.title for s in paper.sections]
    assert (
        titles[0] == "The design"
        and "Every paper value next to the model" in titles
        and titles[-1] == "Closing note"
    )
    # the calibration is explained before any section that shows a calibrated value
    assert titles.index("Calibration") < titles.index("Force at prescribed extension (Fig. 5, §3.1)")
    out = paper.write(tmp_path / "report")
    assert {p.stem for p in (out / "figures").glob("*.png")} == names
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(names)  # self-contained
    results = json.loads((out / "results.json").read_text())
    ids = {row["id"] for row in results["paper values"]}
    assert {"fig5.y0", "fig5.y40", "fig6.3.5kg.200kPa", "fig6.3.5kg.onset", "table1.C10", "eq10.a"} <= ids
    # the Fig. 5 finding (DESIGN.md: ≈ 894, 754, 727, 831, 1041 mm² and ≈ 14 N RMS), at 4 figures on the page
    assert results["prescribed_extension"][0]["best non-increasing area RMS [N]"] == pytest.approx(
        13.75, abs=0.01
    )
    assert (
        "894.2 mm² at 0 mm, 754.1 mm² at 10 mm, 726.5 mm² at 20 mm, 831.4 mm² at 30 mm, 1041 mm² at 40 mm"
        in html
    )
    # one timing, the command's, on the terminal only: none on the page
    assert "took" not in html and "time to build" not in html


def test_results_hold_the_design_inputs_with_units(paper):
    inputs = {row["name"]: row for row in paper.results["inputs"] if row["group"] != "calibrated"}
    # paper.toml: R1o = 24.8017 mm identified from Fig. 6's 160 N blocked force at 200 kPa (issue 25;
    # it was 25.35 mm from Fig. 5's 112 N); θ0 = 25 deg assumed
    assert (
        inputs["cap_outer_radius"]["value"] == pytest.approx(24.8017)
        and inputs["cap_outer_radius"]["unit"] == "mm"
    )
    assert inputs["cap_outer_radius"]["origin"].startswith("identified")
    assert inputs["fold_angle"]["value"] == pytest.approx(25.0) and inputs["fold_angle"]["unit"] == "deg"
    assert inputs["fold_angle"]["origin"].startswith("assumption")
    assert inputs["k3"]["value"] == pytest.approx(4.1481e-4) and inputs["k3"]["unit"] == "N/mm3"  # Eq. 10
    assert (
        inputs["C10"]["value"] == pytest.approx(-3.1992)
        and inputs["C10"]["origin"] == "paper value (Table 1)"
    )
    # n S (1 - sin θ0) = 26 × 4.5 × (1 - sin 25°) = 67.55 mm (paper.toml, issue 25: n from Eq. 10)
    assert inputs["stroke"]["value"] == pytest.approx(67.554, abs=0.01)
    calibrated = [r for r in paper.results["inputs"] if r["group"] == "calibrated"]
    assert {r["name"] for r in calibrated} == {"cap_outer_radius", "stiffness_scale", "contact_extension"}


def test_unidentified_calibration_is_marked(paper):
    # the paper's contact extension is on its bound with a standard error larger than itself
    assert "contact_extension" in paper.results["calibration"]["not identified"]
    assert any("calibrated†" in q for q in paper.summary["quantity"])
    html = paper.to_html()
    # the parameter by its symbol, y_c, typeset (no snake_case on the page)
    assert (
        "†: from a calibration whose parameter <math><msub><mi>y</mi><mi>c</mi></msub></math> the data do not identify"
        in html
    )


def test_material_figure_is_labelled_regenerated(paper):
    material = next(s for s in paper.sections if s.title.startswith("Material"))
    assert material.figures and "not a measurement" in " ".join(material.paragraphs)


def test_existing_output_is_kept_without_overwrite(paper, tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "mine.txt").write_text("keep")
    with pytest.raises(InputError, match="exists; pass --overwrite"):
        paper.write(out)
    assert (out / "mine.txt").read_text() == "keep"
    # --overwrite replaces only an earlier report, never a directory of the user's (review finding)
    with pytest.raises(InputError, match="is not an lssa report"):
        paper.write(out, overwrite=True)
    assert (out / "mine.txt").read_text() == "keep"
    report = tmp_path / "report"
    paper.write(report)
    paper.write(report, overwrite=True)  # an earlier report is replaced
    assert (report / "report.html").exists()
    (report / "notes.txt").write_text("the user's")  # ... but not once the user has put files in it
    with pytest.raises(InputError, match="is an lssa report with other files in it"):
        paper.write(report, overwrite=True)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temporary left behind


def test_output_parents_are_created(paper, tmp_path):
    out = paper.write(tmp_path / "a" / "b" / "report")
    assert (out / "report.html").is_file()
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="is not a directory"):
        paper.write(tmp_path / "file" / "sub" / "report")


@pytest.mark.parametrize("name", ["", ".", ".."])
def test_report_never_replaces_the_working_directory(paper, tmp_path, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError):
        paper.write(name, overwrite=True)
    assert list(tmp_path.iterdir()) == []


def test_user_text_is_escaped():
    y = np.array([0.0, 10.0, 20.0])
    actuator = load_actuator("paper")
    data = Experiment(
        "prescribed_extension",
        pd.DataFrame({"extension": y, "pressure": 0.1, "force": actuator.force(0.1, y).force}),
        {"specimen": "<script>alert(1)</script>"},
        "<b>file</b>.csv",
        "<script>x</script> $\\frac{$",
    )
    report = build_report(
        actuator.replace(name="<img src=x onerror=alert(1)>"), [data], sections=SECTIONS[:5]
    )
    html = render_html(report)
    assert "<script>" not in html and "<img src=x" not in html and "<b>file" not in html
    assert "&lt;script&gt;x&lt;/script&gt;" in html


def test_sections_are_extensible():
    def extra(ctx):
        return Section("Finite elements", ["added by another module"])

    report = build_report(load_actuator("paper"), [], sections=[extra])
    assert [s.title for s in report.sections] == ["Finite elements"]
    assert "added by another module" in report.to_html()


def test_material_section_from_table_1():
    from lssa.report.sections import material_section as _material

    report = build_report(load_actuator("paper"), [], paper=True, sections=[_material])
    section = report.sections[0]
    assert [f.name for f in section.figures] == ["material"]
    assert "not a measurement" in " ".join(section.paragraphs)
    material = report.results["material"]
    assert material["max strain [%]"] == pytest.approx(660.0)
    # ≈ 35.1 MPa at 660 % strain with Table 1 (DESIGN.md; tests/materials recompute it by hand)
    assert material["nominal stress at max strain [MPa]"] == pytest.approx(35.1, abs=0.05)
    # Table 1's MR5 is unstable in equibiaxial stretch above ≈ 1.275 (issue 5's known fact)
    (equibiaxial,) = [
        r for r in material["Drucker-stable stretch ranges (0.1-10)"]["equibiaxial"] if r[0] < 1 < r[1]
    ]
    assert equibiaxial[1] == pytest.approx(1.275, abs=0.002)


def test_no_fem_section_unless_asked():
    report = build_report(load_actuator("paper"), [], fem=False)
    assert all("Finite-element" not in s.title for s in report.sections)


def test_missing_felupe_is_said_in_the_report_and_for_the_terminal(monkeypatch):
    monkeypatch.setattr(
        "lssa.felupe_compat.felupe_version", lambda: None
    )  # as its metadata reads where it is not installed
    report = build_report(load_actuator("paper"), [], fem=None)
    (section,) = [s for s in report.sections if s.title.startswith("Finite-element")]
    assert (
        "felupe is not installed" in section.paragraphs[0]
        and "pip install 'lssa[fem]'" in section.paragraphs[0]
    )
    assert report.notes and "pip install 'lssa[fem]'" in report.notes[0]
    with pytest.raises(InputError, match="needs felupe"):
        build_report(load_actuator("paper"), [], fem=True)


@pytest.mark.parametrize("version", ["11.2.0", "10.1.0", "9.5.0"])
def test_an_unsupported_felupe_is_named_with_the_supported_range(monkeypatch, version):
    # felupe 11.2 and before lack what the FE uses: the report says which is installed and which are supported
    monkeypatch.setattr("lssa.felupe_compat.felupe_version", lambda: version)
    report = build_report(load_actuator("paper"), [], fem=None)
    (section,) = [s for s in report.sections if s.title.startswith("Finite-element")]
    assert f"felupe {version} is installed; the FE model supports felupe >= 11.3" in section.paragraphs[0]
    with pytest.raises(InputError, match=f"felupe {version} is installed"):
        build_report(load_actuator("paper"), [], fem=True)


def test_identified_values_are_not_shown_as_agreement():
    # The paper design's R1o was set from Fig. 6's no-load blocked force at 200 kPa (paper.toml,
    # issue 25; nothing from Fig. 5 any more): the table must say so, and show the model's own
    # effective limit at 125 kPa (32.8 mm) beside Fig. 5's, which no longer identifies S.
    from lssa.report import paper_comparison_table

    table = paper_comparison_table(load_actuator("paper")).set_index("id")
    assert "identify the design's $R_{1o}$" in table.loc["fig6.0kg.200kPa", "note"]
    assert (
        "identify" not in table.loc["fig5.y0", "note"] and "identify" not in table.loc["fig5.limit", "note"]
    )
    assert table.loc["fig5.limit", "paper"] == 40.0 and table.loc["fig5.limit", "unit"] == "mm"
    # the model's own limit, by bisection of Eq. 14 typed by hand (Fy(0.125, y) = 0 with paper.toml:
    # R1o = R2i = 24.8017, R1i = R3i = 20, S = 4.5 mm, θ0 = 25°, n = 26; sin θ = sin 25° + y / 117)
    import math

    def fy(y):
        cos = math.sqrt(max(0.0, 1 - (math.sin(math.radians(25)) + y / 117.0) ** 2))
        return 0.125 * (math.pi * (24.8017**2 - 400) + 2 * math.pi * 4.5 * cos * 4.8017) - (
            4.1481e-4 * y**3 + 1.2865e-2 * y**2 + 2.0789 * y - 0.2246
        )

    lo, hi = 0.0, 60.0
    for _ in range(60):
        lo, hi = ((lo + hi) / 2, hi) if fy((lo + hi) / 2) > 0 else (lo, (lo + hi) / 2)
    assert table.loc["fig5.limit", "model"] == pytest.approx(lo, abs=0.005)  # the table rounds to 0.01 mm
    assert 32.7 < lo < 32.9


# -- how numbers, units and formulas read ---------------------------------------------------------


@pytest.mark.parametrize(
    "value, text",
    [
        (111.992, "112"),
        (32.9409, "32.94"),
        (9.80665, "9.807"),
        (-0.0, "0"),
        (-1e-13, "0"),
        (0.0128651, "0.01287"),
        (4.1481e-4, "4.148 × 10⁻⁴"),
        (-13099.4, "\u221213\u2009100"),
        (5000, "5000"),
        (6, "6"),
        (float("nan"), "–"),
        (None, "–"),
        (math.inf, "–"),
        (0.125, "0.125"),
        (1041.0, "1041"),
    ],
)
def test_numbers_on_the_page(value, text):
    # the examples: 111.992 N, 32.9409 mm, 9.80665, -0, 13 099 mm², NaN
    assert number(value) == text


def test_units_typeset_one_way():
    assert unit("N/mm**3") == unit("N/mm^3") == unit("N/mm3") == "N/mm³"
    assert unit("mm^2") == "mm²" and unit("-") == "–" and unit("kPa") == "kPa"


def test_mathml():
    assert mathml("y^3") == "<math><msup><mi>y</mi><mn>3</mn></msup></math>"
    assert mathml("F_{cell}") == '<math><msub><mi>F</mi><mi mathvariant="normal">cell</mi></msub></math>'
    assert "<mfrac>" in mathml(r"\frac{F + F_K}{P}") and 'display="block"' in mathml("x", display=True)
    assert mathml(r"\theta") == "<math><mi>θ</mi></math>"
    with pytest.raises(ValueError, match="unknown command"):
        mathml(r"\nonsense")
    with pytest.raises(ValueError, match="unbalanced"):
        mathml("a}")
    assert "&lt;" in mathml(r"\text{<b>}")


def test_schematic_walls_are_the_design():
    # a wall of n segments of length S at θ0: n S sin θ0 tall, S cos θ0 wide (lssa.model.geometry)
    from lssa.report.schematic import wall_points

    points = wall_points(20.0, 8.0, math.radians(30.0), 4)
    assert points[-1, 1] == pytest.approx(4 * 8.0 * 0.5)
    assert points[:, 0].max() - points[:, 0].min() == pytest.approx(8.0 * math.cos(math.radians(30.0)))
    assert np.allclose(np.hypot(*np.diff(points, axis=0).T), 8.0)  # every segment keeps its length S


def test_a_section_the_fe_cannot_build_is_said_not_solved():
    # R3i = 22, R2i = 30 mm, S = 6 mm, θ0 = 8°, n = 8: the FE's rounded folds, which keep each wall
    # n S long, reach further than S cos θ0 = 5.94 mm, past the external wall; the centre lines come
    # within 0.22 mm, less than the 0.4834 mm wall: the walls would cross, and the FE refuses the
    # section before meshing (issue 8). The report still comes out, and its FE section says why.
    pytest.importorskip("felupe")
    crossing = paper_before_25().replace(  # its [fem]: the 0.4834 mm wall, 0.4 mm fillet (issue 25)
        cap_outer_radius=30.0,
        cap_inner_radius=22.0,
        outer_wall_radius=30.0,
        inner_wall_radius=22.0,
        fold_length=6.0,
        fold_angle=math.radians(8.0),
        fold_walls=8,
    )
    report = build_report(crossing, [], fem=True)
    (section,) = [s for s in report.sections if s.title.startswith("Finite-element")]
    assert section.paragraphs[0].startswith("Not solved: the FE model cannot take this design")
    assert "would cross" in report.results["fem"]["skipped"] and any("not solved" in n for n in report.notes)


def test_the_identified_wall_thickness_is_not_called_an_assumption():
    # paper.toml: the FE wall thickness is identified from Eq. 10 (lssa fem-calibrate), the other
    # [fem] values are assumed; the design table says which is which
    from lssa.report.build import Context
    from lssa.report.sections.design import _fem_inputs

    rows = {
        r["name"]: r["origin"] for r in _fem_inputs(Context(load_actuator("paper"), [], paper=True, fem=None))
    }
    # issue 25: identified with the fold count, the tie webs in place, at the limit of identifiable
    # (paper.toml's identified_from)
    assert rows["wall_thickness"] == (
        "identified (from Eq. 10 by the FE stiffness case with the tie webs, lssa fem-calibrate, with "
        "fold_walls (r = 0.984-0.993, at the 0.99 limit))"
    )
    assert rows["cap_thickness"] == "assumption (not in the paper)"


def test_stiffness_figure_shades_where_f_k_is_extrapolated_beyond_the_tests():
    # the paper's sleeve (stroke 40.001 mm) with a stiffness test to 20 mm: F_K beyond 20 mm is the
    # polynomial's, not the data's, and both panels shade 20 mm to the stroke; a test to the stroke
    # leaves nothing to shade
    import matplotlib

    matplotlib.use("Agg")
    from lssa.io.experiments import Experiment
    from lssa.report.figures import stiffness_figure

    paper = load_actuator("paper")

    def test_to(top):
        y = np.linspace(0.0, top, 5)
        return Experiment(
            "stiffness",
            pd.DataFrame({"extension": y, "force": paper.stiffness.force(y)}),
            {},
            "t.csv",
            "test",
        )

    fig = stiffness_figure(paper, [test_to(20.0)])
    for ax in fig.axes[:2]:
        (span,) = ax.patches
        assert span.get_x() == pytest.approx(20.0) and span.get_x() + span.get_width() == pytest.approx(
            paper.geometry.stroke
        )
    assert "beyond the tests ($F_K$ extrapolated)" in [
        t.get_text() for t in fig.axes[0].get_legend().get_texts()
    ]
    assert not stiffness_figure(paper, [test_to(paper.geometry.stroke)]).axes[0].patches


def test_a_blocked_ramp_that_ends_while_the_walls_balloon_says_so():
    # the FE pressure area F/P at y = 0 grows from 900 mm² (about Eqs 6-8's 894 mm² for the paper's
    # sleeve) to 1240 mm² when the ramp stops: the report names the ballooning as the likely reason
    # (1240/894.14 = +38.68 %, 1240/900 = +37.78 %); a ramp whose area stays put gets no such line
    from lssa.fem import SectionSettings
    from lssa.fem.model import FemCurve
    from lssa.fem.section import build_section
    from lssa.report.sections.fem.findings import ballooning as _ballooning

    paper = paper_before_25()  # its Eqs 6-8 area, 894.1 mm² (the design before issue 25, frozen)
    section = build_section(paper.geometry, SectionSettings())

    def ramp(areas):
        p = np.linspace(0.0, 0.08, len(areas))
        n = len(p)
        return FemCurve(
            "blocked",
            np.zeros(n),
            p,
            p * np.asarray(areas),
            np.ones(n, int),
            np.zeros(n, int),
            np.ones(n, bool),
            np.full(n, 1e-3),
            np.zeros(n, int),
            np.zeros(n),
            np.full(n, 2e4),
            4,
            False,
            "step 6 did not converge",
            1,
            0.0,
            section,
            None,
        )

    text = _ballooning(ramp([0.0, 900.0, 980.0, 1100.0, 1240.0]), paper)
    assert text.startswith("Likely reason: the walls balloon under pressure. At 80 kPa")
    assert (
        "1240 mm²" in text and "38.68 % above Eqs 6–8's 894.1 mm²" in text and "37.78 % above its own" in text
    )
    assert _ballooning(ramp([0.0, 900.0, 905.0, 910.0, 915.0]), paper) == ""


def test_a_header_without_a_unit_typesets_its_symbols():
    # the correlation table's columns are parameters by symbol ($R_{1o}$, $s$): rendered as math,
    # not shown as TeX; other text is escaped as before
    from lssa.report.html import header

    assert header("$s$") == "<math><mi>s</mi></math>"
    assert "$" not in header("$R_{1o}$") and "<msub>" in header("$R_{1o}$")
    assert header("a < b") == "a &lt; b"


def test_the_full_fe_ramp_is_one_more_job_in_the_reference_ramps_steps():
    # the paper: reference pressure 125 kPa (Fig. 5) in 10 steps; the full ramp goes on to Fig. 6's
    # 200 kPa in the same 12.5 kPa steps (16 of them); without the option, no such job
    from lssa.report.build import Context
    from lssa.report.sections.fem import _jobs

    short = _jobs(Context(load_actuator("paper"), [], paper=True, fem=True))[1]
    assert set(short) == {"stiffness", "pressure", "bracket"}
    full = _jobs(Context(load_actuator("paper"), [], paper=True, fem=True, fem_full_ramp=True))[1]
    case, pressure, step = full["ramp"]
    assert case == "ramp" and pressure == pytest.approx(0.2) and step.tolist() == pytest.approx([0.0125])
    assert {k: v for k, v in full.items() if k != "ramp"}.keys() == short.keys()


def test_the_fe_cache_key_changes_with_felupe_numpy_and_scipy(monkeypatch):
    # a result solved with another felupe (or numpy, scipy) is not taken from the cache: CI's two
    # environments (the lowest and the newest versions) share ~/.cache/lssa/fem
    from lssa.fem.runner import cache_key as _key

    paper = load_actuator("paper")
    key = _key(paper, "stiffness", 0.0, [5.0, 10.0])
    assert _key(paper, "stiffness", 0.0, [5.0, 10.0]) == key
    real = __import__("lssa.provenance", fromlist=["package_versions"]).package_versions
    for name in ("felupe", "numpy", "scipy"):
        monkeypatch.setattr(
            "lssa.provenance.package_versions", lambda names, name=name: {**real(names), name: "0.0.1"}
        )
        assert _key(paper, "stiffness", 0.0, [5.0, 10.0]) != key, name


# -- sections return their results (issue 26, item 4) -------------------------------------------------


def test_a_builders_summary_rows_results_findings_and_notes_reach_the_report():
    # a builder's SectionResult is the only way its numbers reach the report: its summary rows after
    # the headline rows, its results.json entry, its line in the closing note, its terminal note
    from lssa.report import SectionResult, SummaryRow
    from lssa.report.sections import closing_section

    def extra(ctx):
        return SectionResult(
            Section("Extra", ["text"]),
            summary=[SummaryRow("extra quantity", 2.5, "N")],
            results={"extra": {"value [N]": 2.5}},
            findings=["Extra: the finding."],
            notes=["extra: a note for the terminal"],
        )

    report = build_report(load_actuator("paper"), [], sections=[extra, closing_section])
    assert report.summary["quantity"].tolist()[:3] == [
        "geometric stroke",
        "blocked force at 200 kPa",  # no test data: the default range's top (Context.reference_pressure)
        "extension limit at 200 kPa",
    ]
    assert report.summary.iloc[-1].tolist() == ["extra quantity", 2.5, "N"]
    assert report.results["extra"] == {"value [N]": 2.5}
    assert report.results["summary"][-1] == {"quantity": "extra quantity", "value": 2.5, "unit": "N"}
    closing = report.sections[-1].blocks[-1].items
    assert closing[1] == "Extra: the finding."  # after the closing note's own first line
    assert report.notes == ["extra: a note for the terminal"]
    assert [s.title for s in report.sections] == ["Extra", "Closing note"]


def test_a_section_result_is_frozen():
    import dataclasses

    from lssa.report import SectionResult

    result = SectionResult(None, results={"a": 1})
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.summary = ()
    with pytest.raises(TypeError):  # its results.json entries are read-only too
        result.results["a"] = 2


def _with_fit(fit):
    from lssa.report.context import Context

    ctx = Context(load_actuator("paper"), [], paper=True)
    ctx._calibration = fit
    return ctx


def test_the_dagger_follows_the_fits_structured_flags_not_its_warning_text():
    # Context.unidentified reads Calibration.identifiability, .bounded and the standard errors; a
    # warning that merely names a parameter no longer flags it, and a flag with no warning does
    import dataclasses

    from lssa.identifiability import IDENTIFIED, NOT_SIGNIFICANT
    from lssa.identify.calibrate import CalibrationWarning, calibrate
    from lssa.io.paper import paper_experiments
    from lssa.report import PAPER_CALIBRATION

    data = paper_experiments()
    with pytest.warns(CalibrationWarning):
        real = calibrate(load_actuator("paper"), [data["fig5"], data["fig6"]], PAPER_CALIBRATION)
    # the paper's contact extension ends on its lower bound, 0 (the report's † stands for it)
    assert real.bounded == ("contact_extension",)
    assert _with_fit(real).unidentified() == ["contact_extension"]
    assert _with_fit(real).calibrated_label() == "calibrated†"
    # the same fit with every warning's text gone: the same verdict
    quiet = dataclasses.replace(real, warnings=())
    assert _with_fit(quiet).unidentified() == ["contact_extension"]
    assert _with_fit(quiet).not_identified() == ["contact_extension"]

    def verdicts(fit, **given):
        findings = tuple(
            dataclasses.replace(f, verdict=given.get(f.name, IDENTIFIED))
            for f in fit.identifiability.findings
        )
        return dataclasses.replace(fit.identifiability, findings=findings)

    # no bound, every parameter identified, finite errors, but a warning naming a parameter: not flagged
    clean = dataclasses.replace(
        real,
        bounded=(),
        warnings=("cap_outer_radius is named in this warning",),
        standard_errors={n: 1e-3 for n in real.names},
        identifiability=verdicts(real),
        converged=True,
        identifiable=True,
    )
    assert _with_fit(clean).unidentified() == [] and _with_fit(clean).calibrated_label() == "calibrated"
    # not finite: flagged, whatever the verdicts say
    nan = dataclasses.replace(clean, standard_errors={**clean.standard_errors, "cap_outer_radius": math.nan})
    assert _with_fit(nan).unidentified() == ["cap_outer_radius"]
    # a not-significant verdict is flagged (†) but is not "not identified"
    small = dataclasses.replace(clean, identifiability=verdicts(clean, stiffness_scale=NOT_SIGNIFICANT))
    assert _with_fit(small).unidentified() == ["stiffness_scale"]
    assert _with_fit(small).not_identified() == [] and _with_fit(small).not_significant() == [
        "stiffness_scale"
    ]


def test_calibration_flags_say_each_warning_structured():
    # Calibration.flags: one (kind, parameters named) per warning, in order, so that the report's
    # hypotheses note never parses a warning's text. A bound the optimum lies beyond: "on bound"
    from lssa.identify.calibrate import CalibrationWarning, calibrate
    from lssa.io.paper import paper_experiments

    fig5 = paper_experiments()["fig5"]
    paper = load_actuator("paper")
    # s fits Fig. 5 at about 0.7 (the report's calibration): held to 0.1-0.2, it ends on 0.2
    with pytest.warns(CalibrationWarning):
        fit = calibrate(
            paper,
            fig5,
            ["stiffness_scale"],
            bounds={"stiffness_scale": (0.1, 0.2)},
            initial={"stiffness_scale": 0.15},
        )
    assert fit.values["stiffness_scale"] == pytest.approx(0.2)
    assert len(fit.flags) == len(fit.warnings)
    assert ("on bound", ("stiffness_scale",)) in fit.flags and fit.bounded == ("stiffness_scale",)
    on = [w for w, (kind, _) in zip(fit.warnings, fit.flags) if kind == "on bound"]
    assert on and all("on its bound" in w for w in on)
    # two free parameters on one point: no degrees of freedom, and a direction the data cannot see
    import dataclasses

    one = dataclasses.replace(fig5, data=fig5.data.iloc[[2]].reset_index(drop=True))
    with pytest.warns(CalibrationWarning):
        fit = calibrate(paper, one, ["fold_length", "cap_outer_radius"])
    kinds = [kind for kind, _ in fit.flags]
    assert len(fit.flags) == len(fit.warnings) and "no degrees of freedom" in kinds
    assert all(set(named) <= set(fit.names) for _, named in fit.flags)


def test_the_hypotheses_note_is_made_from_the_flags():
    from lssa.report.sections.prescribed import condense

    flags = [("on bound", ("fold_length",)), ("correlated", ("cap_outer_radius", "stiffness_scale"))]
    names = ["cap_outer_radius", "fold_length", "stiffness_scale"]
    # in the fit's order, by their symbols; the reasons in the page's order
    assert condense(flags, names) == "$R_{1o}$, $S$, $s$ not identified (on a bound; correlated beyond ±0.99)"
    assert condense([("not converged", ())], names) == "the parameters not identified (see the fit)"
    assert condense([("not significant", ("fold_length",))], names) == (
        "$S$ not identified (standard error larger than the value)"
    )


def test_the_two_tests_at_rest_imply_an_area_that_falls_with_the_pressure():
    # The paper's two tests at y = 0: Fig. 5's 112 N at 125 kPa and Fig. 6's ≈ 160 N without load at
    # 200 kPa. With Eq. 10's F_K(0) = -0.2246 N: (112 - 0.2246) / 0.125 = 894.2 mm² and
    # (160 - 0.2246) / 0.2 = 798.9 mm², 10.7 % less. An FE ramp whose F/P rises from 900 to 930 mm²
    # (interpolated: 915 at 125 kPa, 930 at 200) meets neither: the report says so; a ramp that
    # stops before 200 kPa gets no such line.
    from lssa.fem import SectionSettings
    from lssa.fem.model import FemCurve
    from lssa.fem.section import build_section
    from lssa.io.paper import paper_experiments
    from lssa.report.context import Context
    from lssa.report.sections.fem.findings import two_tests_at_rest

    paper = load_actuator("paper")
    section = build_section(paper.geometry, SectionSettings())
    tests = list(paper_experiments().values())

    def ramp(top):
        p = np.linspace(0.0, top, 5)
        area = np.interp(p, [0.05, 0.2], [900.0, 930.0])
        n = len(p)
        arrays = (np.ones(n, int), np.zeros(n, int), np.ones(n, bool), np.full(n, 1e-3), np.zeros(n, int))
        return FemCurve(
            "blocked", np.zeros(n), p, p * area, *arrays, np.zeros(n), np.full(n, 2e4), 4, True, "converged",
            1, 0.0, section, None,
        )  # fmt: skip

    text, record = two_tests_at_rest(Context(paper, tests, paper=True), ramp(0.2))
    assert record["measured areas [mm^2]"] == pytest.approx([894.2032, 798.877], abs=1e-3)
    assert record["fe areas [mm^2]"] == pytest.approx([915.0, 930.0], abs=1e-9)
    assert (
        text.startswith("At $y$ = 0 the tests imply")
        and "894 mm²" in text
        and "799 mm²" in text
        and "falls by 11 %" in text
        and "(+1.6 %)" in text
    )
    assert text.endswith("cannot meet both tests, so where the FE meets one it misses the other.")
    assert two_tests_at_rest(Context(paper, tests, paper=True), ramp(0.15)) is None
    assert two_tests_at_rest(Context(paper, tests[:1], paper=True), ramp(0.2)) is None


def test_the_fe_section_says_what_the_ties_are():
    # the paper design's 26 fold walls have 25 fold levels between them (k = 1 .. n - 1), all tied
    # (levels = "all"): as webs (shipped), as springs of 8 strips 0.5 x 2 mm, or none
    from dataclasses import replace

    from lssa.report.sections.fem import _ties_line

    paper = load_actuator("paper")
    assert _ties_line(paper) == (
        "Ties: meshed webs, TPU rings 0.5 mm thick joining the walls at 25 fold levels (all), of the walls' "
        "material; the pressure pushes their faces (the design's [ties] table)."
    )
    springs = replace(paper, ties={**paper.ties, "representation": "springs"})
    assert "axial springs" in _ties_line(springs) and "8 strips 0.5 × 2 mm" in _ties_line(springs)
    assert _ties_line(replace(paper, ties=None)).startswith("Ties: none")
