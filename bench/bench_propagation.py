"""Propagation benchmarks: formflight against established tools, batch scaling, start-up time.

    python bench/bench_propagation.py

1. RK4 at 1 s, EGM2008 J2..J6, one spacecraft, 10 orbits (650 km, 98 deg): formflight's
   Python API next to the Rust yardstick loop (bench/rust, run here if cargo is present)
   and whichever of Orekit (orekit-jpype), brahe, Basilisk (bsk) and nyx-space import;
   each time is the best of several runs, each ratio is tool / formflight; then the
   adaptive integrators with the error each achieved.
2. Batch: 1,000 spacecraft for one orbit on 2 threads against 1.
3. A whole process that imports formflight and runs the first propagation of case 1.

Prints figures; asserts nothing about speed (docs/performance.md records them).
"""

from __future__ import annotations

import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import formflight as ff
import numpy as np
from formflight.elements import elements_to_state

ROOT = Path(__file__).resolve().parents[1]
G6 = ff.Gravity.egm2008(6)
MU, RE = G6.mu, G6.radius
CBAR = (-4.84165143790815e-4, 9.57161207093473e-7, 5.39965866638991e-7,
        6.86702913736681e-8, -1.49953927978527e-7)
A_M = RE + 650e3
ELEMENTS = (A_M, 0.001, math.radians(98.0), 0.3, 0.5, 0.1)
X0 = elements_to_state(*ELEMENTS)
PERIOD = 2 * math.pi * math.sqrt(A_M**3 / MU)
N_STEPS = round(10 * PERIOD)  # whole 1 s steps, ~10 orbits
DURATION = float(N_STEPS)
EVALS = 4 * N_STEPS


def best(fn, repeats=5):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


# ---------------------------------------------------------------- tools
def run_formflight():
    t, res = best(lambda: ff.propagate(X0, DURATION, step=1.0), repeats=7)
    return t, res.states[-1]


def run_yardstick():
    """The Rust yardstick loop's time, from bench/rust (same case, same machine, now)."""
    cargo = shutil.which("cargo")
    if cargo is None:
        raise RuntimeError("cargo not found")
    out = subprocess.run([cargo, "run", "--release", "-q", "-p", "formflight-bench", "--bin",
                          "bench_propagation"], cwd=ROOT, capture_output=True, text=True, timeout=900)
    if out.returncode != 0:
        raise RuntimeError(out.stderr.strip().splitlines()[-1] if out.stderr else "failed")
    print("  " + "\n  ".join(out.stdout.strip().splitlines()))
    m = re.search(r"^yardstick.*?\s([\d.]+)\s+([\d.e+]+)\s+1\.000$", out.stdout, re.M)
    return float(m.group(1)) / 1e3


