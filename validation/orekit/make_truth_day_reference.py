"""Orekit reference for one day of LEO flight under formflight's truth force model.

Orekit (orekit-jpype) propagates one spacecraft for 86,400 s under the same model that
formflight's `TruthForces` applies, in the same simple world as formflight's
`UniformRotationEnvironment` (the Earth turning uniformly about GCRF z, the Sun and Moon
fixed in GCRF), so every input is identical on both sides:
- gravity: EGM2008 20 x 20 from formflight's shipped coefficient file, handed to Orekit as
  an ICGEM file (`HolmesFeatherstoneAttractionModel` in the rotating body frame + central term);
- Sun and Moon point masses (`ThirdBodyAttraction` with formflight's GM values);
- drag: Harris-Priester (Orekit's table, n = 6, WGS84 ellipsoid), atmosphere co-rotating,
  cannonball (`IsotropicDrag`);
- SRP: conical shadow (`ConicallyShadowedLightFluxModel`, Sun radius 6.957e8 m, Earth radius
  6378136.3 m, P = 4.56e-6 N/m^2 at 1 AU), cannonball (`IsotropicRadiationSingleCoefficient`).
The body frame is a Python `TransformProvider`; the Sun and Moon are frames translated from
GCRF, seen through `FrameAdapter`. No Orekit data archive is used.

Run:  pip install orekit-jpype && python validation/orekit/make_truth_day_reference.py
Writes validation/orekit/truth_day_leo.csv.
"""

from __future__ import annotations

import importlib.metadata
import math
import os
import tempfile
import time
from pathlib import Path

import orekit_jpype

HERE = Path(__file__).resolve().parent
# FORMFLIGHT_OMIT="drag,srp" leaves forces out (an ablation written beside the reference).
OMIT = {x for x in os.environ.get("FORMFLIGHT_OMIT", "").split(",") if x}
OUT = HERE / ("truth_day_leo.csv" if not OMIT else f"/tmp/truth_day_leo_no_{'_'.join(sorted(OMIT))}.csv")
COEFFS = HERE.parents[1] / "crates/formflight-core/data/egm2008_70x70.txt"

DEGREE = 20
GM = 3.986004415e14
RADIUS = 6378136.3
SUN_GM = 1.327124400412794e20
MOON_GM = 4.902800118e12
SUN_RADIUS_M = 6.957e8
AU_M = 149_597_870_700.0
P_1AU = 4.56e-6
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
# The simple world (formflight UniformRotationEnvironment).
THETA0_RAD = 1.0
RATE_RAD_S = 7.292115e-5
SUN_POS_M = (1.2e11, -0.8e11, 0.35e11)
MOON_POS_M = (-2.9e8, 2.4e8, -0.9e8)
# Spacecraft (a CanX-4&5-sized cannonball) and orbit.
MASS_KG = 6.5
AREA_M2 = 0.04
CD = 2.2
CR = 1.3
HP_EXPONENT = 6.0
A_M = RADIUS + 500e3
E, INC, RAAN, ARGP, NU = 0.001, math.radians(97.4), 0.3, 0.5, 0.1
DURATION_S = 86_400.0
OUTPUT_STEP_S = 600.0
REL_TOL = 1e-13
ABS_TOL_POS_M = 1e-8
ABS_TOL_VEL_M_S = 1e-11


def write_icgem(path: Path) -> None:
    rows = {}
    for line in COEFFS.read_text().splitlines():
        if line.startswith("#"):
            continue
        n, m, c, s = line.split()
        if int(n) <= DEGREE:
            rows[(int(n), int(m))] = (c, s)
    lines = ["begin_of_head", "product_type gravity_field", "modelname EGM2008_20x20",
             f"earth_gravity_constant {GM!r}", f"radius {RADIUS!r}", f"max_degree {DEGREE}",
             "errors no", "norm fully_normalized", "tide_system tide_free", "end_of_head",
             "gfc 0 0 1.0 0.0", "gfc 1 0 0.0 0.0", "gfc 1 1 0.0 0.0"]
    lines += [f"gfc {n} {m} {c} {s}" for (n, m), (c, s) in sorted(rows.items())]
    path.write_text("\n".join(lines) + "\n")


