"""Property tests over generated scenario tables: validation never crashes or hangs, every
problem it reports names a key path of the input, and a short propagation of any accepted
config gives finite states."""

from __future__ import annotations

import math
import typing

import numpy as np
from formflight.runners import run_scenario
from formflight.scenario import (
    ClusterScenario,
    MissionScenario,
    PropagationScenario,
    ScenarioError,
    StationKeepingScenario,
    get_path,
    validate_scenario,
)
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pydantic import BaseModel

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64),
    st.floats(min_value=-1e7, max_value=1e7),
    st.integers(min_value=-10**6, max_value=10**8),
    st.sampled_from([0, 0.0, 1, 5.0, 65.0, 650e3, 0.001, 98.0, -1.0, 1.0, 200.0]),
)
junk = st.one_of(numbers, st.booleans(), st.text(max_size=4), st.sampled_from(["ato", "pco", "rk4", "hybrid", "lead"]))


def _field_model(annotation):
    for arg in (typing.get_args(annotation) or (annotation,)):
        if isinstance(arg, type) and issubclass(arg, BaseModel):
            return arg
        inner = _field_model(arg) if typing.get_args(arg) else None
        if inner is not None:
            return inner
    return None


def plausible(field):
    """Values of the field's own type near its default (most accepted), else junk."""
    ann = field.annotation
    args = [a for a in (typing.get_args(ann) or (ann,)) if a is not type(None)]
    if typing.get_origin(ann) is typing.Literal:
        return st.sampled_from(typing.get_args(ann))
    base = args[0] if args else ann
    if typing.get_origin(base) is typing.Annotated:
        base = typing.get_args(base)[0]
    default = field.default if isinstance(field.default, (int, float)) and not isinstance(field.default, bool) else 1.0
    if base is bool:
        return st.booleans()
    if base is int:
        return st.integers(min_value=0, max_value=max(2, 2 * int(default)))
    if base is float:
        return st.floats(min_value=0.0, max_value=2.0).map(lambda x: x * (default if default else 1.0))
    if base is str:
        return st.just(field.default) if isinstance(field.default, str) else st.text(max_size=5)
    return junk


def table(model: type[BaseModel], depth: int = 0):
    """Random subset of `model`'s keys with random (often wrong) values, plus sometimes an
    unknown key."""
    entries = {}
    for name, f in model.model_fields.items():
        if name == "kind":
            continue
        sub = _field_model(f.annotation)
        is_list = typing.get_origin(f.annotation) is list
        if sub is not None and depth < 2:
            value = st.lists(table(sub, depth + 1), max_size=2) if is_list else table(sub, depth + 1)
        elif name == "schema_version":
            value = st.one_of(st.just(1), st.just(1), st.just(1), junk)
        else:
            value = st.one_of(plausible(f), plausible(f), plausible(f), junk)
        entries[name] = st.one_of(st.none(), value)
    extra = st.dictionaries(st.sampled_from(["bogus_m", "altitude_km", "gain"]), numbers, max_size=1)

    @st.composite
    def build(draw):
        out = {k: v for k, v in ((k, draw(s)) for k, s in entries.items()) if v is not None}
        out.update(draw(extra))
        if "kind" in model.model_fields and model.model_fields["kind"].default is not None:
            out["kind"] = model.model_fields["kind"].default
        return out

    return build()


any_scenario = st.one_of(table(PropagationScenario), table(StationKeepingScenario), table(MissionScenario),
                         table(ClusterScenario))


def _prefix_exists(data, path: str) -> bool:
    # The reported path (or its parent, for a missing key) must lead into the input.
    parts = path.split(".")
    for n in range(len(parts), 0, -1):
        try:
            get_path(data, ".".join(parts[:n]))
            return True
        except KeyError:
            continue
    return path in ("", "kind") or parts[0] in data or len(parts) == 1


@settings(max_examples=150, deadline=2000, suppress_health_check=[HealthCheck.too_slow])
@given(any_scenario)
def test_validate_never_crashes_and_names_paths(data):
    try:
        model = validate_scenario(data)
    except ScenarioError as exc:
        assert exc.problems
        for p in exc.problems:
            assert ": allowed: " in p.line()
            assert _prefix_exists(data, p.path), (p.line(), data)
        return
    dumped = model.model_dump()
    # An accepted scenario holds no NaN or infinity anywhere.
    stack = [dumped]
    while stack:
        cur = stack.pop()
        if isinstance(cur, dict):
            stack.extend(cur.values())
        elif isinstance(cur, list):
            stack.extend(cur)
        elif isinstance(cur, float):
            assert math.isfinite(cur)


short_propagation = st.fixed_dictionaries({
    "kind": st.just("propagation"),
    "orbits": st.just(1),
    "integrator": st.sampled_from(["rk4", "dop853"]),
    "output_step_s": st.sampled_from([60.0, 120.0]),
    "chief": st.fixed_dictionaries({
        "altitude_m": st.floats(min_value=0.0, max_value=2.2e6),
        "e": st.floats(min_value=0.0, max_value=0.1),
        "inc_deg": st.floats(min_value=0.0, max_value=180.0),
        "nu_deg": st.floats(min_value=-360.0, max_value=360.0),
    }),
    "dynamics": st.fixed_dictionaries({
        "gravity_degree": st.integers(min_value=1, max_value=6),
        "step_s": st.sampled_from([10.0, 20.0, 30.0, 60.0]),
        "drag": st.booleans(),
    }),
    "deputies": st.lists(st.fixed_dictionaries({
        "name": st.sampled_from(["d1", "d2"]),
        "rel_pos_hill_x_m": st.floats(min_value=-5e3, max_value=5e3),
        "rel_vel_hill_y_m_s": st.floats(min_value=-5.0, max_value=5.0),
    }), max_size=1),
})


@settings(max_examples=25, deadline=10000, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(short_propagation)
def test_accepted_propagations_run_finite(tmp_path_factory, data):
    try:
        model = validate_scenario(data)
    except ScenarioError:
        return
    out = tmp_path_factory.mktemp("prop")
    summary = run_scenario(model, out, seed=1)
    from formflight.io.results import read_ephemerides

    t, states = read_ephemerides(out)
    assert np.all(np.diff(t) > 0)
    for st_ in states.values():
        assert np.all(np.isfinite(st_))
    # Every orbit accepted keeps its perigee above the surface during one revolution.
    assert summary["chief"]["min_radius_m"] > 6378136.3


@settings(max_examples=60, deadline=5000, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(any_scenario)
def test_validate_command_on_generated_files(tmp_path_factory, data):
    # The same tables written as TOML files: `formflight validate` exits 0, or 2 with one
    # `path: value V: allowed: ...` line per problem, and never shows a traceback.
    import re

    from formflight.cli.main import app
    from toml_writer import to_toml
    from typer.testing import CliRunner

    path = tmp_path_factory.mktemp("gen") / "s.toml"
    path.write_text(to_toml(data), encoding="utf-8")
    res = CliRunner().invoke(app, ["validate", str(path)])
    assert res.exit_code in (0, 2), (res.exit_code, res.stdout, res.stderr)
    assert "Traceback" not in res.stdout + res.stderr
    if res.exit_code == 2:
        lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
        assert lines
        assert all(re.match(r"^\S+: value .*: allowed: .+", ln) for ln in lines), lines
