"""Make the Orekit reference trajectory that tests/test_foundation_reference.py compares with.

Orekit (orekit-jpype) propagates one spacecraft for 10 orbits under point-mass gravity plus
the EGM2008 zonal harmonics J2..J6, with the same GM, radius and coefficients as
formflight's default `Gravity.egm2008(6)`, using its own DOP853 integrator at tight
tolerances. The coefficients are handed to Orekit as a small ICGEM file written here, so
no Orekit data archive is needed; the body frame is EME2000 itself (a zonal field is
symmetric about the pole, so Earth rotation does not enter).

Run:  python validation/orekit/make_reference.py   (needs `pip install orekit-jpype`)
Writes validation/orekit/egm2008_zonal6_10orbits.csv (t_s and EME2000 state columns).
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import orekit_jpype

HERE = Path(__file__).resolve().parent
OUT = HERE / "egm2008_zonal6_10orbits.csv"

# EGM2008 (Pavlis et al. 2012, tide-free): GM, equatorial radius, fully normalized Cbar_n0.
GM = 3.986004415e14
RADIUS = 6378136.3
CBAR = {2: -4.84165143790815e-4, 3: 9.57161207093473e-7, 4: 5.39965866638991e-7,
        5: 6.86702913736681e-8, 6: -1.49953927978527e-7}

# Initial osculating elements (the case of bench/rust and bench/bench_propagation.py).
A_M = RADIUS + 650e3
E = 0.001
INC = math.radians(98.0)
RAAN, ARGP, NU = 0.3, 0.5, 0.1
N_ORBITS = 10
OUTPUT_STEP_S = 300.0
# Integrator settings: DOP853, relative tolerance, absolute tolerances [m] and [m/s].
REL_TOL = 1e-13
ABS_TOL_POS_M = 1e-8
ABS_TOL_VEL_M_S = 1e-11


def write_icgem(path: Path) -> None:
    lines = [
        "begin_of_head",
        "product_type gravity_field",
        "modelname EGM2008_zonal_J2_J6",
        f"earth_gravity_constant {GM:.10e}",
        f"radius {RADIUS:.4f}",
        "max_degree 6",
        "errors no",
        "norm fully_normalized",
        "tide_system tide_free",
        "end_of_head",
        f"gfc 0 0 {1.0:.15e} {0.0:.15e}",
    ]
    for n in range(1, 7):
        for m in range(0, n + 1):
            c = CBAR.get(n, 0.0) if m == 0 else 0.0
            lines.append(f"gfc {n} {m} {c:.15e} {0.0:.15e}")
    path.write_text("\n".join(lines) + "\n")


def main() -> None:
    orekit_jpype.initVM()
    from java.io import File
    from org.hipparchus.ode.nonstiff import DormandPrince853Integrator
    from org.orekit.data import DataContext, DirectoryCrawler
    from org.orekit.forces.gravity import HolmesFeatherstoneAttractionModel
    from org.orekit.forces.gravity.potential import GravityFieldFactory, ICGEMFormatReader
    from org.orekit.frames import FramesFactory
    from org.orekit.orbits import KeplerianOrbit, OrbitType, PositionAngleType
    from org.orekit.propagation import SpacecraftState
    from org.orekit.propagation.numerical import NumericalPropagator
    from org.orekit.time import AbsoluteDate, TimeScalesFactory

    tmp = Path(tempfile.mkdtemp(prefix="orekit_data_"))
    write_icgem(tmp / "egm2008_zonal6.gfc")
    DataContext.getDefault().getDataProvidersManager().addProvider(DirectoryCrawler(File(str(tmp))))
    GravityFieldFactory.clearPotentialCoefficientsReaders()
    GravityFieldFactory.addPotentialCoefficientsReader(
        ICGEMFormatReader("^.*\\.gfc$", False, TimeScalesFactory.getTT()))
    provider = GravityFieldFactory.getNormalizedProvider(6, 0)
    assert abs(provider.getMu() - GM) == 0.0 and abs(provider.getAe() - RADIUS) == 0.0

    frame = FramesFactory.getEME2000()
    epoch = AbsoluteDate.J2000_EPOCH
    orbit0 = KeplerianOrbit(A_M, E, INC, ARGP, RAAN, NU, PositionAngleType.TRUE, frame, epoch, GM)
    period = orbit0.getKeplerianPeriod()

    integ = DormandPrince853Integrator(1e-6, 600.0,
                                       # Orekit integrates the mass as a 7th state.
                                       [ABS_TOL_POS_M] * 3 + [ABS_TOL_VEL_M_S] * 3 + [1e-9],
                                       [REL_TOL] * 7)
    prop = NumericalPropagator(integ)
    prop.setOrbitType(OrbitType.CARTESIAN)
    prop.setMu(GM)
    prop.addForceModel(HolmesFeatherstoneAttractionModel(frame, provider))
    prop.setInitialState(SpacecraftState(orbit0))

    duration = N_ORBITS * period
    n_out = int(math.floor(duration / OUTPUT_STEP_S))
    times = [k * OUTPUT_STEP_S for k in range(n_out + 1)] + [duration]
    rows = []
    for t in times:
        pv = prop.propagate(epoch.shiftedBy(float(t))).getPVCoordinates(frame)
        p, v = pv.getPosition(), pv.getVelocity()
        rows.append((t, p.getX(), p.getY(), p.getZ(), v.getX(), v.getY(), v.getZ()))

    header = "t_s,pos_eci_x_m,pos_eci_y_m,pos_eci_z_m,vel_eci_x_m_s,vel_eci_y_m_s,vel_eci_z_m_s"
    with OUT.open("w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(f"{x:.17g}" for x in r) + "\n")
    print(f"wrote {OUT} ({len(rows)} rows, {N_ORBITS} orbits = {duration:.6f} s)")


if __name__ == "__main__":
    main()
