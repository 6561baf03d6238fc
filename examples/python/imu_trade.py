#!/usr/bin/env python3
"""An IMU trade study on the memo's vehicle (NAL TM-225): which gyro drift
does each package need?

Flies configs/nominal.yaml (the memo's vehicle and its IMU) with three
packages: the memo's, the HG9900 and the HG1700 (configs/imu/). For each,
the gyro drift (all three axes) is swept over two decades, from a tenth to
ten times its datasheet value, the package's other terms as they are; each
point is a budget of its own. Writes a plot of the injection errors dH
(altitude) and da (semi-major axis) against the drift, each package's
datasheet point marked, and prints the datasheet points as a table.

    python3 examples/python/imu_trade.py [--step 0.01] [--points 9] [--plot imu_trade.png]

The random terms (ARW, VRW) ride in as linear covariance at the RK4 step;
--step 0.1 runs in about a second and moves dH by a few parts in 10^5.
"""

from __future__ import annotations

import argparse
import pathlib

import numpy as np
import pandas as pd

import strapdown

ROOT = pathlib.Path(__file__).resolve().parents[2]


def packages() -> dict[str, strapdown.Config]:
    memo = strapdown.load(ROOT / "configs" / "nominal.yaml")
    return {
        "memo (TM-225)": memo,
        "HG9900": memo.with_instruments(ROOT / "configs" / "imu" / "hg9900.yaml"),
        "HG1700": memo.with_instruments(ROOT / "configs" / "imu" / "hg1700.yaml"),
    }


def totals(cfg: strapdown.Config, step: float) -> pd.Series:
    """The budget's all-sources total (1 sigma, RSS of every term)."""
    budget = strapdown.table(cfg, "budget", step=step)
    return budget[(budget["group"] == "all") & (budget["coefficient"] == "total")].iloc[0]


def sweep(cfg: strapdown.Config, points: int, step: float) -> pd.DataFrame:
    """dH and da with the gyro drift at 0.1 to 10 times the package's."""
    own = cfg.instruments
    drift0 = own["gyro"]["drift_deg_h"][0]
    rows = []
    for k in np.logspace(-1, 1, points):
        ins = cfg.instruments  # a fresh dict each time
        ins["gyro"]["drift_deg_h"] = [drift0 * k] * 3
        t = totals(cfg.with_instruments(ins), step)
        rows.append({"drift_deg_h": drift0 * k, "dH_km": t["dH_km"], "da_km": t["da_km"]})
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--step", type=float, default=0.01, help="RK4 step, s (default 0.01, the memo's)")
    parser.add_argument("--points", type=int, default=9, help="drift values per package (default 9)")
    parser.add_argument("--plot", type=pathlib.Path, default=pathlib.Path("imu_trade.png"), help="the plot (PNG)")
    args = parser.parse_args()

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_h, ax_a) = plt.subplots(1, 2, figsize=(10, 4), sharex=True)
    marks = []
    for (name, cfg), colour in zip(packages().items(), ("C0", "C1", "C2")):
        s = sweep(cfg, args.points, args.step)
        own = totals(cfg, args.step)
        drift = cfg.instruments["gyro"]["drift_deg_h"][0]
        marks.append({"package": name, "drift_deg_h": drift, "dH_km": own["dH_km"], "da_km": own["da_km"],
                      "dVh_m_s": own["dVh_m_s"], "dRh_km": own["dRh_km"]})
        for ax, column in ((ax_h, "dH_km"), (ax_a, "da_km")):
            ax.loglog(s["drift_deg_h"], s[column], color=colour, label=name)
            ax.plot([drift], [own[column]], "o", color=colour)
    for ax, what in ((ax_h, "altitude error dH, km"), (ax_a, "semi-major axis error da, km")):
        ax.set_xlabel("gyro drift, deg/h (all axes)")
        ax.set_ylabel(what + " (1 sigma)")
        ax.grid(True, which="both", alpha=0.3)
    ax_h.legend(title="o: datasheet drift")
    fig.suptitle("TM-225 vehicle at injection: gyro drift swept 0.1x to 10x per package")
    fig.tight_layout()
    fig.savefig(args.plot, dpi=100)
    table = pd.DataFrame(marks)
    print(table.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    print(f"plot: {args.plot}")


if __name__ == "__main__":
    main()
