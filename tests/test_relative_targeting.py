"""Two-impulse targeting (HCW, Kimmich's deltaV in 3D) and the eq. 28 two-thrust solve,
in the linear model and in the nonlinear J2..J6 propagation."""

import formflight as ff
import numpy as np
import pytest
from formflight import frames
from formflight import relative as rel
from formflight.elements import elements_to_state
from scipy.integrate import solve_ivp

N_LEO = 1.0716e-3


def _apply(x0, dv1, dv2, n, tf):
    x = np.array(x0, dtype=float)
    x[3:] += dv1
    xf = rel.hcw_propagate(x, n, tf)
    xf[3:] += dv2
    return xf


def test_two_impulse_reaches_moving_targets_in_the_linear_model():
    rng = np.random.default_rng(11)
    x0 = rng.normal(size=(40, 6)) * [500, 500, 200, 0.3, 0.3, 0.1]
    xt = rng.normal(size=(40, 6)) * [500, 500, 200, 0.3, 0.3, 0.1]
    tf = rng.uniform(60.0, 2.8e3, size=40)  # all below half an orbit (2932 s)
    dv1, dv2 = rel.hcw_two_impulse(x0, xt, N_LEO, tf)
    assert dv1.shape == dv2.shape == (40, 3)
    for k in range(40):
        xf = _apply(x0[k], dv1[k], dv2[k], N_LEO, tf[k])
        assert np.abs(xf[:3] - xt[k, :3]).max() < 1e-9
        assert np.abs(xf[3:] - xt[k, 3:]).max() < 1e-12


def test_planar_case_matches_kimmich_deltav():
    # Kimmich (2009) deltaV for a target at the origin: dv1 = -(PHIrv^-1 PHIrr) dr0 - dv0.
    n, tf = N_LEO, 900.0
    a = n * tf
    prr = np.array([[4 - 3 * np.cos(a), 0], [6 * (np.sin(a) - a), 1]])
    prv = np.array([[np.sin(a), 2 - 2 * np.cos(a)], [2 * np.cos(a) - 2, 4 * np.sin(a) - 3 * a]]) / n
    dr0, dv0 = np.array([300.0, -1200.0]), np.array([0.4, -0.1])
    want = -np.linalg.solve(prv, prr @ dr0) - dv0
    dv1, _ = rel.hcw_two_impulse([*dr0, 0, *dv0, 0], np.zeros(6), n, tf)
    np.testing.assert_allclose(dv1[:2], want, rtol=1e-13)
    assert dv1[2] == 0.0


def test_singular_transfer_times_raise():
    period = 2 * np.pi / N_LEO
    x0 = [10.0, 20.0, 30.0, 0, 0, 0]
    with pytest.raises(ValueError, match="tf_s"):
        rel.hcw_two_impulse(x0, [0, 100.0, 0, 0, 0, 0], N_LEO, period)
    with pytest.raises(ValueError, match="tf_s"):
        rel.hcw_two_impulse(x0, [0, 100.0, 5.0, 0, 0, 0], N_LEO, period / 2)
    with pytest.raises(ValueError, match="tf_s"):
        rel.hcw_two_impulse(x0, np.zeros(6), N_LEO, 0.0)
    # Half an orbit is fine when the coast already meets the target's z (z_f = -z0).
    dv1, dv2 = rel.hcw_two_impulse(x0, [0, 100.0, -30.0, 0, 0, 0], N_LEO, period / 2)
    assert np.all(np.isfinite(dv1)) and dv1[2] == 0.0


def _half_orbit_miss(size_m, gravity, direction=(0.0, 1.0, 0.0)):
    """Arrival error (position [m], velocity [m/s]) of an HCW two-impulse transfer from the
    chief's position to `size_m` along `direction`, over half an orbit, flown in the
    nonlinear force model with both impulses applied as ECI velocity changes."""
    a = gravity.radius + 650e3
    chief0 = elements_to_state(a, 0.0, np.radians(98), 0.3, 0.0, 0.2, gravity=gravity)
    n = np.sqrt(gravity.mu / a**3)
    tf = np.pi / n
    target = np.zeros(6)
    target[:3] = size_m * np.asarray(direction)
    dv1, dv2 = rel.hcw_two_impulse(np.zeros(6), target, n, tf)
    dep0 = frames.eci_from_rel_hill(chief0, np.r_[0, 0, 0, dv1])
    fin = ff.propagate_batch(np.array([chief0, dep0]), tf, integrator="dop853", rtol=1e-13, atol=1e-9,
                             gravity=gravity)
    # The second impulse in ECI: the Hill-frame dv2 rotated into ECI (no omega x r term).
    dep_f = fin[1].copy()
    dep_f[3:] += frames.hill_from_eci(fin[0]).T @ dv2
    arrived = frames.rel_state_hill(fin[0], dep_f)
    err = arrived - target
    return err


