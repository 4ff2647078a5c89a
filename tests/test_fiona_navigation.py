"""FIONA navigation: GPS, blackouts, the EKF and the hybrid control state (section 7)."""

import numpy as np
import pytest
from formflight.fiona import FionaConfig, FormationSpec, NavigationConfig, run_station_keeping
from formflight.fiona.studies import crossing, nees_campaign, velocity_noise_sweep


def test_filter_is_consistent_over_fifty_runs():
    r = nees_campaign(runs=50, orbits=10)
    # Average NEES of 12 states inside its two-sided 95 % chi-square bounds (600 dof).
    assert r["lower"] == pytest.approx(10.68, abs=0.01) and r["upper"] == pytest.approx(13.40, abs=0.01)
    assert r["fraction_inside"] > 0.9
    assert r["anees_mean"] == pytest.approx(12.0, abs=0.6)
    # Estimation beats the measurement: 3.5 cm RMS per axis is 6.1 cm in 3D.
    assert r["rel_pos_error_rms_m"] < NavigationConfig().rel_pos_sigma_m


@pytest.mark.parametrize("spec", [FormationSpec("ato", 1000.0), FormationSpec("pco", 100.0)])
def test_360_s_blackout_drift_below_40_cm(spec):
    t0, t1 = 3000.0, 3360.0
    worst = 0.0
    for seed in range(3):
        nav = NavigationConfig(outages=False, scheduled_outages=((t0, t1),))
        r = run_station_keeping(FionaConfig(seed=seed), spec, 1, settle_orbits=0.0, navigation=nav)
        h = r.history
        i0, i1 = np.searchsorted(h["t_s"], [t0, t1 - 5.0])
        assert h["gps_available"][i0 - 1] == 1 and not h["gps_available"][i0:i1 + 1].any()
        err = np.column_stack([h[f"est_err_rel_pos_eci_{c}_m"] for c in "xyz"])
        worst = max(worst, float(np.max(np.linalg.norm(err[i0:i1 + 1] - err[i0 - 1], axis=1))))
    assert worst < 0.40


def test_velocity_noise_sensitivity_fig15():
    sig = [0.0, 0.002, 0.003, 0.005, 0.01, 0.03]
    recs = velocity_noise_sweep(sig, orbits=6)
    gps = [r["rms_tracking_error_m"] for r in recs if r["control_state"] == "gps"]
    hyb = [r["rms_tracking_error_m"] for r in recs if r["control_state"] == "hybrid"]
    # GPS velocities in the loop: the 1 m requirement is crossed at a few mm/s
    # (paper: 2.7 mm/s); the error grows with the noise.
    x = crossing(sig, gps, 1.0)
    assert 0.002 < x < 0.006
    assert np.all(np.diff(gps) > 0)
    # Hybrid state (eq. 27): insensitive to the GPS velocity noise.
    assert max(hyb) < 0.15 and max(hyb) - min(hyb) < 0.01


@pytest.mark.parametrize("spec, limit", [(FormationSpec("ato", 1000.0), 0.25), (FormationSpec("pco", 100.0), 0.05)])
def test_hybrid_state_fifty_orbits_with_noise_and_outages(spec, limit):
    r = run_station_keeping(FionaConfig(), spec, 50, navigation=NavigationConfig())
    assert r.error is None
    assert r.summary["rms_tracking_error_m"] < 1.0  # mission requirement
    assert r.summary["rms_tracking_error_m"] < limit  # what this loop achieves
    avail = r.history["gps_available"].mean()
    assert 0.3 < avail < 0.8  # 20-50 outages an orbit of 5-360 s plus warm starts


def test_outages_switch_off_measurements_and_filter_only_propagates():
    r = run_station_keeping(FionaConfig(), FormationSpec("ato", 1000.0), 1, settle_orbits=0.0,
                            navigation=NavigationConfig(outages=False, scheduled_outages=((500.0, 800.0),)))
    h = r.history
    off = (h["t_s"] >= 500.0) & (h["t_s"] < 800.0)
    assert not h["gps_available"][off].any() and h["gps_available"][~off].all()
    # No measurement, no residual; the covariance grows through the outage.
    assert np.all(h["residual_rel_pos_eci_x_m"][off] == 0.0)
    sig = h["est_rel_pos_sigma_m"]
    i0, i1 = np.searchsorted(h["t_s"], [500.0, 795.0])
    assert sig[i1] > sig[i0]


