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
    assert (out / "figures" / "fem_static_load.png").is_file()
    assert "Blocked force over the pressure ramp to 200 kPa" in (out / "report.html").read_text()