def test_nonlinear_j2_j6_miss_of_a_1_km_half_orbit_transfer():
    g = ff.Gravity.egm2008(6)
    miss = {s: _half_orbit_miss(s, g) for s in (1000.0, 500.0, 250.0)}
    pos = {s: np.linalg.norm(m[:3]) for s, m in miss.items()}
    vel = {s: np.linalg.norm(m[3:]) for s, m in miss.items()}
    # Validated figures (docs/validation.md): 1.392 m and 2.17 mm/s for 1 km along-track.
    assert pos[1000.0] == pytest.approx(1.392, rel=0.01)
    assert vel[1000.0] == pytest.approx(2.172e-3, rel=0.01)
    # HCW leaves out J2 and the chief's J2-driven eccentricity: an error linear in size.
    assert pos[1000.0] / pos[500.0] == pytest.approx(2.0, rel=0.02)
    # What is left after the linear part (measured on a 1 m transfer, where the
    # nonlinearity is 1e-6 of it) is the nonlinearity: quadratic in the transfer size.
    lin = _half_orbit_miss(1.0, g)
    rest = {s: np.linalg.norm(m[:3] - s * lin[:3]) for s, m in miss.items()}
    assert rest[1000.0] == pytest.approx(0.0550, rel=0.02)
    assert rest[1000.0] / rest[500.0] == pytest.approx(4.0, rel=0.02)
    assert rest[500.0] / rest[250.0] == pytest.approx(4.0, rel=0.02)
    # And it is the same second-order term as in point-mass gravity.
    pm = np.linalg.norm(_half_orbit_miss(1000.0, ff.Gravity.point_mass())[:3])
    assert rest[1000.0] == pytest.approx(pm, rel=0.01)
    # A 1 km radial transfer misses by more: 4.21 m.
    radial = np.linalg.norm(_half_orbit_miss(1000.0, g, direction=(1.0, 0.0, 0.0))[:3])
    assert radial == pytest.approx(4.214, rel=0.01)


def test_nonlinear_point_mass_miss_shrinks_quadratically():
    # Without J2..J6 (and with an exactly circular chief) HCW is the exact linearization,
    # so the whole miss is second order.
    g = ff.Gravity.point_mass()
    pos = [np.linalg.norm(_half_orbit_miss(s, g)[:3]) for s in (1000.0, 500.0, 250.0)]
    assert pos[0] / pos[1] == pytest.approx(4.0, rel=0.01)
    assert pos[1] / pos[2] == pytest.approx(4.0, rel=0.01)
    assert pos[0] < 0.1


def _ode_truth(x0, n, t_end, starts, durations, u1, u2):
    """scipy solve_ivp of x' = A x + B u(t) with the burns as separate arcs; impulses
    added as velocity jumps."""
    a = rel.hcw_system_matrix(n)
    arcs = sorted({0.0, t_end, *starts, *(s + d for s, d in zip(starts, durations))})
    x = np.array(x0, dtype=float)
    for t0, t1 in zip(arcs[:-1], arcs[1:]):
        for s, d, u in zip(starts, durations, (u1, u2)):
            if d == 0.0 and s == t0:
                x[3:] += u
        mid = 0.5 * (t0 + t1)
        acc = sum((u for s, d, u in zip(starts, durations, (u1, u2)) if d > 0 and s <= mid < s + d),
                  np.zeros(3))
        sol = solve_ivp(lambda _t, y: a @ y + np.r_[0, 0, 0, acc], (t0, t1), x, method="DOP853",
                        rtol=1e-13, atol=1e-12)
        x = sol.y[:, -1]
    return x


@pytest.mark.parametrize("durations", [(0.0, 0.0), (45.0, 30.0), (0.0, 120.0)])
def test_eq28_solve_reproduces_its_target(durations):
    x0 = np.array([0.0, -1000.0, 0.0, 0.0, 0.0, 0.0])           # 1 km trailing ATO
    xt = rel.circular_reference("pco", 100.0, N_LEO, 0.0)        # onto a 100 m PCO
    t_end, starts = 4500.0, (200.0, 2200.0)
    u1, u2 = rel.solve_two_thrusts(x0, xt, N_LEO, t_end, starts, durations)
    lin = rel.hcw_state_with_thrusts(x0, N_LEO, t_end, starts, durations, u1, u2)
    assert np.abs(lin[:3] - xt[:3]).max() < 1e-9
    assert np.abs(lin[3:] - xt[3:]).max() < 1e-12
    # Independent check: the HCW ODE integrated by scipy with the burns applied.
    ode = _ode_truth(x0, N_LEO, t_end, starts, durations, u1, u2)
    assert np.abs(ode[:3] - xt[:3]).max() < 1e-9
    assert np.abs(ode[3:] - xt[3:]).max() < 1e-12


def test_eq28_rejects_degenerate_burns():
    x0, xt = np.zeros(6), np.ones(6)
    with pytest.raises(ValueError, match="thrusts"):
        rel.solve_two_thrusts(x0, xt, N_LEO, 1000.0, (100.0, 100.0), (0.0, 0.0))
    with pytest.raises(ValueError, match=r"thrusts\[1\]"):
        rel.solve_two_thrusts(x0, xt, N_LEO, 1000.0, (100.0, 990.0), (0.0, 20.0))
    with pytest.raises(ValueError, match="starts_s"):
        rel.solve_two_thrusts(x0, xt, N_LEO, 1000.0, (-1.0, 500.0), (0.0, 0.0))
