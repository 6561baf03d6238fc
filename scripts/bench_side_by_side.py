#!/usr/bin/env python3
"""Two builds side by side in one run (scripts/bench.sh with BASE=):

    scripts/bench_side_by_side.py OLD_BUILD NEW_BUILD [ROUNDS] [FILTER]

The two strapdown_bench binaries alternate over ROUNDS rounds (default 3)
of five repetitions, the order swapped every round; the table gives each
case's median over all its repetitions, old and new, and new/old. Then the
CLI end to end, the two strapdown_budget binaries alternated: the process
start (--version) and the config read (--check), medians of 41; the budget
of configs/nominal.yaml (median of 21); and the Monte Carlo's samples per
second of the whole run at 1 and 2 threads (--samples 2000, median of 3),
for configs/nominal.yaml and configs/memo_hg1700.yaml. Each build runs on
its own checkout's configs (OLD_BUILD/../configs).
"""
import json, os, pathlib, statistics, subprocess, sys, tempfile, time
old_build, new_build = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve()
old, new = str(old_build / "strapdown_bench"), str(new_build / "strapdown_bench")
rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
flt = sys.argv[4] if len(sys.argv) > 4 else "."
times = {"old": {}, "new": {}}
order = []
for r in range(rounds):
    for tag, exe in (("old", old), ("new", new)) if r % 2 == 0 else (("new", new), ("old", old)):
        with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as f:
            path = f.name
        subprocess.run([exe, f"--benchmark_filter={flt}", "--benchmark_repetitions=5",
                        f"--benchmark_out={path}", "--benchmark_out_format=json"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        for b in json.load(open(path))["benchmarks"]:
            if b.get("run_type") != "iteration":
                continue
            name = b["run_name"]
            if name not in order:
                order.append(name)
            t = b["real_time"] * {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            times[tag].setdefault(name, []).append(t)
        os.unlink(path)
print(f"{'case':45s} {'old ms':>10s} {'new ms':>10s} {'new/old':>8s}")
for name in order:
    o, n = times["old"].get(name), times["new"].get(name)
    if not o or not n:  # a case of one build only
        mo, mn = (f"{statistics.median(x):.2f}" if x else "-" for x in (o, n))
        print(f"{name:45s} {mo:>10s} {mn:>10s}")
        continue
    mo, mn = statistics.median(o), statistics.median(n)
    print(f"{name:45s} {mo:10.2f} {mn:10.2f} {mn / mo:8.3f}")


def cli(build, args):
    """Seconds of one run of build's strapdown_budget, in its checkout."""
    root = build.parent
    t0 = time.perf_counter()
    subprocess.run([str(build / "strapdown_budget")] + args, cwd=root, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - t0


def side_by_side(label, args, runs, per=1.0, unit="ms", scale=1e3):
    t = {"old": [], "new": []}
    for i in range(runs):
        for tag, b in (("old", old_build), ("new", new_build)) if i % 2 == 0 else (("new", new_build), ("old", old_build)):
            t[tag].append(cli(b, args))
    mo, mn = statistics.median(t["old"]), statistics.median(t["new"])
    if unit == "samples/s":
        print(f"{label:45s} {per / mo:10.0f} {per / mn:10.0f} {mo / mn:8.3f}  (samples/s; new/old of the rate)")
    else:
        print(f"{label:45s} {scale * mo:10.2f} {scale * mn:10.2f} {mn / mo:8.3f}")


print()
print(f"{'CLI end to end':45s} {'old':>10s} {'new':>10s} {'new/old':>8s}")
side_by_side("--version (ms, median of 41: the process start)", ["--version"], 41)
side_by_side("configs/nominal.yaml --check (ms, median of 41)", ["configs/nominal.yaml", "--check"], 41)
side_by_side("configs/nominal.yaml budget (ms, median of 21)", ["configs/nominal.yaml"], 21)
for config in ("nominal", "memo_hg1700"):
    for threads in (1, 2):
        side_by_side(f"{config} monte-carlo --samples 2000 --threads {threads}",
                     [f"configs/{config}.yaml", "--table", "monte-carlo", "--samples", "2000", "--threads", str(threads)],
                     3, per=2000, unit="samples/s")
