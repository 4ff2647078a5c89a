import formflight as ff
import numpy as np


def test_circular_orbit_radius_stays_constant_with_point_mass():
    # A circular two-body orbit keeps its radius: |r| = a to 1e-9 relative after one period.
    g = ff.Gravity.point_mass()
    a = g.radius + 650e3
    v = np.sqrt(g.mu / a)
    res = ff.propagate([a, 0, 0, 0, v, 0], 2 * np.pi * np.sqrt(a**3 / g.mu), step=1.0, gravity=g)
    r = np.linalg.norm(res.states[:, :3], axis=1)
    assert np.max(np.abs(r / a - 1)) < 1e-9
