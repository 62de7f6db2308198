"""The README's promises: the two set-up commands exist, CI calls the test command, its Python runs."""

from __future__ import annotations

import re

from conftest import ROOT


def readme() -> str:
    return (ROOT / "README.md").read_text(encoding="utf-8")


def test_two_setup_commands_are_make_targets():
    block = re.search(r"## Set up.*?```sh\n(.*?)```", readme(), re.S).group(1)
    commands = [line.split("#")[0].strip() for line in block.strip().splitlines()]
    assert commands == ["make demo", "make test"]
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(r"^demo:", makefile, re.M) and re.search(r"^test:", makefile, re.M)


def test_ci_runs_the_readme_test_command():
    assert "make test" in (ROOT / ".ci" / "run").read_text()


def test_python_examples_run(capsys):
    for block in re.findall(r"```python\n(.*?)```", readme(), re.S):
        exec(compile(block, "README.md", "exec"), {})
    # the paper design's blocked force at 125 kPa, 0.125 · 798.877 + 0.2246 = 100.08 N (issue 25:
    # A(0) from Fig. 6's 160 N at 200 kPa; it was Fig. 5's 112 N)
    assert "100.08" in capsys.readouterr().out


def test_design_file_example_loads(tmp_path):
    import lssa

    block = re.search(r"## Design files.*?```toml\n(.*?)```", readme(), re.S).group(1)
    path = tmp_path / "my-sleeve.toml"
    path.write_text(block, encoding="utf-8")
    actuator = lssa.load_actuator(path)
    assert actuator.name == "my-sleeve" and actuator.material.model == "mooney_rivlin_5"


def test_own_data_commands_run_as_written(tmp_path):
    # The README's commands on the files in examples/, from a copy of the repository's layout.
    import shlex
    import shutil

    from conftest import run_cli

    block = re.search(r"Your own actuator and data.*?```sh\n(.*?)```", readme(), re.S).group(1)
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    for line in block.strip().splitlines():
        words = shlex.split(line.split("#")[0])
        if words[:2] == ["mkdir", "-p"]:  # the README's outputs go under a directory git ignores
            (tmp_path / words[2]).mkdir(parents=True, exist_ok=True)
            continue
        assert words[0] == "lssa"
        for word in words:  # README commands write only under out/ (in .gitignore), never in the root
            if word.endswith((".toml", ".png", ".csv", ".json")) and not word.startswith(
                ("examples/", "src/")
            ):
                assert word.startswith("out/"), (line, word)
        result = run_cli(*words[1:], *(["--no-fem"] if words[1] == "report" else []), cwd=tmp_path)
        assert result.returncode == 0, (line, result.stderr)
    assert (tmp_path / "out" / "fitted.toml").exists() and (
        tmp_path / "out" / "my-report" / "report.html"
    ).exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["examples", "out"]  # nothing left in the root


def test_readme_outputs_are_ignored_by_git():
    ignored = (ROOT / ".gitignore").read_text().splitlines()
    assert "/out/" in ignored
    for block in re.findall(r"```sh\n(.*?)```", readme(), re.S):
        for line in block.strip().splitlines():
            words = line.split("#")[0].split()
            for i, word in enumerate(words):
                if (
                    words[0] == "lssa"
                    and i
                    and words[i - 1] in ("-o", "--output", "--plot", "--residuals", "--export-file")
                ):
                    assert word.startswith("out/"), line


def test_command_line_block_runs_as_written(tmp_path):
    # "On the command line": every line runs, writes only under out/, and warns on stderr only
    import shlex

    from conftest import run_cli

    block = re.search(r"## On the command line.*?```sh\n(.*?)```", readme(), re.S).group(1)
    (tmp_path / "out").mkdir()
    for line in block.strip().splitlines():
        words = shlex.split(line.split("#")[0])
        assert words[0] == "lssa"
        result = run_cli(*words[1:], cwd=tmp_path)
        assert result.returncode == 0, (line, result.stderr)
        assert "Traceback" not in result.stderr
    assert (tmp_path / "out" / "force.csv").read_text().startswith("pressure [kPa],extension [mm],force [N]")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_dynamics_command_runs_as_written(tmp_path):
    # The README's `lssa simulate` line, as written, from a scratch directory: it ends, writes under out/.
    import shlex

    from conftest import run_cli

    block = re.search(r"## Dynamics.*?```sh\n(.*?)```", readme(), re.S).group(1)
    (tmp_path / "out").mkdir()
    (line,) = [l for l in block.strip().splitlines() if l.startswith("lssa ")]
    result = run_cli(*shlex.split(line)[1:], cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    comment, header = (tmp_path / "out" / "run.csv").read_text().splitlines()[:2]
    assert comment.startswith("# lssa simulate paper: done") and header.startswith(
        "time [s],pressure [kPa],extension [mm]"
    )
    assert (tmp_path / "out" / "run.png").stat().st_size > 10_000