def main() -> None:
    orekit_jpype.initVM()
    from java.io import File
    from jpype import JImplements, JOverride
    from org.hipparchus.geometry.euclidean.threed import Rotation, RotationConvention, Vector3D
    from org.hipparchus.ode.nonstiff import DormandPrince853Integrator
    from org.orekit.bodies import OneAxisEllipsoid
    from org.orekit.data import DataContext, DirectoryCrawler
    from org.orekit.forces.drag import DragForce, IsotropicDrag
    from org.orekit.forces.gravity import HolmesFeatherstoneAttractionModel, ThirdBodyAttraction
    from org.orekit.forces.gravity.potential import GravityFieldFactory, ICGEMFormatReader
    from org.orekit.forces.radiation import (
        ConicallyShadowedLightFluxModel,
        IsotropicRadiationSingleCoefficient,
        RadiationPressureModel,
    )
    from org.orekit.frames import Frame, FramesFactory, Transform
    from org.orekit.models.earth.atmosphere import HarrisPriester
    from org.orekit.orbits import KeplerianOrbit, OrbitType, PositionAngleType
    from org.orekit.propagation import SpacecraftState
    from org.orekit.propagation.numerical import NumericalPropagator
    from org.orekit.time import AbsoluteDate, TimeScalesFactory
    from org.orekit.utils import FrameAdapter

    tmp = Path(tempfile.mkdtemp(prefix="orekit_data_"))
    write_icgem(tmp / "egm2008_20x20.gfc")
    DataContext.getDefault().getDataProvidersManager().addProvider(DirectoryCrawler(File(str(tmp))))
    GravityFieldFactory.clearPotentialCoefficientsReaders()
    GravityFieldFactory.addPotentialCoefficientsReader(
        ICGEMFormatReader("^.*\\.gfc$", False, TimeScalesFactory.getTT()))
    field = GravityFieldFactory.getNormalizedProvider(DEGREE, DEGREE)

    gcrf = FramesFactory.getGCRF()
    epoch = AbsoluteDate.J2000_EPOCH

    @JImplements("org.orekit.frames.TransformProvider")
    class UniformRotation:
        @JOverride
        def getTransform(self, date):
            theta = THETA0_RAD + RATE_RAD_S * date.durationFrom(epoch)
            rot = Rotation(Vector3D.PLUS_K, theta, RotationConvention.FRAME_TRANSFORM)
            return Transform(date, rot, Vector3D(0.0, 0.0, RATE_RAD_S))

    body = Frame(gcrf, UniformRotation(), "EARTH_UNIFORM_ROTATION", False)
    # Check the convention against formflight's itrf_from_gcrf = Rz(theta) axes rotation.
    probe = gcrf.getTransformTo(body, epoch).transformPosition(Vector3D(1.0, 0.0, 0.0))
    assert abs(probe.getX() - math.cos(THETA0_RAD)) < 1e-15
    assert abs(probe.getY() + math.sin(THETA0_RAD)) < 1e-15

    def fixed_point(name, pos):
        # A frame whose origin sits at `pos` in GCRF (Transform translation is -origin).
        frame = Frame(gcrf, Transform(epoch, Vector3D(-pos[0], -pos[1], -pos[2])), name, True)
        return FrameAdapter(frame)

    sun = fixed_point("FIXED_SUN", SUN_POS_M)
    moon = fixed_point("FIXED_MOON", MOON_POS_M)
    earth = OneAxisEllipsoid(WGS84_A, WGS84_F, body)

    orbit0 = KeplerianOrbit(A_M, E, INC, ARGP, RAAN, NU, PositionAngleType.TRUE, gcrf, epoch, GM)
    integ = DormandPrince853Integrator(1e-6, 300.0,
                                       [ABS_TOL_POS_M] * 3 + [ABS_TOL_VEL_M_S] * 3 + [1e-9],
                                       [REL_TOL] * 7)
    prop = NumericalPropagator(integ)
    prop.setOrbitType(OrbitType.CARTESIAN)
    prop.setMu(GM)
    prop.addForceModel(HolmesFeatherstoneAttractionModel(body, field))
    prop.addForceModel(ThirdBodyAttraction(sun, "Sun", SUN_GM))
    prop.addForceModel(ThirdBodyAttraction(moon, "Moon", MOON_GM))
    if "drag" not in OMIT:
        prop.addForceModel(DragForce(HarrisPriester(sun, earth, HP_EXPONENT), IsotropicDrag(AREA_M2, CD)))
    if "srp" not in OMIT:
        flux = ConicallyShadowedLightFluxModel(P_1AU * AU_M**2, SUN_RADIUS_M, sun, RADIUS)
        prop.addForceModel(RadiationPressureModel(flux, IsotropicRadiationSingleCoefficient(AREA_M2, CR)))
    prop.setInitialState(SpacecraftState(orbit0).withMass(MASS_KG))

    n_out = int(DURATION_S // OUTPUT_STEP_S)
    rows = []
    start = time.perf_counter()
    for k in range(n_out + 1):
        t = k * OUTPUT_STEP_S
        pv = prop.propagate(epoch.shiftedBy(float(t))).getPVCoordinates(gcrf)
        p, v = pv.getPosition(), pv.getVelocity()
        rows.append((t, p.getX(), p.getY(), p.getZ(), v.getX(), v.getY(), v.getZ()))
    elapsed = time.perf_counter() - start

    jars = Path(orekit_jpype.__file__).parent / "jars"
    version = next(j.stem for j in jars.glob("orekit-*.jar"))
    with OUT.open("w") as f:
        f.write(f"# {version} (orekit-jpype {importlib.metadata.version('orekit-jpype')}); "
                f"make_truth_day_reference.py; {elapsed:.1f} s wall\n")
        f.write("t_s,pos_gcrf_x_m,pos_gcrf_y_m,pos_gcrf_z_m,vel_gcrf_x_m_s,vel_gcrf_y_m_s,vel_gcrf_z_m_s\n")
        for r in rows:
            f.write(",".join(repr(float(x)) for x in r) + "\n")
    print(f"wrote {OUT} ({len(rows)} rows) in {elapsed:.1f} s")


if __name__ == "__main__":
    main()
