"""Provenance: the versions and the design file's SHA-256 in results.json, the report's last lines and ``lssa --version``."""

import hashlib
import json
import platform
import re
from importlib import metadata
from pathlib import Path

import pytest
from click.testing import CliRunner

import lssa
from lssa import InputError, load_actuator
from lssa.cli import cli
from lssa.provenance import (
    DEPENDENCIES,
    NO_DESIGN_FILE,
    NOT_INSTALLED,
    file_sha256,
    package_versions,
    provenance,
)
from lssa.report import build_report

ROOT = Path(__file__).resolve().parents[1]
PAPER_TOML = ROOT / "src" / "lssa" / "data" / "paper.toml"
PACKAGES = ("numpy", "scipy", "pandas", "pint", "felupe", "matplotlib")  # the issue's list, written out again


def sha256_of(path: Path) -> str:
    """The test's own hash of a file's bytes, independent of lssa.provenance."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def installed(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def test_the_recorded_packages_are_the_issues_list():
    assert DEPENDENCIES == PACKAGES


def test_the_shipped_paper_design_is_hashed_from_its_bytes():
    expected = sha256_of(PAPER_TOML)
    p = provenance("paper")
    assert p.design_sha256 == expected and re.fullmatch(r"[0-9a-f]{64}", expected)
    assert "paper" in p.design and "paper.toml" in p.design
    assert file_sha256(PAPER_TOML) == expected


def test_a_users_design_file_is_hashed_as_read_and_one_byte_changes_it(tmp_path):
    mine = tmp_path / "mine.toml"
    mine.write_bytes(PAPER_TOML.read_bytes())
    assert provenance(mine).design_sha256 == sha256_of(PAPER_TOML)
    assert provenance(mine).design == str(mine)
    mine.write_bytes(PAPER_TOML.read_bytes() + b"\n")  # the same design to TOML, not the same file
    assert load_actuator(mine) == load_actuator("paper")
    assert provenance(mine).design_sha256 == sha256_of(mine) != sha256_of(PAPER_TOML)


def test_no_design_file_is_said_with_a_string_never_null():
    p = provenance(None)
    assert p.design == p.design_sha256 == NO_DESIGN_FILE
    assert json.loads(json.dumps(p.to_dict()))["design_sha256"] == NO_DESIGN_FILE


def test_an_unknown_design_is_one_clear_error():
    with pytest.raises(InputError, match="no-such-design: no such design file"):
        provenance("no-such-design")


def test_versions_are_the_installed_distributions():
    versions = provenance().versions
    assert list(versions) == ["lssa", "python", *PACKAGES]
    assert versions["lssa"] == lssa.__version__
    assert versions["python"] == platform.python_version()
    for name in PACKAGES:
        assert versions[name] == installed(name), name
    assert versions["numpy"] == metadata.version("numpy")  # a core dependency: always installed


def _without(monkeypatch, missing):
    real = metadata.version

    def version(name):
        if name in missing:
            raise metadata.PackageNotFoundError(name)
        return real(name)

    monkeypatch.setattr(metadata, "version", version)


def test_a_missing_optional_package_reads_not_installed(monkeypatch):
    _without(monkeypatch, {"felupe"})
    versions = package_versions()
    assert versions["felupe"] == NOT_INSTALLED == "not installed"
    assert versions["numpy"] == metadata.version("numpy")
    result = CliRunner().invoke(cli, ["--version"])
    assert "felupe not installed" in result.output.splitlines()


def test_version_lists_every_package():
    result = CliRunner().invoke(cli, ["--version"])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == f"lssa {lssa.__version__}"
    assert lines[1] == f"python {platform.python_version()}"
    assert lines[2:] == [f"{name} {installed(name)}" for name in PACKAGES]


def test_version_in_a_real_process_imports_nothing_heavy():
    # the console script as a user runs it: exit 0, and no numpy, pandas, pint or matplotlib imported
    import subprocess
    import sys

    code = (
        "import sys; from lssa.cli import main\ntry:\n    main(['--version'])\nexcept SystemExit as e:\n    code = e.code\n"
        "heavy = sorted(m for m in ('numpy', 'pandas', 'pint', 'matplotlib', 'scipy') if m in sys.modules)\n"
        "print('heavy:', heavy, 'code:', code)"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == f"lssa {lssa.__version__}"
    assert done.stdout.splitlines()[-1] == "heavy: [] code: 0"


@pytest.fixture(scope="module")
def small_report(tmp_path_factory):
    """The paper's design with no sections (no figures, no FE): the fastest report that is written."""
    report = build_report(load_actuator("paper"), [], sections=[], design="paper")
    return report.write(tmp_path_factory.mktemp("prov") / "report")


def test_results_json_has_the_provenance_block(small_report):
    results = json.loads((small_report / "results.json").read_text(encoding="utf-8"))
    block = results["provenance"]
    assert block["design_sha256"] == sha256_of(PAPER_TOML)
    assert block["versions"] == {
        "lssa": lssa.__version__,
        "python": platform.python_version(),
        **{name: installed(name) for name in PACKAGES},
    }
    assert results["lssa version"] == lssa.__version__  # kept: a report directory is recognised by it


def test_the_pages_last_lines_show_the_versions_and_the_hash(small_report):
    page = (small_report / "report.html").read_text(encoding="utf-8")
    footer = page[page.index('<footer id="provenance">') :]
    assert footer.endswith("</footer></body></html>")  # the page's last part
    assert f"lssa {lssa.__version__} with Python {platform.python_version()}" in footer
    for name in PACKAGES:
        assert f"{name} {installed(name)}" in footer
    assert f"<code>{sha256_of(PAPER_TOML)}</code>" in footer and "paper.toml" in footer


def test_an_actuator_made_in_python_says_it_has_no_file():
    report = build_report(load_actuator("paper"), [], sections=[])
    assert report.results["provenance"]["design_sha256"] == NO_DESIGN_FILE
    assert "Design: not read from a file" in report.to_html()


def test_reproduce_writes_the_shipped_designs_hash(tmp_path):
    out = tmp_path / "r"
    result = CliRunner().invoke(cli, ["reproduce", "-o", str(out), "--no-fem"])
    assert result.exit_code == 0, result.output
    results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert results["provenance"]["design_sha256"] == sha256_of(PAPER_TOML)
    assert results["provenance"]["versions"]["matplotlib"] == installed("matplotlib")
    assert sha256_of(PAPER_TOML) in (out / "report.html").read_text(encoding="utf-8")


def test_report_of_a_design_file_writes_its_hash(tmp_path):
    mine = tmp_path / "mine.toml"
    mine.write_bytes(PAPER_TOML.read_bytes() + b"# mine\n")
    out = tmp_path / "r"
    result = CliRunner().invoke(cli, ["report", str(mine), "-o", str(out), "--no-fem"])
    assert result.exit_code == 0, result.output
    results = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert results["provenance"]["design"] == str(mine)
    assert results["provenance"]["design_sha256"] == sha256_of(mine)
