#!/usr/bin/env python3
"""Pictures of strapdown_budget's CSV tables (PNG, or SVG with --svg).

  budget       horizontal bars per coefficient for one column (--column,
               default dH_km), grouped by instrument, totals marked;
               --compare-memo adds the memo's Table 5 values as markers
  history      error growth over time from --table history: one panel per
               local component, one line per coefficient; --log for a log
               scale; --config CONFIG.yaml draws the stage events
  phases       the phase breakdown from --table phases as stacked bars for
               one column (--column, default da_km; the six local components
               and da_km add up over phases, dH_km, E, de and dplane_deg do not)
  monte-carlo  scatter of the samples from --samples-out (dRv against dRh,
               dVv against dVh), with the linear 1-sigma and 3-sigma
               ellipses from --per-source PER_SOURCE.csv and the config's
               coefficients (--config CONFIG.yaml)

The CSV comes from a file or, with '-' or no file, from stdin. Needs Python 3
with matplotlib and numpy (Debian 12: apt-get install -y python3-matplotlib
python3-numpy python3-yaml). Errors go to stderr with a non-zero exit.
"""

import argparse
import csv
import io
import math
import sys

# The memo's Table 5 (NAL TM-225; E in 10^-3), for --compare-memo. e1's dRc
# is 1.921: the printed 2.881 is a misprint (README).
MEMO_TABLE5 = {
    ("gyro", "e0"): [1.325, 0.304, 1.193, 0.167, 0.191, 0.221, 1.541, 0.209],
    ("gyro", "e1"): [0, 0, 10.148, 0, 0, 1.921, 0.014, 0.002],
    ("gyro", "e2"): [0, 0, 5.784, 0, 0, 1.157, 0.004, 0.001],
    ("gyro", "scale_factor"): [4.634, 2.027, 0, 1.136, 1.504, 0, 6.990, 0.947],
    ("gyro", "total"): [4.820, 2.050, 11.741, 1.148, 1.516, 2.253, 7.158, 0.969],
    ("accelerometer", "bias"): [0.915, 0.648, 0.707, 0.340, 0.285, 0.303, 1.882, 0.255],
    ("accelerometer", "pulse_rebalance"): [0.937, 0.412, 0, 0.508, 0.154, 0, 1.634, 0.221],
    ("accelerometer", "scale_factor"): [4.687, 2.060, 0, 2.540, 0.770, 0, 8.182, 1.108],
    ("accelerometer", "total"): [4.867, 2.199, 0.707, 2.613, 0.835, 0.303, 8.553, 1.158],
    ("all", "total"): [6.849, 3.006, 11.763, 2.854, 1.731, 2.273, 11.153, 1.510],
}
MEMO_COLUMNS = ["dVv_m_s", "dVh_m_s", "dVc_m_s", "dRv_km", "dRh_km", "dRc_km", "dH_km", "E"]

UNITS = {"m_s": "m/s", "km": "km", "deg": "deg"}
LOCAL = ["dVv_m_s", "dVh_m_s", "dVc_m_s", "dRv_km", "dRh_km", "dRc_km"]
GROUP_COLOURS = {"gyro": "tab:blue", "accelerometer": "tab:orange", "alignment": "tab:green", "all": "tab:gray"}


class PlotError(Exception):
    pass


def label(column):
    """'dRv_km' -> 'dRv (km)'; 'E' -> 'E (-)'."""
    for suffix, unit in UNITS.items():
        if column.endswith("_" + suffix):
            return f"{column[: -len(suffix) - 1]} ({unit})"
    return f"{column} (-)"


def read_table(path, required):
    """Rows of a CSV as dicts; checks that `required` columns exist."""
    name = "stdin" if path in (None, "-") else path
    try:
        text = sys.stdin.read() if path in (None, "-") else open(path, encoding="utf-8").read()
    except OSError as e:
        raise PlotError(f"{name}: {e.strerror}")
    if not text.strip():
        raise PlotError(f"{name}: empty input; expected a strapdown_budget CSV table")
    # A samples file (--samples-out) opens with a comment line: the run.
    text = "".join(l for l in text.splitlines(keepends=True) if not l.startswith("#"))
    reader = csv.DictReader(io.StringIO(text))
    missing = [c for c in required if c not in (reader.fieldnames or [])]
    if missing:
        raise PlotError(f"{name}: missing column(s) {', '.join(missing)}; is this the right --table?")
    rows = list(reader)
    if not rows:
        raise PlotError(f"{name}: the table has a header but no rows")
    return rows, name


