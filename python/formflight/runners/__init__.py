"""Runner registry: one function per scenario kind turns a checked scenario into results.

A runner is `fn(scenario, out_dir, seed) -> dict`: it writes its time histories into
`out_dir` (Parquet, unit- and frame-suffixed columns; ECI ephemerides through
`formflight.io.results.write_ephemerides` so `export-oem` finds them) and returns the summary
(JSON-able; None for a figure that does not apply, since NaN or infinity in a summary marks
a campaign run as failed). `run_scenario` times it and writes `summary.json` and
`manifest.json`.

Owners register their kind either by calling `register(kind, fn)` or, for the kinds shipped
with formflight, by naming the module in `_BUILTIN_MODULES` (imported on first use, where the
module calls `register`)."""

from __future__ import annotations

import contextlib
import contextvars
import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

RunnerFn = Callable[[Any, Path, int], dict]


@dataclass
class Result:
    """What one run computed, in memory: the summary (as `summary.json` has it), the time
    history and firing log (column name -> array, unit-suffixed), and the kind's own
    result object in `details` (e.g. a mission's plans)."""

    kind: str
    summary: dict
    history: dict = field(default_factory=dict)
    firings: dict = field(default_factory=dict)
    details: Any = None


ComputeFn = Callable[[Any, int], Result]
WriteFn = Callable[[Any, Result, Path], None]


@dataclass(frozen=True)
class Runner:
    """A registered runner (`register`): the kind, the function that runs a scenario into a
    directory, the time history a campaign keeps as its envelope, how `formflight run`
    prints the summary, and, for kinds that run in memory, `compute` and `write`."""

    kind: str
    fn: RunnerFn
    envelope_file: str | None = None
    envelope_column: str | Callable[[Any], str] | None = None
    cli_table: bool = True
    printer: Callable[[dict], None] | None = None
    # Kinds that run in memory: compute(scenario, seed) -> Result, write(scenario, result, out_dir).
    compute: ComputeFn | None = None
    write: WriteFn | None = None

    def envelope_column_for(self, scenario: Any) -> str | None:
        """The envelope column of a scenario of this kind.

        Parameters
        ----------
        scenario : scenario model
            A scenario of this kind.

        Returns
        -------
        str or None
            `envelope_column`, or what it returns for `scenario` when it is a function;
            None without an envelope.

        Examples
        --------
        >>> get_runner("station_keeping").envelope_column_for(None)
        'tracking_error_m'
        """
        c = self.envelope_column
        return c(scenario) if callable(c) else c


_REGISTRY: dict[str, Runner] = {}
_BUILTIN_MODULES: dict[str, str] = {
    "propagation": "formflight.runners.propagation_runner",
    "station_keeping": "formflight.runners.fiona_runner",
    "mission": "formflight.runners.fiona_runner",
    "cluster": "formflight.runners.cluster_runner",
}

# Progress of the run in hand, for a command-line progress bar: runners call
# `report_progress`; only a caller that installed a reporter (the CLI) sees it, so
# Monte Carlo workers stay quiet.
_PROGRESS: contextvars.ContextVar = contextvars.ContextVar("formflight_progress", default=None)


# Figures and reports are for a person looking at one run; a campaign run keeps only its
# figures of merit and envelope, so runners skip them there.
_FIGURES: contextvars.ContextVar = contextvars.ContextVar("formflight_figures", default=True)


def figures_wanted() -> bool:
    """Whether the run in hand should write figures and reports.

    Returns
    -------
    bool
        False inside `campaign_run` (a Monte Carlo run keeps its tables only), else True.

    Examples
    --------
    >>> figures_wanted()
    True
    >>> with campaign_run():
    ...     figures_wanted()
    False
    """
    return bool(_FIGURES.get())


@contextlib.contextmanager
def campaign_run():
    """A context in which runners write their tables only (no figures, no reports).

    Yields
    ------
    None
        The context; `figures_wanted` is False inside it (this thread's context).

    Examples
    --------
    >>> with campaign_run():
    ...     figures_wanted()
    False
    """
    token = _FIGURES.set(False)
    try:
        yield
    finally:
        _FIGURES.reset(token)


def report_progress(done: float, total: float, label: str = "") -> None:
    """Tell the caller's progress reporter, if any (`progress_reporter`), how far the run is.

    Parameters
    ----------
    done, total : float
        Work done and the whole, in the runner's own units (phases, orbits, ...).
    label : str
        What is being done now.

    Examples
    --------
    >>> with progress_reporter(lambda d, t, s: print(d, t, s)):
    ...     report_progress(1, 4, "phase 1")
    1 4 phase 1
    """
    cb = _PROGRESS.get()
    if cb is not None:
        cb(done, total, label)


