"""Drift of the filter's estimate through the paper's 360 s GPS blackout, measured against the
truth, under the onboard J2..J6 as truth and under the default full truth.

Run: `python3 validation/truth_world/blackout_drift.py [seeds] [psd ...]`
(default 10 seeds). One blackout [6000, 6360) s, after an orbit of filtering, no random
outages, 2 orbits of sk_ato1000 and sk_pco100 with hybrid navigation; each psd
[m/s^2/sqrt(Hz)] is also flown under the full truth as both spacecraft's white-acceleration
density. Drift = the largest change, during the blackout, of the estimation error from its
value at the last record with GPS. Prints per case the worst and median drift over the
seeds of the absolute chief position and of the relative position, beside the paper's 40 cm.
The blackout is the scenario key `navigation.gps.scheduled_outages_s`.
"""

from __future__ import annotations

import sys

import formflight as ff
import numpy as np
from _common import CHIEF_POS, columns, scenario

BLACKOUT_S = (6000.0, 6360.0)
EST_CHIEF_POS = [f"est_chief_pos_eci_{c}_m" for c in "xyz"]
EST_ERR_REL_POS = [f"est_err_rel_pos_eci_{c}_m" for c in "xyz"]


def drift_one(name: str, seed: int, *, full_truth: bool, accel_psd: float | None = None,
              correlation: float | None = None) -> dict:
    """Drift [m] of the absolute chief and relative position estimates through the blackout."""
    sc = scenario(name, full_truth=full_truth, orbits=2, accel_psd=accel_psd, correlation=correlation, outages=False,
                  scheduled_outages_s=[BLACKOUT_S])
    h = ff.run(sc, seed=seed).history
    t0, t1 = BLACKOUT_S
    i0, i1 = np.searchsorted(h["t_s"], [t0, t1 - 5.0])
    if h["gps_available"][i0 - 1] != 1 or h["gps_available"][i0:i1 + 1].any():
        raise RuntimeError("the records do not show the scheduled blackout")
    out = {}
    for key, err in (("abs", columns(h, EST_CHIEF_POS) - columns(h, CHIEF_POS)), ("rel", columns(h, EST_ERR_REL_POS))):
        out[key] = float(np.max(np.linalg.norm(err[i0:i1 + 1] - err[i0 - 1], axis=1)))
    out["rel_sigma_growth_m"] = float(h["est_rel_pos_sigma_m"][i1] - h["est_rel_pos_sigma_m"][i0 - 1])
    return out


def drift(name: str, seeds: int, **kw) -> dict:
    rows = [drift_one(name, s, **kw) for s in range(seeds)]
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


def main(argv: list[str]) -> dict:
    seeds = int(argv[0]) if argv else 10
    psds = [float(x) for x in argv[1:]]
    out = {}
    print(f"360 s blackout {BLACKOUT_S}, {seeds} seeds; drift of the estimate against the truth (paper: 40 cm)")
    for name in ("sk_ato1000", "sk_pco100"):
        for kw in [dict(full_truth=False), dict(full_truth=True)] + [dict(full_truth=True, accel_psd=q) for q in psds]:
            d = drift(name, seeds, **kw)
            truth = "full" if kw["full_truth"] else "J2..J6"
            q = kw.get("accel_psd") or 1e-8
            print(f"{name:10s} {truth:6s} q={q:.1e}  absolute chief: worst {d['abs'].max():.3g} m median "
                  f"{np.median(d['abs']):.3g} m   relative: worst {100 * d['rel'].max():.3g} cm median "
                  f"{100 * np.median(d['rel']):.3g} cm", flush=True)
            out[(name, truth, q)] = d
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
