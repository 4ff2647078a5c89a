"""Paper Fig. 7: the chief's orbital rate from FIONA's 5 s backward difference of the
true anomaly (computed from the state, eqs. 15-16) against eq. 17, over one orbit in
J2..J6 gravity, for the CanX-4&5 worst-case orbit (perigee 550 km, apogee 900 km).

It asserts what the figure shows:
- in point-mass gravity the two methods agree (to the differencing lag, < 4e-7 rad/s);
- in J2..J6 gravity eq. 17 departs from the actual rate of the state's true anomaly by
  about 12 % of the mean motion, while the backward difference follows it to < 0.3 %.

Run:  python examples/orbital_rate_fig7.py [--output docs/figures/orbital_rate_fig7.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import formflight as ff  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from formflight import relative as rel  # noqa: E402
from formflight.elements import elements_to_state  # noqa: E402

PERIGEE_ALT_M, APOGEE_ALT_M = 550e3, 900e3
INTERVAL_S = 5.0


def rates(gravity: ff.Gravity) -> dict[str, np.ndarray]:
    """One orbit from perigee with RK4 at 1 s; rates in rad/s on the 1 s grid."""
    rp = gravity.radius + PERIGEE_ALT_M
    ra = gravity.radius + APOGEE_ALT_M
    a, e = 0.5 * (rp + ra), (ra - rp) / (ra + rp)
    x0 = elements_to_state(a, e, np.radians(98.0), 0.3, 0.5, 0.0, gravity=gravity)
    period = 2 * np.pi * np.sqrt(a**3 / gravity.mu)
    traj = ff.propagate(x0, period, integrator="rk4", step=1.0, gravity=gravity)
    nu, eq17 = rel.eq17_rate_of_states(traj.states, mu=gravity.mu)
    bd = rel.backward_difference_rate(traj.t, nu, interval_s=INTERVAL_S, rate0=eq17[0])
    actual = np.gradient(np.unwrap(nu), traj.t)
    keep = slice(int(INTERVAL_S), -1)  # after the first difference; drop the one-sided end
    return {"t_s": traj.t[keep], "bd": bd[keep], "eq17": eq17[keep], "actual": actual[keep],
            "n": np.sqrt(gravity.mu / a**3), "e": e}


def main(output: Path) -> dict[str, float]:
    pm = rates(ff.Gravity.point_mass())
    j6 = rates(ff.Gravity.egm2008(6))
    figures = {
        "point_mass_bd_minus_eq17_rad_s": float(np.abs(pm["bd"] - pm["eq17"]).max()),
        "j2j6_bd_minus_eq17_rad_s": float(np.abs(j6["bd"] - j6["eq17"]).max()),
        "j2j6_eq17_error_rad_s": float(np.abs(j6["eq17"] - j6["actual"]).max()),
        "j2j6_bd_error_rad_s": float(np.abs(j6["bd"] - j6["actual"]).max()),
        "n_rad_s": float(j6["n"]),
    }
    assert figures["point_mass_bd_minus_eq17_rad_s"] < 4e-7
    assert figures["j2j6_eq17_error_rad_s"] > 0.1 * figures["n_rad_s"]
    assert figures["j2j6_bd_error_rad_s"] < 3e-3 * figures["n_rad_s"]
    assert figures["j2j6_bd_minus_eq17_rad_s"] > 300 * figures["point_mass_bd_minus_eq17_rad_s"]

    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, height_ratios=(2, 1))
    t_min = j6["t_s"] / 60.0
    ax.plot(t_min, j6["eq17"], label="eq. 17 (osculating a, e; nu from state)", lw=1.6)
    ax.plot(t_min, j6["bd"], label=f"backward difference every {INTERVAL_S:.0f} s", lw=1.0)
    ax.set_ylabel("orbital rate nu_dot_rad_s")
    ax.set_title(f"Chief orbital rate over one orbit, J2..J6 (e = {j6['e']:.4f}, 550 x 900 km)")
    ax.legend(loc="upper right")
    ax.grid(alpha=0.3)
    ax2.plot(t_min, (j6["eq17"] - j6["actual"]) / j6["n"], label="eq. 17 - actual", lw=1.2)
    ax2.plot(t_min, (j6["bd"] - j6["actual"]) / j6["n"], label="backward difference - actual", lw=1.0)
    ax2.set_xlabel("time since perigee t_min")
    ax2.set_ylabel("error / n")
    ax2.legend(loc="upper right")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    output.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(output, dpi=120)
    plt.close(fig)
    return figures


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--output", type=Path, default=Path("docs/figures/orbital_rate_fig7.png"))
    args = p.parse_args()
    for k, v in main(args.output).items():
        print(f"{k} = {v:.4e}")