@pytest.mark.parametrize("kw, field", [
    (dict(rel_pos_sigma_m=-0.01), "rel_pos_sigma_m"),
    (dict(control_state="magic"), "control_state"),
    (dict(outage_count_min=60), "outage_count_min"),
    (dict(scheduled_outages=((10.0, 5.0),)), "scheduled_outages"),
    (dict(r_scale=0.0), "r_scale"),
])
def test_bad_navigation_settings_name_the_field(kw, field):
    with pytest.raises(ValueError, match=field):
        NavigationConfig(**kw)


def test_reported_covariance_matches_the_actual_errors():
    # The per-axis 1-sigmas the filter reports describe its actual relative-position
    # errors: over 10 seeded orbits, the normalized errors have a unit RMS (within 25 %).
    z = []
    for seed in range(6):
        r = run_station_keeping(FionaConfig(seed=seed), FormationSpec("ato", 1000.0), 4, navigation=NavigationConfig())
        h = r.history
        k = len(h["t_s"]) // 4
        for c in "xyz":
            z.append(h[f"est_err_rel_pos_eci_{c}_m"][k:] / h[f"est_sigma_rel_pos_eci_{c}_m"][k:])
    rms = float(np.sqrt(np.mean(np.concatenate(z) ** 2)))
    assert 0.75 < rms < 1.25, rms


def test_history_holds_the_estimated_absolute_states():
    # The recorded estimates are far closer to the truth than one GPS fix (3.5 m a
    # channel, 6.1 m in 3D): the filter averages fixes through the dynamics (~0.13 m).
    r = run_station_keeping(FionaConfig(), FormationSpec("ato", 1000.0), 2, navigation=NavigationConfig())
    h = r.history
    k = len(h["t_s"]) // 2
    for who in ("chief", "deputy"):
        err = np.sqrt(sum((h[f"est_{who}_pos_eci_{c}_m"][k:] - h[f"{who}_pos_eci_{c}_m"][k:]) ** 2 for c in "xyz"))
        assert np.sqrt(np.mean(err ** 2)) < 0.5


def test_outages_tied_to_slews():
    # The slew-tied option: an outage starts with every slew larger than the threshold and
    # lasts the slew plus the warm start; a threshold no slew reaches gives no outage.
    base = NavigationConfig(outages=True, warm_start_s=30.0)
    tied = run_station_keeping(FionaConfig(), FormationSpec("pco", 100.0), 2, settle_orbits=0.0,
                               navigation=base.replace(slew_threshold_deg=20.0))
    none = run_station_keeping(FionaConfig(), FormationSpec("pco", 100.0), 2, settle_orbits=0.0,
                               navigation=base.replace(slew_threshold_deg=179.9))
    h = tied.history
    lost = 1 - h["gps_available"]
    assert 0.0 < lost.mean() < 1.0 and none.history["gps_available"].all()
    # Each outage spans at least the warm start: count the runs of lost samples (the last
    # may be cut by the end of the run).
    starts = np.flatnonzero(np.diff(np.concatenate([[0.0], lost])) > 0)
    ends = np.flatnonzero(np.diff(np.concatenate([lost, [0.0]])) < 0)
    whole = ends < len(lost) - 1
    assert whole.sum() > 10
    assert np.all((ends - starts + 1)[whole] * 5.0 >= 30.0)


def test_drag_on_both_spacecraft_keeps_the_loop_within_its_bound():
    # Identical ballistic coefficients: the differential drag is second order, the loop
    # still holds the 1000 m ATO well inside 25 cm, and dV changes by under 10 %.
    free = run_station_keeping(FionaConfig(), FormationSpec("ato", 1000.0), 5)
    drag = run_station_keeping(FionaConfig(drag_ballistic_coeff_kg_m2=80.0), FormationSpec("ato", 1000.0), 5)
    assert drag.error is None and drag.summary["rms_tracking_error_m"] < 0.25
    assert drag.summary["dv_m_s"] == pytest.approx(free.summary["dv_m_s"], rel=0.10)
