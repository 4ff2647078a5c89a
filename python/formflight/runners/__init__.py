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
    return bool(_FIGURES.get())


@contextlib.contextmanager
def campaign_run():
    """Inside: runners write their tables only (no figures, no reports)."""
    token = _FIGURES.set(False)
    try:
        yield
    finally:
        _FIGURES.reset(token)


def report_progress(done: float, total: float, label: str = "") -> None:
    cb = _PROGRESS.get()
    if cb is not None:
        cb(done, total, label)


@contextlib.contextmanager
def progress_reporter(callback: Callable[[float, float, str], None]):
    token = _PROGRESS.set(callback)
    try:
        yield
    finally:
        _PROGRESS.reset(token)


def register(kind: str, fn: RunnerFn | None = None, *, envelope_file: str | None = None,
             envelope_column: str | Callable[[Any], str] | None = None, cli_table: bool = True,
             printer: Callable[[dict], None] | None = None, compute: ComputeFn | None = None,
             write: WriteFn | None = None) -> None:
    """Register the runner of `kind`. envelope_file/envelope_column: the time history a
    Monte Carlo campaign keeps per run for its envelope plot (e.g. the tracking error);
    a column of a Parquet file the runner writes, beside a `t_s` column; envelope_column
    may be a function of the scenario returning the column name. cli_table=False: the runner
    prints its own table, so `formflight run` does not print the flattened summary.
    A kind that runs in memory gives `compute` and `write` instead of `fn`."""
    if fn is None and compute is not None and write is not None:
        def fn(scenario, out_dir, seed, _compute=compute, _write=write):
            result = _compute(scenario, seed)
            _write(scenario, result, Path(out_dir))
            return result.summary
    if not callable(fn):
        raise ValueError(f"fn = {fn!r}: must be callable as fn(scenario, out_dir, seed)")
    _REGISTRY[kind] = Runner(kind, fn, envelope_file, envelope_column, cli_table, printer, compute, write)


def get_runner(kind: str) -> Runner:
    if kind not in _REGISTRY and kind in _BUILTIN_MODULES:
        importlib.import_module(_BUILTIN_MODULES[kind])
    if kind not in _REGISTRY:
        have = sorted(set(_REGISTRY) | set(_BUILTIN_MODULES))
        raise ValueError(f"kind = {kind!r}: no runner registered for this kind yet; runnable kinds: {', '.join(have)}")
    return _REGISTRY[kind]


def registered_kinds() -> list[str]:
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
    """Run `scenario` (a scenario model, e.g. `formflight.load("canx45")`, a dict of a file's
    keys or a file path) in memory: the summary `formflight run` writes to summary.json, and
    the records, without writing files. A kind without an in-memory runner runs into a
    temporary folder whose summary is kept."""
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
    """Run `scenario` into `out_dir`: histories, summary.json, then manifest.json (last)."""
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
