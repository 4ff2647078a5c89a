"""Yamanaka-Ankersen STM: reduction to HCW at e = 0 and agreement with a nonlinear
two-body propagation of both spacecraft for a chief with e = 0.1."""

import numpy as np
import pytest

import formflight as ff
from formflight import frames
from formflight import relative as rel
from formflight.elements import elements_to_state

POINT_MASS = ff.Gravity.point_mass()
MU = POINT_MASS.mu


def test_reduces_to_hcw_at_zero_eccentricity():
    a = 7.0e6
    n = np.sqrt(MU / a**3)
    dt = np.linspace(1.0, 3 * 2 * np.pi / n, 60)
    ya = rel.ya_stm(0.0, 2.1, a, MU, dt)
    hcw = rel.hcw_stm(n, dt)
    rel_err = np.abs(ya - hcw).max(axis=(1, 2)) / np.abs(hcw).max(axis=(1, 2))
    assert rel_err.max() < 1e-9


def _nonlinear_vs_ya(d_m):
    # Chief: a = 7500 km, e = 0.1, inclined; deputy on the elliptical PCO of radius d,
    # both propagated one orbit with DOP853 (rtol 1e-13) in point-mass gravity.
    a, e, nu0 = 7.5e6, 0.1, 0.4
    chief0 = elements_to_state(a, e, 0.9, 0.3, 0.5, nu0, gravity=POINT_MASS)
    period = 2 * np.pi * np.sqrt(a**3 / MU)
    k2 = np.sqrt(MU / (a * (1 - e**2)) ** 3)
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
