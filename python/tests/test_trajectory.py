"""Trajectory.from_arrays: the memo's nominal as arrays flies the budget the
trajectory file flies, and arrays that cannot be flown are refused naming
the argument and the sample's index (issue 22)."""

from __future__ import annotations

import numpy as np
import pytest

import strapdown
from conftest import CONFIGS, assert_same_table, cli_table


def memo_arrays():
    # Read by NumPy, not by the package: configs/memo_trajectory.csv, the
    # trajectory CSV of docs/trajectory.md (17 columns, a header row).
    a = np.loadtxt(CONFIGS / "memo_trajectory.csv", delimiter=",", skiprows=1)
    return dict(t=a[:, 0], r=a[:, 1:4], v=a[:, 4:7], q=a[:, 7:11], f=a[:, 11:14], w=a[:, 14:17])


def test_arrays_fly_the_files_budget():
    path = CONFIGS / "imported_memo.yaml"  # memo_trajectory.csv, point-mass gravity, g-sensitive axis x
    from_file = strapdown.load(path)
    traj = strapdown.Trajectory.from_arrays(**memo_arrays())
    from_arrays = from_file.with_trajectory(traj, gravity="point_mass", g_sensitive_axis="x")
    got = strapdown.table(from_arrays, "budget")
    assert_same_table(got, cli_table(path))  # the CLI flying the file: the same bits
    assert from_file.with_trajectory(traj).path == from_file.path


def test_arrays_without_f_and_w_are_derived_as_from_an_11_column_file(tmp_path):
    a = memo_arrays()
    csv = tmp_path / "state_only.csv"
    header = "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz"
    rows = np.column_stack([a["t"], a["r"], a["v"], a["q"]])
    np.savetxt(csv, rows, delimiter=",", header=header, comments="", fmt="%.17g")
    cfg_file = tmp_path / "state_only.yaml"
    # Samples 5 s apart leave the derived force uncertain by ~1.4 m/s^2:
    # refused at the default threshold (1e-5), flown when it is raised.
    yaml = (CONFIGS / "imported_memo.yaml").read_text()
    yaml = yaml.replace("file: memo_trajectory.csv", f"file: {csv}\n  max_force_error_m_s2: 10")
    cfg_file.write_text(yaml)
    traj = strapdown.Trajectory.from_arrays(a["t"], a["r"], a["v"], a["q"], name="state_only")
    assert not traj.has_outputs
    base = strapdown.load(CONFIGS / "imported_memo.yaml")
    with pytest.raises(strapdown.ConfigError, match="derived from state_only is uncertain by about 1.4"):
        base.with_trajectory(traj, g_sensitive_axis="x")
    cfg = base.with_trajectory(traj, g_sensitive_axis="x", max_force_error_m_s2=10)
    assert_same_table(strapdown.table(cfg, "budget"), cli_table(cfg_file))


def test_to_arrays_gives_the_samples_back():
    a = memo_arrays()
    back = strapdown.Trajectory.from_arrays(**a).to_arrays()
    assert sorted(back) == sorted(a)
    for k in ("t", "r", "v", "f", "w"):
        assert np.array_equal(back[k], a[k]), k
    assert np.allclose(back["q"], a["q"], rtol=0, atol=1e-15)
    f = strapdown.Trajectory.from_file(CONFIGS / "memo_trajectory.csv")
    assert len(f) == len(a["t"]) and f.has_outputs
    assert np.array_equal(f.to_arrays()["r"], a["r"])


def bad(arg: str, index: int | None, needle: str, **change):
    a = memo_arrays()
    a.update(change)
    with pytest.raises(strapdown.ConfigError) as e:
        strapdown.Trajectory.from_arrays(**a)
    assert needle in str(e.value)
    if index is not None:
        assert (e.value.argument, e.value.index) == (arg, index)
        assert f"{arg}[{index}]: " in str(e.value)
    else:
        assert str(e.value).find(arg) >= 0
    return e.value


def test_bad_arrays_name_the_argument_and_the_index():
    a = memo_arrays()
    n = len(a["t"])
    bad("r", None, f"r has shape ({n}, 2), expected ({n}, 3)", r=a["r"][:, :2])
    bad("q", None, f"q has shape ({n - 1}, 4), expected ({n}, 4)", q=a["q"][:-1])
    bad("t", None, "t has 2 dimensions", t=a["t"].reshape(-1, 1))
    bad("f and w", None, "f and w go together", w=None)
    r = a["r"].copy()
    r[17, 1] = np.nan
    bad("r", 17, "not a finite number", r=r)
    t = a["t"].copy()
    t[40] = t[38]  # time going back at sample 40 (t[39] > t[38])
    bad("t", 40, "time goes backwards", t=t)
    q = a["q"].copy()
    q[5] *= 1.01
    bad("q", 5, "the quaternion's norm is 1.01", q=q)


def test_a_vehicles_flown_nominal_as_a_trajectory_flies_its_budget_back():
    # docs/trajectory.md: the memo's nominal sampled every 0.1 s and flown
    # back gives its budget to about 1e-10; the bar here 1e-8 of each column.
    vehicle = strapdown.load(CONFIGS / "nominal.yaml")
    traj = strapdown.Trajectory.from_config(vehicle, every=0.1)
    cells = cli_table("--table", "trajectory", "--every", "0.1", CONFIGS / "nominal.yaml")
    assert np.array_equal(traj.to_arrays()["r"], cells[["x_m", "y_m", "z_m"]].to_numpy(dtype=float))
    a = strapdown.table(vehicle)
    b = strapdown.table(vehicle.with_trajectory(traj, g_sensitive_axis="x"))
    x, y = a.select_dtypes("number").to_numpy(), b.select_dtypes("number").to_numpy()
    worst = np.nanmax(np.abs(x - y), axis=0) / np.nanmax(np.abs(x), axis=0)
    assert np.nanmax(worst[3:]) < 1e-8, worst  # the error columns (after the three value columns)


def test_an_undefined_local_frame_names_the_frame_argument():
    # A vehicle standing still (V = 0 along its whole span): the local frame
    # at injection is undefined, the inertial components are not; the error
    # says which argument to pass, not the C++ enumerator.
    cfg = strapdown.load(CONFIGS / "imported_memo.yaml")
    t = np.array([0.0, 10.0])
    still = strapdown.Trajectory.from_arrays(
        t=t, r=np.tile([6378137.0, 0.0, 0.0], (2, 1)), v=np.zeros((2, 3)),
        q=np.tile([1.0, 0.0, 0.0, 0.0], (2, 1)), f=np.tile([9.8, 0.0, 0.0], (2, 1)), w=np.zeros((2, 3)))
    flown = cfg.with_trajectory(still, gravity="point_mass", g_sensitive_axis="x")
    with pytest.raises(strapdown.ConfigError, match="use frame='inertial'") as e:
        strapdown.table(flown, "budget")
    assert "Frame::" not in str(e.value)
    assert len(strapdown.table(flown, "budget", frame="inertial")) > 0