@contextlib.contextmanager
def progress_reporter(callback: Callable[[float, float, str], None]):
    """A context in which `report_progress` calls `callback` (the CLI's progress bar).

    Parameters
    ----------
    callback : callable
        ``callback(done, total, label)``.

    Yields
    ------
    None
        The context.

    Examples
    --------
    >>> seen = []
    >>> with progress_reporter(lambda d, t, s: seen.append((d, t))):
    ...     report_progress(2, 3)
    >>> seen
    [(2, 3)]
    """
    token = _PROGRESS.set(callback)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


def register(kind: str, fn: RunnerFn | None = None, *, envelope_file: str | None = None,
             envelope_column: str | Callable[[Any], str] | None = None, cli_table: bool = True,
             printer: Callable[[dict], None] | None = None, compute: ComputeFn | None = None,
             write: WriteFn | None = None) -> None:
    """Register the runner of `kind` (replacing any runner it had).

    Parameters
    ----------
    kind : str
        The scenario kind (its ``kind`` key).
    fn : callable, optional
        ``fn(scenario, out_dir, seed) -> dict``: runs into `out_dir` and returns the
        summary. A kind that runs in memory gives `compute` and `write` instead; `fn` is
        then made of them.
    envelope_file : str, optional
        The Parquet file (written by the runner, with a ``t_s`` column [s]) whose column a
        Monte Carlo campaign keeps per run for its envelope plot.
    envelope_column : str or callable, optional
        That column (e.g. the tracking error [m]), or a function of the scenario returning
        its name.
    cli_table : bool
        False: the runner prints its own table, so `formflight run` does not print the
        flattened summary.
    printer : callable, optional
        ``printer(summary)``: prints the summary in `formflight run`.
    compute : callable, optional
        ``compute(scenario, seed) -> Result``: runs in memory.
    write : callable, optional
        ``write(scenario, result, out_dir)``: writes a computed result's files.

    Raises
    ------
    ValueError
        Neither a callable `fn` nor both `compute` and `write`.

    Examples
    --------
    >>> register("echo", lambda scenario, out_dir, seed: {"seed": seed})
    >>> "echo" in registered_kinds()
    True
    >>> _ = _REGISTRY.pop("echo")
    """
    if fn is None and compute is not None and write is not None:
        def fn(scenario, out_dir, seed, _compute=compute, _write=write):
            result = _compute(scenario, seed)
            _write(scenario, result, Path(out_dir))
            return result.summary
    if not callable(fn):
        raise ValueError(f"fn = {fn!r}: must be callable as fn(scenario, out_dir, seed)")
    _REGISTRY[kind] = Runner(kind, fn, envelope_file, envelope_column, cli_table, printer, compute, write)


def get_runner(kind: str) -> Runner:
    """The runner of a kind, importing the built-in kind's module on first use.

    Parameters
    ----------
    kind : str
        The scenario kind.

    Returns
    -------
    Runner
        Its registered runner.

    Raises
    ------
    ValueError
        No runner registered for `kind` (the message lists the runnable kinds).

    Examples
    --------
    >>> get_runner("propagation").kind
    'propagation'
    """
    if kind not in _REGISTRY and kind in _BUILTIN_MODULES:
        importlib.import_module(_BUILTIN_MODULES[kind])
    if kind not in _REGISTRY:
        have = sorted(set(_REGISTRY) | set(_BUILTIN_MODULES))
        raise ValueError(f"kind = {kind!r}: no runner registered for this kind yet; runnable kinds: {', '.join(have)}")
    return _REGISTRY[kind]


def registered_kinds() -> list[str]:
    """Every runnable kind: the registered ones and the built-in ones not yet imported.

    Returns
    -------
    list of str
        Sorted.

    Examples
    --------
    >>> {"cluster", "mission", "propagation", "station_keeping"} <= set(registered_kinds())
    True
    """
    return sorted(set(_REGISTRY) | set(_BUILTIN_MODULES))


def _check_seed(seed: Any) -> None:
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0 or seed >= 2**64:
        from formflight.errors import InputError

        raise InputError(f"seed = {seed!r}: must be a whole number from 0 to 2**64 - 1", "seed", seed,
                         "a whole number from 0 to 2**64 - 1")


def _complete(summary: dict, scenario: Any, seed: int, wall: float) -> dict:
    summary = dict(summary)
    summary.setdefault("scenario", scenario.name or scenario.kind)
    summary.setdefault("seed", seed)
    summary.setdefault("wall_time_s", wall)
    return summary


