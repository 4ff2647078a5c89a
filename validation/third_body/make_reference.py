"""Third-body perturbing accelerations in 50-digit arithmetic, the reference for
formflight's Battin-form evaluation (crates/formflight-core/src/dynamics/third_body.rs).

The direct difference GM [(s - r)/|s - r|^3 - s/|s|^3] cancels catastrophically in double
precision when r << s; in 50-digit decimal arithmetic it keeps about 40 digits, so it is an
independent reference. Inputs are exact binary doubles (written with repr), so both sides
start from identical numbers.

Run:  python validation/third_body/make_reference.py   (standard library only)
Writes validation/third_body/high_precision_reference.csv.
"""

from __future__ import annotations

from decimal import Decimal, getcontext
from pathlib import Path

getcontext().prec = 50
OUT = Path(__file__).resolve().parent / "high_precision_reference.csv"
SUN_GM = 1.327124400412794e20
MOON_GM = 4.902800118e12
CASES = [
    (SUN_GM, (6.9e6, 0.0, 1.0e5), (1.0e11, 1.1e11, -0.2e11)),
    (SUN_GM, (-4.1e6, 3.3e6, -4.4e6), (-1.2e11, 0.8e11, 0.35e11)),
    (SUN_GM, (4.2164e7, 0.0, 0.0), (1.47e11, 0.0, 0.0)),
    (SUN_GM, (1.0, 2.0, 7.0e6), (0.3e11, -1.45e11, 0.1e11)),
    (MOON_GM, (6.9e6, 0.0, 1.0e5), (3.8e8, 0.2e8, 0.5e8)),
    (MOON_GM, (-4.1e6, 3.3e6, -4.4e6), (-2.9e8, 2.4e8, -0.9e8)),
    (MOON_GM, (4.2164e7, 0.0, 0.0), (-3.6e8, 0.0, 1.0e8)),
    (MOON_GM, (1.0, 2.0, 7.0e6), (0.0, 4.0e8, 0.0)),
]


def accel(gm: float, r: tuple, s: tuple) -> list[Decimal]:
    g = Decimal(gm)
    rd = [Decimal(x) for x in r]
    sd = [Decimal(x) for x in s]
    d = [si - ri for si, ri in zip(sd, rd)]
    dn = sum(x * x for x in d).sqrt()
    sn = sum(x * x for x in sd).sqrt()
    return [g * (di / dn**3 - si / sn**3) for di, si in zip(d, sd)]


def main() -> None:
    rows = [
        "# direct difference in 50-digit decimal arithmetic (Python decimal); inputs exact doubles",
        "gm_m3_s2,r_x_m,r_y_m,r_z_m,s_x_m,s_y_m,s_z_m,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2",
    ]
    for gm, r, s in CASES:
        a = accel(gm, r, s)
        rows.append(",".join(repr(float(x)) for x in (gm, *r, *s, *a)))
    OUT.write_text("\n".join(rows) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
