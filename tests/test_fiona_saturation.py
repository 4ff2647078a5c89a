"""Saturation of the station-keeping loop and the hand-off of large errors to planned
corrections (docs/models/saturation_station_keeping.md)."""

import math

import numpy as np
import pytest
from formflight import _core
from formflight.fiona import FionaConfig, FormationSpec, run_station_keeping
from formflight.fiona.handoff import fly_supervised_formation
from formflight.fiona.lqr import hcw_a_matrix, hcw_b_matrix
from formflight.fiona.region_of_attraction import (
    correction_ratio,
    fly_offset,
    reference_start,
    station_keeping_cost_per_s,
    study_scenario,
)
from formflight.maneuvers import transfer_problem
from formflight.maneuvers.multi_arc import solve_segment_impulses
from formflight.scenario import Formation
from scipy.optimize import brentq

ATO = Formation(kind="ato", separation_m=1000.0)
PCO = Formation(kind="pco", separation_m=100.0)
IN_PLANE = [0, 1, 3, 4]
OUT_OF_PLANE = [2, 5]


def _max_real(m, idx):
    return max(np.linalg.eigvals(m[np.ix_(idx, idx)]).real)


def test_saturated_gain_destabilizes_only_the_in_plane_loop():
    # A command flown at the PWM authority along its own direction is the LQR with its gain
    # scaled by c = authority / |K e|. The in-plane HCW loop A - c B K loses stability
    # below c* ~ 0.22; the out-of-plane oscillator stays damped for every c > 0.
    cfg = FionaConfig()
    n = cfg.mean_motion_rad_s
    a, b, k = hcw_a_matrix(n), hcw_b_matrix(), cfg.gain()
    c_star = brentq(lambda c: _max_real(a - c * b @ k, IN_PLANE), 0.05, 1.0)
    assert 0.20 < c_star < 0.24
    for c in (1.0, 0.5, 0.1, 0.01, 1e-3):
        assert _max_real(a - c * b @ k, OUT_OF_PLANE) < 0
    assert _max_real(a - 0.1 * b @ k, IN_PLANE) > 0.4 * n


def test_lqr_alone_diverges_from_300_m_along_track_and_the_handoff_converges():
    # The case: 300 m along-track off the 1000 m ATO. Its command is 20.9x the PWM
    # authority (c = 0.048 < c*): left to the LQR the error grows by orders of magnitude.
    cfg = FionaConfig()
    f = FormationSpec("ato", 1000.0)
    x0 = reference_start(study_scenario(ATO)) + np.array([0.0, -300.0, 0, 0, 0, 0])
    free = run_station_keeping(cfg, f, 4, settle_orbits=0, initial_rel_hill=x0)
    assert free.history["tracking_error_m"][-1] > 1e4
    held = run_station_keeping(cfg, f, 4, settle_orbits=0, initial_rel_hill=x0,
                               handoff=dict(handoff_ratio=2.0))
    assert held.error is None
    h = held.summary["handoffs"]
    assert len(h) == 1 and h[0]["t_s"] == 0.0
    # Ratio at the hand-off: |K e| / (U_max T_w / T) from the gain itself.
    authority = cfg.thrust_n / cfg.wet_mass_kg * cfg.thrust_window_s / cfg.pwm_period_s
    assert h[0]["saturation_ratio"] == pytest.approx(np.linalg.norm(cfg.gain() @ np.array([0, 300.0, 0, 0, 0, 0]))
                                                     / authority, rel=0.02)
    last = held.history["t_s"] > held.history["t_s"][-1] - cfg.period_s
    assert held.history["tracking_error_m"][last].max() < 1.0


def test_multi_arc_program_equals_the_closed_form_phasing_cost():
    # A pure along-track shift dy over k whole orbits: two tangential impulses of
    # n dy / (6 pi k) each (HCW secular drift -3 dv_y per unit time) are optimal.
    cfg = FionaConfig()
    f = FormationSpec("ato", 1000.0)
    c0 = cfg.chief_state0()
    from formflight.frames import eci_from_rel_hill

    dy = 300.0
    for k in (1, 2):
        d0 = eci_from_rel_hill(c0, reference_start(study_scenario(ATO)) + np.array([0, -dy, 0, 0, 0, 0]))
        p = transfer_problem(cfg, c0, d0, f, math.ceil(k * cfg.period_s))
        # The HCW closed form for the window actually used (a whole second past k orbits).
        p.target_rel_hill = p.rel0 + np.array([0, dy, 0, 0, 0, 0])
        _, imp, cost = solve_segment_impulses(p, 20.0)
        closed = p.n_rad_s * dy / (3 * math.pi * k)
        # Never below the optimum; above it only by the impulses sitting at segment
        # midpoints, 10 s inside the window, and the window's 1.3 s past whole orbits
        # (measured 1.2 %; 0.6 % with 5 s segments).
        assert 1.0 <= cost / closed < 1.02
        assert np.abs(imp[:, 1]).sum() > 0.96 * cost  # tangential, as the closed form


@pytest.fixture(scope="module")
def sk_cost():
    return {kind: station_keeping_cost_per_s(study_scenario(f), 4) for kind, f in (("ato", ATO), ("pco", PCO))}


@pytest.mark.parametrize("kind, offset", [
    ("ato", [500.0, 2000.0, 500.0, 0.5 / math.sqrt(3), 0.5 / math.sqrt(3), 0.5 / math.sqrt(3)]),
    ("ato", [-500.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
    ("ato", [0.0, 0.0, 0.0, 0.0, 0.5, 0.0]),
    ("pco", [0.0, -2000.0, 500.0, 0.0, 0.0, 0.0]),
    ("pco", [0.0, 0.0, 0.0, -0.5, 0.0, 0.0]),
])
def test_region_of_attraction_subset(kind, offset, sk_cost):
    # Corners and axes of the region-of-attraction grid (docs/figures/
    # fiona_region_of_attraction.png): converged to < 1 m within 3 orbits, and the
    # correction's dV within 1.5x the HCW two-impulse optimum over the same window.
    r = fly_offset(study_scenario(ATO if kind == "ato" else PCO), offset, 4)
    assert r["handoffs"] >= 1
    assert r["converged_orbits"] < 3.0
    assert r["final_max_error_m"] < 1.0
    ratio = correction_ratio(r, sk_cost[kind])
    assert 0.8 < ratio <= 1.5


def test_bad_handoff_settings_are_rejected():
    cfg = FionaConfig()
    c0 = cfg.chief_state0()
    sim = _core.FormationSimulation(cfg.core_dict(), c0, c0.copy())
    with pytest.raises(ValueError, match="handoff_ratio"):
        fly_supervised_formation(sim, cfg, FormationSpec(), cfg.period_s, 0.0, handoff_ratio=0.0)
    phase = dict(kind="station_keeping", formation="ato", separation_m=1000.0, phase_rad=0.0, reference="circular",
                 duration_s=100.0, start_on_reference=True, settle_s=0.0, handoff_saturation_ratio=-1.0)
    out = _core.run_formation(cfg.core_dict(), c0, c0.copy(), [phase])
    assert "handoff_saturation_ratio" in out["error"] and "-1" in out["error"]
