"""``lssa explore``'s bad input, refused before a server starts: one line, exit code 2, nothing written."""

import socket

import pytest
from click.testing import CliRunner
from test_explore import sleeve

from lssa.cli import cli


@pytest.fixture(scope="module")
def design(tmp_path_factory):
    return sleeve(tmp_path_factory.mktemp("design"))


DESIGN = object()  # the sleeve's design file, in the parameters


def run(*args):
    return CliRunner().invoke(cli, ["explore", *args])


@pytest.mark.parametrize(
    "args, line",
    [
        (["nosuch.toml"], "lssa: error: nosuch.toml: no such design file"),
        ([DESIGN, "-p", "400 kPa"], "lssa: error: --pressure: 400 kPa: must be in [0, 300] kPa"),
        ([DESIGN, "-p", "-5 kPa"], "lssa: error: --pressure: '-5 kPa'"),
        ([DESIGN, "--address", "my laptop"], "lssa: error: --address: 'my laptop': not an IP address"),
        (
            [DESIGN, "-o", "design.txt"],
            "lssa: error: --output design.txt: a design file is written as .toml",
        ),
        ([DESIGN, "--surrogate", "nosuch.json"], "lssa: error: nosuch.json: no such surrogate model file"),
        (
            [DESIGN, "-o", "no/such/dir/x.toml"],
            "lssa: error: no/such/dir/x.toml: directory 'no/such/dir' does not exist",
        ),
    ],
)
def test_bad_input_is_one_line(args, line, design, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run(*[design if a is DESIGN else a for a in args])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(line), lines
    assert list(tmp_path.iterdir()) == []


def test_an_existing_file_is_kept_without_overwrite(design, tmp_path):
    out = tmp_path / "mine.toml"
    out.write_text("keep me", encoding="utf-8")
    result = run(design, "-o", str(out))
    assert result.exit_code == 2
    assert result.output.strip() == f"lssa: error: {out}: exists; pass --overwrite to replace it"
    assert out.read_text(encoding="utf-8") == "keep me"


def test_a_taken_port_is_one_line(design):
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = run(design, "--port", str(port))
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"lssa: error: 127.0.0.1:{port}: cannot listen there"), (
        lines
    )


def test_without_the_extra_one_line_names_the_pip_command(design, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "panel" else real(name, *a)
    )
    result = run(design)
    assert result.exit_code == 2
    assert result.output.strip() == "lssa: error: lssa explore needs panel: pip install 'lssa[explore]'"
