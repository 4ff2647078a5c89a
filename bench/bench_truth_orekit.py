"""Orekit on the same full truth force model as bench/rust bench_truth_forces, same run.

Orekit (orekit-jpype, JVM warmed up by a first run) integrates one spacecraft with the
classical RK4 at 1 s under EGM2008 20 x 20 (Holmes-Featherstone), Sun and Moon point
masses, Harris-Priester drag (n = 6) and SRP with the conical shadow, cannonball surface
(Orekit has no cube-facet model without an attitude provider; formflight's cube costs the
same order). The body frame is GCRF itself here so no Python callback enters the timed loop.
The same script then runs formflight's bench binary for the same number of orbits and
prints both figures per spacecraft-step.

Run:  pip install orekit-jpype && cargo build --release -p formflight-bench &&
      python bench/bench_truth_orekit.py [orbits, default 2]
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import orekit_jpype

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "validation" / "orekit"))
import make_truth_day_reference as ref  # noqa: E402  (the ICGEM writer and the constants)


def main() -> None:
    orbits = float(sys.argv[1]) if len(sys.argv) > 1 else 2.0
    orekit_jpype.initVM()
    from java.io import File
    from org.hipparchus.geometry.euclidean.threed import Vector3D
    from org.hipparchus.ode.nonstiff import ClassicalRungeKuttaIntegrator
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
    ref.write_icgem(tmp / "egm2008_20x20.gfc")
    DataContext.getDefault().getDataProvidersManager().addProvider(DirectoryCrawler(File(str(tmp))))
    GravityFieldFactory.clearPotentialCoefficientsReaders()
    GravityFieldFactory.addPotentialCoefficientsReader(ICGEMFormatReader("^.*\\.gfc$", False, TimeScalesFactory.getTT()))
    field = GravityFieldFactory.getNormalizedProvider(20, 20)
    gcrf = FramesFactory.getGCRF()
    epoch = AbsoluteDate.J2000_EPOCH

    def fixed(name, pos):
        return FrameAdapter(Frame(gcrf, Transform(epoch, Vector3D(-pos[0], -pos[1], -pos[2])), name, True))

    sun, moon = fixed("SUN", ref.SUN_POS_M), fixed("MOON", ref.MOON_POS_M)
    earth = OneAxisEllipsoid(ref.WGS84_A, ref.WGS84_F, gcrf)
    a = ref.RADIUS + 650e3
    period = 2 * math.pi * math.sqrt(a**3 / ref.GM)

    def run() -> float:
        orbit = KeplerianOrbit(a, 0.001, math.radians(98.0), 0.5, 0.3, 0.1, PositionAngleType.TRUE, gcrf, epoch, ref.GM)
        prop = NumericalPropagator(ClassicalRungeKuttaIntegrator(1.0))
        prop.setOrbitType(OrbitType.CARTESIAN)
        prop.setMu(ref.GM)
        prop.addForceModel(HolmesFeatherstoneAttractionModel(gcrf, field))
        prop.addForceModel(ThirdBodyAttraction(sun, "Sun", ref.SUN_GM))
        prop.addForceModel(ThirdBodyAttraction(moon, "Moon", ref.MOON_GM))
        prop.addForceModel(DragForce(HarrisPriester(sun, earth, 6.0), IsotropicDrag(0.04, 2.2)))
        flux = ConicallyShadowedLightFluxModel(ref.P_1AU * ref.AU_M**2, ref.SUN_RADIUS_M, sun, ref.RADIUS)
        prop.addForceModel(RadiationPressureModel(flux, IsotropicRadiationSingleCoefficient(0.04, 1.3)))
        prop.setInitialState(SpacecraftState(orbit).withMass(6.5))
        t = time.perf_counter()
        prop.propagate(epoch.shiftedBy(float(orbits * period)))
        return time.perf_counter() - t

    run()  # JVM warm-up
    t_orekit = min(run() for _ in range(2))
    steps = orbits * period
    print(f"Orekit 13.1 RK4 1 s, full truth, 1 spacecraft x {orbits} orbits: {t_orekit:.3f} s "
          f"({1e6 * t_orekit / steps:.2f} us per spacecraft-step)")
    exe = ROOT / "target" / "release" / "bench_truth_forces"
    out = subprocess.run([str(exe), str(orbits)], capture_output=True, text=True, check=True).stdout
    print(out, end="")
    us_orekit = 1e6 * t_orekit / steps
    for label, marker in (("every force at every stage", "every force at every stage"),
                          ("multirate truth (the default)", "the same, multirate")):
        line = next(x for x in out.splitlines() if marker in x)
        us_ff = float(re.search(r"\(([0-9.]+) us per spacecraft-step", line).group(1))
        print(f"Orekit / formflight per spacecraft-step, {label}: {us_orekit / us_ff:.1f}  (asked: >= 10)")


if __name__ == "__main__":
    main()
