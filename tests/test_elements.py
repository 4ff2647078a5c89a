"""Keplerian elements <-> Cartesian states, anomalies, and textbook examples."""

import itertools
import math

import formflight as ff
import numpy as np
import pytest
from formflight.elements import (
    elements_to_state,
    mean_from_true,
    state_to_elements,
    true_anomaly,
    true_from_mean,
)

G6 = ff.Gravity.egm2008(6)
MU, RE = G6.mu, G6.radius
TAU = 2 * math.pi


def wrap(x):
    """Angle difference wrapped to (-pi, pi]."""
    return -((-x + math.pi) % TAU - math.pi)


A_GRID = (RE + 400e3, RE + 20000e3, 42164e3)
E_GRID = (0.0, 1e-9, 1e-5, 0.01, 0.3, 0.7)
I_GRID = (0.0, 1e-9, 1e-3, 0.9, math.pi / 2, 2.5, math.pi - 1e-9, math.pi)
ANGLES = ((0.0, 0.0, 0.0), (0.3, 1.2, 5.9), (4.0, 6.0, 2.5))


def grid():
    for a, e, inc, (raan, argp, nu) in itertools.product(A_GRID, E_GRID, I_GRID, ANGLES):
        if a * (1 - e) > RE:
            yield a, e, inc, raan, argp, nu


def test_state_elements_state_round_trip_over_grid():
    worst_r = worst_v = 0.0
    n = 0
    for el in grid():
        x = elements_to_state(*el)
        back = elements_to_state(*state_to_elements(x))
        worst_r = max(worst_r, np.linalg.norm(back[:3] - x[:3]) / np.linalg.norm(x[:3]))
        worst_v = max(worst_v, np.linalg.norm(back[3:] - x[3:]) / np.linalg.norm(x[3:]))
        n += 1
    assert n > 300
    assert worst_r < 1e-9 and worst_v < 1e-9, (worst_r, worst_v)


def test_elements_round_trip_over_grid_including_singular_orbits():
    # Each element is compared where it is defined and well conditioned; where it is not
    # (e -> 0: periapsis; i -> 0 or pi: node) the combination that stays defined is compared:
    # argument of latitude u = argp + nu, longitude of periapsis raan +- argp, true longitude.
    for a, e, inc, raan, argp, nu in grid():
        out = state_to_elements(elements_to_state(a, e, inc, raan, argp, nu))
        assert abs(out.a_m / a - 1) < 1e-9
        assert abs(out.e - e) < 1e-9 * max(e, 1e-3)
        assert abs(out.inc - inc) < 1e-9
        circular = e < 1e-6
        equatorial = math.sin(inc) < 1e-6
        sign = 1.0 if inc < math.pi / 2 else -1.0  # retrograde: angles about -z
        if not equatorial:
            assert abs(wrap(out.raan - raan)) < 1e-9, ("raan", a, e, inc)
        if not circular and not equatorial:
            assert abs(wrap(out.argp - argp)) < 1e-9, ("argp", a, e, inc)
        if not circular:
            assert abs(wrap(out.nu - nu)) < 1e-9, ("nu", a, e, inc)
            if equatorial:
                lon_p = out.raan + sign * out.argp
                assert abs(wrap(lon_p - (raan + sign * argp))) < 1e-9, ("lon_p", a, e, inc)
        if not equatorial:
            assert abs(wrap(out.argp + out.nu - (argp + nu))) < 1e-9, ("u", a, e, inc)
        lon = out.raan + sign * (out.argp + out.nu)
        assert abs(wrap(lon - (raan + sign * (argp + nu)))) < 1e-9, ("true longitude", a, e, inc)
        # Exactly circular / equatorial orbits follow the documented conventions.
        if e == 0.0:
            assert out.argp == 0.0
        if inc in (0.0, math.pi):
            assert out.raan == 0.0


