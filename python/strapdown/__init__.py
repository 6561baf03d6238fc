"""strapdown: how much orbit-injection error each gyro and accelerometer error
coefficient of a strapdown inertial package causes, by the error-matrix
method of NAL TM-225 (1972), from Python.

    import strapdown
    cfg = strapdown.load("configs/nominal.yaml")
    budget = strapdown.table(cfg, "budget")            # a pandas DataFrame
    hg1700 = cfg.with_instruments("configs/imu/hg1700.yaml")
    samples = strapdown.monte_carlo(hg1700, 2000, seed=1)

The tables are the CLI's (``strapdown_budget --table NAME``): the same
columns, rows and numbers, to the last digit. Units are in the column names
(docs/csv.md). See docs/python.md for the API, and for running a Monte Carlo
on a Dask cluster or a Slurm job array.
"""

from __future__ import annotations

import json
import math
import os
import warnings
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import pandas as pd

from . import _strapdown as _core
from ._errors import ConfigError, NumericalError, OutputError, StrapdownError

__version__: str = _core.version
__all__ = [
    "Config",
    "ConfigError",
    "NumericalError",
    "OutputError",
    "StrapdownError",
    "StrapdownWarning",
    "Trajectory",
    "load",
    "loads",
    "monte_carlo",
    "monte_carlo_summary",
    "read_samples",
    "table",
    "tables",
    "write_samples",
]

PathLike = Union[str, "os.PathLike[str]"]


class StrapdownWarning(UserWarning):
    """What the CLI prints on stderr beside a table or a config (a
    near-circular orbit's dperigee and dapogee, a config's caveats)."""


def _warn(texts: Iterable[str]) -> None:
    for text in texts:
        warnings.warn(text, StrapdownWarning, stacklevel=3)


# ---------------------------------------------------------------- trajectories


class Trajectory:
    """A nominal trajectory as samples, in the trajectory CSV's units and
    conventions (docs/trajectory.md): t in s; r (m) and v (m/s) in an
    Earth-centred inertial frame; q the body-to-inertial quaternion, scalar
    first; f (m/s^2) the specific force and w (rad/s) the body rate, body
    axes. A time repeated on two consecutive samples is an event (an
    impulsive burn may change v there, not r). Without f and w they are
    derived from the samples, as for a CSV of 11 columns."""

    __slots__ = ("_file", "name")

    def __init__(self, file: "_core.TrajectoryFile", name: str):
        self._file = file
        self.name = name

    @classmethod
    def from_arrays(
        cls,
        t: Any,
        r: Any,
        v: Any,
        q: Any,
        f: Any = None,
        w: Any = None,
        name: str = "<arrays>",
    ) -> "Trajectory":
        """Samples from arrays: t (N,), r, v (N, 3), q (N, 4), and f, w (N, 3)
        both or neither. Float64 C-ordered arrays are read in place (no
        copy). Raises ConfigError naming the argument and the sample's index
        (``.argument``, ``.index``) for a wrong shape, a value that is not
        finite, time going back, or a quaternion whose norm is not 1 (to
        2e-5)."""
        def rows(x: Any, arg: str, ndim: int) -> np.ndarray:
            a = np.ascontiguousarray(x, dtype=np.float64)
            if a.ndim != ndim:
                shape = "(N,)" if ndim == 1 else "(N, k)"
                raise ConfigError(f"{name}: {arg} has {a.ndim} dimensions, expected {ndim} {shape}", name)
            return a

        arrays = [rows(t, "t", 1), rows(r, "r", 2), rows(v, "v", 2), rows(q, "q", 2)]
        extra = [None if x is None else rows(x, arg, 2) for x, arg in ((f, "f"), (w, "w"))]
        return cls(_core.trajectory_from_arrays(name, *arrays, *extra), name)

    @classmethod
    def from_file(cls, path: PathLike) -> "Trajectory":
        """A trajectory CSV (docs/trajectory.md: 17 columns, or the first 11
        without f and w)."""
        p = os.fspath(path)
        return cls(_core.read_trajectory_csv(p), p)

    @classmethod
    def from_config(cls, cfg: "Config", every: float = 0.1, step: Optional[float] = None) -> "Trajectory":
        """The nominal `cfg` flies (the targeted one when it has
        `targeting`) as samples every `every` seconds, with a repeated
        pair at each event: the trajectory table's (``--table
        trajectory``), f and w included."""
        df = table(cfg, "trajectory", every=every, step=step)
        columns = lambda *names: df[list(names)].to_numpy()  # noqa: E731
        return cls.from_arrays(df["t_s"].to_numpy(), columns("x_m", "y_m", "z_m"),
                               columns("vx_m_s", "vy_m_s", "vz_m_s"), columns("qw", "qx", "qy", "qz"),
                               columns("fx_m_s2", "fy_m_s2", "fz_m_s2"), columns("wx_rad_s", "wy_rad_s", "wz_rad_s"),
                               name=f"{cfg.path} (flown)")

    def to_arrays(self) -> Dict[str, np.ndarray]:
        """The samples as arrays: t, r, v, q, and f, w when they were given
        (a quaternion as the reader normalised it)."""
        return dict(self._file.arrays())

    @property
    def has_outputs(self) -> bool:
        """Whether f and w were given (else the config derives them)."""
        return bool(self._file.has_outputs)

    def __len__(self) -> int:
        return int(self._file.size)

    def __repr__(self) -> str:
        return f"<strapdown.Trajectory {self.name!r}: {len(self)} samples>"

    def __reduce__(self):
        a = self.to_arrays()
        return (_trajectory_from_pickle, (a, self.name))