def run_orekit():
    import orekit_jpype

    orekit_jpype.initVM()
    from java.io import File
    from org.hipparchus.geometry.euclidean.threed import Vector3D
    from org.hipparchus.ode.nonstiff import ClassicalRungeKuttaIntegrator
    from org.orekit.data import DataContext, DirectoryCrawler
    from org.orekit.forces.gravity import HolmesFeatherstoneAttractionModel
    from org.orekit.forces.gravity.potential import GravityFieldFactory, ICGEMFormatReader
    from org.orekit.frames import FramesFactory
    from org.orekit.orbits import CartesianOrbit, OrbitType
    from org.orekit.propagation import SpacecraftState
    from org.orekit.propagation.numerical import NumericalPropagator
    from org.orekit.time import AbsoluteDate, TimeScalesFactory
    from org.orekit.utils import PVCoordinates

    sys.path.insert(0, str(ROOT / "validation" / "orekit"))
    from make_reference import write_icgem  # the same ICGEM file as the reference data

    tmp = Path(tempfile.mkdtemp(prefix="orekit_bench_"))
    write_icgem(tmp / "egm2008_zonal6.gfc")
    DataContext.getDefault().getDataProvidersManager().addProvider(DirectoryCrawler(File(str(tmp))))
    GravityFieldFactory.clearPotentialCoefficientsReaders()
    GravityFieldFactory.addPotentialCoefficientsReader(
        ICGEMFormatReader("^.*\\.gfc$", False, TimeScalesFactory.getTT()))
    provider = GravityFieldFactory.getNormalizedProvider(6, 0)
    frame = FramesFactory.getEME2000()
    epoch = AbsoluteDate.J2000_EPOCH
    pv = PVCoordinates(Vector3D(*map(float, X0[:3])), Vector3D(*map(float, X0[3:])))
    orbit = CartesianOrbit(pv, frame, epoch, MU)
    force = HolmesFeatherstoneAttractionModel(frame, provider)

    def once():
        prop = NumericalPropagator(ClassicalRungeKuttaIntegrator(1.0))
        prop.setOrbitType(OrbitType.CARTESIAN)
        prop.setMu(MU)
        prop.addForceModel(force)
        prop.setInitialState(SpacecraftState(orbit))
        p = prop.propagate(epoch.shiftedBy(DURATION)).getPVCoordinates(frame)
        return np.array([p.getPosition().getX(), p.getPosition().getY(), p.getPosition().getZ(),
                         p.getVelocity().getX(), p.getVelocity().getY(), p.getVelocity().getZ()])

    once()  # let the JIT compile before timing
    return best(once, repeats=5)


def run_brahe(rtol: float | None = None):
    """brahe with RK4 at 1 s, or with its adaptive RKF78 at `rtol` (abs tol 1e-6 m)."""
    import brahe as bh

    bh.initialize_eop()
    epoch = bh.Epoch.from_datetime(2024, 1, 1, 0, 0, 0.0, 0.0, bh.TimeSystem.UTC)
    if rtol is None:
        cfg = (bh.NumericalPropagationConfig.with_method(bh.IntegrationMethod.RK4)
               .with_initial_step(1.0).with_max_step(1.0))
    else:
        cfg = (bh.NumericalPropagationConfig.with_method(bh.IntegrationMethod.RKF78)
               .with_rel_tol(rtol).with_abs_tol(1e-6))
    # EGM2008 degree 6, order 0 = J2..J6; a zonal field does not depend on Earth rotation,
    # so the cheapest rotation model brahe offers is chosen.
    # At its best for this case: the gravity sum serial (its parallel mode splits a
    # degree-6 sum over threads, which only costs here) and no trajectory stored.
    force = bh.ForceModelConfig(gravity=bh.GravityConfiguration(degree=6, order=0, parallel=bh.ParallelMode.Never),
                                frame_transform=bh.FrameTransformationModel.EARTH_ROTATION_ONLY)

    def once():
        prop = bh.NumericalOrbitPropagator(epoch, X0, cfg, force, None)
        prop.set_trajectory_mode(bh.TrajectoryMode.DISABLED)
        prop.propagate_to(epoch + DURATION)
        return np.array(prop.current_state())

    return best(once, repeats=3)