def test_vallado_example_2_5_rv2coe():
    # Vallado, Fundamentals of Astrodynamics and Applications, 4th ed. (2013), Example 2-5:
    # r = (6524.834, 6862.875, 6448.296) km, v = (4.901327, 5.533756, -1.976341) km/s,
    # mu = 398600.4418 km^3/s^2 -> a = 36127.343 km, e = 0.832853,
    # i = 87.870 deg, RAAN = 227.89 deg, argp = 53.38 deg, nu = 92.335 deg.
    # (Its periapsis lies below the surface; the radius given here only lets the check run.)
    g = ff.Gravity(398600.4418e9, 6000e3)
    x = np.array([6524.834e3, 6862.875e3, 6448.296e3, 4.901327e3, 5.533756e3, -1.976341e3])
    el = state_to_elements(x, gravity=g)
    # a = 1/(2/r - v^2/mu) amplifies the rounding of the 7-digit v ~17x: 1e-6 relative.
    assert el.a_m == pytest.approx(36127.343e3, rel=1e-6)
    assert el.e == pytest.approx(0.832853, abs=1e-6)
    assert math.degrees(el.inc) == pytest.approx(87.870, abs=1e-3)
    assert math.degrees(el.raan) == pytest.approx(227.89, abs=0.01)
    assert math.degrees(el.argp) == pytest.approx(53.38, abs=0.01)
    assert math.degrees(el.nu) == pytest.approx(92.335, abs=1e-3)


def test_vallado_example_2_6_coe2rv():
    # Vallado (2013), Example 2-6: p = 11067.790 km, e = 0.83285, i = 87.87 deg,
    # RAAN = 227.89 deg, argp = 53.38 deg, nu = 92.335 deg ->
    # r = (6525.368, 6861.532, 6449.119) km, v = (4.902279, 5.533140, -1.975710) km/s.
    # Checked to the last published digit (half a unit, rounded up).
    g = ff.Gravity(398600.4418e9, 6000e3)
    e = 0.83285
    x = elements_to_state(11067.790e3 / (1 - e**2), e, math.radians(87.87), math.radians(227.89),
                          math.radians(53.38), math.radians(92.335), gravity=g)
    np.testing.assert_allclose(x[:3] / 1e3, [6525.368, 6861.532, 6449.119], rtol=0, atol=6e-4)
    np.testing.assert_allclose(x[3:] / 1e3, [4.902279, 5.533140, -1.975710], rtol=0, atol=6e-7)


def test_curtis_example_4_3():
    # Curtis, Orbital Mechanics for Engineering Students, 3rd ed. (2014), Example 4.3:
    # r = (-6045, -3490, 2500) km, v = (-3.457, 6.618, 2.533) km/s, mu = 398600 km^3/s^2 ->
    # h = 58310 km^2/s, i = 153.2 deg, RAAN = 255.3 deg, e = 0.1712, argp = 20.07 deg,
    # theta = 28.45 deg, a = 8788 km.
    g = ff.Gravity(398600e9, 6378e3)
    x = np.array([-6045e3, -3490e3, 2500e3, -3.457e3, 6.618e3, 2.533e3])
    el = state_to_elements(x, gravity=g)
    h = np.linalg.norm(np.cross(x[:3], x[3:])) / 1e6
    assert h == pytest.approx(58310, abs=5)
    assert math.degrees(el.inc) == pytest.approx(153.2, abs=0.05)
    assert math.degrees(el.raan) == pytest.approx(255.3, abs=0.05)
    assert el.e == pytest.approx(0.1712, abs=5e-5)
    assert math.degrees(el.argp) == pytest.approx(20.07, abs=0.005)
    assert math.degrees(el.nu) == pytest.approx(28.45, abs=0.005)
    assert el.a_m / 1e3 == pytest.approx(8788, abs=0.5)


def test_true_anomaly_from_state_matches_elements_and_is_defined_for_circular_orbits():
    a = RE + 3000e3
    for e in (0.3, 0.01, 1e-6):
        for nu in np.linspace(0, TAU, 13)[:-1]:
            x = elements_to_state(a, e, 1.0, 0.4, 2.0, nu)
            assert abs(wrap(true_anomaly(x) - nu)) < 1e-8 / max(e, 1e-3)
    # e = 0: the periapsis is undefined and the argument of latitude is returned.
    x = elements_to_state(a, 0.0, 1.0, 0.4, 2.0, 1.1)
    assert abs(wrap(true_anomaly(x) - 3.1)) < 1e-12
    xs = np.array([elements_to_state(a, 0.1, 1.0, 0.4, 2.0, nu) for nu in (0.5, 4.0)])
    np.testing.assert_allclose(true_anomaly(xs), [0.5, 4.0], atol=1e-10)


def test_kepler_equation_round_trip():
    for e in (0.0, 0.1, 0.5, 0.9, 0.99):
        for m in np.linspace(-3.1, 3.1, 25):
            nu = true_from_mean(m, e)
            assert abs(wrap(mean_from_true(nu, e) - m)) < 1e-12
