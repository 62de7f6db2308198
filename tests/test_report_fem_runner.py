"""lssa.fem.runner: the FE cache the report reads (hit, miss, broken entry) and its worker pool's
fallback, without solving a model (the solver is replaced by a stub that records its calls)."""

import pickle

import pytest

from lssa import load_actuator
from lssa.fem import runner

PAPER = load_actuator("paper")


@pytest.fixture
def solved(monkeypatch):
    """The jobs the runner solves itself (not read from the cache), in order."""
    calls = []

    def fake(args):
        _, case, pressure, extension = args
        calls.append(case)
        return ("solved", case, pressure)

    monkeypatch.setattr(runner, "_solve", fake)
    return calls


def test_a_cached_case_is_read_back_and_not_solved(tmp_path, solved):
    jobs = {"stiffness": ("stiffness", 0.0, [10.0, 20.0])}
    key = runner.cache_key(PAPER, "stiffness", 0.0, [10.0, 20.0])
    (tmp_path / f"{key}.pickle").write_bytes(pickle.dumps("from the cache"))
    curves, cached = runner.solve_cases(PAPER, jobs, cache=tmp_path, parallel=False)
    assert curves == {"stiffness": "from the cache"} and cached == {"stiffness": True}
    assert solved == []


def test_a_missing_or_broken_entry_is_solved_and_written(tmp_path, solved):
    jobs = {"a": ("stiffness", 0.0, [10.0]), "b": ("blocked", 0.125, None)}
    broken = tmp_path / f"{runner.cache_key(PAPER, 'blocked', 0.125, None)}.pickle"
    broken.write_bytes(b"not a pickle")
    curves, cached = runner.solve_cases(PAPER, jobs, cache=tmp_path, parallel=False)
    assert cached == {"a": False, "b": False} and sorted(solved) == ["blocked", "stiffness"]
    assert curves["b"] == ("solved", "blocked", 0.125)
    # written: a second run reads both back and solves nothing
    solved.clear()
    again, cached = runner.solve_cases(PAPER, jobs, cache=tmp_path, parallel=False)
    assert cached == {"a": True, "b": True} and solved == [] and again == curves


def test_the_key_tells_cases_pressures_extensions_and_designs_apart():
    key = runner.cache_key(PAPER, "stiffness", 0.0, [10.0])
    other = PAPER.replace(fold_length=PAPER.geometry.fold_length + 0.01)
    assert (
        len(
            {
                key,
                runner.cache_key(PAPER, "blocked", 0.0, [10.0]),
                runner.cache_key(PAPER, "stiffness", 0.1, [10.0]),
                runner.cache_key(PAPER, "stiffness", 0.0, [10.5]),
                runner.cache_key(other, "stiffness", 0.0, [10.0]),
            }
        )
        == 5
    )


def test_no_cache_directory_solves_every_time(solved):
    runner.solve_cases(PAPER, {"a": ("stiffness", 0.0, None)}, cache=None, parallel=False)
    runner.solve_cases(PAPER, {"a": ("stiffness", 0.0, None)}, cache=None, parallel=False)
    assert solved == ["stiffness", "stiffness"]


def test_default_cache_dir_follows_xdg_cache_home(monkeypatch, tmp_path):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert runner.default_cache_dir() == tmp_path / "lssa" / "fem"


def test_a_worker_runs_one_blas_thread():
    # two FE workers on two cores, each with the BLAS's own thread count, oversubscribe the machine
    # (the paper's three cases took 11.0 s in two workers against 6.0 s with one thread each): a
    # worker's solve runs inside one_blas_thread, where every BLAS/OpenMP pool threadpoolctl finds
    # has one thread; outside, the limits are as before
    import numpy as np
    from threadpoolctl import threadpool_info

    from lssa.fem.runner import one_blas_thread

    np.dot(np.ones((2, 2)), np.ones((2, 2)))  # the BLAS loaded
    before = [pool["num_threads"] for pool in threadpool_info()]
    with one_blas_thread():
        assert all(pool["num_threads"] == 1 for pool in threadpool_info())
    assert [pool["num_threads"] for pool in threadpool_info()] == before
