"""The Sun and Moon of the environment against a second, independent method: the low-precision
formulas of the Astronomical Almanac (section C for the Sun, quoted to 0.01 deg for 1950-2050;
section D for the Moon, quoted to 0.3 deg in longitude, 0.2 deg in latitude, 0.003 deg in
horizontal parallax). Both give mean-equinox-of-date coordinates; they are brought to J2000 by
the general precession in longitude (50.29 arcsec/yr), and the Sun's aberration (-20.5 arcsec)
is taken out. The environment's GCRF vectors are turned into J2000 ecliptic coordinates with
the J2000 obliquity 23.4392911 deg."""

from __future__ import annotations

from datetime import datetime, timedelta

import numpy as np
import pytest
from formflight import timescales

EPS0 = np.radians(23.4392911)
EARTH_RADIUS_M = 6_378_137.0
DAYS = [-9000.0, -3000.0, 0.0, 1234.5, 6209.5, 9000.25, 12000.0, 18000.75]  # TT days from J2000.0


def ecliptic_j2000(v: np.ndarray) -> tuple[float, float, float]:
    x, y, z = v
    ye = np.cos(EPS0) * y + np.sin(EPS0) * z
    ze = -np.sin(EPS0) * y + np.cos(EPS0) * z
    r = float(np.linalg.norm(v))
    return float(np.degrees(np.arctan2(ye, x)) % 360), float(np.degrees(np.arcsin(ze / r))), r


def wrap_deg(a: float) -> float:
    return (a + 180.0) % 360.0 - 180.0


def sample(days: float) -> dict:
    """The environment at J2000.0 + `days` of TT (a run of zero length starting there)."""
    epoch = (datetime(2000, 1, 1, 12) + timedelta(days=days)).isoformat()
    return {k: v[0] for k, v in timescales.environment(epoch, "TT", [0.0]).items()}


@pytest.mark.parametrize("n", DAYS)
def test_sun_direction_and_distance_within_the_almanac_accuracy(n):
    g = np.radians(357.528 + 0.9856003 * n)
    lam_app = 280.460 + 0.9856474 * n + 1.915 * np.sin(g) + 0.020 * np.sin(2 * g)
    r_au = 1.00014 - 0.01671 * np.cos(g) - 0.00014 * np.cos(2 * g)
    lam_j2000 = lam_app + 20.5 / 3600 - 50.29 / 3600 * (n / 365.25)
    lam, beta, r = ecliptic_j2000(sample(n)["sun_pos_gcrf_m"])
    assert abs(wrap_deg(lam - lam_j2000)) < 0.01
    assert abs(beta) < 0.01
    assert abs(r / 149_597_870_700.0 - r_au) < 1e-4


@pytest.mark.parametrize("n", DAYS)
def test_moon_direction_and_distance_within_the_almanac_accuracy(n):
    t = n / 36525.0
    s = lambda a, b: np.sin(np.radians(a + b * t))  # noqa: E731
    c = lambda a, b: np.cos(np.radians(a + b * t))  # noqa: E731
    lam_date = (218.32 + 481267.881 * t + 6.29 * s(135.0, 477198.87) - 1.27 * s(259.3, -413335.36)
                + 0.66 * s(235.7, 890534.22) + 0.21 * s(269.9, 954397.74) - 0.19 * s(357.5, 35999.05)
                - 0.11 * s(186.5, 966404.03))
    beta_ref = (5.13 * s(93.3, 483202.02) + 0.28 * s(228.2, 960400.89) - 0.28 * s(318.3, 6003.15)
                - 0.17 * s(217.6, -407332.21))
    par = (0.9508 + 0.0518 * c(135.0, 477198.87) + 0.0095 * c(259.3, -413335.38) + 0.0078 * c(235.7, 890534.22)
           + 0.0028 * c(269.9, 954397.70))
    lam, beta, r = ecliptic_j2000(sample(n)["moon_pos_gcrf_m"])
    lam_j2000 = lam_date - 50.29 / 3600 * (n / 365.25)
    assert abs(wrap_deg(lam - lam_j2000)) < 0.3
    assert abs(beta - beta_ref) < 0.2
    r_ref = EARTH_RADIUS_M / np.sin(np.radians(par))
    # 0.003 deg of parallax at 0.95 deg is 0.3 % of the distance.
    assert abs(r - r_ref) / r_ref < 0.0035
