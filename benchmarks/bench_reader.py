"""Benchmark: reading an actuator log and a tensile export, against pandas.read_csv of the same file.

Run: ``python benchmarks/bench_reader.py``. Prints the median time of ``lssa.read_test`` (layout
sniffing, column recognition, unit conversion and, for the log, plateau extraction) and of
``pandas.read_csv`` given the delimiter, decimal mark and header row (what a user who already knows
the layout would write), and their ratio, measured in this run on files made here: a 30 s log at
1 kHz (30 001 rows, tab-separated) and the Ecoflex 00-10 export of tests/io/data/srmd (751 rows).
"""

from __future__ import annotations

import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))
sys.path.insert(0, str(ROOT / "tests" / "io"))

import makers  # noqa: E402
import pandas as pd  # noqa: E402

from lssa.io.reader import read_test  # noqa: E402


def median_time(function, repeat=5):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    folder = Path(tempfile.mkdtemp())
    log = makers.daq_log(folder / "log.tsv", rate=1000.0)
    export = ROOT / "tests" / "io" / "data" / "srmd" / "Ecoflex 00-10.csv"
    cases = [
        (
            "log, 30001 rows",
            lambda: read_test(log, "prescribed_extension"),
            lambda: pd.read_csv(log, sep="\t"),
        ),
        (
            "tensile export, 751 rows",
            lambda: read_test(export),
            lambda: pd.read_csv(export, sep=";", skiprows=17),
        ),
    ]
    print(f"{'file':<26} {'lssa.read_test [ms]':>20} {'pandas.read_csv [ms]':>21} {'ratio':>7}")
    for name, ours, baseline in cases:
        a, b = median_time(ours), median_time(baseline)
        print(f"{name:<26} {a * 1e3:>20.1f} {b * 1e3:>21.1f} {a / b:>7.1f}")


if __name__ == "__main__":
    main()
