"""Results directories: unit- and frame-suffixed Parquet columns, summary.json,
manifest.json with the scenario as run, atomic writes, and the physics in them checked
against closed forms."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pyarrow.parquet as pq
import pytest
from formflight.cli.main import app
from formflight.io.results import read_ephemerides, read_json, write_json
from formflight.runners import get_runner, register, registered_kinds, run_scenario
from formflight.scenario import load_scenario, validate_scenario
from typer.testing import CliRunner

UNIT = re.compile(r"^(t_s|epoch_utc|epoch_tai_s|[a-z0-9_]+_(pos|vel)_(eci|hill)_[xyz]_(m|m_s)|[a-z0-9_]+_(range|radius)_m)$")

TWO_BODY = {
    "kind": "propagation", "name": "two-body", "orbits": 2, "integrator": "rk4", "output_step_s": 10.0,
    "chief": {"altitude_m": 650e3, "e": 0.01, "inc_deg": 98.0},
    "dynamics": {"gravity_degree": 1, "step_s": 1.0},
    "deputies": [{"name": "twin"}, {"name": "ato", "rel_pos_hill_y_m": -1000.0}],
}


@pytest.fixture(scope="module")
def two_body_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    model = validate_scenario(TWO_BODY)
    summary = run_scenario(model, out, seed=42)
    return out, model, summary


def test_columns_carry_units_and_frames(two_body_run):
    out, _, _ = two_body_run
    for name in ("ephemeris.parquet", "relative.parquet"):
        cols = pq.read_schema(out / name).names
        assert cols[0] == "t_s"
        bad = [c for c in cols if not UNIT.match(c)]
        assert not bad, bad


def test_manifest_records_the_run(two_body_run):
    from formflight import __version__

    out, model, summary = two_body_run
    man = read_json(out / "manifest.json")
    assert man["formflight_version"] == __version__
    assert man["seed"] == 42
    assert man["wall_time_s"] > 0
    assert validate_scenario(man["scenario"]) == model
    assert {"ephemeris.parquet", "relative.parquet", "summary.json"} <= set(man["files"])
    assert read_json(out / "summary.json")["seed"] == 42
    assert not [p for p in out.iterdir() if p.name.startswith(".")]  # no temporary files left


def test_two_body_physics_in_the_files(two_body_run):
    # Point-mass gravity: specific energy and angular momentum are conserved (RK4 at 1 s
    # keeps them to ~1e-10 relative); the period is 2 pi sqrt(a^3/mu), so after two orbits
    # the chief is back at its start to well under a metre; a deputy started on the chief
    # stays on it exactly.
    out, model, summary = two_body_run
    mu = 3.986004415e14
    t, st = read_ephemerides(out)
    c = st["chief"]
    r = np.linalg.norm(c[:, :3], axis=1)
    energy = 0.5 * np.sum(c[:, 3:] ** 2, axis=1) - mu / r
    h = np.linalg.norm(np.cross(c[:, :3], c[:, 3:]), axis=1)
    assert np.max(np.abs(energy / energy[0] - 1)) < 1e-9
    assert np.max(np.abs(h / h[0] - 1)) < 1e-9
    a = model.chief.semi_major_axis_m()
    assert math.isclose(t[-1], 2 * 2 * math.pi * math.sqrt(a**3 / mu), rel_tol=1e-12)
    assert np.linalg.norm(c[-1, :3] - c[0, :3]) < 0.5
    assert np.array_equal(st["twin"], c)
    # The second deputy against Kepler's equation (a second method): advance its mean
    # anomaly by n t from its initial elements and compare the final position.
    from formflight import Gravity
    from formflight.elements import (
        elements_to_state,
        mean_from_true,
        state_to_elements,
        true_from_mean,
    )

    g = Gravity.point_mass()
    el = state_to_elements(st["ato"][0], gravity=g)
    n = math.sqrt(mu / el.a_m**3)
    m1 = (mean_from_true(el.nu, el.e) + n * t[-1]) % (2 * math.pi)
    kepler = elements_to_state(el.a_m, el.e, el.inc, el.raan, el.argp, true_from_mean(m1, el.e), gravity=g)
    assert np.linalg.norm(st["ato"][-1, :3] - kepler[:3]) < 1e-3
    assert summary["deputies"]["ato"]["min_range_m"] > 0


def test_cli_run_writes_results(tmp_path):
    res = CliRunner().invoke(app, ["run", "propagation_demo", "--out", str(tmp_path / "demo"), "--seed", "3"])
    assert res.exit_code == 0, res.stdout + res.stderr
    man = read_json(tmp_path / "demo" / "manifest.json")
    assert man["seed"] == 3 and man["scenario"]["name"] == "propagation_demo"
    t, st = read_ephemerides(tmp_path / "demo")
    assert set(st) == {"chief", "ato", "pco"}
    # The PCO deputy starts on a closed HCW ellipse: after 5 orbits under J2..J6 it stays
    # within a few metres of its 50 m x 100 m ellipse.
    rel = pq.read_table(tmp_path / "demo" / "relative.parquet").to_pydict()
    rng = np.asarray(rel["pco_rel_range_m"])
    assert 40 < rng.min() and rng.max() < 120


def test_cli_run_reports_a_kind_without_runner_cleanly(tmp_path, monkeypatch):
    import formflight.runners as runners

    monkeypatch.delitem(runners._REGISTRY, "station_keeping", raising=False)
    monkeypatch.delitem(runners._BUILTIN_MODULES, "station_keeping", raising=False)
    f = tmp_path / "c.toml"
    f.write_text('schema_version = 1\nkind = "station_keeping"\n')
    res = CliRunner().invoke(app, ["run", str(f), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "no runner registered" in res.stderr and "Traceback" not in res.stderr
    assert "station_keeping" not in registered_kinds()


def test_register_a_runner(tmp_path):
    # A runner plugged in by kind gets the checked model and writes through the same writer.
    seen = {}

    def fake(model, out_dir, seed):
        seen["args"] = (model.kind, out_dir, seed)
        return {"value_m": 1.5}

    old = get_runner("propagation")
    try:
        register("propagation", fake)
        s = run_scenario(validate_scenario({"kind": "propagation"}), tmp_path, seed=9)
        assert seen["args"] == ("propagation", tmp_path, 9)
        assert read_json(tmp_path / "summary.json")["value_m"] == 1.5 == s["value_m"]
    finally:
        register("propagation", old.fn, envelope_file=old.envelope_file, envelope_column=old.envelope_column,
                 cli_table=old.cli_table)


def test_json_writer_never_writes_nan(tmp_path):
    p = write_json(tmp_path / "x.json", {"a": float("nan"), "b": np.float64(2.0), "c": [np.int64(3)]})
    assert json.loads(p.read_text()) == {"a": None, "b": 2.0, "c": [3]}


def test_bad_seed_is_rejected(tmp_path):
    with pytest.raises(ValueError, match="seed"):
        run_scenario(load_scenario("propagation_demo"), tmp_path, seed=-1)


def test_chunked_rk4_history_equals_one_long_propagation():
    # The runner propagates RK4 in chunks; the force model is autonomous and every chunk is
    # a whole number of steps, so the samples equal one uninterrupted propagation exactly.
    from formflight import Gravity, propagate
    from formflight.runners.propagation_runner import _trajectory

    sc = validate_scenario({"kind": "propagation", "orbits": 2, "output_step_s": 10.0})
    g = Gravity.egm2008(6)
    x0 = np.array([7028e3, 0.0, 0.0, 0.0, 7530.0, 100.0])
    duration = 11727.386525626696
    t, states = _trajectory(x0, duration, sc, g, None)
    full = propagate(x0, duration, step=1.0, gravity=g)
    idx = np.arange(0, len(full.t), 10)
    idx = np.append(idx, len(full.t) - 1) if idx[-1] != len(full.t) - 1 else idx
    assert np.array_equal(states, full.states[idx])
    assert np.array_equal(t, full.t[idx])
