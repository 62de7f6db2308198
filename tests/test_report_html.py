"""The written report as a reader gets it, parsed (html.parser): the paper's report without FE."""

import pytest

from lssa.report import paper_report
from report_check import check_report, significant_figures


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("paper") / "report"
    paper_report(fem=False).write(out)
    return out


def test_the_paper_report_reads_right(written):
    page, results = check_report(written)
    titles = [t for tag, t in page.headings if tag == "h2"]
    assert titles[:3] == ["Summary", "The design", "Material: TPU 85A (Table 1)"]
    # the summary quotes the blocked force at the paper's 125 kPa: 0.125 · 798.877 + 0.2246 = 100.08 N
    # (issue 25: predicted, A(0) from Fig. 6's 160 N at 200 kPa; Fig. 5 measured ≈ 112 N)
    assert results["summary"][1]["quantity"] == "blocked force at 125 kPa"
    assert results["summary"][1]["value"] == pytest.approx(100.08, abs=0.01)
    # the formulas are MathML
    assert "<math" in (written / "report.html").read_text()


@pytest.mark.parametrize(
    "text, figures",
    [
        ("112", 3),
        ("32.94", 4),
        ("4.148 × 10⁻⁴", 4),
        ("13\u2009100", 3),
        ("0.01287", 4),
        ("5000", 1),
        ("1041", 4),
    ],
)
def test_significant_figures_are_counted_right(text, figures):
    assert significant_figures(text) == figures


def test_the_full_fe_ramp_predicts_all_of_fig_6(tmp_path):
    # --fe-full-ramp: the FE blocked ramp goes on from Fig. 5's 125 kPa to Fig. 6's 200 kPa in the
    # same 12.5 kPa steps, so all five Fig. 6 points are predicted (none beyond the ramp). The
    # RMSE is recomputed here from the ramp's own points: the load cell reads max(F(P) - W, 0),
    # F interpolated linearly between the ramp's points (the report's model, §2.3).
    import numpy as np

    from lssa.io.paper import paper_experiments

    out = tmp_path / "report"
    paper_report(fem=True, fem_full_ramp=True).write(out)
    page, results = check_report(out)
    fem = results["fem"]
    ramp = fem["points"]["blocked ramp"]
    p, f = np.array(ramp["pressure [kPa]"]), np.array(ramp["force [N]"])
    assert p[-1] == pytest.approx(200.0) and np.allclose(np.diff(p), 12.5)
    assert all(ramp["trusted"])
    # the ramp's first part is the 125 kPa blocked case itself (the same steps, the same path)
    blocked = fem["points"]["blocked"]
    assert np.allclose(f[: len(blocked["force [N]"])], blocked["force [N]"], rtol=1e-9)
    d = paper_experiments()["fig6"].data
    predicted = np.maximum(np.interp(d["pressure"].to_numpy() * 1e3, p, f) - d["load"].to_numpy(), 0.0)
    rms = float(np.sqrt(np.mean((predicted - d["force"].to_numpy()) ** 2)))
    static = fem["static load"]
    assert static["points"] == 5 and static["points beyond the FE ramp"] == 0
    assert static["fe [N]"] == pytest.approx(rms, rel=1e-9)
    summary = {r["quantity"]: r["value"] for r in results["summary"]}
    assert static["analytical [N]"] == pytest.approx(summary["paper, Fig. 6 (§3.2): model RMSE"], rel=1e-9)
    # the summary quotes both blind predictions, Fig. 6's only because all of its points are predicted
    assert summary["paper, Fig. 6 (§3.2): FE blind prediction RMSE"] == pytest.approx(rms, rel=1e-9)
    assert summary["paper, Fig. 5 (§3.1): FE blind prediction RMSE"] == pytest.approx(
        fem["fig5 rmse [N]"]["fe"], rel=1e-12
    )
    # and Fig. 5 read as the cell reads it, max(F, 0), beside the signed number (issue 25, item 7):
    # recomputed from the extension points the report lists and §3.1's forces
    ext = fem["points"]["extension"]
    quoted = {0.0: 112.0, 10.0: 72.0, 20.0: 41.0, 30.0: 19.0, 40.0: 0.0}
    pairs = [(f, quoted[y]) for y, f in zip(ext["extension [mm]"], ext["fe_force [N]"]) if y in quoted]
    clipped = float(np.sqrt(np.mean([(max(f, 0.0) - m) ** 2 for f, m in pairs])))
    assert fem["fig5 rmse [N]"]["fe max(F,0)"] == pytest.approx(clipped, rel=1e-9)
    assert summary["paper, Fig. 5 (§3.1): FE blind prediction RMSE of max(F, 0)"] == pytest.approx(
        clipped, rel=1e-12
    )
    assert "read as the load cell reads it, max(F, 0)" in (out / "report.html").read_text()
    # the material bracket (issue 25, item 3): the same ramp with the Drucker-stable Yeoh fitted to
    # MR5's uniaxial curve; its design-material end is the report's own extension curve, and the
    # Yeoh (μ0 3.68 against 7.56 MPa) gives the softer stiffness force, so the larger net force at
    # every y > 0 where both are results
    band = fem["material bracket"]
    by_y = dict(zip(ext["extension [mm]"], ext["fe_force [N]"]))
    assert band["force, design material [N]"] == pytest.approx(
        [by_y[y] for y in band["extension [mm]"]], rel=1e-12
    )
    mr5, yeoh = np.array(band["force, design material [N]"]), np.array(band["force, stable Yeoh [N]"])
    assert np.all(yeoh[np.array(band["extension [mm]"]) > 0] > mr5[np.array(band["extension [mm]"]) > 0])
    assert band["band width [N]"] == pytest.approx(np.abs(yeoh - mr5), rel=1e-12) and band["trusted"]
    assert (out / "figures" / "fem_static_load.png").is_file()
    assert "Blocked force over the pressure ramp to 200 kPa" in (out / "report.html").read_text()
