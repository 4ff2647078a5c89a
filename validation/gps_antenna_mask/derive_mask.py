"""How far the deputy's GPS antenna may tilt off the zenith before fewer than four GPS
satellites stay in common view with the chief: the geometry behind the default
`navigation.gps.antenna_mask_deg` (docs/models/gps_outages.md).

Constellation: a Walker 24/6/1 at 55 deg and 26 559.7 km (the size and shape of the GPS
baseline 24-slot constellation; the slots of the SPS Performance Standard are close to it).
Receivers at 650 km on a 98 deg orbit. A GPS satellite counts for a receiver when the line
of sight clears the Earth with its atmosphere (6 478 km) and lies within 85 deg of the
antenna's boresight (a patch antenna is of little use in its last 5 deg). The chief's
antenna points at the zenith; the deputy's is tilted by phi toward a random azimuth.
Output: the probability of >= 4 common satellites against phi, written to mask.json.

    python validation/gps_antenna_mask/derive_mask.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

MU = 3.986004418e14
R_GPS = 26_559.7e3
R_BLOCK = 6_378.137e3 + 100e3
FOV_DEG = 85.0


def gps_positions(t_s: np.ndarray) -> np.ndarray:
    """(n_t, 24, 3) ECI positions of a Walker 24/6/1 at 55 deg."""
    n = math.sqrt(MU / R_GPS**3)
    planes, per = 6, 4
    out = np.empty((t_s.size, planes * per, 3))
    inc = math.radians(55.0)
    k = 0
    for p in range(planes):
        raan = 2 * math.pi * p / planes
        for s in range(per):
            u0 = 2 * math.pi * s / per + 2 * math.pi * p / (planes * per)
            u = u0 + n * t_s
            x, y = R_GPS * np.cos(u), R_GPS * np.sin(u)
            out[:, k, 0] = x * math.cos(raan) - y * math.cos(inc) * math.sin(raan)
            out[:, k, 1] = x * math.sin(raan) + y * math.cos(inc) * math.cos(raan)
            out[:, k, 2] = y * math.sin(inc)
            k += 1
    return out


def leo_positions(t_s: np.ndarray) -> np.ndarray:
    r = 6_378.137e3 + 650e3
    n = math.sqrt(MU / r**3)
    inc = math.radians(98.0)
    u = n * t_s
    return np.stack([r * np.cos(u), r * np.sin(u) * math.cos(inc), r * np.sin(u) * math.sin(inc)], axis=1)


def in_view(rx: np.ndarray, boresight: np.ndarray, sats: np.ndarray) -> np.ndarray:
    """(n_t, 24) bool: line of sight clear of the Earth and within FOV_DEG of the boresight."""
    los = sats - rx[:, None, :]
    d = np.linalg.norm(los, axis=2)
    u = los / d[..., None]
    # Closest approach of the segment rx -> sat to the Earth's centre.
    s = np.clip(-np.einsum("tk,tsk->ts", rx, u), 0.0, d)
    closest = np.linalg.norm(rx[:, None, :] + s[..., None] * u, axis=2)
    clear = closest > R_BLOCK
    cosang = np.einsum("tk,tsk->ts", boresight, u)
    return clear & (cosang >= math.cos(math.radians(FOV_DEG)))


def main() -> None:
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 86_400.0, 60.0)
    sats = gps_positions(t)
    rx = leo_positions(t)
    zen = rx / np.linalg.norm(rx, axis=1)[:, None]
    chief = in_view(rx, zen, sats)
    # A horizontal basis at each epoch for the tilt azimuth.
    e1 = np.cross(zen, np.array([0.0, 0.0, 1.0]))
    e1 /= np.linalg.norm(e1, axis=1)[:, None]
    e2 = np.cross(zen, e1)
    rows = []
    for phi in range(0, 91, 5):
        az = rng.uniform(0, 2 * math.pi, t.size)
        h = np.cos(az)[:, None] * e1 + np.sin(az)[:, None] * e2
        b = math.cos(math.radians(phi)) * zen + math.sin(math.radians(phi)) * h
        common = (chief & in_view(rx, b, sats)).sum(axis=1)
        rows.append({"tilt_deg": phi, "p_ge4": float(np.mean(common >= 4)),
                     "median_common": float(np.median(common)), "mean_chief": float(chief.sum(axis=1).mean())})
        print(f"tilt {phi:2d} deg: P(>=4 common) = {rows[-1]['p_ge4']:.3f}, median common {rows[-1]['median_common']:.0f}")
    out = Path(__file__).with_name("mask.json")
    out.write_text(json.dumps({"constellation": "Walker 24/6/1, 55 deg, 26559.7 km", "receiver_alt_m": 650e3,
                               "inc_deg": 98.0, "fov_deg": FOV_DEG, "block_radius_m": R_BLOCK, "rows": rows},
                              indent=1) + "\n")


if __name__ == "__main__":
    main()
