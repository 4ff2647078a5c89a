"""HCW model: closed-form STM against the matrix exponential (scipy), composition,
finite-burn input matrix, batch shapes and input errors."""

import numpy as np
import pytest
from scipy.linalg import expm

from formflight import relative as rel

N_LEO = 1.0716e-3  # mean motion of a 650 km circular orbit [rad/s]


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
