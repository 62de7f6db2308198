"""Tensile data files: what the reader assumes it says, and what it refuses (CLI review)."""

from __future__ import annotations

from click.testing import CliRunner

from lssa.cli import cli


def run(*args):
    return CliRunner().invoke(cli, ["fit-material", *map(str, args)])


def test_specimen_defaults_are_said(tmp_path):
    raw = tmp_path / "raw.csv"
    raw.write_text("extension [mm],force [N]\n0,0\n10,5\n20,8\n30,10\n40,12\n")
    result = run(raw, "--case", "uniaxial", "--model", "neo_hookean")
    assert result.exit_code == 0
    assert "ASTM D638 type IV values used: gauge length 25 mm, width 6 mm, thickness 3.2 mm" in result.stderr


def test_a_loop_is_refused_with_its_line(tmp_path):
    loop = tmp_path / "loop.csv"
    loop.write_text("stretch [-],nominal stress [MPa]\n1,0\n2,1\n1.5,0.7\n3,2\n")
    result = run(loop, "--case", "uniaxial", "--model", "neo_hookean")
    assert result.exit_code == 2
    assert (
        result.output.strip()
        == f"lssa: error: {loop}: line 4: stretch turns back (2 -> 1.5); give one loading branch, in order, not a loop"
    )


def test_compression_branch_is_fine(tmp_path):
    down = tmp_path / "down.csv"
    down.write_text("stretch [-],nominal stress [MPa]\n1,0\n0.9,-0.1\n0.8,-0.25\n0.7,-0.45\n")
    assert run(down, "--case", "uniaxial", "--model", "neo_hookean").exit_code == 0


def test_bad_specimen_size_names_the_file(tmp_path):
    bad = tmp_path / "neg.csv"
    bad.write_text("# gauge length: -25 mm\nextension [mm],force [N]\n0,0\n10,5\n20,8\n")
    result = run(bad, "--case", "uniaxial", "--model", "neo_hookean")
    assert result.exit_code == 2 and result.output.startswith(f"lssa: error: {bad}: ")
