"""The one configuration path: scenario model -> core config (keys as in the file) -> run;
the cross-key rules live in the core and name the file's key; typed errors."""

from __future__ import annotations

import json
import math

import formflight as ff
import numpy as np
import pytest
from formflight import _core
from formflight.cli.main import app
from formflight.runners.fiona_runner import lqr_gain_of
from formflight.scenario import Gnc, RelativeState, StationKeepingScenario
from formflight.scenario.station_keeping import Deputy, Handoff
from pydantic import BaseModel
from toml_writer import to_toml
from typer.testing import CliRunner


def _short_sk(**update):
    return ff.load("sk_pco100").model_copy(update={"orbits": 2, **update})


def test_regression_pin_station_keeping_through_the_core_config():
    # Pinned from the run before the settings went through the core config (the then
    # FionaConfig path): 2 orbits of sk_pco100, seed 3; same bits since.
    r = ff.run(_short_sk(), seed=3)
    assert r.summary["dv_m_s"] == 0.005978909154860233
    assert r.summary["firings"] == len(r.firings["t_start_s"])


def test_regression_pin_hand_off_through_the_core_config():
    # Regression pin: 700 m along-track off the 1000 m ATO, 4 orbits, seed 0; one hand-off
    # at the start. First pinned from the run before the hand-off's simulation was built
    # from the core config (the then FionaConfig path gave the same bits:
    # 0.08260493421197057); re-pinned when firings began to wait for their slew and the
    # correction to be planned from the deputy's thrust axis (fiona/handoff.py).
    sc = ff.load("sk_ato1000").model_copy(update={
        "orbits": 4, "deputy": Deputy(initial=RelativeState(rel_pos_hill_y_m=700.0))})
    r = ff.run(sc, seed=0)
    assert r.summary["handoffs"] == 1 and r.details["handoffs"][0]["t_s"] == 0.0
    assert r.summary["dv_m_s"] == 0.08169962814542744


