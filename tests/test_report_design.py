"""``lssa report DIR`` of a sweep, an optimisation and a tolerance result (lssa.report.results_report).

Each report is built from a small real run made here (a few hundred designs, a few generations, a
few hundred sleeves); the numbers on the page and in results.json are checked against the result's
own files, read independently with pandas, and the hand-made results give hand-worked values.
"""

from __future__ import annotations

import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from click.testing import CliRunner

pytest.importorskip("matplotlib")
pytest.importorskip("pyarrow")

from lssa.cli import cli  # noqa: E402
from lssa.errors import InputError  # noqa: E402
from lssa.report.fmt import number  # noqa: E402
from lssa.report.results_report import design_result_report, detect  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _spec(tmp: Path) -> Path:
    text = (ROOT / "examples" / "optimize.toml").read_text(encoding="utf-8")
    text = text.replace("seed = 1\n", 'seed = 1\nmethod = "sobol"\nsamples = 256\n', 1)
    path = tmp / "space.toml"
    path.write_text(text, encoding="utf-8")
    return path


TOLERANCE = """
[scatter]
"fem.wall_thickness" = { sd = "0.03 mm" }
"geometry.outer_wall_radius" = { sd = "0.05 mm" }
"geometry.fold_angle" = { sd = "1 deg" }
leakage = { max = "5 kPa" }
[link]
"geometry.cap_outer_radius" = "geometry.outer_wall_radius"
[analysis]
pressure = "125 kPa"
extensions = { min = "0 mm", max = "30 mm", points = 16 }
extension = "20 mm"
samples = 256
sobol_samples = 128
seed = 1
stiffness_exponent = 3
"""


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A sweep (256 designs), an optimisation (24 × 4 generations) and a tolerance run (256 sleeves)."""
    from lssa.design.optimize import optimize, parse_objective, write_result
    from lssa.design.spec import read_spec
    from lssa.design.sweep import run_sweep

    tmp = tmp_path_factory.mktemp("design-results")
    space = read_spec(_spec(tmp))
    run_sweep(space, tmp / "sweep.parquet")
    objectives = [parse_objective(t) for t in ("max force_at_extension", "max extension_limit")]
    write_result(optimize(space, objectives, population=24, generations=4), tmp / "opt", count=3)
    tol = tmp / "tol"
    tol.mkdir()
    (tol / "tolerance.toml").write_text(TOLERANCE, encoding="utf-8")
    shutil.copy(ROOT / "src" / "lssa" / "data" / "paper.toml", tol / "paper.toml")
    r = CliRunner().invoke(
        cli,
        [
            "tolerance",
            str(tol / "paper.toml"),
            str(tol / "tolerance.toml"),
            "-o",
            str(tol / "bands.csv"),
            "--sensitivity",
            str(tol / "sensitivity.csv"),
        ],
    )
    assert r.exit_code == 0, r.output
    return tmp


def _write(report, out: Path) -> tuple[str, dict]:
    report.write(out)
    return (out / "report.html").read_text(encoding="utf-8"), json.loads(
        (out / "results.json").read_text(encoding="utf-8")
    )


def _table(results: dict, caption_start: str) -> list[dict]:
    (table,) = [t for t in results["tables"] if t["caption"].startswith(caption_start)]
    return table["rows"]


def _summary(results: dict, quantity: str) -> float:
    (row,) = [r for r in results["summary"] if r["quantity"] == quantity]
    return row["value"]


def test_detect_kinds_and_refusals(runs, tmp_path):
    assert detect(runs / "sweep.parquet").kind == "sweep"
    assert detect(runs / "opt").kind == "optimization"
    assert detect(runs / "tol").kind == "tolerance"
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="is not a design result"):
        detect(tmp_path / "empty")
    half = tmp_path / "half"
    half.mkdir()
    shutil.copy(runs / "tol" / "bands.csv", half / "bands.csv")
    with pytest.raises(InputError, match="without the Sobol indices"):
        detect(half)
    with pytest.raises(InputError, match="is not a directory"):
        detect(runs / "tol" / "bands.csv")


def test_cli_refuses_a_directory_that_is_no_result(tmp_path):
    (tmp_path / "nothing").mkdir()
    (tmp_path / "nothing" / "notes.csv").write_text("a,b\n1,2\n", encoding="utf-8")
    r = CliRunner().invoke(cli, ["report", str(tmp_path / "nothing"), "-o", str(tmp_path / "out")])
    assert r.exit_code == 2
    lines = [line for line in r.output.splitlines() if line.strip()]
    assert len(lines) == 1 and "is not a design result" in lines[0] and "Traceback" not in r.output
    assert not (tmp_path / "out").exists()  # nothing half-written


def test_interrupted_sweep_refused(runs, tmp_path):
    copy = tmp_path / "sweep.parquet"
    shutil.copytree(runs / "sweep.parquet", copy)
    manifest = json.loads((copy / "_lssa_sweep.json").read_text())
    manifest["complete"] = False
    (copy / "_lssa_sweep.json").write_text(json.dumps(manifest))
    with pytest.raises(InputError, match="interrupted sweep"):
        design_result_report(copy)


def test_sweep_report_numbers_are_the_datasets(runs, tmp_path):
    html, results = _write(design_result_report(runs / "sweep.parquet"), tmp_path / "r")
    frame = pd.read_parquet(runs / "sweep.parquet")  # the dataset read on its own
    assert len(frame) == 256
    fraction = 100.0 * frame["feasible"].sum() / len(frame)
    assert _summary(results, "feasible fraction") == pytest.approx(fraction, rel=1e-12)
    assert f"{number(fraction)} %" in html
    feasible = frame[frame["feasible"]]
    rows = {r["output"]: r for r in _table(results, "Each output over the feasible designs")}
    for column, name in (("blocked_force [N]", "blocked force"), ("extension_limit [mm]", "extension limit")):
        v = feasible[column].dropna().to_numpy()
        assert rows[name]["P50"] == pytest.approx(np.median(v), rel=1e-12)
        assert rows[name]["max"] == pytest.approx(v.max(), rel=1e-12)
        assert f'<td class="num">{number(float(np.median(v)))}</td>' in html
    manifest = json.loads((runs / "sweep.parquet" / "_lssa_sweep.json").read_text())
    assert manifest["spec_key"] in html and results["result"]["spec_key"] == manifest["spec_key"]
    assert "held fixed" in html  # what the forces rest on, said
    assert "125 kPa; force at extension is the force at 20 mm" in html  # examples/optimize.toml's [operating]
    for name in ("sweep_histograms", "sweep_scatter"):
        assert (tmp_path / "r" / "figures" / f"{name}.png").stat().st_size > 5000
    files = {f["file"] for f in results["provenance"]["files"]}
    assert "_lssa_sweep.json" in files and any(f.startswith("part-") for f in files)
    assert re.search(r"SHA-256 <code>[0-9a-f]{64}</code>", html)


def test_sweep_report_hand_worked(tmp_path):
    """A four-design sweep written by hand: 3 feasible, blocked forces 1, 2, 4 N among them.

    Feasible fraction 3/4 = 75 %; the median of (1, 2, 4) is 2 N; numpy's default (linear)
    5th percentile of three sorted values is 1 + 0.05·2·(2 − 1) = 1.1 N. Exact in binary to 1e-12.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    d = tmp_path / "hand.parquet"
    d.mkdir()
    table = pa.table(
        {
            "valid": [True, True, True, False],
            "feasible": [True, True, True, False],
            "blocked_force [N]": [1.0, 2.0, 4.0, math.nan],
            "extension_limit [mm]": [10.0, 20.0, 30.0, math.nan],
        }
    )
    pq.write_table(table, d / "part-000000-0.parquet")
    (d / "_lssa_sweep.json").write_text(
        json.dumps(
            {
                "lssa": "0",
                "spec": "hand.toml",
                "spec_key": "k" * 64,
                "designs": 4,
                "complete": True,
                "method": "grid",
                "seed": 0,
                "parameters": [],
                "stiffness": "FK(y) held fixed: hand",
            }
        )
    )
    report = design_result_report(d)
    assert "hand.toml is not found beside the result" in str(report.sections[0].blocks[0].items)
    assert _summary(report.results, "feasible fraction") == pytest.approx(75.0, abs=1e-12)
    rows = {r["output"]: r for r in report.results["sweep"]["distributions"]}
    assert rows["blocked force"]["P50"] == pytest.approx(2.0, abs=1e-12)
    assert rows["blocked force"]["P5"] == pytest.approx(1.1, abs=1e-12)
    assert rows["extension limit"]["P95"] == pytest.approx(20.0 + 0.9 * 10.0, abs=1e-12)  # 29 mm


