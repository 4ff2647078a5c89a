"""Reference trajectories (eqs. 9-14) and the chief's true anomaly and orbital rate
(eqs. 15-17, section 4.3), including the Fig. 7 example (examples/orbital_rate_fig7.py)."""

import importlib.util
from pathlib import Path

import formflight as ff
import numpy as np
import pytest
from formflight import frames
from formflight import relative as rel
from formflight.elements import elements_to_state, mean_from_true, true_anomaly, true_from_mean


def _d4(f, t, h):
    """Fourth-order central difference of f (returns (..., 6)) at t."""
    return (f(t - 2 * h) - 8 * f(t - h) + 8 * f(t + h) - f(t + 2 * h)) / (12 * h)


@pytest.mark.parametrize("formation", ["ato", "pco"])
def test_circular_references_satisfy_hcw(formation):
    # Scaled units n = 1, d = 1: residual of x' = A x below 1e-9.
    t = np.linspace(0.0, 7.0, 50)
    def f(tt):
        return rel.circular_reference(formation, 1.0, 1.0, tt, alpha_rad=0.6)
    resid = _d4(f, t, 1e-3) - f(t) @ rel.hcw_system_matrix(1.0).T
    assert np.abs(resid).max() < 1e-9


@pytest.mark.parametrize("formation", ["ato", "pco"])
def test_elliptical_references_satisfy_the_eccentric_linear_dynamics(formation):
    # Scaled units mu = a = 1, e = 0.3: nu(t) from Kepler's equation, nu_dot from eq. 17.
    e, nu0 = 0.3, 0.25
    k2 = 1.0 / (1 - e**2) ** 1.5

    def f(tt):
        nu = rel.true_anomaly_after(e, nu0, 1.0, tt)
        return rel.elliptical_reference(formation, 1.0, e, nu, k2 * (1 + e * np.cos(nu)) ** 2)

    t = np.linspace(0.0, 2 * np.pi, 40)
    a_t = rel.lerm_system_matrix(e, rel.true_anomaly_after(e, nu0, 1.0, t), 1.0, 1.0)
    resid = _d4(f, t, 1e-3) - np.einsum("kij,kj->ki", a_t, f(t))
    assert np.abs(resid).max() < 1e-9


def test_circular_geometry_ato_offset_and_pco_circle():
    n = 1.07e-3
    t = np.linspace(0, 3 * 2 * np.pi / n, 500)
    ato = rel.circular_reference("ato", 1000.0, n, t)
    np.testing.assert_array_equal(ato, np.tile([0, 1000.0, 0, 0, 0, 0], (500, 1)))
    pco = rel.circular_reference("pco", 100.0, n, t, alpha_rad=0.3)
    assert np.abs(np.hypot(pco[:, 1], pco[:, 2]) - 100.0).max() < 1e-11


@pytest.mark.parametrize("formation", ["ato", "pco"])
def test_elliptical_tends_to_circular_with_phase_pi_over_2(formation):
    # As e -> 0 the elliptical reference equals the circular one with alpha = pi/2 (the
    # paper's "phase offset"), with n t = nu; the difference is first order in e.
    n = 1.07e-3
    nu = np.linspace(0, 2 * np.pi, 73)
    circ = rel.circular_reference(formation, 100.0, n, nu / n, alpha_rad=np.pi / 2)
    diffs = []
    for e in [1e-2, 1e-3, 1e-4, 0.0]:
        ell = rel.elliptical_reference(formation, 100.0, e, nu, n)
        d = np.abs(ell - circ)
        d[:, 3:] /= n
        diffs.append(d.max())
    assert diffs[0] / diffs[1] == pytest.approx(10.0, rel=0.02)
    assert diffs[1] / diffs[2] == pytest.approx(10.0, rel=0.02)
    assert diffs[3] < 1e-12
    if formation == "ato":
        # ATO: y = d / (1 + e cos nu), x = z = 0.
        ell = rel.elliptical_reference("ato", 100.0, 0.02, nu, n)
        np.testing.assert_allclose(ell[:, 1], 100.0 / (1 + 0.02 * np.cos(nu)), rtol=1e-15)


def test_reference_inputs_are_checked():
    with pytest.raises(ValueError, match="formation"):
        rel.circular_reference("leader", 1.0, 1e-3, 0.0)
    with pytest.raises(ValueError, match="e = 1.2"):
        rel.elliptical_reference("pco", 1.0, 1.2, 0.0, 1e-3)
    with pytest.raises(ValueError, match="d_m"):
        rel.circular_reference("ato", np.inf, 1e-3, 0.0)


def test_true_anomaly_from_state_matches_kepler_to_1e_9():
    # Unperturbed orbit, e = 0.1: eqs. 15-16 on DOP853 states vs Kepler's equation.
    g = ff.Gravity.point_mass()
    a, e, nu0 = 7.2e6, 0.1, 0.3
    x0 = elements_to_state(a, e, 1.0, 0.4, 2.0, nu0, gravity=g)
    n = np.sqrt(g.mu / a**3)
    res = ff.propagate(x0, 2 * np.pi / n, integrator="dop853", step=30.0, rtol=1e-13, atol=1e-9, gravity=g)
    nu_state = true_anomaly(res.states, gravity=g)
    m0 = mean_from_true(nu0, e)
    nu_kepler = np.array([true_from_mean(m0 + n * t, e) for t in res.t])
    diff = np.angle(np.exp(1j * (nu_state - nu_kepler)))
    assert np.abs(diff).max() < 1e-9