def test_a_gcrf_chief_reaches_the_simulation_as_given():
    # The state a source resolves to is the simulation's start, bit for bit (no round
    # trip through elements): the first history row is the file's state.
    x = [7.0e6, 0.0, 0.0, 0.0, -1.05e3, 7.47e3]  # ~620 km, i ~ 98 deg
    keys = ("pos_gcrf_x_m", "pos_gcrf_y_m", "pos_gcrf_z_m", "vel_gcrf_x_m_s", "vel_gcrf_y_m_s", "vel_gcrf_z_m_s")
    sc = StationKeepingScenario(orbits=2, chief={"gcrf": dict(zip(keys, x))}, handoff=Handoff(enabled=False))
    assert sc.to_core()["chief"]["gcrf"]["epoch_utc"].startswith("2010-01-01T00:00:00")
    h = ff.run(sc).history
    cols = [f"chief_{q}_eci_{a}_{u}" for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"]
    assert [float(h[c][0]) for c in cols] == x


def test_hand_off_rule_lives_in_the_core():
    with pytest.raises(ValueError, match=r"handoff\.max_transfer_orbits.*>= transfer_orbits \(2\)"):
        StationKeepingScenario(handoff=Handoff(transfer_orbits=2.0, max_transfer_orbits=1.5))


def test_the_pwm_rule_lives_once_and_names_the_file_key():
    # The scenario model asks the core: the same rule, the same key, from both entry points.
    with pytest.raises(ValueError, match=r"gnc\.pwm_period_s.*whole multiple of gnc\.gnc_period_s \(5 s\)"):
        StationKeepingScenario(gnc=Gnc(pwm_period_s=67.0))
    cfg = StationKeepingScenario().to_core()
    cfg["gnc"]["pwm_period_s"] = 67.0
    with pytest.raises(ff.InputError) as info:
        _core.run_station_keeping_config(json.dumps(cfg), 0, 0, [0.0] * 18)
    assert info.value.field == "gnc.pwm_period_s"
    assert float(info.value.value) == 67.0
    assert "whole multiple" in info.value.allowed


def test_model_copy_checks_the_update_like_a_file():
    sc = StationKeepingScenario()
    with pytest.raises(ValueError, match=r"gnc\.pwm_period_s"):
        sc.model_copy(update={"gnc": Gnc(pwm_period_s=70.0, gnc_period_s=5.0).model_copy(update={"gnc_period_s": 3.0})})
    with pytest.raises(ValueError, match="altitude_m"):
        sc.model_copy(update={"chief": sc.chief.model_copy(update={"altitude_m": 50e3})})


def test_core_config_refuses_unknown_and_missing_keys():
    cfg = StationKeepingScenario().to_core()
    cfg["gnc"]["pwm_period"] = 65.0
    with pytest.raises(ff.InputError, match="unknown field `pwm_period`"):
        _core.run_station_keeping_config(json.dumps(cfg), 0, 0, [0.0] * 18)
    cfg = StationKeepingScenario().to_core()
    del cfg["thruster"]["isp_s"]
    with pytest.raises(ff.InputError, match="missing field `isp_s`"):
        _core.run_station_keeping_config(json.dumps(cfg), 0, 0, [0.0] * 18)


def test_lqr_gain_is_the_riccati_gain_at_the_chief_mean_motion():
    # Closed form: for the HCW out-of-plane channel (z'' = -n^2 z + u) with Q = diag(n^2, 1),
    # R = 0.01/n^2 the Riccati solution gives K = [p12/r, p22/r] with p12 = r(-n^2 + sqrt(n^4 + q1/r)).
    sc = StationKeepingScenario()
    n = sc.chief.mean_motion_rad_s()
    k = np.array(lqr_gain_of(sc)).reshape(3, 6)
    r = 0.01 / n**2
    p12 = r * (-n * n + math.sqrt(n**4 + n * n / r))
    p22 = math.sqrt(r * (1.0 + 2.0 * p12))
    assert k[2, 2] == pytest.approx(p12 / r, rel=1e-9)
    assert k[2, 5] == pytest.approx(p22 / r, rel=1e-9)
    assert math.isclose(n, math.sqrt(3.986004415e14 / (6378136.3 + 650e3) ** 3), rel_tol=1e-15)


def test_run_in_memory_gives_the_cli_summary(tmp_path):
    sc = ff.load("canx45")
    phases = [p.model_copy(update={"orbits": 2}) if p.kind == "formation" else p for p in sc.phases[:4]]
    sc = sc.model_copy(update={"phases": phases})
    path = tmp_path / "short.toml"
    path.write_text(to_toml(sc.model_dump()))
    res = CliRunner().invoke(app, ["run", str(path), "--out", str(tmp_path / "out"), "--seed", "4"])
    assert res.exit_code == 0, res.stdout + res.stderr
    cli = json.loads((tmp_path / "out" / "summary.json").read_text())
    mem = ff.run(ff.load(path), seed=4).summary
    # Timings (wall and CPU) differ run to run; every figure else must agree.
    for timing in [k for k in cli if k.endswith(("_time_s", "_cpu_s"))]:
        cli.pop(timing), mem.pop(timing)
    assert json.loads(json.dumps(mem)) == cli


def test_a_stopped_run_raises_simulation_stopped_with_its_records():
    # A deputy thrown down at 1.5 km/s from 650 km crosses the floor 30 km below the
    # surface in about ten minutes (its 5 mN cannot stop it); the records up to then come back.
    # validate refuses this start (its perigee is below the surface), so the copy skips the
    # checks to reach the run-time stop they guard against; without the hand-off, which
    # would otherwise report that no correction can stop the fall.
    sc = _short_sk(handoff=Handoff(enabled=False))
    sc = BaseModel.model_copy(sc, update={"deputy": BaseModel.model_copy(sc.deputy, update={
        "initial": RelativeState(rel_vel_hill_x_m_s=-1500.0)})})
    with pytest.raises(ff.SimulationStopped) as info:
        ff.run(sc)
    e = info.value
    assert isinstance(e, FloatingPointError)
    assert e.reason == "deputy below the surface"
    # Kepler (point mass) from the deputy's first recorded state: the time to fall to the
    # radius 30 km under the equatorial radius, from r = a (1 - e cos E) and Kepler's equation.
    h0 = e.partial["history"]
    r0 = np.array([h0[f"deputy_pos_eci_{c}_m"][0] for c in "xyz"])
    v0 = np.array([h0[f"deputy_vel_eci_{c}_m_s"][0] for c in "xyz"])
    mu = 3.986004415e14
    a = 1.0 / (2.0 / np.linalg.norm(r0) - v0 @ v0 / mu)
    ecc_vec = ((v0 @ v0 - mu / np.linalg.norm(r0)) * r0 - (r0 @ v0) * v0) / mu
    ecc = np.linalg.norm(ecc_vec)

    def mean_anomaly(r, falling):
        big_e = math.acos((1 - r / a) / ecc)
        big_e = -big_e if falling else big_e
        return big_e - ecc * math.sin(big_e)

    m0 = mean_anomaly(np.linalg.norm(r0), falling=True)
    m1 = mean_anomaly(6378136.3 - 30e3, falling=True)
    t_fall = (m1 - m0) / math.sqrt(mu / a**3)
    assert e.t_s == pytest.approx(t_fall, abs=2 * sc.dynamics.step_s)
    t = e.partial["history"]["t_s"]
    assert t[-1] <= e.t_s and len(t) >= int(e.t_s // sc.gnc.gnc_period_s)
