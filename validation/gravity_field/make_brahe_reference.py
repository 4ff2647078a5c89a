"""Reference accelerations of the EGM2008 field from brahe, for formflight's gravity field.

brahe (PyPI) evaluates the same EGM2008 coefficients with its Clenshaw-summation kernel,
an algorithm independent of formflight's normalized Cunningham V/W recursion. Points are
body-fixed positions from 300 km altitude to beyond GEO, including one over the pole;
each is evaluated at several degree x order truncations.

Run:  pip install brahe && python validation/gravity_field/make_brahe_reference.py
Writes validation/gravity_field/brahe_accel_body.csv.
"""

from __future__ import annotations

from pathlib import Path

import brahe
import numpy as np

OUT = Path(__file__).resolve().parent / "brahe_accel_body.csv"
POSITIONS_M = [
    (6_678_136.3, 0.0, 0.0),
    (4.1e6, -3.3e6, 4.4e6),
    (-2.0e6, 1.5e6, -6.6e6),
    (1.0, -2.0, 7.0e6),
    (-5.1e6, -4.4e6, 1.2e6),
    (2.6e7, 3.0e7, 1.0e6),
]
TRUNCATIONS = [(0, 0), (2, 0), (6, 0), (8, 3), (20, 20), (40, 17), (70, 70)]


def main() -> None:
    model = brahe.GravityModel.from_model_type(brahe.GravityModelType.EGM2008_120)
    rows = [
        f"# brahe {brahe.__version__}, GravityModel EGM2008_120 (tide-free, fully normalized), "
        "compute_spherical_harmonics_clenshaw; body-fixed frame, central term included",
        "degree,order,pos_x_m,pos_y_m,pos_z_m,acc_x_m_s2,acc_y_m_s2,acc_z_m_s2",
    ]
    for n, m in TRUNCATIONS:
        for p in POSITIONS_M:
            a = model.compute_spherical_harmonics_clenshaw(np.array(p), n, m)
            rows.append(",".join([str(n), str(m)] + [repr(float(x)) for x in (*p, *a)]))
    OUT.write_text("\n".join(rows) + "\n")
    print(f"wrote {OUT} ({len(rows) - 2} rows)")


if __name__ == "__main__":
    main()
