"""Orbital dynamics and integrators: conservation laws, the J2 node drift, RK4 against DOP853,
drag against the closed-form decay rate, and batch against single propagation."""

import math

import formflight as ff
import numpy as np
from formflight.elements import elements_to_state, state_to_elements

G6 = ff.Gravity.egm2008(6)
MU, RE = G6.mu, G6.radius


def period(a_m, mu=MU):
    return 2 * math.pi * math.sqrt(a_m**3 / mu)


def leo(gravity=G6, alt_m=650e3, e=0.001, inc_deg=98.0):
    a = gravity.radius + alt_m
    return a, elements_to_state(a, e, math.radians(inc_deg), 0.3, 0.5, 0.1, gravity=gravity)


def test_two_body_energy_and_angular_momentum_conserved_over_10_orbits_with_dop853():
    # Conservation laws of the Kepler problem: specific energy and angular momentum are
    # constants of the motion; the adaptive integrator must keep both to 1e-10 relative.
    g = ff.Gravity.point_mass()
    a = RE + 2000e3
    x0 = elements_to_state(a, 0.1, math.radians(63.4), 1.0, 2.0, 0.5, gravity=g)
    res = ff.propagate(x0, 10 * period(a), integrator="dop853", step=60.0, gravity=g)
    r, v = res.states[:, :3], res.states[:, 3:]
    energy = 0.5 * np.sum(v * v, axis=1) - g.mu / np.linalg.norm(r, axis=1)
    h = np.cross(r, v)
    de = np.max(np.abs(energy / energy[0] - 1))
    dh = np.max(np.linalg.norm(h - h[0], axis=1)) / np.linalg.norm(h[0])
    assert de < 1e-10, de
    assert dh < 1e-10, dh


def test_j2_secular_raan_drift_matches_first_order_theory():
    # Secular node rate under J2: dRAAN/dt = -(3/2) n J2 (Re/p)^2 cos i (e.g. Vallado,
    # Fundamentals of Astrodynamics, eq. 9-41). Fit the mean slope over whole orbits so the
    # twice-per-orbit short-period terms average out.
    g = ff.Gravity(MU, RE, (G6.zonal[0],))
    a0, x0 = leo(g)
    days = 10
    res = ff.propagate(x0, days * 86400.0, step=10.0, gravity=g)
    t, states = res.t[::6], res.states[::6]  # every 60 s
    els = np.array([state_to_elements(s, gravity=g) for s in states])
    a_mean, e_mean, i_mean = els[:, 0].mean(), els[:, 1].mean(), els[:, 2].mean()
    n_orbits = math.floor(t[-1] / period(a_mean))
    keep = t <= n_orbits * period(a_mean)
    slope = np.polyfit(t[keep], np.unwrap(els[keep, 3]), 1)[0]
    n = math.sqrt(MU / a_mean**3)
    p = a_mean * (1 - e_mean**2)
    analytic = -1.5 * n * g.zonal[0] * (RE / p) ** 2 * math.cos(i_mean)
    assert analytic > 0  # retrograde orbit: the node moves east
    assert abs(slope / analytic - 1) < 0.01, (slope, analytic)


def test_rk4_1s_matches_tight_dop853_within_1mm_after_10_orbits():
    a, x0 = leo()
    duration = 10 * period(a)
    rk = ff.propagate(x0, duration, integrator="rk4", step=1.0)
    ref = ff.propagate(x0, duration, integrator="dop853", rtol=1e-13, atol=1e-9, step=duration)
    ref_loose = ff.propagate(x0, duration, integrator="dop853", rtol=1e-12, atol=1e-9, step=duration)
    # The reference itself has converged far below the 1 mm being tested.
    assert np.linalg.norm(ref.states[-1, :3] - ref_loose.states[-1, :3]) < 2e-4
    assert rk.t[-1] == duration and len(rk.t) == math.ceil(duration) + 1
    err = np.linalg.norm(rk.states[-1, :3] - ref.states[-1, :3])
    assert err < 1e-3, err
    # 4th order: doubling the step multiplies the error by about 2^4 (at 1 s the error is
    # partly round-off, so the order is checked between 2 s and 4 s).
    e2, e4 = (np.linalg.norm(ff.propagate(x0, duration, step=h).states[-1, :3] - ref.states[-1, :3])
              for h in (2.0, 4.0))
    assert 14 < e4 / e2 < 19, e4 / e2


def test_drag_decay_rate_matches_closed_form_for_circular_equatorial_orbit():
    # Constant density (huge scale height), prograde circular equatorial orbit: the drag is
    # along-track with v_rel = v - w_E r, so da/dt = -(rho/B) sqrt(mu a) (v_rel / v)^2.
    g = ff.Gravity.point_mass()
    rho, b = 1e-11, 50.0
    drag = ff.Drag(b, (rho, 0.0, 1e15))
    a0 = RE + 400e3
    x0 = elements_to_state(a0, 0.0, 0.0, 0.0, 0.0, 0.0, gravity=g)
    duration = period(a0)
    res = ff.propagate(x0, duration, integrator="dop853", step=duration / 4, gravity=g, drag=drag)
    a_end = state_to_elements(res.states[-1], gravity=g).a_m
    w_e = 7.292115e-5
    v = math.sqrt(MU / a0)
    rate = -(rho / b) * math.sqrt(MU * a0) * ((v - w_e * a0) / v) ** 2
    measured = (a_end - a0) / duration
    assert abs(measured / rate - 1) < 1e-3, (measured, rate)


def test_batch_final_states_equal_single_propagations_on_any_thread_count():
    rng = np.random.default_rng(7)
    states = []
    for _ in range(16):
        a = RE + rng.uniform(400e3, 1200e3)
        states.append(elements_to_state(a, rng.uniform(0, 0.02), rng.uniform(0, math.pi),
                                        *rng.uniform(0, 2 * math.pi, 3)))
    states = np.array(states)
    duration = 1234.5  # not a multiple of the step: the last step is shorter
    one = ff.propagate_batch(states, duration, step=2.0, threads=1)
    two = ff.propagate_batch(states, duration, step=2.0, threads=2)
    single = np.array([ff.propagate(s, duration, step=2.0).states[-1] for s in states])
    assert one.shape == (16, 6)
    np.testing.assert_array_equal(one, two)
    np.testing.assert_array_equal(one, single)


def test_batch_in_vector_lanes_matches_single_propagations_over_one_orbit():
    # 21 spacecraft: two full sets of lanes and a partly filled one; one orbit of J2..J6.
    rng = np.random.default_rng(11)
    states = np.array([elements_to_state(RE + rng.uniform(450e3, 900e3), rng.uniform(0, 0.01),
                                         rng.uniform(0.2, 3.0), *rng.uniform(0, 2 * math.pi, 3))
                       for _ in range(21)])
    duration = round(period(RE + 650e3))
    batch = ff.propagate_batch(states, duration, step=1.0, threads=1)
    single = np.array([ff.propagate(s, duration, step=1.0).states[-1] for s in states])
    assert np.max(np.linalg.norm(batch[:, :3] - single[:, :3], axis=1)) <= 1e-9
    np.testing.assert_array_equal(batch, single)
