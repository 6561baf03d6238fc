"""Configs from Python: every bad config of the CLI's tests raises ConfigError
with the CLI's file, line, column and message (the CLI run on the same
file is the reference); dicts and text load as files do; the with_*
methods leave the original alone; a Config pickles (issue 22)."""

from __future__ import annotations

import pickle
import re

import pytest

import strapdown
from conftest import CONFIGS, assert_same_table, cli_table, run_cli

LAUNCH = "launch: {elevation_deg: 80.0}\n"
STAGE = "  - {total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0}\n"
BASE = LAUNCH + "stages:\n" + STAGE


def stage(fields: str) -> str:
    return LAUNCH + "stages:\n  - {" + fields + "}\n"


def bomb() -> str:
    text = BASE + "a0: &a0 [x, x, x, x, x, x, x, x]\n"
    for i in range(1, 10):
        text += f"a{i}: &a{i} [*a{i - 1}, *a{i - 1}, *a{i - 1}, *a{i - 1}]\n"
    return text


HEADER = "t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,qw,qx,qy,qz,fx_m_s2,fy_m_s2,fz_m_s2,wx_rad_s,wy_rad_s,wz_rad_s"
ROW0 = "0,0,0,6378137,0,0,0,1,0,0,0,0,0,9.8,0,0,0"
ROW1 = "1,0,0,6378137,0,0,0,1,0,0,0,0,0,9.8,0,0,0"