def _as_model(scenario: Any) -> Any:
    """A scenario model from a model, a dict of the file's keys or a file path / built-in name,
    else an InputError naming the argument."""
    if isinstance(scenario, dict):
        from formflight.scenario import validate_scenario

        return validate_scenario(scenario)
    if isinstance(scenario, (str, Path)):
        from formflight.scenario import load_scenario

        return load_scenario(scenario)
    if not isinstance(getattr(scenario, "kind", None), str):
        from formflight.errors import InputError

        allowed = "a scenario model (formflight.load), a dict of a scenario file's keys, or a file path"
        raise InputError(f"scenario = {type(scenario).__name__}: allowed: {allowed}", "scenario",
                         type(scenario).__name__, allowed)
    return scenario


def run(scenario: Any, seed: int = 0) -> Result:
    """Run a scenario in memory: the summary `formflight run` writes to summary.json, and
    the records, without writing files. A kind without an in-memory runner runs into a
    temporary folder (no figures) whose summary is kept, with empty records.

    Parameters
    ----------
    scenario : scenario model, dict, str or pathlib.Path
        A scenario model (e.g. ``formflight.load("canx45")``), a dict of a scenario file's
        keys, or a file path or built-in name.
    seed : int
        Seed of the random streams, 0 to 2**64 - 1.

    Returns
    -------
    Result
        The summary (with ``scenario``, ``seed`` and ``wall_time_s`` [s] added where the
        runner did not set them), the history and firing tables (column name to array,
        unit-suffixed) and the kind's own result in `details`.

    Raises
    ------
    InputError
        A bad seed, or an argument that is not a scenario; the scenario's checks raise
        their own errors.
    SimulationStopped
        A run that could not go on (`.partial` holds the records so far).

    Examples
    --------
    >>> import formflight as ff
    >>> r = run(ff.load("sk_pco100"), seed=1)  # doctest: +SKIP
    >>> r.summary["dv_per_orbit_m_s"]  # doctest: +SKIP
    """
    import tempfile

    _check_seed(seed)
    scenario = _as_model(scenario)
    runner = get_runner(scenario.kind)
    t0 = time.perf_counter()
    if runner.compute is not None:
        result = runner.compute(scenario, seed)
        result.summary = _complete(result.summary, scenario, seed, time.perf_counter() - t0)
        return result
    with tempfile.TemporaryDirectory() as tmp, campaign_run():
        summary = runner.fn(scenario, Path(tmp), seed)
    return Result(scenario.kind, _complete(summary, scenario, seed, time.perf_counter() - t0))


def run_scenario(scenario: Any, out_dir: str | Path, seed: int = 0) -> dict:
    """Run a scenario into a directory: its histories and figures, summary.json, then
    manifest.json (last: a directory with a manifest is complete; a stale one is removed
    first). Absolute epochs in the Parquet files come from the scenario's ``epoch`` and
    ``time_scale``.

    Parameters
    ----------
    scenario : scenario model
        A checked scenario (`formflight.load`).
    out_dir : str or pathlib.Path
        The directory, created if missing.
    seed : int
        Seed of the random streams, 0 to 2**64 - 1.

    Returns
    -------
    dict
        The summary as written to summary.json.

    Raises
    ------
    InputError
        A bad seed.
    ValueError
        No runner for the scenario's kind.
    SimulationStopped
        A run that could not go on.

    Examples
    --------
    >>> import formflight as ff
    >>> summary = run_scenario(ff.load("sk_pco100"), "out/sk_pco100", seed=0)  # doctest: +SKIP
    """
    from formflight.io.results import write_json, write_manifest

    _check_seed(seed)
    runner = get_runner(scenario.kind)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stale = out / "manifest.json"
    if stale.exists():
        stale.unlink()  # the directory is complete again only when this run finishes
    from formflight.io.schema import result_epoch

    t0 = time.perf_counter()
    with result_epoch(getattr(scenario, "epoch", None), getattr(scenario, "time_scale", "UTC")):
        summary = runner.fn(scenario, out, seed)
    wall = time.perf_counter() - t0
    summary = _complete(summary, scenario, seed, wall)
    write_json(out / "summary.json", summary)
    extra: dict[str, Any] = {"kind": scenario.kind}
    if getattr(scenario, "chief", None) is not None:
        # The orbit the run started from, whatever gave it (elements, TLE, state, file).
        from formflight import Gravity
        from formflight.runners.chief_start import chief_start

        extra["chief_start"] = chief_start(scenario, Gravity.egm2008(scenario.dynamics.gravity_degree)).manifest()
    write_manifest(out, scenario=scenario.model_dump(mode="json"), seed=seed, wall_time_s=wall, extra=extra)
    return summary
