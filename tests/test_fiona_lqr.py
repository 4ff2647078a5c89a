"""LQR gain for the HCW error dynamics with the paper's weights (eqs. 18-21)."""

import numpy as np
import pytest
from formflight.fiona import FionaConfig, hcw_a_matrix, lqr_gain, paper_weights
from formflight.fiona.lqr import hcw_b_matrix
from scipy.linalg import solve_continuous_lyapunov

N = FionaConfig().mean_motion_rad_s  # 650 km circular-equivalent chief

PINNED_POS = [1.5124654682143077e-05, 1.1200019771605361e-05, 1.0351521494182332e-05]
PINNED_VEL = [0.012020389351674961, 0.011701429454355613, 0.01162265322499033]


def kleinman_gain(a, b, q, r, k0, iters=60):
    """Newton-Kleinman iteration: an independent Riccati solve by Lyapunov equations."""
    k = k0
    for _ in range(iters):
        ac = a - b @ k
        p = solve_continuous_lyapunov(ac.T, -(q + k.T @ r @ k))
        k = np.linalg.solve(r, b.T @ p)
    return k


def test_closed_loop_is_stable():
    k = lqr_gain(N)
    eig = np.linalg.eigvals(hcw_a_matrix(N) - hcw_b_matrix() @ k)
    assert np.all(eig.real < 0)


def test_gain_matches_newton_kleinman():
    a, b = hcw_a_matrix(N), hcw_b_matrix()
    q, r = paper_weights(N)
    # Any stabilizing start: a large damping-and-stiffness gain.
    k0 = np.hstack([np.eye(3) * 10 * N * N, np.eye(3) * 10 * N])
    k0[0, 0] += 3 * N * N
    k_ref = kleinman_gain(a, b, q, r, k0)
    k = lqr_gain(N)
    assert np.max(np.abs(k - k_ref)) <= 1e-9 * np.max(np.abs(k))


def test_riccati_residual_vanishes():
    a, b = hcw_a_matrix(N), hcw_b_matrix()
    q, r = paper_weights(N)
    k = lqr_gain(N)
    # P of the optimal gain: the cost-to-go Lyapunov equation of the closed loop.
    p = solve_continuous_lyapunov((a - b @ k).T, -(q + k.T @ r @ k))
    res = a.T @ p + p @ a - p @ b @ np.linalg.solve(r, b.T @ p) + q
    assert np.max(np.abs(res)) <= 1e-9 * np.max(np.abs(q))


def test_gain_pinned_for_paper_weights():
    # Regression pin of the validated gain at a fixed n = 1.0695e-3 rad/s (a LEO rate).
    k = lqr_gain(1.0695e-3)
    expected_diag_pos = np.array([k[0, 0], k[1, 1], k[2, 2]])
    expected_diag_vel = np.array([k[0, 3], k[1, 4], k[2, 5]])
    np.testing.assert_allclose(expected_diag_pos, PINNED_POS, rtol=1e-6)
    np.testing.assert_allclose(expected_diag_vel, PINNED_VEL, rtol=1e-6)
    # The out-of-plane axis decouples from the in-plane ones.
    assert np.all(k[2, [0, 1, 3, 4]] == pytest.approx(0.0, abs=1e-15))


def test_bad_weights_are_rejected():
    with pytest.raises(ValueError, match="q"):
        lqr_gain(N, q=np.eye(5), r=np.eye(3))
    with pytest.raises(ValueError, match="n"):
        lqr_gain(-1.0)
