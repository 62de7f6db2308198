"""`lssa report` with the FE section on two designs that are not the paper's (one with a stroke
under 30 mm), every kind of data file given twice: the report uses and shows each file, derives
its pressures, extensions and loads from the design and data, and carries none of the paper's
titles or values."""

import json
import re

import pytest
from click.testing import CliRunner

from lssa import load_actuator
from lssa.cli import cli
from report_check import check_report
from report_designs import write_data

pytest.importorskip("felupe")

PAPER_TITLES = {
    "Material: TPU 85A (Table 1)",
    "Axial stiffness (Fig. 4, Eqs 9–12)",
    "Force at prescribed extension (Fig. 5, §3.1)",
    "Force under a static load (Fig. 6, §3.2)",
    "Every paper value next to the model",
    "Force and extension limit over 0–200 kPa × 0–40 mm",
}
# the paper's own numbers and references (its pressure, range, masses, blocked force, Fig. 5 finding)
PAPER_VALUES = [
    "125 kPa",
    "200 kPa",
    "3.5 kg",
    "112 N",
    "13.75",
    "24.16",
    "(Fig. 5",
    "(Fig. 6",
    "§3.1",
    "§3.2",
    "Eq. 10",
]


@pytest.fixture(scope="module", params=["short", "wide"])
def written(request, tmp_path_factory):
    folder = tmp_path_factory.mktemp(request.param)
    files = write_data(folder, request.param)
    cache = folder / "cache"
    args = [
        "report",
        str(folder / f"{request.param}.toml"),
        *[str(f) for f in files],
        "-o",
        str(folder / "out" / "report"),
        "--fem",
    ]
    if request.param == "short":
        args += ["--free", "cap_outer_radius,stiffness_scale"]
    result = CliRunner(env={"XDG_CACHE_HOME": str(cache)}).invoke(cli, args)
    assert result.exit_code == 0, result.output
    return request.param, folder, files, folder / "out" / "report", result.output, args, cache


def test_the_report_reads_right_and_is_the_designs(written):
    name, folder, files, out, output, _, _ = written
    page, results = check_report(out)
    titles = {t for tag, t in page.headings if tag == "h2"}
    assert not titles & PAPER_TITLES
    assert "Finite-element model (felupe)" in titles
    text = " ".join(page.text)
    for value in PAPER_VALUES:
        assert value not in text, f"the paper's {value!r} in the report of {name}"
    if name == "short":
        assert "Table 1" not in text and "TPU 85A" not in text
    # the pressures are the tests' (60/90 kPa or 70/150 kPa): the summary is at the highest prescribed one
    top = {"short": "90 kPa", "wide": "150 kPa"}[name]
    assert results["summary"][1]["quantity"] == f"blocked force at {top}"
    stroke = load_actuator(folder / f"{name}.toml").geometry.stroke
    if name == "short":
        assert stroke < 30.0
    assert results["summary"][0]["value"] == pytest.approx(stroke)
    assert f"0–{top.split()[0]} kPa × 0–" in text  # the maps' range is the data's and the design's


def test_every_data_file_is_used_and_shown(written):
    name, folder, files, out, *_ = written
    results = json.loads((out / "results.json").read_text())
    html = (out / "report.html").read_text()
    assert len(results["data"]) == len(files)
    for path in files:
        assert str(path) in html or path.stem.split("-")[1] in html
    labels = [d["label"] for d in results["data"]]
    for label in labels:
        assert label in html
    stiffness = [d for d in results["data"] if d["kind"] == "stiffness"]
    assert len(results["stiffness"]["comparisons"]) == len(stiffness) == 2
    assert len(results["prescribed_extension"]) == 2
    assert len(results["static_load"]["tests"]) == 2
    figures = {p.stem for p in (out / "figures").glob("*.png")}
    expected = {
        "design",
        "stiffness",
        "prescribed_1",
        "prescribed_2",
        "static_load",
        "maps",
        "fem_blocked",
        "fem_shape",
    }
    # the FE forces against extension only where the extension case got beyond y = 0 (else a note says why)
    if max(results["fem"]["points"]["extension"]["extension [mm]"]) > 0:
        expected.add("fem_forces")
    else:
        assert "The FE forces against extension are not drawn" in html
    assert expected <= figures
    if name == "wide":  # two tensile tests, both drawn and tabulated
        assert len(results["material"]["tests"]) == 2


def test_the_fe_section_says_which_material_and_where_it_came_from(written):
    name, folder, files, out, *_ = written
    results = json.loads((out / "results.json").read_text())
    fem = results["fem"]
    extensions = fem["extensions [mm]"]
    stroke = load_actuator(folder / f"{name}.toml").geometry.stroke
    # the stroke in four steps, never beyond it, reaching it within the 2 µm by which a value is put
    # on the 0.01 mm grid (lssa.report.sections.fem._jobs)
    assert max(extensions) <= stroke and max(extensions) == pytest.approx(stroke, abs=2e-3)
    if name == "short":
        assert (
            fem["material"]["model"] == "neo_hookean"
            and fem["material"]["origin"] == "the design's [material]"
        )
    else:  # no [material]: the FE falls back to Table 1's MR5, and says so
        assert (
            fem["material"]["model"] == "mooney_rivlin_5" and "has no [material]" in fem["material"]["origin"]
        )
        assert "Table 1" in (out / "report.html").read_text()
    inputs = {r["name"]: r for r in results["inputs"] if r["group"] == "FE"}
    assert (
        inputs["wall_thickness"]["unit"] == "mm" and inputs["wall_thickness"]["origin"] == "design file [fem]"
    )
    assert inputs["collar_height"]["origin"] == "lssa default (assumption)"


# on the short design only: the code path is the same, and the wide one's FE (150 kPa, its folds
# in contact) takes a minute to solve afresh
@pytest.mark.parametrize("written", ["short"], indirect=True)
def test_the_fe_cache_is_used_on_a_second_run_and_no_cache_solves_afresh(written):
    name, folder, files, out, output, args, cache = written
    assert list(cache.rglob("*.pickle"))
    again = CliRunner(env={"XDG_CACHE_HOME": str(cache)}).invoke(cli, [*args, "--overwrite"])
    assert again.exit_code == 0, again.output
    cached = json.loads((out / "results.json").read_text())["fem"]["cached"]
    assert all(cached.values())
    fresh = CliRunner(env={"XDG_CACHE_HOME": str(cache)}).invoke(cli, [*args, "--overwrite", "--no-cache"])
    assert fresh.exit_code == 0, fresh.output
    assert not any(json.loads((out / "results.json").read_text())["fem"]["cached"].values())
    # one timing, the command's, on the terminal; none in the report
    assert re.search(r"wrote .*report\.html in \d+\.\d s", again.output)
    assert " s)" not in (out / "report.html").read_text()
