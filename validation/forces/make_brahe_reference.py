"""Acceleration-level references from brahe for formflight's non-gravitational truth forces.

brahe (PyPI) is an independent implementation of the same published models:
- `density_harris_priester`: Montenbruck & Gill's Harris-Priester (mean activity, n = 6,
  30 deg bulge lag, WGS84 geodetic height); positions and Sun given in one body frame.
- `eclipse_conical`: the conical Earth shadow with penumbra (Earth radius 6378136.3 m,
  Sun radius 6.957e8 m).
- `accel_solar_radiation_pressure`: cannonball SRP, P = 4.56e-6 N/m^2 at 1 AU.
- `accel_drag`: cannonball drag with the atmosphere co-rotating with the body frame.
Eclipse entry/exit times are found on a circular orbit with the Sun fixed by bisection of
brahe's shadow function to 1e-6 s.

Run:  pip install brahe && python validation/forces/make_brahe_reference.py
Writes harris_priester_density.csv, conical_shadow.csv, eclipse_times.csv, srp_drag_accel.csv.
"""

from __future__ import annotations

import math
from pathlib import Path

import brahe as bh
import numpy as np

HERE = Path(__file__).resolve().parent
HEAD = f"# brahe {bh.__version__}"
SUN = np.array([1.2e11, -0.8e11, 0.35e11])

# Circular orbit of the eclipse-time case: radius, inclination, node; Sun fixed at SUN.
ECL_RADIUS_M = 6_378_136.3 + 550e3
ECL_INC_RAD = math.radians(97.6)
ECL_RAAN_RAD = 0.4
ECL_DURATION_S = 3 * 2 * math.pi * math.sqrt(ECL_RADIUS_M**3 / 3.986004415e14)


def circular_position(t_s: float) -> np.ndarray:
    n = math.sqrt(3.986004415e14 / ECL_RADIUS_M**3)
    u = n * t_s
    ci, si = math.cos(ECL_INC_RAD), math.sin(ECL_INC_RAD)
    co, so = math.cos(ECL_RAAN_RAD), math.sin(ECL_RAAN_RAD)
    p = np.array([co, so, 0.0])
    q = np.array([-so * ci, co * ci, si])
    return ECL_RADIUS_M * (math.cos(u) * p + math.sin(u) * q)


def crossings(level_fn, t_end: float) -> list[tuple[float, str]]:
    """Times where level_fn changes sign, by 1 s scan and bisection to 1e-6 s."""
    out = []
    t, f = 0.0, level_fn(0.0)
    while t < t_end:
        t2 = min(t + 1.0, t_end)
        f2 = level_fn(t2)
        if (f > 0) != (f2 > 0):
            a, b, fa = t, t2, f
            while b - a > 1e-6:
                m = 0.5 * (a + b)
                fm = level_fn(m)
                if (fm > 0) == (fa > 0):
                    a, fa = m, fm
                else:
                    b = m
            out.append((0.5 * (a + b), "down" if f > 0 else "up"))
        t, f = t2, f2
    return out


def main() -> None:
    rng = np.random.default_rng(13)
    rows = [HEAD + " density_harris_priester (positions and Sun in one body frame)",
            "pos_x_m,pos_y_m,pos_z_m,sun_x_m,sun_y_m,sun_z_m,density_kg_m3"]
    for h in [110e3, 200e3, 333e3, 400e3, 550e3, 650e3, 799e3, 990e3]:
        for _ in range(3):
            d = rng.normal(size=3)
            d /= np.linalg.norm(d)
            p = (bh.R_EARTH + h) * d
            rho = bh.density_harris_priester(p, SUN)
            rows.append(",".join(repr(float(x)) for x in (*p, *SUN, rho)))
    (HERE / "harris_priester_density.csv").write_text("\n".join(rows) + "\n")

    rows = [HEAD + " eclipse_conical", "pos_x_m,pos_y_m,pos_z_m,sun_x_m,sun_y_m,sun_z_m,sunlit_fraction"]
    t = 0.0
    while t < ECL_DURATION_S:
        p = circular_position(t)
        nu = bh.eclipse_conical(p, SUN)
        if 0.0 < nu < 1.0 or rng.random() < 0.02:
            rows.append(",".join(repr(float(x)) for x in (*p, *SUN, nu)))
        t += 0.5
    (HERE / "conical_shadow.csv").write_text("\n".join(rows) + "\n")

    lit = crossings(lambda s: (bh.eclipse_conical(circular_position(s), SUN) >= 1.0) - 0.5, ECL_DURATION_S)
    umbra = crossings(lambda s: bh.eclipse_conical(circular_position(s), SUN) - 1e-300, ECL_DURATION_S)
    rows = [HEAD + f" eclipse_conical on a circular orbit: radius {ECL_RADIUS_M!r} m, inclination "
            f"{ECL_INC_RAD!r} rad, node {ECL_RAAN_RAD!r} rad, GM 3.986004415e14, argument of latitude "
            "n t from the node at t = 0; Sun fixed at " + " ".join(repr(float(x)) for x in SUN) + " m",
            "event,t_s"]
    names = {("lit", "down"): "penumbra_entry", ("lit", "up"): "penumbra_exit",
             ("umbra", "down"): "umbra_entry", ("umbra", "up"): "umbra_exit"}
    events = [(t, names[("lit", d)]) for t, d in lit] + [(t, names[("umbra", d)]) for t, d in umbra]
    for t, name in sorted(events):
        rows.append(f"{name},{t!r}")
    (HERE / "eclipse_times.csv").write_text("\n".join(rows) + "\n")

    rows = [HEAD + " accel_solar_radiation_pressure (cr 1.3, area 0.04 m^2, mass 6.5 kg, p0 4.56e-6) "
            "and accel_drag (cd 2.2, area 0.04 m^2, mass 6.5 kg, density as given, body frame = "
            "inertial at this instant, rotation 7.292115e-5 rad/s about z)",
            "pos_x_m,pos_y_m,pos_z_m,vel_x_m_s,vel_y_m_s,vel_z_m_s,sun_x_m,sun_y_m,sun_z_m,density_kg_m3,"
            "srp_x_m_s2,srp_y_m_s2,srp_z_m_s2,drag_x_m_s2,drag_y_m_s2,drag_z_m_s2"]
    for _ in range(6):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        p = (bh.R_EARTH + 500e3) * d
        vdir = np.cross(d, rng.normal(size=3))
        v = 7600.0 * vdir / np.linalg.norm(vdir)
        rho = 1e-12 * (1 + rng.random())
        srp = bh.accel_solar_radiation_pressure(p, SUN, 6.5, 1.3, 0.04, 4.56e-6)
        drag = bh.accel_drag_for_body(np.concatenate([p, v]), rho, 6.5, 0.04, 2.2, np.eye(3),
                                      [0.0, 0.0, 7.292115e-5])
        rows.append(",".join(repr(float(x)) for x in (*p, *v, *SUN, rho, *srp, *drag)))
    (HERE / "srp_drag_accel.csv").write_text("\n".join(rows) + "\n")
    print("wrote", HERE)


if __name__ == "__main__":
    main()
