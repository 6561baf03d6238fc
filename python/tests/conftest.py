"""Fixtures of the package's tests: the repository, and the CLI that every
table is checked against (STRAPDOWN_BUDGET, else build/strapdown_budget,
which the README's test command builds first)."""

from __future__ import annotations

import io
import os
import pathlib
import subprocess
from typing import List, NamedTuple

import numpy as np
import pandas as pd
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"


class Run(NamedTuple):
    status: int
    out: str
    err: str


def cli_path() -> pathlib.Path:
    p = pathlib.Path(os.environ.get("STRAPDOWN_BUDGET", ROOT / "build" / "strapdown_budget"))
    if not p.exists():
        raise RuntimeError(f"no strapdown_budget at {p}: build it (cmake --build build) or set STRAPDOWN_BUDGET")
    return p


def run_cli(*args: str) -> Run:
    r = subprocess.run([str(cli_path()), *map(str, args)], capture_output=True, text=True)
    return Run(r.returncode, r.stdout, r.stderr)


def cli_table(*args: str) -> pd.DataFrame:
    """The CLI's CSV as text cells (every cell a str, empty ones '')."""
    r = run_cli(*args)
    assert r.status == 0, r.err
    return read_csv_text(r.out)


def read_csv_text(text: str) -> pd.DataFrame:
    return pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False)


def assert_same_table(got: pd.DataFrame, cells: pd.DataFrame) -> None:
    """`got` holds exactly the CSV's cells: the same column names in order,
    the same rows; a number column each cell's correctly rounded double
    (Python's float, bit for bit; an empty cell NaN), an integer column
    its whole number, a text column its text (an empty cell missing)."""
    assert list(got.columns) == list(cells.columns)
    assert len(got) == len(cells) > 0
    for name in cells.columns:
        col, text = got[name], list(cells[name])
        if pd.api.types.is_integer_dtype(col):
            assert list(col) == [int(x) for x in text], name
        elif pd.api.types.is_float_dtype(col):
            want = np.array([float(x) if x else np.nan for x in text])
            assert np.array_equal(col.to_numpy(), want, equal_nan=True), (name, col.to_numpy() - want)
            assert any(not _is_int(x) for x in text), f"{name}: whole numbers only, yet float64"
        else:
            assert [None if pd.isna(x) else x for x in col] == [x or None for x in text], name


def _is_int(x: str) -> bool:
    try:
        int(x)
        return True
    except ValueError:
        return False


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT
