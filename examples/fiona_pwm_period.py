"""PWM period sweep with attitude prediction on and off (Eyer et al. 2010, section 6).

Shows: the loop goes unstable just above 155 s (the paper's figure), where the sampled
loop Phi(T)(I - T B K) loses stability; without prediction the penalty in tracking error
and dV grows with the period.
"""

from __future__ import annotations

import sys

import matplotlib.pyplot as plt
from _common import out_dir
from formflight.fiona.studies import (
    instability_period_s,
    pwm_period_sweep,
    sampled_loop_stability_limit_s,
)

PERIODS = [20, 40, 65, 100, 130, 150, 155, 160, 180, 200, 240]


def main(argv=None):
    d = out_dir(argv)
    recs = pwm_period_sweep(PERIODS, orbits=6)
    limit = sampled_loop_stability_limit_s()
    t_unstable = instability_period_s(recs)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for pred, style in ((True, "o-"), (False, "s--")):
        rows = [r for r in recs if r["prediction"] == pred]
        lab = "prediction on" if pred else "prediction off"
        ax[0].plot([r["pwm_period_s"] for r in rows], [r["rms_tracking_error_m"] for r in rows], style, label=lab)
        ax[1].plot([r["pwm_period_s"] for r in rows], [r["dv_per_orbit_m_s"] for r in rows], style, label=lab)
    for a in ax:
        a.axvline(limit, color="k", lw=0.8, ls=":", label=f"sampled-loop limit {limit:.1f} s")
        a.axvline(155, color="r", lw=0.8, ls="-.", label="paper: 155 s")
        a.set_xlabel("pwm_period_s [s]")
        a.legend(fontsize=8)
    ax[0].set_ylabel("rms_tracking_error_m [m]")
    ax[1].set_ylabel("dv_per_orbit_m_s [m/s]")
    ax[1].set_yscale("log")
    fig.suptitle("1000 m ATO, 6 orbits, perfect navigation")
    fig.tight_layout()
    fig.savefig(d / "fiona_pwm_period.png", dpi=110)
    plt.close(fig)
    print(f"sampled-loop stability limit {limit:.2f} s; simulated loop unstable from {t_unstable:.0f} s (paper: 155 s)")
    assert abs(limit - 155.0) < 1.5 and 155.0 <= t_unstable <= 160.0
    on = {r["pwm_period_s"]: r for r in recs if r["prediction"]}
    off = {r["pwm_period_s"]: r for r in recs if not r["prediction"]}
    stable = [t for t in PERIODS if t < 150]
    pen = [off[t]["rms_tracking_error_m"] - on[t]["rms_tracking_error_m"] for t in stable]
    assert all(b > a for a, b in zip(pen, pen[1:])), pen
    return dict(limit_s=limit, unstable_s=t_unstable, records=recs)


if __name__ == "__main__":
    main(sys.argv[1:])
