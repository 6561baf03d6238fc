#!/usr/bin/env python3
"""What calling from Python costs (issue 22): strapdown.table against the
same table from C++ (strapdown_bench's make_table/*, io::make_table, the
call the package makes), for configs/nominal.yaml, in one run: ROUNDS
rounds, each the C++ benchmark (median of its REPS repetitions) then the
Python call (median of as many calls), the two alternating so that the
machine's drift falls on both. Prints the medians over the rounds and the
ratio Python / C++.

    build/venv/bin/python scripts/bench_python.py [BUILD] [ROUNDS]

Second, in this one process, call by call alternating: the extension's
io::make_table alone (strapdown._core.table_csv, the C++ with the CSV
text) against strapdown.table (the same plus the typed columns and the
DataFrame): the overhead alone, in microseconds, out of the machine's
drift.

Then a Dask Monte Carlo on a LocalCluster of two single-threaded worker
processes against one process on two threads: samples per second.
"""

from __future__ import annotations

import json
import pathlib
import statistics
import subprocess
import sys
import time

import strapdown

ROOT = pathlib.Path(__file__).resolve().parents[1]
build = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "build")
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 3
REPS = 15
cfg = strapdown.load(ROOT / "configs" / "nominal.yaml")
CASES = [("budget", "budget", {}), ("per_source", "per-source", {}),
         ("monte_carlo", "monte-carlo", {"samples": 256, "threads": 2})]


def cpp_medians() -> dict[str, float]:
    out = subprocess.run([str(build / "strapdown_bench"), "--benchmark_filter=^make_table/",
                          f"--benchmark_repetitions={REPS}", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"], capture_output=True, text=True, check=True).stdout
    return {b["run_name"].split("/")[1]: b["real_time"] for b in json.loads(out)["benchmarks"]
            if b.get("aggregate_name") == "median"}  # ms


def python_median(name: str, options: dict) -> float:
    times = []
    for _ in range(REPS):
        t0 = time.perf_counter()
        strapdown.table(cfg, name, **options)
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times)


def alternating(name: str, options: dict, calls: int = 41) -> tuple[float, float]:
    """Medians (ms) of make_table alone and of strapdown.table, alternating."""
    args = strapdown._args(name, None, None, None, options.get("samples"), None, None, options.get("threads"))
    raw, full = [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        strapdown._core.table_csv(cfg._core, name, args)
        t1 = time.perf_counter()
        strapdown.table(cfg, name, **options)
        t2 = time.perf_counter()
        raw.append((t1 - t0) * 1e3)
        full.append((t2 - t1) * 1e3)
    return statistics.median(raw), statistics.median(full)


def main() -> None:
    strapdown.table(cfg)  # warm: page faults, the first import of pandas' paths
    cpp = {k: [] for k, _, _ in CASES}
    py = {k: [] for k, _, _ in CASES}
    for _ in range(rounds):
        for k, v in cpp_medians().items():
            cpp[k].append(v)
        for k, name, options in CASES:
            py[k].append(python_median(name, options))
    print(f"== strapdown.table against io::make_table, configs/nominal.yaml ({rounds} rounds of {REPS}; ms)")
    print(f"{'table':<12} {'C++':>9} {'Python':>9} {'ratio':>7}")
    for k, _, _ in CASES:
        c, p = statistics.median(cpp[k]), statistics.median(py[k])
        print(f"{k:<12} {c:9.3f} {p:9.3f} {p / c:7.3f}")

    print(f"\n== in one process, alternating call by call (median of 41; ms)")
    print(f"{'table':<12} {'make_table':>10} {'table()':>9} {'overhead':>9} {'ratio':>7}")
    for k, name, options in CASES[:2]:
        c, p = alternating(name, options)
        print(f"{k:<12} {c:10.3f} {p:9.3f} {p - c:9.3f} {p / c:7.3f}")

    try:
        import distributed
    except ImportError:
        return
    N = 2000
    print(f"\n== Monte Carlo of {N} samples, configs/nominal.yaml (samples/s, median of {rounds})")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        strapdown.monte_carlo(cfg, 16, client=client)  # the workers import the package
        rates = {"one process, 2 threads": [], "Dask, 2 workers x 1 thread": []}
        for _ in range(rounds):
            for label, kw in (("one process, 2 threads", {"threads": 2}), ("Dask, 2 workers x 1 thread", {"client": client})):
                t0 = time.perf_counter()
                strapdown.monte_carlo(cfg, N, **kw)
                rates[label].append(N / (time.perf_counter() - t0))
        for label, r in rates.items():
            print(f"{label:<28} {statistics.median(r):8.0f}")


if __name__ == "__main__":  # Dask's worker processes import this file
    main()
