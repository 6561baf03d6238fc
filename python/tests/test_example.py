"""examples/python/imu_trade.py runs at a coarse step and writes its plot;
its HG1700 row is the CLI's budget of configs/memo_hg1700.yaml (the memo
vehicle with configs/imu/hg1700.yaml) at that step (issue 22)."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import strapdown
from conftest import CONFIGS, ROOT, cli_table


@pytest.mark.skipif(os.environ.get("STRAPDOWN_NO_PLOT") == "1",
                    reason="STRAPDOWN_NO_PLOT=1: an environment without matplotlib (the README's NumPy 2 run)")
def test_the_trade_study_runs_and_writes_its_plot(tmp_path):
    plot = tmp_path / "trade.png"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "imu_trade.py"), "--step", "0.1",
                        "--points", "3", "--plot", str(plot)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # A PNG (its 8-byte signature), not an empty canvas: the two panels with
    # curves, grids and legend took 52 kB at 1000 x 400 px; two empty axes 8.7 kB.
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and plot.stat().st_size > 10_000
    rows = {line.split()[0]: line.split() for line in r.stdout.splitlines()[1:4]}
    assert list(rows) == ["memo", "HG9900", "HG1700"]
    cli = cli_table("--step", "0.1", CONFIGS / "memo_hg1700.yaml")
    total = cli[(cli["group"] == "all") & (cli["coefficient"] == "total")].iloc[0]
    assert float(rows["HG1700"][2]) == pytest.approx(float(total["dH_km"]), rel=5e-4)  # printed to 4 digits
    assert float(rows["HG1700"][3]) == pytest.approx(float(total["da_km"]), rel=5e-4)


def test_instruments_as_a_dict_give_the_package_back():
    for name in ("nominal.yaml", "memo_hg1700.yaml", "memo_hg9900.yaml"):
        cfg = strapdown.load(CONFIGS / name)
        a, b = strapdown.table(cfg), strapdown.table(cfg.with_instruments(cfg.instruments))
        # Through the config's units and back: to a few ulp of the column (25e-6 g is not 2.5e-5 g to the bit).
        assert list(a["coefficient"]) == list(b["coefficient"])
        x, y = a.select_dtypes("number").to_numpy(), b.select_dtypes("number").to_numpy()
        assert np.array_equal(np.isnan(x), np.isnan(y))
        scale = np.nanmax(np.abs(x), axis=0)
        assert (np.nan_to_num(np.abs(x - y)) <= 2e-15 * scale).all(), name  # measured: 0, 0, 8.1e-16
    assert strapdown.load(CONFIGS / "nominal.yaml").instruments["gyro"]["drift_deg_h"] == [0.1, 0.1, 0.1]
