"""The Monte Carlo from Python: its samples are the CLI's --samples-out bit
for bit, whatever the threads, the blocks, the shards or the Dask workers;
saved shards make the CLI's monte-carlo table (issue 22)."""

from __future__ import annotations

import pytest

import strapdown
from conftest import CONFIGS, assert_same_table, cli_table, read_csv_text, run_cli

NOMINAL = CONFIGS / "nominal.yaml"
STEP = 0.05  # coarse: these tests are about bits and bookkeeping, not statistics


@pytest.fixture(scope="module")
def cfg():
    return strapdown.load(NOMINAL)


@pytest.fixture(scope="module")
def one_process(cfg):
    return strapdown.monte_carlo(cfg, 64, seed=3, step=STEP)


def cli_samples(tmp_path, *flags):
    out = tmp_path / "samples.csv"
    r = run_cli("--table", "monte-carlo", "--step", str(STEP), "--samples-out", out, *flags, NOMINAL)
    assert r.status == 0, r.err
    text = out.read_text()
    run_line, rest = text.split("\n", 1)
    return run_line, read_csv_text(rest), out


def test_samples_are_the_clis_file(tmp_path, one_process):
    run_line, cells, _ = cli_samples(tmp_path, "--samples", "64", "--seed", "3")
    assert_same_table(one_process, cells)
    r = one_process.attrs["run"]
    assert run_line == (f"# strapdown_samples version={r['version']} seed={r['seed']} step_s={r['step_s']} "
                        f"frame={r['frame']} fingerprint={r['fingerprint']}")
    assert r["version"] == strapdown.__version__ and r["seed"] == 3


def test_single_precision_samples_are_the_clis_and_near_the_double_ones(tmp_path, one_process):
    # integration.monte_carlo: single (docs/config.md): the CLI's samples
    # file cell for cell, blocks and threads to the bit, another
    # fingerprint, and every sample within 2e-4 relative of the double
    # flight's (the C++ tests' bar; the RMS of 64 samples spreads by 9 %).
    text = NOMINAL.read_text().replace("integration: {", "integration: {monte_carlo: single, ", 1)
    path = tmp_path / "single.yaml"
    path.write_text(text)
    single_cfg = strapdown.load(path)
    single = strapdown.monte_carlo(single_cfg, 64, seed=3, step=STEP)
    out = tmp_path / "single_samples.csv"
    r = run_cli("--table", "monte-carlo", "--step", str(STEP), "--samples", "64", "--seed", "3",
                "--samples-out", out, path)
    assert r.status == 0, r.err
    assert_same_table(single, read_csv_text(out.read_text().split("\n", 1)[1]))
    assert strapdown.monte_carlo(single_cfg, sample_range=(5, 64), seed=3, step=STEP, threads=1).reset_index(
        drop=True).equals(single.iloc[5:].reset_index(drop=True))
    assert single.attrs["run"]["fingerprint"] != one_process.attrs["run"]["fingerprint"]
    for columns in (["dRv_km", "dRh_km", "dRc_km"], ["dVv_m_s", "dVh_m_s", "dVc_m_s"]):
        a, b = single[columns].to_numpy(), one_process[columns].to_numpy()
        rel = ((a - b) ** 2).sum(axis=1) ** 0.5 / (b ** 2).sum(axis=1) ** 0.5
        assert 0 < rel.max() < 2e-4, rel.max()


def test_threads_blocks_and_ranges_do_not_change_a_bit(cfg, one_process):
    assert strapdown.monte_carlo(cfg, 64, seed=3, step=STEP, threads=1).equals(one_process)
    pieces = [strapdown.monte_carlo(cfg, sample_range=(a, b), seed=3, step=STEP) for a, b in [(0, 5), (5, 40), (40, 64)]]
    import pandas as pd

    assert pd.concat(pieces, ignore_index=True).equals(one_process)
    assert not strapdown.monte_carlo(cfg, 64, seed=4, step=STEP).equals(one_process)  # the seed matters


def test_the_summary_is_the_clis_table(cfg, one_process):
    expected = cli_table("--table", "monte-carlo", "--samples", "64", "--seed", "3", "--step", str(STEP), NOMINAL)
    assert_same_table(strapdown.monte_carlo_summary(cfg, one_process), expected)
    assert_same_table(strapdown.table(cfg, "monte-carlo", samples=64, seed=3, step=STEP), expected)
    shuffled = one_process.sample(frac=1.0, random_state=0)
    shuffled.attrs = one_process.attrs
    assert_same_table(strapdown.monte_carlo_summary(cfg, shuffled), expected)  # any order


