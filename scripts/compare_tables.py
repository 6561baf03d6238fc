#!/usr/bin/env python3
"""Every table of every config in configs/, written by two builds of
strapdown_budget, compared: byte for byte, else number by number to a
relative tolerance (default 1e-12, against each column's largest magnitude
so a model zero is held to its column's scale).

    scripts/compare_tables.py OLD_BINARY NEW_BINARY [--rtol 1e-12] [--old-root DIR]

With --old-root (a checkout of the old commit) the old binary reads that
checkout's configs, so that a config the change had to edit is compared
as each commit has it; file names in messages are compared without the root.

Used for a change that must leave behaviour as it is (a refactor): prints
one line per (config, table, options) and a closing count; exit 1 on any
difference beyond the tolerance, or on a different exit status or stderr.
"""
import argparse
import csv
import io
import pathlib
import re
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent

TABLES = ["budget", "sensitivity", "per-source", "covariance", "dispersion", "injection", "orbit", "targeting",
          "validation", "monte-carlo", "requirements", "phases", "history", "trajectory"]
FRAMED = {"budget", "sensitivity", "per-source", "covariance", "dispersion", "phases", "history", "monte-carlo"}


def cases():
    for config in sorted((ROOT / "configs").glob("*.yaml")):
        text = config.read_text()
        for table in TABLES:
            extra = []
            if table == "monte-carlo":
                extra = ["--samples", "200", "--threads", "2"]
            if table == "validation":
                extra = ["--threads", "2"]
            yield config, table, extra
            if table in FRAMED:
                yield config, table, extra + ["--frame", "inertial"]
            if table in {"budget", "covariance", "injection"} and "trajectory:" not in text:
                yield config, table, extra + ["--integrator", "cvode"]
        yield config, "check", ["--check"]


def run(binary, root, config, table, extra, tmp):
    config = root / "configs" / config.name
    args = [binary, str(config)] + (["--table", table] if table != "check" else []) + extra
    samples = None
    if table == "monte-carlo":
        samples = pathlib.Path(tmp) / "samples.csv"
        args += ["--samples-out", str(samples)]
    p = subprocess.run(args, capture_output=True, text=True, cwd=root)
    out = p.stdout
    if samples is not None and samples.exists():
        # The run line (samples.hpp: seed, step, fingerprint) is not compared: the samples are.
        text = "".join(l for l in samples.read_text().splitlines(keepends=True) if not l.startswith("# strapdown_samples"))
        out += "\n#samples\n" + text
        samples.unlink()
    # Progress lines come only after a second, with the elapsed time: not behaviour.
    err = re.sub(r"^strapdown_budget: [a-z -]+ [0-9]+/[0-9]+ in [0-9.e+-]+ s\n", "", p.stderr, flags=re.M)
    return p.returncode, out.replace(str(root), "ROOT"), err.replace(str(root), "ROOT")


def numbers_agree(a, b, rtol):
    """Same cells, with numeric cells within rtol of the column's scale."""
    ra, rb = list(csv.reader(io.StringIO(a))), list(csv.reader(io.StringIO(b)))
    if len(ra) != len(rb) or any(len(x) != len(y) for x, y in zip(ra, rb)):
        return False, "shape differs"
    scale = {}
    for row in ra:
        for j, cell in enumerate(row):
            try:
                scale[j] = max(scale.get(j, 0.0), abs(float(cell)))
            except ValueError:
                pass
    worst = 0.0
    for x, y in zip(ra, rb):
        for j, (p, q) in enumerate(zip(x, y)):
            if p == q:
                continue
            try:
                d = abs(float(p) - float(q)) / (scale[j] or 1.0)
            except (ValueError, KeyError):
                return False, f"cell '{p}' against '{q}'"
            worst = max(worst, d)
    return worst <= rtol, f"worst {worst:.2e} of the column's largest"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rtol", type=float, default=1e-12)
    ap.add_argument("--old-root", type=pathlib.Path, default=ROOT)
    a = ap.parse_args()
    same = close = bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for config, table, extra in cases():
            label = f"{config.name} {table} {' '.join(extra)}".strip()
            o = run(a.old, a.old_root.resolve(), config, table, extra, tmp)
            n = run(a.new, ROOT, config, table, extra, tmp)
            if o == n:
                same += 1
                print(f"identical  {label} (exit {o[0]})")
                continue
            if o[0] != n[0] or o[2] != n[2]:
                bad += 1
                print(f"DIFFERENT  {label}: exit {o[0]} -> {n[0]}\n  old stderr: {o[2]!r}\n  new stderr: {n[2]!r}")
                continue
            ok, why = numbers_agree(o[1], n[1], a.rtol)
            if ok:
                close += 1
                print(f"within     {label}: {why}")
            else:
                bad += 1
                print(f"DIFFERENT  {label}: {why}")
    print(f"{same} identical, {close} within {a.rtol:g}, {bad} different")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
