"""State transition matrices: HCW (closed form against the matrix exponential,
composition, finite-burn matrix, batches, input errors) and Yamanaka-Ankersen (reduction
to HCW at e = 0, agreement with nonlinear two-body propagation of both spacecraft)."""

import formflight as ff
import numpy as np
import pytest
from formflight import frames
from formflight import relative as rel
from formflight.elements import elements_to_state
from scipy.linalg import expm

N_LEO = 1.0716e-3  # mean motion of a 650 km circular orbit [rad/s]
POINT_MASS = ff.Gravity.point_mass()
MU = POINT_MASS.mu


@pytest.mark.parametrize("n", [1.0, N_LEO])
def test_stm_equals_expm_to_1e_12_over_two_orbits(n):
    # Independent truth: scipy's Pade exponential of A t, for n t from 0 to 4 pi.
    t = np.linspace(0.0, 4 * np.pi / n, 201)
    phi = rel.hcw_stm(n, t)
    a = rel.hcw_system_matrix(n)
    worst = max(np.abs(p - expm(a * tk)).max() / np.abs(expm(a * tk)).max() for p, tk in zip(phi, t))
    assert phi.shape == (201, 6, 6)
    assert worst < 1e-12


def test_stm_composes():
    rng = np.random.default_rng(3)
    for t1, t2 in rng.uniform(-6000, 9000, size=(20, 2)):
        lhs = rel.hcw_stm(N_LEO, t1 + t2)
        rhs = rel.hcw_stm(N_LEO, t2) @ rel.hcw_stm(N_LEO, t1)
        assert np.abs(lhs - rhs).max() / np.abs(lhs).max() < 1e-13


def test_burn_input_matrix_is_the_integral_of_the_stm():
    # Second method: Gauss-Legendre quadrature of Phi(s) B over [0, D].
    b = rel.hcw_input_matrix()
    for d in [0.5, 30.0, 600.0, 5000.0]:
        x, w = np.polynomial.legendre.leggauss(40)
        s = 0.5 * d * (x + 1)
        quad = 0.5 * d * np.einsum("k,kij->ij", w, rel.hcw_stm(N_LEO, s) @ b)
        g = rel.hcw_burn_input_matrix(N_LEO, d)
        assert np.abs(g - quad).max() / np.abs(quad).max() < 1e-13


def test_propagate_a_batch_of_times_and_reject_bad_input():
    x0 = np.array([10.0, -50.0, 5.0, 0.01, 0.02, -0.005])
    t = np.array([0.0, 100.0, 2000.0])
    xs = rel.hcw_propagate(x0, N_LEO, t)
    assert xs.shape == (3, 6)
    np.testing.assert_allclose(xs[0], x0, rtol=0, atol=0)
    # Energy-like invariant of the out-of-plane oscillator: z^2 n^2 + vz^2 is conserved.
    inv = xs[:, 2] ** 2 * N_LEO**2 + xs[:, 5] ** 2
    np.testing.assert_allclose(inv, inv[0], rtol=1e-13)
    with pytest.raises(ValueError, match="n"):
        rel.hcw_stm(-1e-3, 10.0)
    with pytest.raises(ValueError, match="t"):
        rel.hcw_stm(1e-3, [1.0, np.nan])
    with pytest.raises(ValueError, match="duration"):
        rel.hcw_burn_input_matrix(1e-3, -1.0)


def test_reduces_to_hcw_at_zero_eccentricity():
    a = 7.0e6
    n = np.sqrt(MU / a**3)
    dt = np.linspace(1.0, 3 * 2 * np.pi / n, 60)
    ya = rel.ya_stm(0.0, 2.1, a, MU, dt)
    hcw = rel.hcw_stm(n, dt)
    rel_err = np.abs(ya - hcw).max(axis=(1, 2)) / np.abs(hcw).max(axis=(1, 2))
    assert rel_err.max() < 1e-9


def _nonlinear_vs_ya(d_m, drifting=False):
    # Chief: a = 7500 km, e = 0.1, inclined; deputy on the elliptical PCO of radius d (or,
    # drifting, d times a fixed state), both propagated one orbit with DOP853 (rtol 1e-13)
    # in point-mass gravity. Returns (error / separation, error [m]) in position.
    a, e, nu0 = 7.5e6, 0.1, 0.4
    chief0 = elements_to_state(a, e, 0.9, 0.3, 0.5, nu0, gravity=POINT_MASS)
    period = 2 * np.pi * np.sqrt(a**3 / MU)
    k2 = np.sqrt(MU / (a * (1 - e**2)) ** 3)
    if drifting:
        rel0 = d_m * np.array([0.3, 0.9, 0.3, 2e-4, -1e-3, 5e-4])
    else:
        rel0 = rel.elliptical_reference("pco", d_m, e, nu0, k2 * (1 + e * np.cos(nu0)) ** 2)
    dep0 = frames.eci_from_rel_hill(chief0, rel0)
    fin = ff.propagate_batch(np.array([chief0, dep0]), period, integrator="dop853", rtol=1e-13,
                             atol=1e-9, gravity=POINT_MASS)
    truth = frames.rel_state_hill(fin[0], fin[1])
    pred = rel.ya_propagate(rel0, e, nu0, a, MU, period)
    sep = np.linalg.norm(truth[:3])
    return np.linalg.norm(truth[:3] - pred[:3]) / sep, np.linalg.norm(truth[:3] - pred[:3])


def test_predicts_nonlinear_two_body_within_1e_2_and_shrinks_quadratically():
    frac100, miss100 = _nonlinear_vs_ya(100.0)
    frac50, miss50 = _nonlinear_vs_ya(50.0)
    frac25, miss25 = _nonlinear_vs_ya(25.0)
    # Issue requirement: within 1e-2 of the separation after one orbit.
    assert frac100 < 1e-2
    # Validated figure (docs/validation.md): 1.44 cm miss, 1.40e-4 of the separation.
    assert miss100 == pytest.approx(1.440e-2, rel=0.01)
    # Linearization error is second order: halving the separation quarters the miss.
    assert miss100 / miss50 == pytest.approx(4.0, rel=0.01)
    assert miss50 / miss25 == pytest.approx(4.0, rel=0.01)
    # A drifting start (about 920 m apart after one orbit): 7.68 cm, 8.3e-5 of it.
    frac_drift, miss_drift = _nonlinear_vs_ya(100.0, drifting=True)
    assert miss_drift == pytest.approx(7.68e-2, rel=0.01)
    assert frac_drift < 1e-4


def test_targeting_with_ya_reaches_target_in_linear_model():
    a, e, nu0 = 7.5e6, 0.1, 1.2
    x0 = np.array([100.0, -500.0, 20.0, 0.1, 0.0, -0.02])
    xt = np.array([0.0, 200.0, 0.0, 0.0, -0.05, 0.01])
    tf = np.array([500.0, 1500.0, 2500.0])
    dv1, dv2 = rel.ya_two_impulse(x0, xt, e, nu0, a, MU, tf)
    for k in range(3):
        x = x0.copy()
        x[3:] += dv1[k]
        xf = rel.ya_propagate(x, e, nu0, a, MU, tf[k])
        xf[3:] += dv2[k]
        assert np.abs(xf[:3] - xt[:3]).max() < 1e-9
        assert np.abs(xf[3:] - xt[3:]).max() < 1e-12
    with pytest.raises(ValueError, match="e = 1.0"):
        rel.ya_stm(1.0, 0.0, a, MU, 10.0)
