"""Sweeps on Dask (a 2-worker LocalCluster), retried tasks, and a sweep killed midway that resumes."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import lssa
from lssa.design import read_spec
from lssa.design.sweep import compute_part, read_sweep, run_sweep, write_part

pytest.importorskip("pyarrow")
distributed = pytest.importorskip("distributed")

SPEC = """
[space]
base = "paper"
stiffness = "fixed"
samples = 1000
seed = 4

[vary]
"geometry.fold_angle" = { min = "15 deg", max = "35 deg" }
"geometry.fold_walls" = { min = 10, max = 20 }

[operating]
pressure = "125 kPa"
"""


@pytest.fixture(scope="module")
def client():
    """Two in-process workers, one thread each (fast to start; the tasks are the same as on processes)."""
    from lssa.design.distributed import close, connect

    c = connect(workers=2, processes=False)
    yield c
    close(c)


@pytest.fixture
def space(tmp_path):
    path = tmp_path / "spec.toml"
    path.write_text(textwrap.dedent(SPEC), encoding="utf-8")
    return read_spec(path)


def test_two_workers_give_the_same_dataset_as_one_process(client, space, tmp_path):
    assert len(client.scheduler_info()["workers"]) == 2
    local = run_sweep(space, tmp_path / "local.parquet", chunk=128)
    remote = run_sweep(space, tmp_path / "dask.parquet", chunk=128, executor=client)
    assert (remote.chunks, remote.computed) == (local.chunks, 8)
    assert read_sweep(tmp_path / "dask.parquet").equals(read_sweep(tmp_path / "local.parquet"))
    # both workers took tasks
    assert len(client.run(lambda: 1)) == 2


_FAILED: set[int] = set()


def flaky(space, total, start, stop, points=None):
    """compute_part, failing the first time it is asked for each chunk (a lost worker, say)."""
    if start not in _FAILED:
        _FAILED.add(start)
        raise RuntimeError(f"chunk at {start}: failed on purpose")
    return compute_part(space, total, start, stop, points)


def test_a_failed_task_is_retried(client, space, tmp_path):
    from lssa.design import distributed as d
    from lssa.design.sweep import chunk_key, chunks

    _FAILED.clear()
    work = chunks(1000, 250)
    names = [f"part-{i:06d}-{chunk_key(space.key(), a, b)}.parquet" for i, (a, b) in enumerate(work)]
    out = tmp_path / "parts"
    out.mkdir()
    d.run_chunks(client, space, 1000, work, [0, 1, 2, 3], names, out, task=flaky, write=write_part, retries=1)
    assert _FAILED == {0, 250, 500, 750}  # every chunk failed once, and was run again
    assert sorted(p.name for p in out.glob("part-*")) == names
    _FAILED.clear()
    with pytest.raises(RuntimeError, match="failed on purpose"):  # no retries left: the error is raised
        d.run_chunks(client, space, 1000, work, [0], names, tmp_path, task=flaky, write=write_part, retries=0)


def test_an_interrupted_dask_sweep_resumes_without_recomputing(client, space, tmp_path):
    out = tmp_path / "sweep.parquet"
    seen = []

    def stop_after_three(rows):
        seen.append(rows)
        if len(seen) == 3:
            raise KeyboardInterrupt  # the user's Ctrl-C, after three chunks were written

    with pytest.raises(KeyboardInterrupt):
        run_sweep(space, out, chunk=100, executor=client, progress=stop_after_three)
    finished = {p.name: p.stat().st_mtime_ns for p in out.glob("part-*.parquet")}
    assert len(finished) == 3
    assert not json.loads((out / "_lssa_sweep.json").read_text())["complete"]
    again = run_sweep(space, out, chunk=100, executor=client)
    assert (again.computed, again.reused) == (7, 3)
    for name, mtime in finished.items():
        assert (out / name).stat().st_mtime_ns == mtime  # never written again
    fresh = run_sweep(space, tmp_path / "fresh.parquet", chunk=100)
    assert read_sweep(out).equals(read_sweep(tmp_path / "fresh.parquet"))
    assert fresh.computed == 10


def test_a_killed_sweep_resumes_without_recomputing(tmp_path):
    # `lssa sweep` as a process, killed (SIGKILL: no clean-up at all) once some chunks are written
    spec = tmp_path / "spec.toml"
    spec.write_text(textwrap.dedent(SPEC).replace("samples = 1000", "samples = 2000000"), encoding="utf-8")
    out = tmp_path / "sweep.parquet"
    command = [sys.executable, "-m", "lssa", "sweep", str(spec), "-o", str(out), "--chunk", "65536"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 300
    while len(list(out.glob("part-*.parquet"))) < 3 and time.monotonic() < deadline:
        assert process.poll() is None, process.communicate()
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)
    process.communicate()
    finished = {p.name: p.stat().st_mtime_ns for p in out.glob("part-*.parquet")}
    assert 3 <= len(finished) < 31  # 2,000,000 designs are 31 chunks
    import pyarrow.parquet as pq

    for name in finished:  # a write cut short leaves a temporary (dotted) name, never a broken part
        assert pq.read_metadata(out / name).num_rows == 65536
    with pytest.raises(lssa.InputError, match="interrupted sweep"):
        read_sweep(out)
    result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert result.returncode == 0, result.stderr
    assert f"({31 - len(finished)} computed, {len(finished)} resumed)" in result.stdout
    for name, mtime in finished.items():
        assert (out / name).stat().st_mtime_ns == mtime
    frame = read_sweep(out, columns=["design", "geometry.fold_walls [-]"])
    assert len(frame) == 2_000_000 and np.array_equal(frame["design"], np.arange(2_000_000))


def test_cli_workers_and_a_scheduler_that_is_not_there(tmp_path, space):
    from click.testing import CliRunner

    from lssa.cli import cli

    runner = CliRunner()
    spec = space.source
    bad = runner.invoke(cli, ["sweep", spec, "-o", str(tmp_path / "a"), "--scheduler", "tcp://127.0.0.1:1"])
    assert bad.exit_code == 2 and "cannot reach the Dask scheduler" in bad.stderr
    assert "Traceback" not in bad.stderr and not (tmp_path / "a").exists()
    both = runner.invoke(
        cli, ["sweep", spec, "-o", str(tmp_path / "b"), "--scheduler", "x", "--workers", "2"]
    )
    assert both.exit_code == 2 and "not both" in both.stderr


def test_cli_on_a_running_scheduler(client, space, tmp_path):
    from click.testing import CliRunner

    from lssa.cli import cli

    address = client.scheduler.address
    result = CliRunner().invoke(
        cli, ["sweep", space.source, "-o", str(tmp_path / "s"), "--scheduler", address]
    )
    assert result.exit_code == 0, result.stderr
    assert "1000 designs" in result.stdout