def test_optimize_report_numbers_are_the_fronts(runs, tmp_path):
    report = design_result_report(runs / "opt")
    html, results = _write(report, tmp_path / "r")
    front = pd.read_csv(runs / "opt" / "front.csv", keep_default_na=False, na_values=[""])
    chosen = front[front["chosen"] != ""]
    marker = json.loads((runs / "opt" / "_lssa_optimize.json").read_text())
    assert len(chosen) == len(marker["designs"]) >= 2
    record = results["optimization"]["chosen"]
    for rank, (_, row) in enumerate(chosen.iterrows()):
        for column in ("force_at_extension [N]", "extension_limit [mm]", "geometry.outer_wall_radius [mm]"):
            assert record[rank][column] == pytest.approx(float(row[column]), rel=1e-12)
            assert f'<td class="num">{number(float(row[column]))}</td>' in html
    assert _summary(results, "best force at extension on the front (max)") == pytest.approx(
        front["force_at_extension [N]"].max(), rel=1e-12
    )
    assert marker["spec key"] in html and "FK(y) is the base design" in html
    assert "125 kPa; force at extension is the force at 20 mm" in html
    # the front's figure: units on both axes; each chosen design's half-section drawn
    (fig,) = [f for s in report.sections for f in s.figures if f.name == "pareto_front"]
    ax = fig.figure.axes[0]
    assert "[N]" in ax.get_xlabel() and "[mm]" in ax.get_ylabel()
    # the required extension named from the spec's [operating] extension = "20 mm"
    assert ax.get_xlabel() == "force at 20 mm [N], maximised"
    assert ax.get_ylabel() == "extension limit [mm], maximised"
    for name in ("pareto_front", *(f"chosen_{k:02d}" for k in range(1, len(chosen) + 1))):
        assert (tmp_path / "r" / "figures" / f"{name}.png").stat().st_size > 5000
    files = {f["file"] for f in results["provenance"]["files"]}
    assert {"_lssa_optimize.json", "front.csv", "designs/design-01.toml"} <= files