def number(row, column, name):
    try:
        return float(row[column])
    except (TypeError, ValueError):
        raise PlotError(f"{name}: column {column}: '{row.get(column)}' is not a number")


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_budget(args):
    column = args.column
    rows, name = read_table(args.csv, ["group", "coefficient", column])
    plt = pyplot()
    names, values, colours, hatches = [], [], [], []
    for r in rows:
        names.append(f"{r['group']} {r['coefficient']}")
        values.append(number(r, column, name))
        colours.append(GROUP_COLOURS.get(r["group"], "tab:purple"))
        hatches.append("//" if r["coefficient"] == "total" else "")
    fig, ax = plt.subplots(figsize=(8, 0.35 * len(rows) + 1.5), dpi=100)
    y = list(range(len(rows)))[::-1]
    bars = ax.barh(y, values, color=colours, edgecolor="black", linewidth=0.5)
    for bar, hatch in zip(bars, hatches):
        bar.set_hatch(hatch)
    if args.compare_memo:
        if column not in MEMO_COLUMNS:
            raise PlotError(f"--compare-memo: the memo's Table 5 has no column {column}")
        j = MEMO_COLUMNS.index(column)
        xs, ys = [], []
        for yi, r in zip(y, rows):
            memo = MEMO_TABLE5.get((r["group"], r["coefficient"]))
            if memo is not None:
                xs.append(memo[j] * (1e-3 if column == "E" else 1.0))
                ys.append(yi)
        ax.plot(xs, ys, "kD", markersize=5, label="NAL TM-225 Table 5")
    ax.set_yticks(y)
    ax.set_yticklabels(names)
    ax.set_xlabel(label(column))
    ax.set_title(f"Injection error budget: {label(column)} per coefficient (totals hatched)")
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for g, c in GROUP_COLOURS.items()]
    legend = ax.legend(handles, list(GROUP_COLOURS), loc="lower right", fontsize=8)
    if args.compare_memo:
        ax.add_artist(legend)
        ax.legend(loc="upper right", fontsize=8)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def stage_events(config_path):
    """Burn and coast boundaries of a config's stages, s."""
    try:
        import yaml
    except ImportError:
        raise PlotError("--config needs PyYAML (Debian: python3-yaml)")
    try:
        with open(config_path, encoding="utf-8") as f:
            cfg = yaml.safe_load(f)
        t, events = 0.0, []
        for s in cfg["stages"]:
            t += float(s["burn_s"])
            events.append((t, f"{s.get('name', '')} burnout"))
            t += float(s.get("coast_s", 0.0))
        return events
    except (OSError, KeyError, TypeError, ValueError, yaml.YAMLError) as e:
        raise PlotError(f"{config_path}: cannot read the stages ({e})")


def plot_history(args):
    rows, name = read_table(args.csv, ["t_s", "group", "coefficient"] + LOCAL)
    plt = pyplot()
    series = {}
    for r in rows:
        key = f"{r['group']} {r['coefficient']}"
        series.setdefault(key, []).append([number(r, c, name) for c in ["t_s"] + LOCAL])
    events = stage_events(args.config) if args.config else []
    fig, axes = plt.subplots(2, 3, figsize=(13, 7), dpi=100, sharex=True)
    for k, (ax, column) in enumerate(zip(axes.flat, LOCAL)):
        for key, pts in series.items():
            ts = [p[0] for p in pts]
            vs = [p[k + 1] for p in pts]
            if args.log:
                ts, vs = zip(*[(t, v) for t, v in zip(ts, vs) if v > 0]) if any(v > 0 for v in vs) else ([], [])
            ax.plot(ts, vs, label=key)
        for t, _ in events:
            ax.axvline(t, color="gray", linestyle=":", linewidth=0.8)
        if args.log:
            ax.set_yscale("log")
        ax.set_title(label(column))
        ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("time since launch (s)")
    axes[0][0].legend(fontsize=7, loc="upper left")
    fig.suptitle("Error growth per coefficient (RSS over axes, local frame at each time)"
                 + ("; dotted: stage burnouts" if events else ""))
    fig.tight_layout()
    return fig


def plot_phases(args):
    column = args.column
    rows, name = read_table(args.csv, ["group", "coefficient", "phase", column])
    plt = pyplot()
    coefficients, phases = [], []
    for r in rows:
        c = f"{r['group']} {r['coefficient']}"
        if c not in coefficients:
            coefficients.append(c)
        if r["phase"] not in phases:
            phases.append(r["phase"])
    value = {(f"{r['group']} {r['coefficient']}", r["phase"]): number(r, column, name) for r in rows}
    fig, ax = plt.subplots(figsize=(10, 5), dpi=100)
    pos = [0.0] * len(coefficients)
    neg = [0.0] * len(coefficients)
    colours = plt.get_cmap("tab10")
    for k, p in enumerate(phases):
        vals = [value.get((c, p), 0.0) for c in coefficients]
        bottoms = [pos[i] if v >= 0 else neg[i] for i, v in enumerate(vals)]
        ax.bar(range(len(coefficients)), vals, bottom=bottoms, label=p, color=colours(k % 10),
               edgecolor="black", linewidth=0.3)
        for i, v in enumerate(vals):
            if v >= 0:
                pos[i] += v
            else:
                neg[i] += v
    ax.axhline(0, color="black", linewidth=0.8)
    ax.set_xticks(range(len(coefficients)))
    ax.set_xticklabels(coefficients, rotation=30, ha="right")
    ax.set_ylabel(label(column))
    additive = column in LOCAL or column == "da_km"
    ax.set_title(f"Where {label(column)} comes from: contribution of each phase"
                 + (" (signed, adds up)" if additive else " (not additive: magnitudes per phase)"))
    ax.legend(fontsize=8, ncol=2)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