def run_basilisk():
    from Basilisk.simulation import spacecraft, svIntegrators
    from Basilisk.utilities import SimulationBaseClass, macros, simIncludeGravBody

    tmp = Path(tempfile.mkdtemp(prefix="bsk_bench_"))
    grav_file = tmp / "egm2008_zonal6.txt"
    # Basilisk's spherical-harmonics file: radius, mu, ..., degree, order, normalized, ...
    # then n, m, Cbar, Sbar rows.
    lines = [f"{RE:.10e},{MU:.10e},0.0,6,6,1,0.0,0.0"]
    for n in range(0, 7):
        for m in range(0, n + 1):
            c = 1.0 if (n, m) == (0, 0) else (CBAR[n - 2] if m == 0 and n >= 2 else 0.0)
            lines.append(f"{n},{m},{c:.15e},0.0,0.0,0.0")
    grav_file.write_text("\n".join(lines) + "\n")

    def once():
        sim = SimulationBaseClass.SimBaseClass()
        proc = sim.CreateNewProcess("proc")
        proc.addTask(sim.CreateNewTask("task", macros.sec2nano(1.0)))
        sc = spacecraft.Spacecraft()
        sc.setIntegrator(svIntegrators.svIntegratorRK4(sc))
        sim.AddModelToTask("task", sc)
        grav = simIncludeGravBody.gravBodyFactory()
        earth = grav.createEarth()
        earth.isCentralBody = True
        earth.mu = MU
        earth.radEquator = RE
        earth.useSphericalHarmonicsGravityModel(str(grav_file), 6)
        grav.addBodiesTo(sc)
        sc.hub.r_CN_NInit = [[float(v)] for v in X0[:3]]
        sc.hub.v_CN_NInit = [[float(v)] for v in X0[3:]]
        rec = sc.scStateOutMsg.recorder(macros.sec2nano(DURATION))
        sim.AddModelToTask("task", rec)
        sim.InitializeSimulation()
        sim.ConfigureStopTime(macros.sec2nano(DURATION))
        t0 = time.perf_counter()
        sim.ExecuteSimulation()
        elapsed = time.perf_counter() - t0
        x = np.concatenate([np.array(rec.r_BN_N[-1]), np.array(rec.v_BN_N[-1])])
        return elapsed, x

    runs = [once() for _ in range(3)]
    t = min(r[0] for r in runs)
    return t, runs[-1][1]


NYX_EARTH_TPC = """KPL/PCK

Earth for a zonal-gravity benchmark: its pole on the inertial z axis (a zonal field is then
the same in the inertial and the body-fixed frame).

\\begindata
BODY399_RADII     = ( {r_km:.7f} {r_km:.7f} 6356.7519 )
BODY399_POLE_RA   = ( 0.0 0.0 0.0 )
BODY399_POLE_DEC  = ( 90.0 0.0 0.0 )
BODY399_PM        = ( 0.0 360.9856235 0.0 )
\\begintext
"""
NYX_GM_TPC = """KPL/PCK

\\begindata
BODY399_GM = ( {gm_km3_s2:.10f} )
\\begintext
"""


def run_nyx(rtol: float | None = None):
    """nyx-space offline: an ANISE planetary-constants file converted from text kernels
    written here (`anise.utils.convert_tpc`), and a zonal gravity file (SHADR layout: a
    header line, then n, m, C_nm, S_nm normalized) with the same EGM2008 J2..J6."""
    import nyx_space as nyx
    from nyx_space.anise.utils import convert_tpc

    an = nyx.anise
    tmp = Path(tempfile.mkdtemp(prefix="nyx_bench_"))
    (tmp / "earth.tpc").write_text(NYX_EARTH_TPC.format(r_km=RE / 1e3))
    (tmp / "gm.tpc").write_text(NYX_GM_TPC.format(gm_km3_s2=MU / 1e9))
    convert_tpc(str(tmp / "earth.tpc"), str(tmp / "gm.tpc"), str(tmp / "earth.pca"), True)
    lines = [f"{RE / 1e3:.7f}, {MU / 1e9:.10f}, 0.0, 6, 6, 1, 0.0, 0.0"]
    for n in range(0, 7):
        for m in range(0, n + 1):
            c = 1.0 if (n, m) == (0, 0) else (CBAR[n - 2] if m == 0 and n >= 2 else 0.0)
            lines.append(f"{n}, {m}, {c:.15e}, 0.0")
    (tmp / "zonal6.sha").write_text("\n".join(lines) + "\n")
    almanac = an.Almanac(str(tmp / "earth.pca"))
    frame = almanac.frame_info(an.constants.Frames.EARTH_J2000)
    epoch = an.time.Epoch("2024-01-01T00:00:00 UTC")
    md = nyx.mission_design
    sc = md.Spacecraft(an.astro.Orbit.from_cartesian(*(float(v) / 1e3 for v in X0), epoch, frame))
    # Field in the inertial frame: with the pole on z it equals the body-fixed zonal field,
    # and no Earth ephemeris (SPK) is needed to move between the two.
    field = md.GravityFieldConfig(6, 0, str(tmp / "zonal6.sha"), an.constants.Frames.EARTH_J2000.to_frameuid())
    dyn = md.Dynamics(accel_models=md.AccelModels(gravity_field=field))
    if rtol is None:
        step = an.time.Duration("1 s")
        prop = md.Propagator(dyn, almanac, method=md.IntegratorMethod.RungeKutta4,
                             options=md.IntegratorOptions(min_step=step, max_step=step))
    else:
        prop = md.Propagator(dyn, almanac, method=md.IntegratorMethod.DormandPrince78,
                             options=md.IntegratorOptions(tolerance=rtol))
    dur = an.time.Duration(f"{DURATION} s")

    def once():
        r = prop.for_duration(sc, dur, False)
        o = r.state.orbit
        return 1e3 * np.array([o.x_km, o.y_km, o.z_km, o.vx_km_s, o.vy_km_s, o.vz_km_s])

    return best(once, repeats=3)