def _trajectory_from_pickle(a: Dict[str, np.ndarray], name: str) -> Trajectory:
    return Trajectory.from_arrays(a["t"], a["r"], a["v"], a["q"], a.get("f"), a.get("w"), name=name)


# --------------------------------------------------------------------- configs


class Config:
    """A config: the nominal (the built-in vehicle, or a trajectory), the
    instrument package, the integration and the requirements, as a YAML
    config file gives them (docs/config.md). Immutable: ``with_*`` return
    new configs. Picklable (a Dask worker rebuilds it from the same text
    and files; the files it names must be at the same paths there)."""

    __slots__ = ("_core", "_recipe")

    def __init__(self, core: "_core.Config", recipe: Tuple[Any, ...]):
        self._core = core
        self._recipe = recipe

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], base_dir: PathLike = ".") -> "Config":
        """A config from a dict of the YAML schema (docs/config.md); relative
        file names resolve against base_dir. A ConfigError's file is
        '<dict>' and its line that of ``json.dumps(d, indent=1)``; its
        message names the key."""
        return loads(_dict_text(d), base_dir=base_dir, name="<dict>")

    def with_instruments(self, instruments: Union[Mapping[str, Any], PathLike]) -> "Config":
        """This config with another instrument package: a dict of the
        ``instruments`` section's schema, or the path of a YAML file holding
        it (relative to the working directory), in the config's units."""
        if isinstance(instruments, Mapping):
            text, name, base = _dict_text(instruments), "<dict>", self._core.base_dir
        else:
            path = os.path.abspath(os.fspath(instruments))
            text, name, base = json.dumps(path), os.fspath(instruments), ""
        core = _core.with_instruments(self._core, text, name, base)
        return Config(core, self._recipe + (("instruments", text, name, base),))

    def with_trajectory(
        self,
        trajectory: Trajectory,
        gravity: str = "point_mass",
        end_s: Optional[float] = None,
        max_force_error_m_s2: Optional[float] = None,
        g_sensitive_axis: str = "own",
    ) -> "Config":
        """This config flying `trajectory` instead of its nominal, in
        `gravity` (point_mass or j2), as a config's ``trajectory:`` section
        does: injection at end_s (default the last sample); f and w derived
        when the trajectory lacks them, refused when more uncertain than
        max_force_error_m_s2 (default 1e-5); g-sensitive drift loaded along
        g_sensitive_axis ('own', 'x', 'y' or 'z'). The built-in vehicle and its
        targeting go; constants, instruments, integration and requirements
        stay."""
        if not isinstance(trajectory, Trajectory):
            raise TypeError(f"with_trajectory takes a strapdown.Trajectory, not {type(trajectory).__name__}")
        step = ("trajectory", trajectory, gravity, end_s, max_force_error_m_s2, g_sensitive_axis)
        core = _core.with_trajectory(self._core, trajectory._file, trajectory.name, gravity, end_s,
                                     max_force_error_m_s2, g_sensitive_axis)
        return Config(core, self._recipe + (step,))

    def check(self, integrator: Optional[str] = None, step: Optional[float] = None) -> str:
        """What the config defines, in one line, without integrating (the
        CLI's --check)."""
        return _core.config_summary(self._core, integrator, step)

    @property
    def path(self) -> str:
        """The config's name in messages: its file, '<string>' or '<dict>'."""
        return self._core.path

    @property
    def title(self) -> str:
        return self._core.title

    @property
    def step_s(self) -> float:
        """The config's RK4 step, s (integration.step_s)."""
        return float(self._core.step_s)

    @property
    def instruments(self) -> Dict[str, Any]:
        """The instrument package as a config's ``instruments`` section
        gives it (docs/config.md): every term that is not zero, under its
        base key in its config unit (drift_deg_h, bias_g, ...), a fresh dict
        to edit and hand to with_instruments."""
        return _core.instruments(self._core)

    @property
    def warnings(self) -> List[str]:
        """The reader's caveats (also issued as StrapdownWarning at load)."""
        return list(self._core.warnings)

    def __repr__(self) -> str:
        kind = "trajectory" if self._core.is_trajectory else "vehicle"
        return f"<strapdown.Config {self.path!r} ({kind}){': ' + self.title if self.title else ''}>"

    def __reduce__(self):
        return (_replay, (self._recipe,))


