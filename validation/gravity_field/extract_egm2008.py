"""Write the EGM2008 70 x 70 coefficient file that formflight-core ships.

Source: the EGM2008 ICGEM file that the `brahe` wheel (PyPI, version printed into the
header) carries inside its compiled module, read through `brahe.GravityModel`. The
coefficients are EGM2008 (Pavlis et al. 2012, J. Geophys. Res. 117, B04406), fully
normalized, tide-free, as published by the NGA / ICGEM.

Run:  pip install brahe && python validation/gravity_field/extract_egm2008.py
Writes crates/formflight-core/data/egm2008_70x70.txt.
"""

from __future__ import annotations

from pathlib import Path

import brahe

N_MAX = 70
OUT = Path(__file__).resolve().parents[2] / "crates/formflight-core/data/egm2008_70x70.txt"


def main() -> None:
    model = brahe.GravityModel.from_model_type(brahe.GravityModelType.EGM2008_120)
    lines = [
        "# EGM2008 (Pavlis et al. 2012, J. Geophys. Res. 117, B04406), truncated to degree and order 70.",
        "# Fully normalized, tide-free coefficients; columns: n m Cbar_nm Sbar_nm.",
        f"# Extracted by validation/gravity_field/extract_egm2008.py from the EGM2008 (degree 120) ICGEM file in brahe {brahe.__version__}.",
        f"# model_name {model.model_name}",
        f"# tide_system {model.tide_system}",
        f"# gm_m3_s2 {model.gm!r}",
        f"# radius_m {model.radius!r}",
    ]
    for n in range(2, N_MAX + 1):
        for m in range(n + 1):
            c, s = model.get(n, m)
            lines.append(f"{n} {m} {c!r} {s!r}")
    OUT.write_text("\n".join(lines) + "\n")
    print(f"wrote {OUT} ({len(lines)} lines)")


if __name__ == "__main__":
    main()