def _version(dist: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(dist)
    except PackageNotFoundError:
        return "?"


# (name, distribution, runner, the configuration it runs with)
PEERS = [
    ("Orekit", "orekit-jpype", run_orekit, "NumericalPropagator + ClassicalRungeKuttaIntegrator 1 s, "
     "HolmesFeatherstoneAttractionModel 6x0; best of 5 after a JIT warm-up"),
    ("brahe", "brahe", run_brahe, "NumericalOrbitPropagator RK4 fixed 1 s, EGM2008 6x0 with ParallelMode.Never, "
     "EARTH_ROTATION_ONLY, trajectory mode DISABLED"),
    ("Basilisk", "bsk", run_basilisk, "Spacecraft + svIntegratorRK4 1 s, spherical harmonics degree 6 from a file "
     "of the same coefficients"),
    ("nyx-space", "nyx_space", run_nyx, "Propagator RungeKutta4 1 s, ANISE almanac from text kernels "
     "(convert_tpc), zonal 6x0 file, field in the inertial frame, no trajectory kept"),
]


# ---------------------------------------------------------------- sections
def single_spacecraft():
    print(f"== RK4 1 s, EGM2008 J2..J6, one spacecraft, {N_STEPS} steps = 10 orbits, "
          f"{EVALS} force evaluations")
    t_ff, x_ff = run_formflight()
    rows = [("formflight (Python API)", t_ff, None)]
    try:
        t_y = run_yardstick()
        rows.insert(0, ("Rust yardstick loop (bench/rust)", t_y, None))
    except Exception as exc:  # noqa: BLE001 - report and go on
        t_y = None
        print(f"  yardstick: not run ({exc})")
    for name, dist, fn, config in PEERS:
        try:
            t, x = fn()
            rows.append((f"{name} {_version(dist)}", t, float(np.linalg.norm(np.asarray(x[:3]) - x_ff[:3]))))
            print(f"  {name} {_version(dist)}: {config}")
        except Exception as exc:  # noqa: BLE001 - report and go on
            msg = " ".join(str(exc).split())[:160]
            print(f"  {name}: not run ({type(exc).__name__}: {msg})")
    print(f"  {'path':<34} {'time_ms':>10} {'evals_per_s':>12} {'vs_formflight':>14} "
          f"{'vs_yardstick':>13} {'final_pos_diff_m':>17}")
    for name, t, d in rows:
        vy = f"{t / t_y:13.2f}" if t_y else f"{'-':>13}"
        dd = f"{d:17.3e}" if d is not None else f"{'-':>17}"
        print(f"  {name:<34} {1e3 * t:10.2f} {EVALS / t:12.3e} {t / t_ff:14.2f} {vy} {dd}")


def adaptive():
    """Adaptive integrators: time and achieved error (final position against formflight's
    DOP853 at rtol 1e-13), each tool at the same requested relative tolerance."""
    rtol = 1e-10
    ref = ff.propagate(X0, DURATION, integrator="dop853", rtol=1e-13, atol=1e-9, step=DURATION).states[-1]
    print(f"== adaptive integrators, same case, rtol {rtol:g}; error = final position vs DOP853 at rtol 1e-13")
    rows = []
    t, r = best(lambda: ff.propagate(X0, DURATION, integrator="dop853", rtol=rtol, atol=1e-6, step=DURATION),
                repeats=5)
    rows.append((f"formflight {_version('formflight')} DOP853 (atol 1e-6)", t, r.states[-1]))
    for name, dist, fn, how in [("brahe", "brahe", run_brahe, "RKF78 (abs tol 1e-6 m)"),
                                ("nyx-space", "nyx_space", run_nyx, "DormandPrince78")]:
        try:
            t, x = fn(rtol)
            rows.append((f"{name} {_version(dist)} {how}", t, x))
        except Exception as exc:  # noqa: BLE001 - report and go on
            print(f"  {name}: not run ({type(exc).__name__}: {' '.join(str(exc).split())[:160]})")
    print(f"  {'tool and method':<46} {'time_ms':>10} {'achieved_error_m':>17}")
    for name, t, x in rows:
        print(f"  {name:<46} {1e3 * t:10.2f} {np.linalg.norm(np.asarray(x[:3]) - ref[:3]):17.3e}")


def batch_scaling():
    rng = np.random.default_rng(1)
    states = np.array([elements_to_state(RE + rng.uniform(500e3, 800e3), rng.uniform(0, 0.01),
                                         rng.uniform(0, math.pi), *rng.uniform(0, 2 * math.pi, 3))
                       for _ in range(1000)])
    dur = PERIOD
    print(f"== batch: 1000 spacecraft, one orbit ({dur:.0f} s), RK4 1 s, J2..J6 "
          f"({os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} before)")
    # Interleaved runs, best wall time of each; the process CPU time shows whether both
    # threads really ran (cpu/wall ~ 2) or the cores were busy with other work.
    res = {1: [], 2: []}
    out = {}
    for _ in range(4):
        for th in (1, 2):
            w0, c0 = time.perf_counter(), time.process_time()
            out[th] = ff.propagate_batch(states, dur, step=1.0, threads=th)
            res[th].append((time.perf_counter() - w0, time.process_time() - c0))
    assert np.array_equal(out[1], out[2])
    (t1, c1), (t2, c2) = min(res[1]), min(res[2])
    print(f"  1 thread  {t1:.3f} s wall, {c1:.3f} s cpu (cpu/wall {c1 / t1:.2f})")
    print(f"  2 threads {t2:.3f} s wall, {c2:.3f} s cpu (cpu/wall {c2 / t2:.2f})   "
          f"speed-up {t1 / t2:.2f}x   ({1000 * 4 * math.ceil(dur) / t2:.3e} evaluations/s)")
    print(f"  load average after: {os.getloadavg()[0]:.2f}")


def startup():
    code = ("import math, formflight as ff\n"
            "from formflight.elements import elements_to_state\n"
            f"x0 = elements_to_state(*{ELEMENTS!r})\n"
            f"r = ff.propagate(x0, {DURATION!r}, step=1.0)\n")
    times = []
    for _ in range(7):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        times.append(time.perf_counter() - t0)
    bare = min(best(lambda: subprocess.run([sys.executable, "-c", "pass"], check=True))[0]
               for _ in range(1))
    imp = []
    for _ in range(5):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", "import formflight"], check=True)
        imp.append(time.perf_counter() - t0)
    print("== whole process: python -c 'import formflight; first propagation (case 1)'")
    print(f"  import + first propagation {min(times):.3f} s (best of 7; median {np.median(times):.3f} s)")
    print(f"  import formflight only     {min(imp):.3f} s;  bare interpreter {bare:.3f} s")


if __name__ == "__main__":
    single_spacecraft()
    adaptive()
    batch_scaling()
    startup()
