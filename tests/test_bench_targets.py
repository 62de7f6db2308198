"""benchmarks/_timing: a missed target makes the benchmark exit non-zero (make bench fails), a met one not."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"

SCRIPT = """
import sys
sys.path.insert(0, {folder!r})
from _timing import finish, target
print("ratio", target("ratio", float("{value}"), 1.3))
print("speed", target("points/s", 5.0, 2.0, at_least=True))
finish()
"""


@pytest.mark.parametrize(
    "value, code, verdict",
    [(1.21, 0, "OK"), (1.3, 0, "OK"), (1.42, 1, "MISSED"), (float("nan"), 1, "MISSED")],
)
def test_a_missed_target_exits_1(tmp_path, value, code, verdict):
    # 1.42 against 1.3: the bench_force figure that exited 0; NaN is never a met target
    script = tmp_path / "bench_x.py"
    script.write_text(SCRIPT.format(folder=str(BENCHMARKS), value=value), encoding="utf-8")
    done = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=60)
    assert done.returncode == code, done.stderr
    assert f"ratio {verdict}" in done.stdout and "speed OK" in done.stdout
    if code:
        assert "1 of 2 targets MISSED" in done.stderr and "against the target <= 1.3" in done.stderr
    else:
        assert "all 2 targets met" in done.stdout


def test_every_benchmark_with_a_target_checks_it():
    """A benchmark that prints a target calls _timing.target and finish."""
    pending: set[str] = set()
    unchecked = []
    for path in sorted(BENCHMARKS.glob("bench_*.py")):
        text = path.read_text(encoding="utf-8")
        if "target" in text and path.name not in pending:
            if "finish()" not in text or "from _timing import" not in text:
                unchecked.append(path.name)
    assert not unchecked, unchecked
