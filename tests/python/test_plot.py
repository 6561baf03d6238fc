"""scripts/plot.py on real output of strapdown_budget: every plot gives a
valid PNG of sensible size; bad input gives a clear error and exit 1."""

import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PLOT = ROOT / "scripts" / "plot.py"
EXE = os.environ.get("STRAPDOWN_BUDGET", str(ROOT / "build" / "strapdown_budget"))
CONFIG = ROOT / "configs" / "nominal.yaml"


def budget_table(tmp_path, name, *args):
    out = tmp_path / name
    with open(out, "wb") as f:
        subprocess.run([EXE, *args, str(CONFIG)], stdout=f, stderr=subprocess.DEVNULL, check=True)
    return out


def plot(*args):
    return subprocess.run([sys.executable, str(PLOT), *map(str, args)], capture_output=True, text=True)


def png_size(path):
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


@pytest.fixture(scope="module")
def tables(tmp_path_factory):
    d = tmp_path_factory.mktemp("tables")
    t = {
        "budget": budget_table(d, "budget.csv"),
        "history": budget_table(d, "history.csv", "--table", "history", "--every", "30"),
        "phases": budget_table(d, "phases.csv", "--table", "phases"),
        "per-source": budget_table(d, "per_source.csv", "--table", "per-source"),
    }
    t["samples"] = d / "samples.csv"
    budget_table(d, "mc.csv", "--table", "monte-carlo", "--samples", "40", "--step", "0.02",
                 "--samples-out", str(t["samples"]))
    return t


@pytest.mark.parametrize("kind,extra", [
    ("budget", ["--compare-memo"]),
    ("budget", ["--column", "dVc_m_s"]),
    ("history", ["--log", "--config", CONFIG]),
    ("phases", []),
    ("monte-carlo", ["--config", CONFIG]),
])
def test_each_plot_writes_a_png(tables, tmp_path, kind, extra):
    source = tables["samples"] if kind == "monte-carlo" else tables[kind]
    if kind == "monte-carlo":
        extra = extra + ["--per-source", tables["per-source"]]
    out = tmp_path / f"{kind}.png"
    r = plot(kind, source, "-o", out, *extra)
    assert r.returncode == 0, r.stderr
    width, height = png_size(out)
    assert 600 <= width <= 2000 and 300 <= height <= 1500  # readable at 100 dpi
    assert out.stat().st_size > 10_000  # there is a picture, not a blank canvas


def test_svg_on_request(tables, tmp_path):
    out = tmp_path / "budget.svg"
    r = plot("budget", tables["budget"], "--svg", "-o", out)
    assert r.returncode == 0, r.stderr
    assert b"<svg" in out.read_bytes()[:2000]


def test_stdin(tables, tmp_path):
    out = tmp_path / "stdin.png"
    with open(tables["budget"], "rb") as f:
        r = subprocess.run([sys.executable, str(PLOT), "budget", "-", "-o", str(out)], stdin=f,
                           capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    png_size(out)


def test_missing_column_is_a_clear_error(tables, tmp_path):
    out = tmp_path / "x.png"
    r = plot("history", tables["budget"], "-o", out)  # a budget is not a history
    assert r.returncode == 1
    assert "missing column(s) t_s" in r.stderr
    assert not out.exists()


def test_empty_file_is_a_clear_error(tmp_path):
    empty = tmp_path / "empty.csv"
    empty.write_text("")
    r = plot("budget", empty, "-o", tmp_path / "x.png")
    assert r.returncode == 1
    assert "empty input" in r.stderr


def test_help_lists_every_plot():
    r = plot("--help")
    assert r.returncode == 0
    for kind in ("budget", "history", "phases", "monte-carlo", "--compare-memo", "--svg", "--log"):
        assert kind in r.stdout