def _rates(gravity, e):
    # CanX-4&5-like chief (perigee 550 km, apogee 900 km has e = 0.0246), one orbit with
    # RK4 at 1 s; "truth" is the central difference of the state's true anomaly at 1 s.
    rp = gravity.radius + 550e3
    a = rp / (1 - e)
    x0 = elements_to_state(a, e, np.radians(98), 0.3, 0.5, 0.0, gravity=gravity)
    res = ff.propagate(x0, 2 * np.pi * np.sqrt(a**3 / gravity.mu), integrator="rk4", step=1.0, gravity=gravity)
    nu, eq17 = rel.eq17_rate_of_states(res.states, mu=gravity.mu)
    bd = rel.backward_difference_rate(res.t, nu, interval_s=5.0, rate0=eq17[0])
    truth = np.gradient(np.unwrap(nu), res.t)
    keep = slice(5, -1)
    return bd[keep], eq17[keep], truth[keep], np.sqrt(gravity.mu / a**3)


def test_backward_difference_vs_eq17_point_mass_and_j2_j6():
    e = 0.0246
    bd, eq17, truth, n = _rates(ff.Gravity.point_mass(), e)
    # Unperturbed: eq. 17 is exact; the 5 s difference lags by its hold-and-average error,
    # bounded by |nu_ddot| * (hold 4 s + half interval 2.5 s) with |nu_ddot| <= 2.2 e n^2.
    assert np.abs(eq17 - truth).max() < 1e-10
    assert np.abs(bd - truth).max() < 2.2 * e * n**2 * 6.5
    two_body_gap = np.abs(bd - eq17).max()
    bd6, eq176, truth6, _ = _rates(ff.Gravity.egm2008(6), e)
    # J2..J6: eq. 17 misses the perturbed rate of the state's true anomaly by ~12 % of n,
    # while the backward difference keeps within ~0.3 % (figures in docs/validation.md).
    err17 = np.abs(eq176 - truth6).max()
    err_bd = np.abs(bd6 - truth6).max()
    assert err17 == pytest.approx(1.302e-4, rel=0.01)
    assert err_bd < 3.0e-6
    assert err17 > 30 * err_bd
    assert np.abs(bd6 - eq176).max() > 300 * two_body_gap



def test_state_driven_elliptical_reference_is_a_natural_trajectory():
    # A deputy started on the elliptical PCO (e from the chief's state, nu from eqs.
    # 15-16, nu_dot by the 5 s backward difference) stays on the reference built from the
    # chief's propagated state: two-body, e = 0.05, d = 100 m, one orbit sampled at 1 s.
    g = ff.Gravity.point_mass()
    a, e = 7.2e6, 0.05
    chief0 = elements_to_state(a, e, 1.2, 0.1, 0.7, 0.0, gravity=g)
    _, rate0 = rel.eq17_rate_of_states(chief0, mu=g.mu)
    ref0 = rel.elliptical_reference_from_chief("pco", 100.0, chief0, rate0, mu=g.mu)
    # Same as the explicit form at the chief's true anomaly 0.
    np.testing.assert_allclose(ref0, rel.elliptical_reference("pco", 100.0, e, 0.0, rate0), atol=1e-9)
    period = 2 * np.pi * np.sqrt(a**3 / g.mu)
    chief = ff.propagate(chief0, period, integrator="rk4", step=1.0, gravity=g)
    dep = ff.propagate(frames.eci_from_rel_hill(chief0, ref0), period, integrator="rk4", step=1.0, gravity=g)
    actual = frames.rel_state_hill(chief.states, dep.states)
    nu, eq17 = rel.eq17_rate_of_states(chief.states, mu=g.mu)
    bd = rel.backward_difference_rate(chief.t, nu, interval_s=5.0, rate0=rate0)
    err = {}
    for name, nu_dot in (("bd", bd), ("eq17", eq17)):
        ref = rel.elliptical_reference_from_chief("pco", 100.0, chief.states, nu_dot, mu=g.mu)
        err[name] = (np.linalg.norm(actual[:, :3] - ref[:, :3], axis=1).max(),
                     np.linalg.norm(actual[:, 3:] - ref[:, 3:], axis=1).max())
    # Position: the nonlinearity, ~ (d / a) d = 1.4e-3 m times O(10): 1.04 cm.
    assert err["bd"][0] == pytest.approx(1.035e-2, rel=0.02)
    # Velocity: eq. 17 is exact in two-body (3.0e-6 m/s, nonlinearity only); the
    # backward difference adds its lag, |d pos / d nu| * 3.6e-7 rad/s ~ 8e-5 m/s.
    assert err["eq17"][1] < 5e-6
    assert err["bd"][1] < 1e-4


EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_orbital_rate_fig7_example(tmp_path):
    out = tmp_path / "fig7.png"
    figures = _load("orbital_rate_fig7").main(out)  # the example asserts its claims itself
    assert out.stat().st_size > 10_000
    # Figures stated in docs/validation.md.
    assert figures["j2j6_eq17_error_rad_s"] == pytest.approx(1.300e-4, rel=0.01)
    assert figures["j2j6_bd_error_rad_s"] == pytest.approx(2.75e-6, rel=0.02)
    assert figures["point_mass_bd_minus_eq17_rad_s"] == pytest.approx(3.58e-7, rel=0.02)