# tests/test_cli.cpp, "every class of bad config" and "every class of bad
# trajectory input": (file, text) and, for a trajectory, its CSV.
BAD_CONFIGS = [
    ("empty.yaml", ""),
    ("nul.yaml", "launch: {elevation_deg: 80.0}\n\0\x01\x02"),
    ("not_yaml.yaml", "launch: [\n  {"),
    ("scalar.yaml", "42\n"),
    ("list.yaml", "- 1\n- 2\n"),
    ("unknown_key.yaml", BASE + "instrument: {}\n"),
    ("missing_key.yaml", "stages: []\n"),
    ("string_for_number.yaml", BASE + "instruments: {accelerometer: {bias_g: [1e-4, x, 0]}}\n"),
    ("map_for_list.yaml", BASE + "attitude_program: {from_s: 0, to_s: 10}\n"),
    ("two_axes.yaml", BASE + "instruments: {gyro: {drift_deg_h: [0.1, 0.1]}}\n"),
    ("four_axes.yaml", BASE + "instruments: {gyro: {drift_deg_h: [0.1, 0.1, 0.1, 0.1]}}\n"),
    ("nan.yaml", BASE + "instruments: {gyro: {drift_deg_h: [.nan, 0, 0]}}\n"),
    ("inf.yaml", stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: .inf, isp_s: 300.0, burn_s: 60.0")),
    ("huge.yaml", stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 1e308, isp_s: 300.0, burn_s: 60.0")),
    ("negative_mass.yaml", stage("total_mass_t: -10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0")),
    ("zero_mass.yaml", stage("total_mass_t: 10.0, burnout_mass_t: 0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0")),
    ("zero_burn.yaml", stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 0")),
    ("zero_step.yaml", BASE + "integration: {step_s: 0}\n"),
    ("burnout.yaml", stage("total_mass_t: 10.0, burnout_mass_t: 12.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 60.0")),
    ("cannot_lift.yaml", stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 9.0, isp_s: 300.0, burn_s: 60.0")),
    ("overlap.yaml", BASE + "attitude_program:\n  - {from_s: 0, to_s: 30}\n  - {from_s: 20, to_s: 40}\n"),
    ("backwards.yaml", BASE + "attitude_program:\n  - {from_s: 30, to_s: 20}\n"),
    ("past_end.yaml", BASE + "attitude_program:\n  - {from_s: 30, to_s: 90}\n"),
    ("close_events.yaml", BASE + "attitude_program:\n  - {from_s: 0, to_s: 59.9999999995}\n"),
    ("too_many_steps.yaml",
     stage("total_mass_t: 10.0, burnout_mass_t: 4.0, thrust_tf: 30.0, isp_s: 300.0, burn_s: 600000.0")
     + "integration: {step_s: 0.001}\n"),
    ("integrator.yaml", BASE + "integration: {method: euler}\n"),
    ("deep.yaml", BASE + "title: " + "[" * 1000 + "]" * 1000 + "\n"),
    ("alias_bomb.yaml", bomb()),
    ("not_3x3.yaml", BASE + "instruments: {gyro: {misalignment_mrad: [[0, 1, 0], [0, 0, 0]]}}\n"),
    ("diagonal.yaml", BASE + "instruments: {accelerometer: {misalignment_rad: [[1e-3, 0, 0], [0, 0, 0], [0, 0, 0]]}}\n"),
    ("markov_no_tau.yaml", BASE + "instruments: {gyro: {bias_instability_deg_h: [1, 1, 1]}}\n"),
    ("tau_no_markov.yaml", BASE + "instruments: {gyro: {bias_correlation_s: [1, 1, 1]}}\n"),
    ("negative_psd.yaml", BASE + "instruments: {accelerometer: {vrw_m_s_rt_h: [0.01, -0.01, 0]}}\n"),
    ("zero_tau.yaml",
     BASE + "instruments: {accelerometer: {bias_instability_ug: [5, 5, 5], bias_correlation_s: [0, 1, 1]}}\n"),
    ("two_units.yaml", BASE + "instruments: {accelerometer: {vrw_m_s_rt_h: [0.01, 0, 0], vrw_ug_rt_hz: [5, 0, 0]}}\n"),
    ("bad_imu_file.yaml", BASE + "instruments: bad_imu.yaml\n"),
]
BAD_TRAJECTORIES = [
    ("header.csv", HEADER.replace("fx_m_s2", "fx") + f"\n{ROW0}\n{ROW1}\n"),
    ("short_header.csv", "t_s,x_m,y_m\n"),
    ("cell.csv", f"{HEADER}\n{ROW0}\n1,0,0,6378137,zero,0,0,1,0,0,0,0,0,9.8,0,0,0\n"),
    ("norm.csv", f"{HEADER}\n{ROW0}\n1,0,0,6378137,0,0,0,1.01,0,0,0,0,0,9.8,0,0,0\n"),
    ("backwards.csv", f"{HEADER}\n{ROW1}\n{ROW0}\n"),
    ("one_sample.csv", f"{HEADER}\n{ROW0}\n"),
    ("nonfinite.csv", f"{HEADER}\n{ROW0}\n1,0,0,inf,0,0,0,1,0,0,0,0,0,9.8,0,0,0\n"),
    ("cells.csv", f"{HEADER}\n{ROW0}\n1,0,0\n"),
]
BAD_TRAJECTORY_CONFIGS = [
    "trajectory: {file: good.csv}\nlaunch: {elevation_deg: 80}\n",
    "trajectory: {file: good.csv, gravity: j4}\n",
    "trajectory: {file: good.csv, end_s: 5}\n",
    "trajectory: {file: absent.csv}\n",
]


def cases(tmp_path):
    (tmp_path / "bad_imu.yaml").write_text("gyro: {drift_deg_h: [0.1, 0.1, 0.1]}\naccelerometer: {bias_kg: [1, 1, 1]}\n")
    (tmp_path / "good.csv").write_text(f"{HEADER}\n{ROW0}\n{ROW1}\n")
    for name, text in BAD_CONFIGS:
        (tmp_path / name).write_bytes(text.encode())
        yield tmp_path / name
    for name, csv in BAD_TRAJECTORIES:
        (tmp_path / name).write_text(csv)
        (tmp_path / (name + ".yaml")).write_text(f"trajectory: {{file: {name}}}\n")
        yield tmp_path / (name + ".yaml")
    for k, text in enumerate(BAD_TRAJECTORY_CONFIGS):
        (tmp_path / f"traj_{k}.yaml").write_text(text)
        yield tmp_path / f"traj_{k}.yaml"
    yield tmp_path / "absent.yaml"
    yield tmp_path  # a directory


def test_every_bad_config_is_the_clis_config_error(tmp_path):
    located = 0
    for path in cases(tmp_path):
        r = run_cli(path)
        assert r.status == 3, (path, r.err)
        with pytest.raises(strapdown.ConfigError) as e:
            strapdown.load(path)
        message = r.err.strip().removeprefix("strapdown_budget: ")
        assert str(e.value) == message, path
        where = re.match(r"(.*?):(\d+):(\d+): ", message)
        if where:
            located += 1
            assert (e.value.file, e.value.line, e.value.column) == (where[1], int(where[2]), int(where[3])), path
        else:
            assert message.startswith(e.value.file + ": ") and e.value.line == 0, path
    assert located >= 40  # most name a line: the test sees them


def test_loads_and_from_dict_read_as_a_file_does(tmp_path):
    text = (CONFIGS / "memo_hg1700.yaml").read_text()
    from_text = strapdown.loads(text, base_dir=CONFIGS)  # instruments: imu/hg1700.yaml, relative to base_dir
    assert_same_table(strapdown.table(from_text), cli_table(CONFIGS / "memo_hg1700.yaml"))
    d = {
        "launch": {"elevation_deg": 80.0},
        "stages": [{"total_mass_t": 10.0, "burnout_mass_t": 4.0, "thrust_tf": 30.0, "isp_s": 300.0, "burn_s": 60.0}],
        "instruments": {"gyro": {"drift_deg_h": [0.1, 0.1, 0.1]}, "accelerometer": {"bias_g": [1e-4, 0, 1e-4]}},
    }
    (tmp_path / "d.yaml").write_text(
        BASE + "instruments: {gyro: {drift_deg_h: [0.1, 0.1, 0.1]}, accelerometer: {bias_g: [1.0e-4, 0, 1.0e-4]}}\n")
    assert_same_table(strapdown.table(strapdown.Config.from_dict(d)), cli_table(tmp_path / "d.yaml"))
    d["stages"][0]["burn"] = 60.0
    with pytest.raises(strapdown.ConfigError, match="did you mean 'burn_s'") as e:
        strapdown.Config.from_dict(d)
    assert e.value.file == "<dict>" and e.value.line > 0
    with pytest.raises(strapdown.ConfigError, match="<string>:1:1: .*must be a map"):
        strapdown.loads("- 1\n")


def test_with_instruments_returns_a_new_config(tmp_path):
    memo = strapdown.load(CONFIGS / "nominal.yaml")
    before = strapdown.table(memo)
    hg = memo.with_instruments(CONFIGS / "imu" / "hg1700.yaml")
    # The same package written into the config: the CLI's budget.
    (tmp_path / "hg.yaml").write_text(
        (CONFIGS / "nominal.yaml").read_text().split("instruments:")[0]
        + f"instruments: {CONFIGS / 'imu' / 'hg1700.yaml'}\n")
    assert_same_table(strapdown.table(hg), cli_table(tmp_path / "hg.yaml"))
    assert strapdown.table(memo).equals(before)  # the original is unchanged
    drift = memo.with_instruments({"gyro": {"drift_deg_h": [0.2, 0.2, 0.2]}})
    rows = strapdown.table(drift)
    assert list(rows["coefficient"]) == list(before["coefficient"])  # every term, zero where not given
    assert rows["dH_km"][0] == pytest.approx(2 * before["dH_km"][0], rel=1e-12)  # linear in the coefficient
    others = ~rows["coefficient"].isin(["e0", "total"])
    assert (rows.loc[others, "dH_km"] == 0).all() and rows["dH_km"].iloc[-1] == rows["dH_km"][0]
    with pytest.raises(strapdown.ConfigError, match="instruments.gyro.drift_deg_h"):
        memo.with_instruments({"gyro": {"drift_deg_h": [0.2, 0.2]}})


def test_a_config_pickles_to_the_same_tables():
    hg = strapdown.load(CONFIGS / "nominal.yaml").with_instruments({"gyro": {"drift_deg_h": [0.3, 0.1, 0.1]}})
    traj = strapdown.Trajectory.from_file(CONFIGS / "memo_trajectory.csv")
    flown = hg.with_trajectory(traj, g_sensitive_axis="x")
    for cfg in (hg, flown):
        back = pickle.loads(pickle.dumps(cfg))
        assert back.path == cfg.path
        assert strapdown.table(back).equals(strapdown.table(cfg))
    e = strapdown.ConfigError("f.yaml:3:4: x", "f.yaml", 3, 4)
    back = pickle.loads(pickle.dumps(e))
    assert (str(back), back.file, back.line, back.column) == ("f.yaml:3:4: x", "f.yaml", 3, 4)


def test_an_aided_config_gives_the_clis_aided_tables_and_its_refusals(tmp_path):
    # docs/config.md "Aiding": the budget tables and the Monte Carlo fly the
    # filter (the same CSV as the CLI's), the requirements refuse it as the
    # CLI does.
    path = tmp_path / "aided.yaml"
    path.write_text((CONFIGS / "nominal.yaml").read_text() + "aiding:\n  gnss: {position_sigma_m: 5.0, interval_s: 1.0}\n")
    cfg = strapdown.load(path)
    table = strapdown.table(cfg)
    assert_same_table(table, cli_table(path))
    assert ("aiding", "gnss") in set(zip(table["group"], table["coefficient"]))
    mc = ("--table", "monte-carlo", "--samples", "8", "--step", "0.05")
    assert_same_table(strapdown.table(cfg, "monte-carlo", samples=8, step=0.05), cli_table(path, *mc))
    aided = strapdown.monte_carlo(cfg, 8, step=0.05)
    unaided = strapdown.monte_carlo(cfg, 8, step=0.05, aiding=False)
    plain = strapdown.monte_carlo(strapdown.load(CONFIGS / "nominal.yaml"), 8, step=0.05)
    assert aided.attrs["run"]["fingerprint"] != unaided.attrs["run"]["fingerprint"]
    assert unaided.equals(plain) and unaided.attrs["run"] == plain.attrs["run"]
    # The filter holds the radial position to metres; unaided it is km.
    assert (aided["dRv_km"].abs() < 0.05).all() and (unaided["dRv_km"].abs() > 0.05).any()
    r = run_cli(path, "--table", "requirements")
    assert r.status == 3 and "cannot use 'aiding'" in r.err
    with pytest.raises(strapdown.ConfigError) as e:
        strapdown.table(cfg, "requirements")
    # The same words, each front end naming its own way to fly it unaided.
    assert str(e.value).endswith(" (aiding=False)") and r.err.strip().endswith(" (--aiding off)")
    assert (str(e.value).removesuffix(" (aiding=False)")
            == r.err.strip().removeprefix("strapdown_budget: ").removesuffix(" (--aiding off)"))
    # aiding=False is the CLI's --aiding off: the unaided tables.
    assert_same_table(strapdown.table(cfg, aiding=False), cli_table(path, "--aiding", "off"))
    assert_same_table(strapdown.table(cfg, aiding=False), cli_table(CONFIGS / "nominal.yaml"))
    assert_same_table(strapdown.table(cfg, "monte-carlo", samples=8, step=0.05, aiding=False),
                      cli_table(CONFIGS / "nominal.yaml", *mc))


def test_aiding_windows_are_checked_against_a_trajectory_given_later(tmp_path):
    # A window read inside the config's own flight (0 to 810 s) but outside
    # the trajectory flown instead (injection at 500 s) is a ConfigError at
    # `aiding`, not measurements silently dropped.
    path = tmp_path / "aided.yaml"
    text = (CONFIGS / "nominal.yaml").read_text()
    path.write_text(text + "aiding:\n  gnss: {position_sigma_m: 5.0, interval_s: 1.0, windows: [[0, 300], [420, 810]]}\n")
    cfg = strapdown.load(path)
    traj = strapdown.Trajectory.from_file(CONFIGS / "memo_trajectory.csv")
    line = len(text.splitlines()) + 2
    with pytest.raises(strapdown.ConfigError, match=r"aiding.gnss.windows\[1\] \(420 to 810 s\) is outside the flight") as e:
        cfg.with_trajectory(traj, end_s=500, g_sensitive_axis="x")
    assert e.value.line == line
    assert not strapdown.table(cfg.with_trajectory(traj, g_sensitive_axis="x")).empty