def _dict_text(d: Mapping[str, Any]) -> str:
    # JSON is YAML (flow style); one key per line, so a line names a key.
    try:
        return json.dumps(d, indent=1, allow_nan=False, default=_plain)
    except (TypeError, ValueError) as e:
        raise ConfigError(f"<dict>: not a config of plain values: {e}", "<dict>") from None


def _plain(x: Any) -> Any:
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    raise TypeError(f"{type(x).__name__} is not a number, text, list or map")


def _replay(recipe: Tuple[Any, ...]) -> Config:
    (_, text, name, base), steps = recipe[0], recipe[1:]
    cfg = Config(_core.parse_config(text, name, base), recipe[:1])
    for step in steps:
        if step[0] == "instruments":
            _, text, name, base = step
            cfg = Config(_core.with_instruments(cfg._core, text, name, base), cfg._recipe + (step,))
        else:
            cfg = cfg.with_trajectory(*step[1:])
    return cfg


def load(path: PathLike) -> Config:
    """The YAML config at `path`; file names in it resolve against its
    folder, as in the CLI. Raises ConfigError with the CLI's file, line and
    column."""
    p = os.fspath(path)
    core = _core.load_config(p)
    with open(p, encoding="utf-8") as f:  # the recipe a Dask worker replays
        text = f.read()
    base = os.path.dirname(os.path.abspath(p))
    _warn(core.warnings)
    return Config(core, (("text", text, p, base),))


def loads(yaml_text: str, base_dir: PathLike = ".", name: str = "<string>") -> Config:
    """A config from YAML text; file names in it resolve against base_dir.
    `name` is the file name its errors give."""
    base = os.path.abspath(os.fspath(base_dir))
    core = _core.parse_config(yaml_text, name, base)
    _warn(core.warnings)
    return Config(core, (("text", yaml_text, name, base),))


# ---------------------------------------------------------------------- tables

_TABLES: Dict[str, Tuple[str, int, bool]] = {name: (help, options, rk4) for name, help, options, rk4 in _core.tables()}


def tables() -> List[str]:
    """The tables' names, as the CLI's --table takes them."""
    return list(_TABLES)


def _taking(option: int) -> str:
    names = [n for n, (_, o, _) in _TABLES.items() if o & option]
    return ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else names[0]


def _whole(name: str, x: Any, low: int) -> int:
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or x < low:
        raise ValueError(f"{name} needs a whole number >= {low}, not {x!r}")
    return int(x)


def _seconds(name: str, x: Any) -> float:
    try:
        s = float(x)
    except (TypeError, ValueError):
        s = math.nan
    if not (s > 0 and math.isfinite(s)):
        raise ValueError(f"{name} needs a positive number of seconds, not {x!r}")
    return s


