"""Unmodelled acceleration: the default full truth minus the onboard J2..J6 along the orbit.

Run: `python3 validation/truth_world/accel_budget.py [scenario] [orbits]`
(default sk_ato1000, 3 orbits). Prints, for the chief, the deputy (coasting records only) and
their difference, the RMS per GCRF axis and in 3D of a_truth - a_onboard, its correlation time
and the white-acceleration density the tuning rule of docs/models/formation_ekf.md derives.

Method: from each recorded truth state x(t) the onboard model (EGM2008 J2..J6, pole along
GCRF z, RK4 1 s) is propagated over one record period h; the truth's state at t + h differs
from it by r_truth - r_onboard = a_diff h^2 / 2 + da_diff/dt h^3 / 6 + O(h^4), so
2 (r_truth - r_onboard) / h^2 is a_diff at t + h/3 to O(h^2). The deputy's records with a firing in [t, t + h] are left out.
"""

from __future__ import annotations

import sys

import formflight as ff
import numpy as np
from _common import CHIEF_POS, CHIEF_VEL, DEPUTY_POS, DEPUTY_VEL, columns, scenario
from formflight.scenario.truth import Truth


def accel_difference(history: dict) -> dict:
    """a_truth - a_onboard [m/s^2] (N-1, 3) for chief and deputy, and the coasting mask."""
    t = history["t_s"]
    h = float(np.diff(t)[0])
    if not np.allclose(np.diff(t), h):
        raise ValueError("records must be evenly spaced")
    out = {"t_s": t[:-1] + h / 3, "h_s": h}
    g = ff.Gravity.egm2008(6)
    for name, pos, vel in (("chief", CHIEF_POS, CHIEF_VEL), ("deputy", DEPUTY_POS, DEPUTY_VEL)):
        x = np.hstack([columns(history, pos), columns(history, vel)])
        pred = ff.propagate_batch(x[:-1], h, step=1.0, gravity=g, threads=1)
        out[name] = 2.0 * (x[1:, :3] - pred[:, :3]) / h ** 2
    thrust = history["thrusting"].astype(bool)
    out["coasting"] = ~(thrust[:-1] | thrust[1:])
    return out


def correlation_time_s(a: np.ndarray, dt: float) -> float:
    """Integral of the normalised autocorrelation of each axis (mean removed) up to its first
    zero (trapezoidal, the zero interpolated), averaged over the axes weighted by their variance."""
    num = den = 0.0
    for k in range(a.shape[1]):
        x = a[:, k] - a[:, k].mean()
        var = float(x @ x) / len(x)
        if var == 0.0:
            continue
        f = np.fft.rfft(x, 2 * len(x))
        r = np.fft.irfft(f * np.conj(f))[: len(x)] / (var * np.arange(len(x), 0, -1))
        i = int(np.argmax(r <= 0.0)) or len(r)
        # Trapezoids up to the last positive lag, then the triangle to the interpolated zero.
        area = float(np.sum(r[:i]) - 0.5 * r[0] - 0.5 * r[i - 1]) * dt
        if i < len(r):
            area += 0.5 * r[i - 1] * dt * r[i - 1] / (r[i - 1] - r[i])
        num += var * area
        den += var
    return num / den if den > 0.0 else 0.0


def white_psd(a: np.ndarray, dt: float) -> tuple[float, float, float]:
    """(per-axis RMS [m/s^2], correlation time [s], density sqrt(2 sigma^2 tau) [m/s^2/sqrt(Hz)]):
    the white noise with the low-frequency power of a first-order Gauss-Markov process of
    that variance and time constant."""
    sigma = float(np.sqrt(np.mean(a ** 2)))  # per axis, mean included: a bias is unmodelled too
    tau = correlation_time_s(a, dt)
    return sigma, tau, float(np.sqrt(2.0 * sigma ** 2 * tau))


OFF = dict(sun=False, moon=False, drag="none", srp=False)
PARTS = {
    "field 20x20 only": Truth(**OFF),
    "J2..J6 about the ITRF pole": Truth(gravity_degree=6, gravity_order=0, **OFF),
    "Sun and Moon only": Truth(gravity_degree=6, gravity_order=0, **{**OFF, "sun": True, "moon": True}),
    "drag only": Truth(gravity_degree=6, gravity_order=0, **{**OFF, "drag": "harris_priester"}),
    "SRP only": Truth(gravity_degree=6, gravity_order=0, **{**OFF, "srp": True}),
}


def budget(name: str = "sk_ato1000", orbits: int = 3, seed: int = 0, truth: Truth | None = None,
           full_truth: bool = True) -> dict:
    """RMS, correlation time and white density of truth - onboard for chief, deputy, difference."""
    sc = scenario(name, full_truth=full_truth, orbits=orbits, mode="perfect", truth=truth)
    r = ff.run(sc, seed=seed)
    d = accel_difference(r.history)
    coast = d["coasting"]
    parts = {"chief": d["chief"], "deputy": d["deputy"][coast],
             "differential": (d["deputy"] - d["chief"])[coast]}
    rows = {}
    for k, a in parts.items():
        dt = d["h_s"]
        sigma, tau, q = white_psd(a, dt)
        rows[k] = dict(rms_axes_m_s2=np.sqrt(np.mean(a ** 2, axis=0)), rms_3d_m_s2=float(np.sqrt(np.mean(np.sum(a ** 2, 1)))),
                       sigma_m_s2=sigma, tau_s=tau, psd_m_s2_sqrt_hz=q, samples=len(a))
    return rows


def _print(title: str, rows: dict) -> None:
    print(title)
    print("  part          RMS x, y, z [m/s^2]                 3D [m/s^2]  sigma/axis  tau [s]  sqrt(2 s^2 tau)")
    for k, v in rows.items():
        ax = ", ".join(f"{x:.2e}" for x in v["rms_axes_m_s2"])
        print(f"  {k:13s} {ax:35s} {v['rms_3d_m_s2']:.2e}    {v['sigma_m_s2']:.2e}   {v['tau_s']:7.0f}  {v['psd_m_s2_sqrt_hz']:.2e}")


def main(argv: list[str]) -> dict:
    name = argv[0] if argv else "sk_ato1000"
    orbits = int(argv[1]) if len(argv) > 1 else 3
    rows = budget(name, orbits)
    _print(f"{name}, {orbits} orbits, default full truth minus onboard J2..J6 (GCRF z pole)", rows)
    _print("method floor: J2..J6 truth minus the same onboard model", budget(name, orbits, full_truth=False))
    for part, truth in PARTS.items():
        _print(f"{part} (truth) minus onboard J2..J6", budget(name, orbits, truth=truth))
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])
