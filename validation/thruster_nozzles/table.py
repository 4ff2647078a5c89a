"""canx45 under the rigid-body attitude with the nozzle model switched on one part at a
time: the centre-of-mass offset untrimmed and trimmed (off-pulsing), then the nozzles'
bias, misalignment and impulse-bit errors. Prints the Table 1 rows of each variant, the
total dV and the largest wheel momentum (docs/models/thruster_nozzles.md).

    python validation/thruster_nozzles/table.py [--orbits N]
"""

from __future__ import annotations

import argparse
import time

import formflight as ff
from formflight.mission import run_mission

# Assumed CanX-4&5-class values (documented on the model page).
COM = [0.0, 0.003, -0.002]
ERRORS = dict(bias_sigma_frac=0.02, misalignment_sigma_deg=0.5, impulse_bit_sigma_n_s=2.5e-5)
VARIANTS = {
    "ideal nozzle": {"layout": "ideal"},
    "cruciform, CoM offset, untrimmed": {"layout": "cruciform", "com_offset_body_m": COM, "off_pulsing": False},
    "cruciform, CoM offset, off-pulsing": {"layout": "cruciform", "com_offset_body_m": COM},
    "+ bias 2 % only": {"layout": "cruciform", "com_offset_body_m": COM, "bias_sigma_frac": 0.02},
    "+ misalignment 0.5 deg only": {"layout": "cruciform", "com_offset_body_m": COM, "misalignment_sigma_deg": 0.5},
    "+ impulse bits 25 uN s only": {"layout": "cruciform", "com_offset_body_m": COM, "impulse_bit_sigma_n_s": 2.5e-5},
    "+ bias, misalignment, impulse bits (uncalibrated)": {"layout": "cruciform", "com_offset_body_m": COM, **ERRORS},
    "+ calibrated to 20 %": {"layout": "cruciform", "com_offset_body_m": COM, **ERRORS,
                             "calibration_residual_frac": 0.2},
}


def scenario(nozzles: dict, orbits: int | None):
    sc = ff.load("canx45")
    att = sc.attitude.model_copy(update={"model": "dynamics"})
    thr = sc.thruster.model_copy(update={"nozzles": sc.thruster.nozzles.model_copy(update=nozzles)})
    sc = sc.model_copy(update={"attitude": att, "thruster": thr})
    if orbits is not None:
        phases = [p.model_copy(update={"orbits": orbits}) if p.kind == "formation" else p for p in sc.phases]
        sc = sc.model_copy(update={"phases": phases})
    return sc


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--orbits", type=int, default=None, help="orbits per formation (default the scenario's)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    for name, nozzles in VARIANTS.items():
        t0 = time.perf_counter()
        r = run_mission(scenario(nozzles, args.orbits), seed=args.seed)
        print(f"## {name}  ({time.perf_counter() - t0:.1f} s)")
        for p in r.phases:
            err = p["rms_tracking_error_m"] if p["kind"] == "formation" else p["overshoot_m"]
            mx = p["max_tracking_error_m"] if p["kind"] == "formation" else None
            print(f"  {p['name']:<12} dV {p['dv_m_s']:.4f} m/s  error {err if err is None else round(err, 4)}"
                  + ("" if mx is None else f" (max {mx:.4f})"))
        print(f"  total dV {r.total_dv_m_s:.4f} m/s, wheel momentum peak {r.wheel_momentum_peak_n_m_s:.2e} N m s")
        for w in r.warnings:
            print("  warning:", w[:160])


if __name__ == "__main__":
    main()