def _args(name: str, frame, integrator, step, samples, seed, every, threads) -> "_core.TableArgs":
    """The options of `name` checked as the CLI checks its flags."""
    if name not in _TABLES:
        raise ValueError(f"unknown table {name!r} ({', '.join(_TABLES)})")
    options = _TABLES[name][1]
    for given, option, what in (
        (frame, _core.frame_option, "frame"),
        (samples, _core.samples_option, "samples"),
        (seed, _core.samples_option, "seed"),
        (threads, _core.threads_option, "threads"),
        (every, _core.every_option, "every"),
    ):
        if given is not None and not options & option:
            raise ValueError(f"{what} applies to {_taking(option)}, not to table {name!r}")
    a = _core.TableArgs()
    if frame is not None:
        if frame not in ("local", "inertial"):
            raise ValueError(f"unknown frame {frame!r} (local, inertial)")
        a.frame = frame
    if integrator is not None:
        if integrator not in ("rk4", "cvode"):
            raise ValueError(f"unknown integrator {integrator!r} (rk4, cvode)")
        if integrator == "cvode" and not _core.have_cvode:
            raise ValueError("integrator 'cvode' is not available: this build has no SUNDIALS")
        a.integrator = integrator
    if step is not None:
        a.step_s = _seconds("step", step)
    if samples is not None:
        a.samples = _whole("samples", samples, 1)
    if seed is not None:
        a.seed = _whole("seed", seed, 0)
    if every is not None:
        a.every_s = _seconds("every", every)
    if threads is not None:
        a.threads = _whole("threads", threads, 1)
    return a


def _frame(columns: Sequence[Tuple[str, Any]]) -> pd.DataFrame:
    return pd.DataFrame({name: values for name, values in columns}, copy=False)


def table(
    cfg: Config,
    name: str = "budget",
    *,
    frame: Optional[str] = None,
    integrator: Optional[str] = None,
    step: Optional[float] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    every: Optional[float] = None,
    threads: Optional[int] = None,
    progress: bool = False,
    aiding: bool = True,
) -> pd.DataFrame:
    """The table `name` of `cfg` as a DataFrame: the CLI's CSV
    (``strapdown_budget --table NAME``), the same columns, rows and numbers.

    Options, as the CLI's flags (an option a table does not take is a
    ValueError): frame ('local' or 'inertial'), integrator ('rk4' or
    'cvode'), step (RK4 step, s; default the config's), samples and seed
    (monte-carlo), every (history and trajectory, s), threads (validation
    and monte-carlo; default all cores). progress: a tqdm bar for the
    monte-carlo's samples, when tqdm is installed. aiding=False flies a
    config with `aiding` unaided (the CLI's --aiding off).

    Raises ConfigError (the CLI's exit 3), NumericalError (exit 4), or
    ValueError for an option the CLI would refuse (exit 2). Warnings the CLI
    prints go to warnings.warn as StrapdownWarning.

    The tables:
    """
    args = _args(name, frame, integrator, step, samples, seed, every, threads)
    if not isinstance(aiding, bool):
        raise ValueError(f"aiding needs True or False, not {aiding!r}")
    args.aiding = aiding
    if name == "monte-carlo" and not cfg._core.is_guided:  # a guided config's flies whole, in the library
        drawn = monte_carlo(cfg, 1000 if samples is None else args.samples, seed=1 if seed is None else args.seed,
                            step=step, threads=threads, progress=progress, frame=frame or "local", aiding=aiding)
        return _summary(cfg, drawn, args)
    columns, notes = _core.table(cfg._core, name, args)
    _warn(notes)
    return _frame(columns)


table.__doc__ = (table.__doc__ or "") + "".join(
    f"\n    {n:<13}" + help.replace("\n", "\n" + " " * 17) for n, (help, _, _) in _TABLES.items()
) + "\n"


# ----------------------------------------------------------------- monte carlo

_runs: Dict[Any, "_core.MonteCarloRun"] = {}


def _prepared(cfg: Config, step: Optional[float], seed: int, frame: str, aiding: bool) -> "_core.MonteCarloRun":
    """The run made ready (the truth flown once, the filter's gains
    computed), kept for the config's recipe: a Dask worker flies many
    shards of one run."""
    key = (id(cfg._core), step, seed, frame, aiding)  # the entry keeps the config alive: its id is not reused
    if key not in _runs:
        if len(_runs) >= 8:
            _runs.clear()
        _runs[key] = (cfg._core, _core.prepare_monte_carlo(cfg._core, step, seed, frame, aiding))
    return _runs[key][1]


