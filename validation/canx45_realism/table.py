"""Table 1 of `formflight run canx45` with the spacecraft's realism switched on one part at
a time, then all together: the rigid-body attitude with its wheels, the nozzles (CNAPS's
cruciform with an offset centre of mass, off-pulsing, biases, misalignments and impulse
bits), separation tip-off rates and a dispersed spring separation (a 1-sigma draw of the
dispersions of validation/separation_dispersion/campaign.py). canx45's other conditions
(geometry-driven outages, J2..J6 truth = onboard model, GPS noise with the EKF) hold in
every row. Prints a markdown table (docs/validation/canx45_mission.md).

    python validation/canx45_realism/table.py [--seed N]
"""

from __future__ import annotations

import argparse

import formflight as ff
from formflight.mission import run_mission

# Assumed class values (docs/models/thruster_nozzles.md, attitude_dynamics.md,
# validation/separation_dispersion/campaign.py).
NOZZLES = dict(layout="cruciform", com_offset_body_m=[0.0, 0.003, -0.002], bias_sigma_frac=0.02,
               misalignment_sigma_deg=0.5, impulse_bit_sigma_n_s=2.5e-5)
TIP_OFF_DEG_S = [2.0, -3.0, 1.5]
# +1 sigma in magnitude and direction of the spring dispersions.
SPRINGS = dict(dv_each_m_s=0.08 * 1.05, along_track_m_s=0.026 + 0.0028, radial_tilt_deg=2.0)


def variant(dynamics=False, nozzles=False, tip_off=False, springs=False):
    sc = ff.load("canx45")
    upd = {}
    if dynamics or tip_off or nozzles:
        upd["attitude"] = sc.attitude.model_copy(update={"model": "dynamics"})
    if nozzles:
        upd["thruster"] = sc.thruster.model_copy(update={"nozzles": sc.thruster.nozzles.model_copy(update=NOZZLES)})
    sep = sc.phases[0]
    sep_upd = {}
    if tip_off:
        sep_upd["tip_off_rate_deg_s"] = TIP_OFF_DEG_S
    if springs:
        sep_upd.update(SPRINGS)
    if sep_upd:
        upd["phases"] = [sep.model_copy(update=sep_upd)] + list(sc.phases[1:])
    return sc.model_copy(update=upd)


ROWS = {
    "canx45 (kinematic attitude, ideal nozzle)": {},
    "+ rigid-body attitude and wheels": dict(dynamics=True),
    "+ nozzles (rigid body)": dict(nozzles=True),
    "+ tip-off (2, -3, 1.5) deg/s (rigid body)": dict(tip_off=True),
    "+ springs +1 sigma (kinematic)": dict(springs=True),
    "all of them": dict(dynamics=True, nozzles=True, tip_off=True, springs=True),
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=0)
    seed = ap.parse_args().seed
    cols = ["Separation", "1000 m ATO", "ATO -> ATO", "500 m ATO", "ATO -> PCO", "50 m PCO", "PCO -> PCO", "100 m PCO"]
    print("| variant | " + " | ".join(cols) + " | total dV | wheel peak |")
    print("|---" * (len(cols) + 3) + "|")
    for name, kw in ROWS.items():
        r = run_mission(variant(**kw), seed=seed)
        cells = []
        for p in r.phases:
            if p["kind"] == "formation":
                cells.append(f"{p['dv_per_orbit_m_s']:.4f} / {p['rms_tracking_error_m']:.4f}")
            else:
                cells.append(f"{p['dv_m_s']:.4f} / {p['overshoot_m']:.3f}")
        peak = r.wheel_momentum_peak_n_m_s
        print(f"| {name} | " + " | ".join(cells) + f" | {r.total_dv_m_s:.3f} | "
              + ("-" if peak is None else f"{peak:.2e}") + " |")
        for w in r.warnings:
            print(f"<!-- {name}: {w} -->")


if __name__ == "__main__":
    main()
