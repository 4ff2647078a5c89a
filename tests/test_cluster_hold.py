"""Held formations (`guidance.mode = "hold"`, docs/models/natural_formations.md): the Kimmich
triangle kept 20 orbits under the J2..J6 truth as a natural formation, the rigid triangle's
cost against the gravity gradient's closed form, the designed starts, the passive-safety
(e/i-separation) check and the rules of the [formation] table."""

from __future__ import annotations

import math

import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.gravity import Gravity
from formflight.scenario import ScenarioError, load_scenario, loads_scenario
from formflight.scenario.loader import builtin_text


def _hold(name: str):
    return load_scenario(name)


def _with_shape(sc, shape: str):
    """The circular scenario with another natural shape, its chasers on that design."""
    sc = sc.model_copy(update={"formation": sc.formation.model_copy(update={"shape": shape})})
    st = sc.formation_design()["states"]
    keys = ("pos_x_m", "pos_y_m", "pos_z_m", "vel_x_m_s", "vel_y_m_s", "vel_z_m_s")
    sats = [s.model_copy(update=dict(zip(keys, map(float, st[i])))) for i, s in enumerate(sc.satellites)]
    return sc.model_copy(update={"satellites": sats})


@pytest.mark.parametrize("shape", ["circular", "ei_separated"])
def test_natural_triangle_is_kept_20_orbits_under_j2_to_j6(shape):
    # The bound: <= 1 m/s per chaser per orbit, never inside the keep-out radius,
    # sensing noise on (GPS 5 m, relative 1 m) and the onboard J2 model against the truth's J2..J6.
    sc = _with_shape(_hold("cluster_hold_circular"), shape)
    assert sc.dynamics.gravity_degree == 6 and sc.formation.onboard_gravity_degree == 2
    res = run_cluster(sc, 1)
    assert res.error is None
    per = res.dv_per_orbit_m_s()
    assert per.shape[0] == 20
    assert per[:, 1:].max() <= 1.0, per.max(axis=0)
    assert res.min_distance_m > sc.keep_out_m
    # Every correction passed the 3-sigma collision-risk check (the others stay ~1 km off).
    assert sc.formation.safety_n_sigma == 3.0 and np.all(res.safety_vetoes == 0)
    # The designed sides (closed forms): the circle's stay d, the e/i ellipses' breathe
    # between d and sqrt(5) d; the station keeping holds them within 2 %.
    d = res.pairwise_distances()[:, [0, 0, 1], [1, 2, 2]]
    assert d.min() > 0.98 * sc.spacing_m
    assert d.max() < (1.02 if shape == "circular" else 1.02 * math.sqrt(5)) * sc.spacing_m


def test_rigid_triangle_pays_the_gravity_gradient():
    # Holding a radial offset x against the linear gravity gradient takes 3 n^2 x of thrust
    # (Clohessy-Wiltshire): 3 n^2 x T per orbit, x = 500 m, T = the lead's period.
    sc = _hold("cluster_hold_rigid")
    res = run_cluster(sc, 1)
    assert res.error is None and res.min_distance_m > sc.keep_out_m
    per = res.dv_per_orbit_m_s()
    r = np.linalg.norm(res.states[0, 0, :3])
    n = math.sqrt(Gravity.point_mass().mu / r**3)
    closed = 3.0 * n**2 * 500.0 * res.orbit_period_s()
    np.testing.assert_allclose(per[:, 1:].mean(axis=0), closed, rtol=0.05)
    # Against the natural triangle of the same sides: two orders of magnitude.
    nat = run_cluster(_hold("cluster_hold_circular"), 1).dv_per_orbit_m_s()[:, 1:].mean()
    assert per[:, 1:].mean() > 50.0 * nat


def test_the_files_start_on_their_designs():
    # The chasers' listed starts are the design's (written from formation_design()).
    for name in ("cluster_hold_circular", "cluster_hold_rigid"):
        sc = _hold(name)
        np.testing.assert_allclose(sc.initial_states_eci(), sc.formation_design()["states"], rtol=0, atol=1e-6)
    # The lead on the circular equatorial orbit of the J2 field: v^2 = mu/r (1 + 3/2 J2 (R/r)^2).
    g = Gravity.egm2008(2)
    lead = _hold("cluster_hold_circular").initial_states_eci()[0]
    r = np.linalg.norm(lead[:3])
    v2 = g.mu / r * (1.0 + 1.5 * g.zonal[0] * (g.radius / r) ** 2)
    assert abs(np.linalg.norm(lead[3:]) / math.sqrt(v2) - 1.0) < 1e-12


def test_passive_safety_check_separates_the_shapes():
    # e/i separation (closed forms): the circle's radial and cross-track offsets vanish
    # together (0: not passively safe); the e/i ellipses keep d (less the cross-track's
    # J2 phase gain over the period, < 1 %).
    base = _hold("cluster_hold_circular")
    circ = base.formation_design()["ei_separation_m"]
    ei = _with_shape(base, "ei_separated").formation_design()["ei_separation_m"]
    off = ~np.eye(3, dtype=bool)
    assert circ[off].max() < 0.02 * base.spacing_m
    assert ei[off].min() > 0.99 * base.spacing_m and ei[off].max() <= base.spacing_m * (1 + 1e-4)


HOLD = builtin_text("cluster_hold_circular")


@pytest.mark.parametrize("old,new,path", [
    ('mode = "hold"', 'mode = "field"', "formation"),
    ("[formation]\n", "[unused]\n", "guidance.mode"),
    ("dims = 3", "dims = 2", "formation.shape"),
    ("control_period_s = 600.0", "control_period_s = 615.0", "formation.control_period_s"),
    ("correction_time_s = 1200.0", "correction_time_s = 2400.0", "formation.correction_time_s"),
    ("deadband_m = 10.0", "deadband_m = 0.0", "formation.deadband_m"),
    ('shape = "circular"', 'shape = "rigid"', "satellites.1.slot_hill_x_m"),
    ("safety_n_sigma = 3.0", "safety_n_sigma = -1.0", "formation.safety_n_sigma"),
])
def test_bad_formation_keys_name_the_field(old, new, path):
    text = HOLD.replace(old, new)
    if path == "guidance.mode":
        text = text.split("[unused]")[0]
    if path == "formation.shape":
        text = "\n".join(ln.split("=")[0] + "= 0.0" if ln.startswith(("pos_z_m", "vel_z_m_s")) else ln
                         for ln in text.splitlines())
    with pytest.raises(ScenarioError) as exc:
        loads_scenario(text)
    assert any(p.path == path for p in exc.value.problems), str(exc.value)
