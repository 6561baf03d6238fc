"""Every table from Python is the CLI's CSV to the last digit (issue 22):
the same columns and rows, each number the double the CLI's shortest
round-trip text reads back to (Python's float, correctly rounded)."""

from __future__ import annotations

import warnings

import pytest

import strapdown
from conftest import CONFIGS, assert_same_table, cli_table, run_cli

# (config, table, CLI flags, Python options): each table of the registry,
# with the options that change what it computes.
CASES = [
    (c, t, flags, opts)
    for c in ("nominal.yaml", "memo_hg1700.yaml")
    for t, flags, opts in [
        ("budget", [], {}),
        ("budget", ["--frame", "inertial"], {"frame": "inertial"}),
        ("sensitivity", [], {}),
        ("per-source", [], {}),
        ("per-source", ["--frame", "inertial"], {"frame": "inertial"}),
        ("covariance", [], {}),
        ("injection", [], {}),
        ("orbit", [], {}),
        ("validation", ["--threads", "2"], {"threads": 2}),
        ("monte-carlo", ["--samples", "24", "--step", "0.1", "--seed", "7"], {"samples": 24, "step": 0.1, "seed": 7}),
        ("phases", [], {}),
        ("history", ["--every", "20"], {"every": 20}),
        ("history", ["--frame", "inertial"], {"frame": "inertial"}),
        ("trajectory", ["--every", "1"], {"every": 1}),
        ("budget", ["--step", "0.02"], {"step": 0.02}),
    ]
] + [
    ("memo_hg1700.yaml", "requirements", [], {}),
    ("memo_circular.yaml", "targeting", [], {}),
    ("memo_circular.yaml", "budget", [], {}),
    ("nominal.yaml", "dispersion", [], {}),
    ("guided_two_stage.yaml", "dispersion", [], {}),
    ("guided_two_stage.yaml", "dispersion", ["--frame", "inertial"], {"frame": "inertial"}),
    ("guided_two_stage.yaml", "budget", [], {}),
    ("guided_two_stage.yaml", "monte-carlo", ["--samples", "4", "--step", "0.05"], {"samples": 4, "step": 0.05}),
]
if strapdown._core.have_cvode:
    CASES.append(("nominal.yaml", "budget", ["--integrator", "cvode"], {"integrator": "cvode"}))


@pytest.mark.parametrize("config,name,flags,options", CASES,
                         ids=[f"{c}-{t}-{'-'.join(f).replace('--', '')}" for c, t, f, _ in CASES])
def test_table_equals_the_cli_csv(config, name, flags, options):
    path = CONFIGS / config
    expected = cli_table("--table", name, *flags, path)
    cfg = strapdown.load(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", strapdown.StrapdownWarning)
        got = strapdown.table(cfg, name, **options)
    assert_same_table(got, expected)


def test_the_orbit_tables_warning_is_the_clis():
    path = CONFIGS / "nominal.yaml"
    r = run_cli("--table", "orbit", path)
    with pytest.warns(strapdown.StrapdownWarning) as w:
        strapdown.table(strapdown.load(path), "orbit")
    assert [str(x.message) for x in w] == [line.removeprefix("strapdown_budget: ") for line in r.err.splitlines()]


def test_a_table_without_its_section_is_the_clis_config_error():
    path = CONFIGS / "nominal.yaml"
    r = run_cli("--table", "requirements", path)
    assert r.status == 3
    with pytest.raises(strapdown.ConfigError) as e:
        strapdown.table(strapdown.load(path), "requirements")
    assert "strapdown_budget: " + str(e.value) == r.err.strip()
    assert e.value.file == str(path)


def test_options_the_cli_refuses_are_value_errors():
    cfg = strapdown.load(CONFIGS / "nominal.yaml")
    for name, options, needle in [
        ("nope", {}, "unknown table 'nope'"),
        ("injection", {"frame": "inertial"}, "frame applies to"),
        ("budget", {"samples": 10}, "samples applies to monte-carlo"),
        ("budget", {"every": 10}, "every applies to history and trajectory"),
        ("budget", {"frame": "polar"}, "unknown frame 'polar'"),
        ("budget", {"step": -1}, "step needs a positive number of seconds"),
        ("budget", {"integrator": "euler"}, "unknown integrator 'euler'"),
        ("monte-carlo", {"samples": 0}, "samples needs a whole number >= 1"),
        ("history", {"every": 0.015}, "every: "),  # not whole RK4 steps: the library's OptionError
    ]:
        with pytest.raises(ValueError, match=needle):
            strapdown.table(cfg, name, **options)


def test_help_lists_the_tables():
    doc = strapdown.table.__doc__
    assert strapdown.tables()[0] == "budget"
    for name in strapdown.tables():
        assert f"\n    {name}" in doc
    assert len(strapdown.tables()) == 14  # the registry's tables, as `strapdown_budget --help` lists them


def test_quoted_cells_read_as_the_csv_gives_them(tmp_path):
    # A stage named with a comma and a quote: the phases table's CSV quotes
    # that cell (RFC 4180); the DataFrame holds the name itself.
    text = (CONFIGS / "nominal.yaml").read_text().replace('{name: "1",', "{name: 'first, \"big\" one',", 1)
    path = tmp_path / "quoted.yaml"
    path.write_text(text)
    got = strapdown.table(strapdown.load(path), "phases")
    assert 'first, "big" one burn' in set(got["phase"])
    assert_same_table(got, cli_table("--table", "phases", path))
