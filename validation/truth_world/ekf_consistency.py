"""EKF consistency and relative-position accuracy under the default full truth and under the
onboard J2..J6 as truth, over seeded Monte Carlo runs of the paper's navigation.

Run: `python3 validation/truth_world/ekf_consistency.py [scenario] [runs] [orbits] [psd[:rho] ...]`
(default sk_ato1000, 50 runs of 10 orbits, seeds 0..runs-1, hybrid navigation; each
psd [m/s^2/sqrt(Hz)] is flown under the full truth as both spacecraft's white-acceleration
density, with their correlation rho (navigation.ekf.accel_noise_correlation, default 0;
`rule` for the tuning rule's 1 - q_rel^2 / (2 psd^2) with the budget's q_rel = RULE_Q_REL)). Prints per case: the 12-state ANEES mean, its 95 % chi-square bounds and the fraction
of record times inside them (after the first half orbit), the relative-position and absolute
chief-position estimation errors (3D RMS), and the station-keeping dV per orbit.
"""

from __future__ import annotations

import sys

import formflight as ff
import numpy as np
from _common import CHIEF_POS, columns, scenario
from scipy.stats import chi2

EST_CHIEF_POS = [f"est_chief_pos_eci_{c}_m" for c in "xyz"]
EST_ERR_REL_POS = [f"est_err_rel_pos_eci_{c}_m" for c in "xyz"]
STATES = 12
# The differential white-acceleration density of the budget (accel_budget.py, sk_ato1000 under
# the default full truth) [m/s^2/sqrt(Hz)].
RULE_Q_REL = 5.9e-7


def rule_correlation(q_abs: float, q_rel: float) -> float:
    """The correlation rho that gives two white accelerations of density `q_abs` each the
    difference density `q_rel`: q_rel^2 = 2 q_abs^2 (1 - rho)."""
    return 1.0 - q_rel**2 / (2.0 * q_abs**2)


def campaign(*, full_truth: bool, runs: int = 50, orbits: int = 10, accel_psd: float | None = None,
             correlation: float | None = None, name: str = "sk_ato1000", skip_orbits: float = 0.5) -> dict:
    """ANEES against its two-sided 95 % bounds, estimation errors and dV over seeds 0..runs-1."""
    sc = scenario(name, full_truth=full_truth, orbits=orbits, accel_psd=accel_psd, correlation=correlation)
    nees, rel, absolute, dv = [], [], [], []
    t = np.empty(0)
    for seed in range(runs):
        r = ff.run(sc, seed=seed)
        h = r.history
        t = h["t_s"]
        nees.append(h["nees"])
        rel.append(np.sum(columns(h, EST_ERR_REL_POS) ** 2, axis=1))
        absolute.append(np.sum((columns(h, EST_CHIEF_POS) - columns(h, CHIEF_POS)) ** 2, axis=1))
        dv.append(r.summary["dv_m_s"] / orbits)
    keep = t >= skip_orbits * sc.chief.period_s()
    avg = np.mean(nees, axis=0)[keep]
    lo, hi = chi2.ppf(0.025, STATES * runs) / runs, chi2.ppf(0.975, STATES * runs) / runs
    return dict(name=name, full_truth=full_truth, accel_psd=sc.navigation.ekf.chief_accel_noise_m_s2_per_sqrt_hz,
                correlation=sc.navigation.ekf.accel_noise_correlation,
                runs=runs, orbits=orbits, lower=float(lo), upper=float(hi), anees_mean=float(avg.mean()),
                anees_median=float(np.median(avg)), fraction_inside=float(np.mean((avg >= lo) & (avg <= hi))),
                rel_pos_rms_m=float(np.sqrt(np.mean(np.array(rel)[:, keep]))),
                abs_pos_rms_m=float(np.sqrt(np.mean(np.array(absolute)[:, keep]))),
                dv_per_orbit_m_s=float(np.mean(dv)))


def line(c: dict) -> str:
    truth = "full" if c["full_truth"] else "J2..J6"
    return (f"{c['name']:10s} {truth:7s} q={c['accel_psd']:.1e} rho=1-{1 - c['correlation']:.3g}  ANEES mean {c['anees_mean']:.4g} median {c['anees_median']:.4g} "
            f"bounds [{c['lower']:.2f}, {c['upper']:.2f}] inside {100 * c['fraction_inside']:.1f} %  "
            f"rel pos {100 * c['rel_pos_rms_m']:.2f} cm  abs pos {c['abs_pos_rms_m']:.3g} m  "
            f"dV {1000 * c['dv_per_orbit_m_s']:.2f} mm/s/orbit")


def main(argv: list[str]) -> list[dict]:
    name = argv.pop(0) if argv and not argv[0][0].isdigit() else "sk_ato1000"
    runs = int(argv[0]) if argv else 50
    orbits = int(argv[1]) if len(argv) > 1 else 10
    cases = []
    for arg in argv[2:]:
        q_text, _, rho_text = arg.partition(":")
        q = float(q_text)
        rho = rule_correlation(q, RULE_Q_REL) if rho_text == "rule" else float(rho_text or 0.0)
        cases.append(dict(full_truth=True, accel_psd=q, correlation=rho))
    out = []
    for kw in [dict(full_truth=False), dict(full_truth=True)] + cases:
        c = campaign(runs=runs, orbits=orbits, name=name, **kw)
        print(line(c), flush=True)
        out.append(c)
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