def test_tolerance_report_numbers_are_the_tables(runs, tmp_path):
    report = design_result_report(runs / "tol")
    html, results = _write(report, tmp_path / "r")
    bands = pd.read_csv(runs / "tol" / "bands.csv")
    indices = pd.read_csv(runs / "tol" / "sensitivity.csv")
    page_bands = _table(results, "The band:")
    assert len(page_bands) == len(bands)
    for got, (_, want) in zip(page_bands, bands.iterrows(), strict=True):
        for column in ("extension [mm]", "nominal force [N]", "P5 force [N]", "P95 force [N]"):
            assert got[column] == pytest.approx(float(want[column]), rel=1e-12) or (
                got[column] == "NaN" and math.isnan(want[column])
            )
    width = float(bands["P95 force [N]"].iloc[0] - bands["P5 force [N]"].iloc[0])
    assert _summary(results, "P5–P95 band width at rest") == pytest.approx(width, rel=1e-12)
    i20 = int(np.flatnonzero(np.isclose(bands["extension [mm]"], 20.0))[0])
    w20 = float(bands["P95 force [N]"].iloc[i20] - bands["P5 force [N]"].iloc[i20])
    assert _summary(results, "P5–P95 band width at 20 mm") == pytest.approx(w20, rel=1e-12)
    rows = _table(results, "The indices and the ends")
    assert [r["ST [-]"] for r in rows] == pytest.approx(indices["ST"].tolist(), rel=1e-12)
    for value in indices["S1"]:
        assert f'<td class="num">{number(float(value))}</td>' in html
    # the bar chart: one bar an index, at the files' values, S1 and ST, with whiskers
    (fig,) = [f for s in report.sections for f in s.figures if f.name == "sobol_indices"]
    first = fig.figure.axes[0]
    heights = [p.get_height() for p in first.patches]
    block = indices[indices["output"] == indices["output"].iloc[0]]
    assert heights == pytest.approx([*block["S1"], *block["ST"]], rel=1e-12)
    assert len(first.collections) >= 2  # the two sets of error bars
    for name in ("tolerance_band", "sobol_indices", "tolerance_design"):
        assert (tmp_path / "r" / "figures" / f"{name}.png").stat().st_size > 5000
    assert "(t/t0)^3" in html  # the stiffness assumption stated, from the spec
    assert "256 Monte Carlo sleeves" in html
    sha = {f["file"]: f["sha256"] for f in results["provenance"]["files"]}
    from lssa.provenance import file_sha256

    assert sha["paper.toml"] == file_sha256(runs / "tol" / "paper.toml")
    assert results["provenance"]["design_sha256"] == sha["paper.toml"]


