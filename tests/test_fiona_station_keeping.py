"""FIONA station keeping with perfect navigation (Eyer et al. 2010, sections 4-6)."""

import math

import formflight as ff
import numpy as np
import pytest
from formflight.fiona import FionaConfig, FormationSpec, run_station_keeping
from formflight.fiona.studies import (
    instability_period_s,
    pwm_period_sweep,
    reference_selection_sweep,
    sampled_loop_stability_limit_s,
)
from formflight.frames import hill_from_eci
from formflight.scenario import Formation, StationKeepingScenario
from formflight.scenario.station_keeping import Handoff

G0 = 9.80665


def _scenario(kind: str, separation_m: float, orbits: int) -> StationKeepingScenario:
    # The LQR alone (no hand-off), the paper's settings.
    return StationKeepingScenario(formation=Formation(kind=kind, separation_m=separation_m), orbits=orbits,
                                  handoff=Handoff(enabled=False))


@pytest.fixture(scope="module")
def fifty_orbit_runs():
    return {k: ff.run(_scenario(kind, d, 50)) for k, kind, d in (("ato1000", "ato", 1000.0), ("pco100", "pco", 100.0))}


def test_fifty_orbits_track_within_25_cm(fifty_orbit_runs):
    # Issue 4: RMS 3D tracking error after the first orbit below 0.25 m for both.
    for key, r in fifty_orbit_runs.items():
        assert r.summary["rms_tracking_error_m"] < 0.25, key
    # Regression pins of the validated figures (docs/validation.md).
    assert fifty_orbit_runs["ato1000"].summary["rms_tracking_error_m"] == pytest.approx(0.109, abs=0.01)
    assert fifty_orbit_runs["pco100"].summary["rms_tracking_error_m"] == pytest.approx(0.0121, abs=0.002)


def test_dv_is_the_rocket_equation_of_the_propellant(fifty_orbit_runs):
    sc = StationKeepingScenario()
    for r in fifty_orbit_runs.values():
        m0 = sc.deputy.wet_mass_kg
        m1 = r.history["mass_kg"][-1]
        dv_rocket = sc.thruster.isp_s * G0 * math.log(m0 / m1)
        assert r.history["dv_m_s"][-1] == pytest.approx(dv_rocket, rel=1e-3)
        # Impulse bookkeeping: on-time times thrust over mass, to the thrust errors' size.
        on = r.firings["on_time_s"].sum()
        assert r.summary["dv_m_s"] == pytest.approx(on * sc.thruster.thrust_n / m0, rel=0.02)


def test_pwm_instability_matches_sampled_loop_and_paper():
    limit = sampled_loop_stability_limit_s()
    assert limit == pytest.approx(155.0, abs=1.5)  # paper: "above 155 s ... unstable"
    recs = pwm_period_sweep([65, 150, 155, 160], orbits=6, prediction=(True,))
    t_unstable = instability_period_s(recs)
    assert 155.0 <= t_unstable <= 160.0
    assert limit <= t_unstable + 1e-9


def test_prediction_penalty_grows_with_pwm_period():
    recs = pwm_period_sweep([40, 65, 100, 130], orbits=6)
    on = {r["pwm_period_s"]: r for r in recs if r["prediction"]}
    off = {r["pwm_period_s"]: r for r in recs if not r["prediction"]}
    pen_err = [off[t]["rms_tracking_error_m"] - on[t]["rms_tracking_error_m"] for t in sorted(on)]
    pen_dv = [off[t]["dv_per_orbit_m_s"] - on[t]["dv_per_orbit_m_s"] for t in sorted(on)]
    assert all(p > 0 for p in pen_err) and all(p > 0 for p in pen_dv)
    assert np.all(np.diff(pen_err) > 0) and np.all(np.diff(pen_dv) > 0)


def test_reference_selection_against_eccentricity():
    pco = reference_selection_sweep([0.001, 0.01, 0.04], formation=Formation(kind="pco", separation_m=100.0), orbits=4)
    ato = reference_selection_sweep([0.001, 0.02, 0.05], formation=Formation(kind="ato", separation_m=1000.0), orbits=4)

    def by(recs):
        out = {}
        for r in recs:
            out.setdefault(r["e"], {})[r["reference"]] = r["rms_tracking_error_m"]
        return out

    # PCO: circular references win for e < 0.05, as the paper finds (Fig. 8).
    for e, v in by(pco).items():
        assert v["circular"] < v["elliptical"], e
    # ATO: elliptical wins once the orbit is eccentric (Fig. 9); near e = 0 the J2 noise
    # on the osculating true anomaly makes the circular reference better.
    a = by(ato)
    assert a[0.001]["circular"] < a[0.001]["elliptical"]
    assert a[0.02]["elliptical"] < a[0.02]["circular"]
    assert a[0.05]["elliptical"] < a[0.05]["circular"]


def test_attitude_targets_follow_the_formation_geometry(fifty_orbit_runs):
    # Figs. 11-12: unit target vectors; an ATO thrusts in the orbit plane, a PCO also
    # out of it.
    sc = StationKeepingScenario()
    n_orbit = int(sc.chief.period_s() / sc.gnc.gnc_period_s)
    out_of_plane = {}
    for key, r in fifty_orbit_runs.items():
        h = r.history
        tgt = np.column_stack([h[f"target_eci_{c}"] for c in "xyz"])[n_orbit:2 * n_orbit]
        np.testing.assert_allclose(np.linalg.norm(tgt, axis=1), 1.0, atol=1e-12)
        chief = np.column_stack([h[n] for n in ("chief_pos_eci_x_m", "chief_pos_eci_y_m", "chief_pos_eci_z_m",
                                                "chief_vel_eci_x_m_s", "chief_vel_eci_y_m_s", "chief_vel_eci_z_m_s")])
        hz = np.array([hill_from_eci(c)[2] for c in chief[n_orbit:2 * n_orbit]])
        out_of_plane[key] = np.abs(np.sum(tgt * hz, axis=1))
    assert np.median(out_of_plane["ato1000"]) < 0.05
    assert np.median(out_of_plane["pco100"]) > 0.2


def test_same_seed_same_result_other_seed_differs():
    sc = _scenario("pco", 50.0, 2)
    a, b, c = ff.run(sc, seed=7), ff.run(sc, seed=7), ff.run(sc, seed=8)
    assert np.array_equal(a.history["deputy_pos_eci_x_m"], b.history["deputy_pos_eci_x_m"])
    assert not np.array_equal(a.history["deputy_pos_eci_x_m"], c.history["deputy_pos_eci_x_m"])


@pytest.mark.parametrize("kw, field", [
    (dict(e=1.2), "e"),
    (dict(wet_mass_kg=-1.0), "wet_mass_kg"),
    (dict(thrust_n=0.0), "thrust_n"),
    (dict(pwm_period_s=float("nan")), "pwm_period_s"),
    (dict(thrust_window_s=100.0), "thrust_window_s"),
    (dict(gravity_degree=9), "gravity_degree"),
])
def test_bad_settings_name_the_field(kw, field):
    with pytest.raises(ValueError, match=field):
        FionaConfig(**kw)


def test_pwm_period_off_the_gnc_grid_is_rejected():
    with pytest.raises(ValueError, match="pwm_period_s"):
        FionaConfig(pwm_period_s=67.0)
    with pytest.raises(ValueError, match="orbits"):
        run_station_keeping(FionaConfig(), FormationSpec("ato", 1000.0), 2.5)
