#!/usr/bin/env bash
# Runs the benchmarks and prints the figures: Google Benchmark medians of
# the library cases, then the CLI end to end (YAML in, CSV out) for
# configs/nominal.yaml, median of 21 runs. Needs a configured build with
# Google Benchmark (libbenchmark-dev): BUILD=build by default.
#
# With BASE=OTHER_BUILD (a build of another commit, in its own checkout:
# OTHER_BUILD/../configs), the two builds side by side in one run instead
# (scripts/bench_side_by_side.py): medians old and new, and their ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
reps=${REPS:-10}

if [ -n "${BASE:-}" ]; then
  cmake --build "$build" -j2 --target strapdown_bench strapdown_budget >&2
  exec python3 scripts/bench_side_by_side.py "$BASE" "$build" "${ROUNDS:-3}"
fi

cmake --build "$build" -j2 --target strapdown_bench strapdown_budget >&2
if [ ! -x "$build/strapdown_bench" ]; then
  echo "scripts/bench.sh: $build/strapdown_bench was not built (install libbenchmark-dev and reconfigure)" >&2
  exit 1
fi

echo "== library (median of $reps repetitions; ns_per_step_source = time / steps / sources)"
"$build/strapdown_bench" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_enable_random_interleaving=true 2>/dev/null | grep -E "^(Benchmark|[a-z_/0-9]+_median)"

echo
python3 - "$build/strapdown_budget" <<'PY'
import os, statistics, subprocess, sys, tempfile, time
exe = sys.argv[1]


def seconds(args, runs):
    """Each run's wall time of the CLI with args."""
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run([exe] + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - t0)
    return times


print(f"== CLI end to end: {exe} configs/nominal.yaml > /dev/null (21 runs)")
t = seconds(["configs/nominal.yaml"], 21)
print(f"median {1e3 * statistics.median(t):.1f} ms, min {1e3 * min(t):.1f} ms, max {1e3 * max(t):.1f} ms")

print("\n== CLI fixed costs: --version (the process start) and --check (the config read), median of 41")
for args in (["--version"], ["configs/nominal.yaml", "--check"]):
    print(f"{' '.join(args)}: median {1e3 * statistics.median(seconds(args, 41)):.2f} ms")

print("\n== Monte Carlo end to end: --table monte-carlo --samples 2000 (median of 3); 'single': the same config")
print("   with integration.monte_carlo: single (a copy beside it in configs/, removed after)")
for config in ("nominal", "memo_hg1700"):
    text = open(f"configs/{config}.yaml").read()
    assert "integration: {" in text, config
    single = tempfile.NamedTemporaryFile("w", suffix=".yaml", dir="configs", delete=False)
    single.write(text.replace("integration: {", "integration: {monte_carlo: single, ", 1))
    single.close()
    try:
        for arithmetic, path in (("double", f"configs/{config}.yaml"), ("single", single.name)):
            for threads in (1, 2):
                med = statistics.median(seconds([path, "--table", "monte-carlo", "--samples", "2000",
                                                 "--threads", str(threads)], 3))
                print(f"configs/{config}.yaml {arithmetic} --threads {threads}: {2000 / med:.0f} samples/s"
                      f" (whole CLI run, median {med:.2f} s)")
    finally:
        os.unlink(single.name)
PY