def test_cli_report_of_an_optimization(runs, tmp_path):
    out = tmp_path / "r"
    r = CliRunner().invoke(cli, ["report", str(runs / "opt"), "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert (out / "report.html").is_file() and (out / "results.json").is_file()
    again = CliRunner().invoke(cli, ["report", str(runs / "opt"), "-o", str(out)])
    assert again.exit_code == 2 and "--overwrite" in again.output
    data = CliRunner().invoke(cli, ["report", str(runs / "opt"), "x.csv", "-o", str(tmp_path / "s")])
    assert data.exit_code == 2 and "not taken with a design result directory" in data.output


def test_sweep_past_max_rows_is_thinned_and_says_so(runs, monkeypatch):
    """256 designs, at most 100 held: one row in ceil(256/100) = 3; the counts stay exact."""
    from lssa.report.sections import design_sweep

    monkeypatch.setattr(design_sweep, "MAX_ROWS", 100)
    report = design_result_report(runs / "sweep.parquet")
    frame = pd.read_parquet(runs / "sweep.parquet", columns=["feasible", "blocked_force [N]"])
    assert report.results["sweep"]["stride"] == 3
    thinned = frame.iloc[::3]
    rows = {r["output"]: r for r in report.results["sweep"]["distributions"]}
    assert rows["blocked force"]["designs"] == str(int(thinned["feasible"].sum()))
    assert report.results["sweep"]["counts"]["feasible"] == int(frame["feasible"].sum())
    assert "one row in 3 of each part" in " ".join(report.sections[2].paragraphs)


def test_single_objective_optimization_has_no_front(tmp_path):
    """One objective: no front to draw; the optimum's table, half-section and value as in front.csv."""
    from lssa.design.optimize import optimize, parse_objective, write_result
    from lssa.design.spec import read_spec

    space = read_spec(_spec(tmp_path))
    write_result(
        optimize(space, [parse_objective("max force_at_extension")], population=8, generations=2),
        tmp_path / "opt1",
    )
    report = design_result_report(tmp_path / "opt1")
    names = [f.name for s in report.sections for f in s.figures]
    assert "pareto_front" not in names and names == ["chosen_01"]
    front = pd.read_csv(tmp_path / "opt1" / "front.csv", keep_default_na=False, na_values=[""])
    assert _summary(report.results, "best force at extension on the result (max)") == pytest.approx(
        front["force_at_extension [N]"].max(), rel=1e-12
    )


def test_counts_are_whole():
    """A count is shown whole: 619,851 feasible designs is not '619 900' (four figures are for measures)."""
    from lssa.report.sections.design_sweep import count, label

    assert count(619851) == "619\u2009851" and count(12) == "12"
    assert label("air_per_stroke [mm^3]") == "air per stroke [mm³]"


def test_sweep_with_a_surrogate_says_how_far_to_trust_it(tmp_path):
    """A hand-made sweep with the surrogate's columns: 4 designs, all feasible, 1 outside the sampled
    space. Its FK standard deviation at the required extension 0.5, 1, 2, 4 N: median (1 + 2)/2 = 1.5 N;
    1 of 4 feasible designs outside, said in a warning and in the summary."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    d = tmp_path / "surrogate.parquet"
    d.mkdir()
    pq.write_table(
        pa.table(
            {
                "valid": [True] * 4,
                "feasible": [True] * 4,
                "blocked_force [N]": [1.0, 2.0, 3.0, 4.0],
                "stiffness_sd_at_extension [N]": [0.5, 1.0, 2.0, 4.0],
                "in_sampled_space": [True, True, True, False],
            }
        ),
        d / "part-000000-0.parquet",
    )
    note = "FK(y) of each design from the stiffness surrogate m.json (a GP of FE samples)"
    (d / "_lssa_sweep.json").write_text(
        json.dumps(
            {
                "lssa": "0",
                "spec": "s.toml",
                "spec_key": "0" * 64,
                "designs": 4,
                "complete": True,
                "method": "grid",
                "seed": 0,
                "parameters": [],
                "stiffness": note,
            }
        )
    )
    report = design_result_report(d)
    rows = {r["output"]: r for r in report.results["sweep"]["distributions"]}
    assert rows["stiffness sd at extension"]["P50"] == pytest.approx(1.5, abs=1e-12)
    assert report.results["sweep"]["counts"]["feasible outside"] == 1
    assert _summary(report.results, "feasible designs outside the surrogate's sampled space") == 1.0
    html = report.to_html()
    assert "1 feasible design lies outside the stiffness surrogate" in html
    assert note in html and "held fixed" not in html


def test_optimization_with_a_surrogate_flags_chosen_designs_outside(runs, tmp_path):
    """front.csv with the surrogate's columns (as `stiffness = "surrogate"` writes them): the chosen
    design 1 outside the sampled space is flagged; its FK sd is in the chosen designs' table."""
    copy = tmp_path / "opt"
    shutil.copytree(runs / "opt", copy)
    front = pd.read_csv(copy / "front.csv", keep_default_na=False, na_values=[""])
    first = int(np.flatnonzero(front["chosen"] == "design-01.toml")[0])
    front["stiffness_sd_at_extension [N]"] = 0.25 * np.arange(1, len(front) + 1)
    front["in_sampled_space"] = [i != first for i in range(len(front))]
    front.to_csv(copy / "front.csv", index=False)
    report = design_result_report(copy)
    html = report.to_html()
    assert "Design 1 lies outside the stiffness surrogate" in html
    record = report.results["optimization"]["chosen"][0]
    assert record["stiffness_sd_at_extension [N]"] == pytest.approx(0.25 * (first + 1), abs=1e-12)


def test_tolerance_tables_as_json_give_the_same_report(runs, tmp_path):
    """`lssa tolerance -o bands.json --sensitivity indices.json` (records, NaN spelt "NaN"): same numbers."""
    from lssa.json_format import dumps

    d = tmp_path / "tol"
    d.mkdir()
    for name, out in (("bands.csv", "bands.json"), ("sensitivity.csv", "indices.json")):
        frame = pd.read_csv(runs / "tol" / name)
        (d / out).write_text(dumps(frame.to_dict("records")), encoding="utf-8")
    as_json = design_result_report(d).results
    as_csv = design_result_report(runs / "tol").results
    assert as_json["tolerance"] == as_csv["tolerance"]
    assert "No tolerance spec beside the tables" in str(design_result_report(d).sections[0].blocks[0].items)
