"""ECI <-> Hill frame: axes, round trip, a deputy on the same orbit, and the rotating-frame
relative velocity checked against a finite difference of propagated relative positions."""

import math

import formflight as ff
import numpy as np
from formflight.elements import elements_to_state
from formflight.frames import eci_from_rel_hill, hill_from_eci, rel_state_hill

G6 = ff.Gravity.egm2008(6)
MU, RE = G6.mu, G6.radius


def chiefs(max_alt_m=30000e3):
    rng = np.random.default_rng(11)
    for _ in range(20):
        a = RE + rng.uniform(300e3, max_alt_m)
        e = rng.uniform(0, 0.5) * (a * 0.5 > RE)
        yield elements_to_state(a, e, rng.uniform(0, math.pi), *rng.uniform(0, 2 * math.pi, 3))


def test_hill_axes_radial_normal_and_along_track():
    for c in chiefs():
        m = hill_from_eci(c)
        np.testing.assert_allclose(m @ m.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(m) > 0
        r, v = c[:3], c[3:]
        h = np.cross(r, v)
        np.testing.assert_allclose(m[0], r / np.linalg.norm(r), atol=1e-15)  # x radial
        np.testing.assert_allclose(m[2], h / np.linalg.norm(h), atol=1e-15)  # z orbit normal
        np.testing.assert_allclose(m[1], np.cross(m[2], m[0]), atol=1e-15)  # y = z x x
        assert m[1] @ v > 0  # y points along the motion


def test_eci_hill_eci_round_trip_below_1e_9_m():
    # Low Earth orbit chiefs: there one unit in the last place of an ECI coordinate is
    # ~1e-9 m, the floor of any round trip through ECI.
    rng = np.random.default_rng(3)
    worst_p = worst_v = 0.0
    for c in chiefs(max_alt_m=1500e3):
        for _ in range(10):
            rel = np.concatenate([rng.normal(0, 5e3, 3), rng.normal(0, 5.0, 3)])
            d = eci_from_rel_hill(c, rel)
            back = rel_state_hill(c, d)
            worst_p = max(worst_p, np.max(np.abs(back[:3] - rel[:3])))
            worst_v = max(worst_v, np.max(np.abs(back[3:] - rel[3:])))
            # and the other way round, from an ECI deputy
            d2 = eci_from_rel_hill(c, rel_state_hill(c, d))
            worst_p = max(worst_p, np.max(np.abs(d2[:3] - d[:3])))
    assert worst_p < 1e-9, worst_p
    assert worst_v < 1e-12, worst_v


def test_deputy_1000_m_behind_on_same_circular_orbit():
    a = RE + 650e3
    theta = 1000.0 / a  # 1000 m of arc behind the chief
    inc, raan, u = math.radians(98.0), 0.4, 1.3
    chief = elements_to_state(a, 0.0, inc, raan, 0.0, u)
    deputy = elements_to_state(a, 0.0, inc, raan, 0.0, u - theta)
    rel = rel_state_hill(chief, deputy)
    # Exact geometry on the circle: x = a (cos theta - 1), y = -a sin theta, z = 0, and the
    # two spacecraft are at rest relative to each other in the rotating frame.
    np.testing.assert_allclose(rel[:3], [a * (math.cos(theta) - 1), -a * math.sin(theta), 0.0],
                               atol=1e-6)
    assert abs(rel[1] + 1000.0) < 1e-5 and abs(rel[0]) < 0.08
    assert np.max(np.abs(rel[3:])) < 1e-9


def test_relative_velocity_is_the_rate_seen_in_the_rotating_frame():
    # Second method: differentiate the Hill relative position of two propagated spacecraft
    # numerically; it must equal the relative velocity (which includes -omega x rho).
    g = ff.Gravity.point_mass()
    a = RE + 700e3
    chief0 = elements_to_state(a, 0.05, 1.0, 0.2, 0.7, 0.3, gravity=g)
    deputy0 = chief0 + np.array([150.0, -400.0, 250.0, 0.3, -0.2, 0.15])
    dt = 1.0
    kw = dict(integrator="dop853", rtol=1e-13, atol=1e-10, step=dt, gravity=g)
    c = ff.propagate(chief0, 600.0, **kw).states
    d = ff.propagate(deputy0, 600.0, **kw).states
    rel = rel_state_hill(c, d)
    k = np.arange(2, len(rel) - 2)
    # fourth-order central difference
    deriv = (-rel[k + 2, :3] + 8 * rel[k + 1, :3] - 8 * rel[k - 1, :3] + rel[k - 2, :3]) / (12 * dt)
    np.testing.assert_allclose(deriv, rel[k, 3:], atol=1e-7)
    # It differs from the rotated inertial velocity difference by omega x rho, with the
    # frame rate omega = |h| / r^2 about the Hill z axis.
    j = k[0]
    plain = hill_from_eci(c[j]) @ (d[j, 3:] - c[j, 3:])
    omega = np.linalg.norm(np.cross(c[j, :3], c[j, 3:])) / np.dot(c[j, :3], c[j, :3])
    np.testing.assert_allclose(plain - rel[j, 3:], np.cross([0, 0, omega], rel[j, :3]), atol=1e-12)
    assert np.linalg.norm(plain - rel[j, 3:]) > 0.05