def test_cli_shards_read_back_make_the_clis_table(tmp_path, cfg):
    import pandas as pd

    shards = []
    for a, b in [(0, 10), (10, 25), (25, 40)]:
        d = tmp_path / f"{a}"
        d.mkdir()
        shards.append(strapdown.read_samples(cli_samples(d, "--sample-range", f"{a}:{b}")[2]))
    merged = pd.concat(shards, ignore_index=True)
    merged.attrs = shards[0].attrs
    expected = cli_table("--table", "monte-carlo", "--samples", "40", "--step", str(STEP), NOMINAL)
    assert_same_table(strapdown.monte_carlo_summary(cfg, merged), expected)
    assert merged.equals(strapdown.monte_carlo(cfg, 40, step=STEP))
    # What the CLI refuses, Python refuses, naming the row.
    missing = merged[merged["sample"] != 12]
    missing.attrs = merged.attrs
    with pytest.raises(strapdown.ConfigError, match="samples 12 to 12 are missing"):
        strapdown.monte_carlo_summary(cfg, missing)
    twice = pd.concat([merged, merged.iloc[[3]]], ignore_index=True)
    twice.attrs = merged.attrs
    with pytest.raises(strapdown.ConfigError, match=r"samples_df:41:1: sample 3 is given twice \(also at samples_df:4\)"):
        strapdown.monte_carlo_summary(cfg, twice)
    other = strapdown.monte_carlo(cfg, 40, seed=2, step=STEP)
    # The summary takes the seed from the samples; another package is refused.
    with pytest.raises(strapdown.ConfigError, match="samples_df:1:1: drawn with fingerprint .*another nominal or instrument"):
        strapdown.monte_carlo_summary(cfg.with_instruments({"gyro": {"drift_deg_h": [1, 1, 1]}}), other)
    # Written back, the CLI reads them.
    path = tmp_path / "merged.csv"
    strapdown.write_samples(merged, path)
    r = run_cli("--table", "monte-carlo", "--step", str(STEP), "--samples-in", path, NOMINAL)
    assert r.status == 0, r.err
    assert_same_table(strapdown.monte_carlo_summary(cfg, merged), read_csv_text(r.out))


def test_bad_calls_are_refused(cfg):
    for kwargs, needle in [
        ({}, "needs samples or sample_range"),
        ({"samples": 4, "sample_range": (0, 4)}, "give one"),
        ({"sample_range": (5, 5)}, "is empty"),
        ({"samples": 4, "frame": "polar"}, "unknown frame"),
        ({"samples": 4, "threads": 0}, "threads needs a whole number >= 1"),
    ]:
        with pytest.raises(ValueError, match=needle):
            strapdown.monte_carlo(cfg, **kwargs)
    with pytest.raises(strapdown.ConfigError, match="RK4 steps"):
        strapdown.monte_carlo(cfg, 4, step=1e-6)


@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as c:
            yield c


@pytest.mark.parametrize("shard_size", [1, 7, 64])
def test_dask_shards_are_one_process_to_the_bit(client, cfg, one_process, shard_size):
    got = strapdown.monte_carlo(cfg, 64, seed=3, step=STEP, client=client, shard_size=shard_size)
    assert got.equals(one_process)
    assert got.attrs["run"] == one_process.attrs["run"]


def test_a_workers_error_reaches_the_caller(client, cfg):
    with pytest.raises(strapdown.ConfigError) as local:
        strapdown.monte_carlo(cfg, 4, step=1e-6)
    with pytest.raises(strapdown.ConfigError) as remote:
        strapdown.monte_carlo(cfg, 4, step=1e-6, client=client)
    assert str(remote.value) == str(local.value)
    assert (remote.value.file, remote.value.line) == (local.value.file, local.value.line)


def test_progress_changes_nothing(cfg, one_process):
    # A tqdm bar when tqdm is installed; without it, nothing: the samples are the same.
    assert strapdown.monte_carlo(cfg, 64, seed=3, step=STEP, progress=True).equals(one_process)


def test_ctrl_c_stops_a_long_monte_carlo_between_blocks():
    # 10^5 samples would take minutes here; SIGINT once the flights have
    # begun must end the call with KeyboardInterrupt after the block in
    # flight (128 samples a thread), not at the end of the run.
    import signal
    import subprocess
    import sys
    import time

    # The child sets Python's default SIGINT handler itself: an ignored
    # SIGINT is inherited through exec, and Python leaves it ignored.
    code = ("import signal, sys, strapdown\n"
            "signal.signal(signal.SIGINT, signal.default_int_handler)\n"
            f"cfg = strapdown.load({str(NOMINAL)!r})\n"
            "print('flying', flush=True)\n"
            "strapdown.monte_carlo(cfg, 100_000, threads=1)\n"
            "print('finished', flush=True)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "flying"
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=60)  # the whole run: more than 100 s on one thread
    except subprocess.TimeoutExpired:
        p.kill()
        out, err = p.communicate()
        pytest.fail(f"SIGINT did not stop the run within 60 s; its stdout {out!r}, stderr {err[-2000:]!r}")
    assert p.returncode != 0 and "KeyboardInterrupt" in err
    assert "finished" not in out