def _samples_frame(run: Dict[str, Any], index: np.ndarray, names: List[str], values: List[np.ndarray]) -> pd.DataFrame:
    data: Dict[str, Any] = {"sample": index.astype(np.int64)}
    data.update(zip(names, values))
    df = pd.DataFrame(data, copy=False)
    df.attrs["run"] = dict(run)
    return df


def _progress_bar(enabled: bool, total: int):
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm  # optional
    except ImportError:
        return None
    return tqdm(total=total, unit="sample", desc="monte-carlo")


def monte_carlo(
    cfg: Config,
    samples: Optional[int] = None,
    seed: int = 1,
    sample_range: Optional[Tuple[int, int]] = None,
    step: Optional[float] = None,
    threads: Optional[int] = None,
    client: Any = None,
    progress: bool = False,
    frame: str = "local",
    shard_size: Optional[int] = None,
    aiding: bool = True,
) -> pd.DataFrame:
    """Samples of the Monte Carlo (every coefficient drawn from N(0,
    value^2), each sample a nonlinear flight, with the filter in the loop
    when the config has `aiding`; aiding=False: unaided, the CLI's
    --aiding off), as ``--samples-out`` writes
    them: one row per sample, its index in the seed's sequence in column
    'sample', the errors in their units. ``df.attrs['run']`` is the file's
    run line (version, seed, step_s, frame, fingerprint).

    samples: samples 0 to samples-1; or sample_range=(a, b): samples a to
    b-1 (a shard). A sample depends only on (seed, index): the result is the
    same bits whatever the threads, the blocks, the shards or the workers.

    client: a dask.distributed.Client. The samples are split into shards of
    shard_size (default: about four per worker thread), flown on the
    workers (threads per shard: `threads`, default 1) and concatenated in
    index order. An error on a worker is raised here.

    Without a client the samples are flown here in blocks on `threads`
    threads (default all cores), the GIL released; Ctrl-C stops between
    blocks. progress: a tqdm bar when tqdm is installed.
    """
    if (samples is None) == (sample_range is None):
        raise ValueError("monte_carlo needs samples or sample_range=(a, b): give one")
    if sample_range is not None:
        if len(sample_range) != 2:
            raise ValueError(f"sample_range must be (a, b), not {sample_range!r}")
        a, b = _whole("sample_range[0]", sample_range[0], 0), _whole("sample_range[1]", sample_range[1], 1)
        if b <= a:
            raise ValueError(f"sample_range {sample_range!r} is empty (b must be above a)")
    else:
        a, b = 0, _whole("samples", samples, 1)
    seed = _whole("seed", seed, 0)
    if step is not None:
        step = _seconds("step", step)
    if frame not in ("local", "inertial"):
        raise ValueError(f"unknown frame {frame!r} (local, inertial)")
    if threads is not None:
        threads = _whole("threads", threads, 1)
    if not isinstance(aiding, bool):
        raise ValueError(f"aiding needs True or False, not {aiding!r}")
    if client is not None:
        return _monte_carlo_dask(cfg, a, b, seed, step, threads, client, progress, frame, shard_size, aiding)

    run = _prepared(cfg, step, seed, frame, aiding)
    n_threads = threads or os.cpu_count() or 1
    block = 128 * n_threads
    bar = _progress_bar(progress, b - a)
    parts: List[Tuple[np.ndarray, List[str], List[np.ndarray]]] = []
    try:
        for first in range(a, b, block):
            count = min(block, b - first)
            parts.append(run.fly(first, count, threads or 0))
            if bar is not None:
                bar.update(count)
    finally:
        if bar is not None:
            bar.close()
    names = list(parts[0][1])
    index = np.concatenate([p[0] for p in parts])
    values = [np.concatenate([p[2][k] for p in parts]) for k in range(len(names))]
    return _samples_frame(run.run, index, names, values)