def linear_covariance(per_source_path, config_path, columns):
    """Sum over (coefficient, axis) of value^2 r r^T, r the per-unit signed
    errors of the per-source table, value the config's coefficient."""
    import numpy as np

    try:
        import yaml
    except ImportError:
        raise PlotError("--config needs PyYAML (Debian: python3-yaml)")
    rows, name = read_table(per_source_path, ["group", "coefficient", "axis"] + columns)
    try:
        with open(config_path, encoding="utf-8") as f:
            instruments = (yaml.safe_load(f) or {}).get("instruments", {}) or {}
    except (OSError, yaml.YAMLError) as e:
        raise PlotError(f"{config_path}: {e}")
    keys = {("gyro", "e0"): "drift_deg_h", ("gyro", "e1"): "g_drift_deg_h_g", ("gyro", "e2"): "g2_drift_deg_h_g2",
            ("gyro", "scale_factor"): "scale_factor", ("accelerometer", "bias"): "bias_g",
            ("accelerometer", "pulse_rebalance"): "pulse_rebalance",
            ("accelerometer", "scale_factor"): "scale_factor"}
    cov = np.zeros((2, 2))
    for r in rows:
        if r["group"] == "alignment":
            values = instruments.get("initial_misalignment_deg", [0, 0, 0])
        else:
            values = (instruments.get(r["group"], {}) or {}).get(keys[(r["group"], r["coefficient"])], [0, 0, 0])
        v = float(values["xyz".index(r["axis"])])
        vec = np.array([number(r, c, name) for c in columns]) * v
        cov += np.outer(vec, vec)
    return cov


def ellipse(cov, k):
    import numpy as np

    w, v = np.linalg.eigh(cov)
    t = np.linspace(0, 2 * math.pi, 200)
    circle = np.vstack([np.cos(t), np.sin(t)])
    return v @ (k * np.sqrt(np.maximum(w, 0))[:, None] * circle)


def plot_monte_carlo(args):
    pairs = [("dRh_km", "dRv_km"), ("dVh_m_s", "dVv_m_s")]
    rows, name = read_table(args.csv, ["sample"] + [c for p in pairs for c in p])
    if bool(args.per_source) != bool(args.config):
        raise PlotError("monte-carlo: the linear ellipses need both --per-source and --config")
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 5), dpi=100)
    for ax, (cx, cy) in zip(axes, pairs):
        xs = [number(r, cx, name) for r in rows]
        ys = [number(r, cy, name) for r in rows]
        ax.plot(xs, ys, ".", markersize=3, alpha=0.6, label=f"{len(rows)} nonlinear samples")
        if args.per_source:
            cov = linear_covariance(args.per_source, args.config, [cx, cy])
            for k, style in ((1, "-"), (3, "--")):
                e = ellipse(cov, k)
                ax.plot(e[0], e[1], "k" + style, linewidth=1, label=f"linear {k}-sigma")
        ax.set_xlabel(label(cx))
        ax.set_ylabel(label(cy))
        ax.axhline(0, color="gray", linewidth=0.5)
        ax.axvline(0, color="gray", linewidth=0.5)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Monte Carlo injection errors against the linear covariance")
    fig.tight_layout()
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("kind", choices=["budget", "history", "phases", "monte-carlo"], help="which plot")
    parser.add_argument("csv", nargs="?", default="-", help="strapdown_budget CSV (default: stdin)")
    parser.add_argument("-o", "--output", help="output file (default: KIND.png, or .svg with --svg)")
    parser.add_argument("--svg", action="store_true", help="write SVG instead of PNG")
    parser.add_argument("--column", help="budget and phases: the column to plot (default dH_km; phases: da_km)")
    parser.add_argument("--compare-memo", action="store_true", help="budget: mark the memo's Table 5 values")
    parser.add_argument("--log", action="store_true", help="history: logarithmic error axis")
    parser.add_argument("--config", help="history: stage events from this config; monte-carlo: its coefficients")
    parser.add_argument("--per-source", help="monte-carlo: --table per-source CSV for the linear ellipses")
    args = parser.parse_args(argv)
    out = args.output or f"{args.kind}.{'svg' if args.svg else 'png'}"
    if args.column is None:
        args.column = "da_km" if args.kind == "phases" else "dH_km"
    try:
        fig = {"budget": plot_budget, "history": plot_history, "phases": plot_phases,
               "monte-carlo": plot_monte_carlo}[args.kind](args)
        fig.savefig(out, format="svg" if args.svg else "png")
    except PlotError as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"plot.py: {out}: {e.strerror}", file=sys.stderr)
        return 1
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