def _shard(cfg: Config, a: int, b: int, seed: int, step: Optional[float], threads: Optional[int], frame: str,
           aiding: bool):
    return monte_carlo(cfg, sample_range=(a, b), seed=seed, step=step, threads=threads or 1, frame=frame,
                       aiding=aiding)


def _monte_carlo_dask(cfg, a, b, seed, step, threads, client, progress, frame, shard_size, aiding) -> pd.DataFrame:
    from distributed import as_completed  # optional: pip install dask[distributed]

    if shard_size is None:
        workers = sum(client.nthreads().values()) or 1
        shard_size = max(1, -(-(b - a) // (4 * workers)))
    shard_size = _whole("shard_size", shard_size, 1)
    [remote] = client.scatter([cfg], broadcast=True, hash=False)  # a key of its own: another call may release its copy
    starts = list(range(a, b, shard_size))
    futures = [
        client.submit(_shard, remote, s, min(s + shard_size, b), seed, step, threads, frame, aiding, pure=False)
        for s in starts
    ]
    bar = _progress_bar(progress, b - a)
    done: Dict[str, pd.DataFrame] = {}
    try:
        for future in as_completed(futures):
            done[future.key] = future.result()  # a worker's error is raised here, with its message
            if bar is not None:
                bar.update(len(done[future.key]))
    except BaseException:
        client.cancel(futures)
        raise
    finally:
        if bar is not None:
            bar.close()
    shards = [done[f.key] for f in futures]  # index order
    runs = {json.dumps(s.attrs["run"], sort_keys=True) for s in shards}
    if len(runs) != 1:  # a worker read other files under the same names
        raise ConfigError(f"{cfg.path}: the workers' shards are of different runs: {sorted(runs)}", cfg.path)
    df = pd.concat(shards, ignore_index=True)
    df.attrs["run"] = dict(shards[0].attrs["run"])
    return df


def _summary(cfg: Config, samples_df: pd.DataFrame, args: "_core.TableArgs") -> pd.DataFrame:
    run = samples_df.attrs.get("run")
    if not run:
        raise ConfigError(
            "the samples have no run (df.attrs['run']): make them with strapdown.monte_carlo or read them with "
            "strapdown.read_samples", cfg.path)
    if "sample" not in samples_df.columns:
        raise ConfigError("the samples have no 'sample' column (the index in the seed's sequence)", cfg.path)
    index = samples_df["sample"].to_numpy()
    if index.dtype.kind not in "iu" or (index < 0).any():
        raise ConfigError("'sample' must hold whole numbers >= 0", cfg.path)
    names = [c for c in samples_df.columns if c != "sample"]
    values = [np.ascontiguousarray(samples_df[c].to_numpy(), dtype=np.float64) for c in names]
    columns = _core.monte_carlo_summary(cfg._core, "samples_df", run, np.ascontiguousarray(index, dtype=np.uint64),
                                        values, args)
    return _frame(columns)


def monte_carlo_summary(cfg: Config, samples_df: pd.DataFrame) -> pd.DataFrame:
    """The monte-carlo table of saved samples (the CLI's --samples-in): the
    samples' RMS against the linear budget. The samples (from monte_carlo
    or read_samples, in any order, possibly concatenated from shards) must
    be samples 0 to N-1 of one run of this config, each once: another
    seed, step, frame, config or version is a ConfigError, as is a missing
    or repeated index."""
    return _summary(cfg, samples_df, _core.TableArgs())


def read_samples(path: PathLike) -> pd.DataFrame:
    """A samples file of the CLI's --samples-out as monte_carlo returns it."""
    run, index, names, values = _core.read_samples(os.fspath(path))
    return _samples_frame(run, index, list(names), list(values))


def write_samples(samples_df: pd.DataFrame, path: PathLike) -> None:
    """Samples as --samples-out writes them (the CLI's --samples-in reads
    them); the file is written whole or not at all (OutputError)."""
    run = samples_df.attrs.get("run")
    if not run:
        raise ValueError("the samples have no run (df.attrs['run'])")
    names = [c for c in samples_df.columns if c != "sample"]
    text = _core.samples_csv(run, np.ascontiguousarray(samples_df["sample"].to_numpy(), dtype=np.uint64),
                             [np.ascontiguousarray(samples_df[c].to_numpy(), dtype=np.float64) for c in names])
    _core.write_text_file(os.fspath(path), text)
