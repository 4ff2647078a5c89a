"""Bad input raises a ValueError that names the argument; the CLI answers bad arguments with
one line and a non-zero exit code, and writes unit-suffixed columns."""

import math
import subprocess
import sys

import formflight as ff
import numpy as np
import pytest
from formflight.elements import elements_to_state, state_to_elements, true_anomaly
from formflight.frames import eci_from_rel_hill, hill_from_eci, rel_state_hill
from formflight.io.tables import read_table

RE = ff.Gravity.egm2008(6).radius
GOOD = elements_to_state(RE + 650e3, 0.001, 1.7, 0.3, 0.5, 0.1)


@pytest.mark.parametrize("call, name", [
    (lambda: ff.propagate([np.nan, 0, 0, 0, 7500, 0], 100.0), "state0"),
    (lambda: ff.propagate([7e6, 0, 0, 0, np.inf, 0], 100.0), "state0"),
    (lambda: ff.propagate([6000e3, 0, 0, 0, 7500, 0], 100.0), "state0"),  # below the surface
    (lambda: ff.propagate(GOOD[:5], 100.0), "state0"),
    (lambda: ff.propagate(GOOD.reshape(2, 3), 100.0), "state0"),
    (lambda: ff.propagate("abc", 100.0), "state0"),
    (lambda: ff.propagate(GOOD, 0.0), "duration"),
    (lambda: ff.propagate(GOOD, -10.0), "duration"),
    (lambda: ff.propagate(GOOD, np.nan), "duration"),
    (lambda: ff.propagate(GOOD, 100.0, step=0.0), "step"),
    (lambda: ff.propagate(GOOD, 100.0, step=-1.0), "step"),
    (lambda: ff.propagate(GOOD, 100.0, integrator="dop853", step=0.0), "step"),
    (lambda: ff.propagate(GOOD, 100.0, integrator="dop853", rtol=-1e-9), "rtol"),
    (lambda: ff.propagate(GOOD, 100.0, integrator="dop853", atol=0.0), "atol"),
    (lambda: ff.propagate(GOOD, 100.0, integrator="euler"), "integrator"),
    (lambda: ff.propagate(GOOD, 100.0, gravity="egm2008"), "gravity"),
    (lambda: ff.propagate_batch(GOOD, 100.0), "states0"),
    (lambda: ff.propagate_batch(np.zeros((3, 5)), 100.0), "states0"),
    (lambda: ff.propagate_batch(np.array([GOOD, [np.nan] * 6]), 100.0), "states0"),
    (lambda: ff.propagate_batch(np.array([GOOD, [6e6, 0, 0, 0, 7e3, 0]]), 100.0), "states0[1]"),
    (lambda: ff.propagate_batch(np.array([GOOD]), 100.0, threads=0), "threads"),
    (lambda: elements_to_state(RE + 500e3, 1.0, 0.1, 0, 0, 0), "e"),
    (lambda: elements_to_state(RE + 500e3, 1.4, 0.1, 0, 0, 0), "e"),
    (lambda: elements_to_state(RE + 500e3, -0.1, 0.1, 0, 0, 0), "e"),
    (lambda: elements_to_state(RE - 500e3, 0.0, 0.1, 0, 0, 0), "a_m"),
    (lambda: elements_to_state(RE + 500e3, 0.3, 0.1, 0, 0, 0), "a_m"),  # periapsis sub-surface
    (lambda: elements_to_state(RE + 500e3, 0.0, np.nan, 0, 0, 0), "inc"),
    (lambda: elements_to_state(RE + 500e3, 0.0, 4.0, 0, 0, 0), "inc"),
    (lambda: state_to_elements([7e6, 0, 0, 0, 12e3, 0]), "state"),  # hyperbolic
    (lambda: state_to_elements([7e6, 0, 0, 7e3, 0, 0]), "state"),  # rectilinear
    (lambda: state_to_elements(GOOD[:4]), "state"),
    (lambda: true_anomaly(np.zeros((2, 7))), "states"),
    (lambda: hill_from_eci(np.zeros(5)), "chief"),
    (lambda: rel_state_hill(GOOD, GOOD[:3]), "deputy"),
    (lambda: rel_state_hill(np.array([GOOD, GOOD]), np.array([GOOD])), "deputy"),
    (lambda: eci_from_rel_hill(GOOD, [np.nan] * 6), "rel"),
    (lambda: hill_from_eci([7e6, 0, 0, 10.0, 0, 0]), "chief"),  # r parallel to v
    (lambda: rel_state_hill(np.array([GOOD, np.zeros(6)]), np.array([GOOD, GOOD])), "chief[1]"),
    (lambda: rel_state_hill(GOOD, "abc"), "deputy"),
    (lambda: true_anomaly("abc"), "states"),
    (lambda: ff.Gravity(-1.0, RE), "mu"),
    (lambda: ff.Gravity(3.9e14, 0.0), "radius"),
    (lambda: ff.Gravity(3.9e14, RE, (1e-3, np.nan)), "zonal[1]"),
    (lambda: ff.Gravity.egm2008(7), "degree"),
    (lambda: ff.Drag(-2.0), "ballistic_coeff_kg_m2"),
    (lambda: ff.Drag(50.0, (1e-12, 0.0, -5.0)), "scale_height_m"),
])
def test_bad_input_raises_value_error_naming_the_argument(call, name):
    with pytest.raises(ValueError) as exc:
        call()
    assert str(exc.value).startswith(name), str(exc.value)


def test_curtis_example_4_7_hyperbolic_elements_are_rejected():
    # Curtis (2014), Example 4.7: h = 80000 km^2/s, e = 1.4 (a hyperbola). Elliptic-only
    # routines must refuse it, naming e and what is allowed.
    mu = 398600e9
    e = 1.4
    p = (80000e6) ** 2 / mu
    with pytest.raises(ValueError, match=r"^e = 1.4: must satisfy 0 <= e < 1"):
        elements_to_state(p / (1 - e**2), e, math.radians(30), math.radians(40), math.radians(60),
                          math.radians(30), gravity=ff.Gravity(mu, 6378e3))


def run_cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "formflight", *args], capture_output=True,
                          text=True, cwd=cwd, timeout=120)


@pytest.mark.parametrize("args, word", [
    (["propagate", "--e", "1.5"], "--e = 1.5"),
    (["propagate", "--e", "abc"], "--e"),
    (["propagate", "--altitude-m", "-7000000"], "--altitude-m"),
    (["propagate", "--step-s", "0"], "--step-s"),
    (["propagate", "--orbits", "-1"], "--orbits"),
    (["propagate", "--degree", "9"], "--degree"),
    (["propagate", "--integrator", "euler"], "--integrator"),
    (["propagate", "--out", "trajectory.txt"], "--out"),
    (["propagate", "--no-such-flag"], "--no-such-flag"),
    (["no-such-command"], "no-such-command"),
    (["propagate", "--orbits", "1e9"], "--orbits"),
])
def test_cli_bad_arguments_give_one_line_and_nonzero_exit(args, word, tmp_path):
    r = run_cli(*args, cwd=tmp_path)
    assert r.returncode != 0
    assert "Traceback" not in r.stderr + r.stdout
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("error: ") and word in lines[0], lines[0]
    assert not list(tmp_path.iterdir())  # nothing half-written


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_cli_propagate_writes_unit_suffixed_columns(suffix, tmp_path):
    out = tmp_path / f"x{suffix}"
    r = run_cli("propagate", "--orbits", "0.5", "--step-s", "10", "--out", str(out))
    assert r.returncode == 0, r.stderr
    cols = read_table(out)
    assert list(cols) == ["t_s", "pos_eci_x_m", "pos_eci_y_m", "pos_eci_z_m",
                          "vel_eci_x_m_s", "vel_eci_y_m_s", "vel_eci_z_m_s"]
    # The file holds the same trajectory as the API: same first and last state.
    g = ff.Gravity.egm2008(6)
    a = g.radius + 650e3
    x0 = elements_to_state(a, 0.001, math.radians(98.0), 0.0, 0.0, 0.0, gravity=g)
    ref = ff.propagate(x0, 0.5 * 2 * math.pi * math.sqrt(a**3 / g.mu), step=10.0)
    assert len(cols["t_s"]) == len(ref.t)
    names = list(cols)[1:]
    np.testing.assert_array_equal([cols[n][0] for n in names], x0)
    np.testing.assert_array_equal([cols[n][-1] for n in names], ref.states[-1])
    np.testing.assert_array_equal(cols["t_s"], ref.t)


def test_cli_version():
    r = run_cli("--version")
    assert r.returncode == 0 and r.stdout.strip() == f"formflight {ff.__version__}"


def test_cli_long_run_in_chunks_with_progress_gives_the_same_trajectory(tmp_path):
    # 35 orbits at 1 s is > 200,000 rows: the command propagates in chunks of whole steps
    # (advancing a progress bar) and must give the trajectory of one API call.
    out = tmp_path / "long.parquet"
    r = run_cli("propagate", "--orbits", "35", "--step-s", "1", "--out", str(out))
    assert r.returncode == 0, r.stderr
    cols = read_table(out)
    g = ff.Gravity.egm2008(6)
    a = g.radius + 650e3
    x0 = elements_to_state(a, 0.001, math.radians(98.0), 0.0, 0.0, 0.0, gravity=g)
    ref = ff.propagate(x0, 35 * 2 * math.pi * math.sqrt(a**3 / g.mu), step=1.0)
    assert len(cols["t_s"]) == len(ref.t) > 200_000
    np.testing.assert_array_equal(cols["t_s"], ref.t)
    np.testing.assert_array_equal(cols["pos_eci_z_m"], ref.states[:, 2])


def test_a_run_that_reaches_the_surface_stops_and_keeps_its_states():
    # A suborbital arc (perigee 130 km below the surface): the propagation stops at the
    # step that crosses the floor and hands back every state before it, all above it.
    g = ff.Gravity.egm2008(2)
    ra, rp = g.radius + 200e3, g.radius - 130e3
    # Elements with a sub-surface periapsis are refused for the orbit itself, so the state
    # is built against a smaller reference radius; it is the same state.
    x0 = elements_to_state(0.5 * (ra + rp), (ra - rp) / (ra + rp), 0.5, 0.0, 0.0, math.pi,
                           gravity=ff.Gravity(g.mu, g.radius - 200e3, g.zonal))
    with pytest.raises(ff.PropagationError, match="below the surface") as info:
        ff.propagate(x0, 4000.0, step=1.0, gravity=g)
    part = info.value.partial
    r = np.linalg.norm(part.states[:, :3], axis=1)
    assert len(part.t) == len(part.states) > 100 and part.t[-1] < 4000.0
    assert np.all(r >= g.radius - 30e3) and r[-1] < g.radius - 29e3 + 8e3


# A 160 km chief at B = 1 kg/m^2 under drag decays in about a fifth of an orbit; it once
# fell through the whole atmosphere (the impact floor lies 30 km below the equatorial
# radius) until RK4's step diverged and flung it to |r| = 7.5e17 m, finite and above the floor.
DECAYING = {"kind": "propagation", "orbits": 5, "output_step_s": 10.0,
            "chief": {"altitude_m": 160e3, "e": 0.001, "inc_deg": 98.0},
            "dynamics": {"gravity_degree": 6, "step_s": 1.0, "drag": True, "ballistic_coeff_kg_m2": 1.0}}


def test_a_decaying_orbit_stops_at_reentry_with_its_time(tmp_path):
    from formflight.runners.chief_start import chief_start
    from formflight.scenario import validate_scenario

    sc = validate_scenario(DECAYING)  # the checker accepts it: a real orbit that re-enters
    with pytest.raises(ff.SimulationStopped) as info:
        ff.run(sc)
    stop = info.value
    assert stop.reason == "chief re-entered" and str(stop).startswith("chief re-entered at t = ")
    # A second integrator (adaptive DOP853, 1e-12) from the same start crosses 100 km at the
    # same output second as RK4 at 1 s.
    x0 = chief_start(sc, ff.Gravity.egm2008(6)).state_eci
    with pytest.raises(ff.SimulationStopped) as dop:
        ff.propagate(x0, 3000.0, integrator="dop853", step=1.0, drag=ff.Drag(1.0))
    t_dop = float(str(dop.value).split("at t = ")[1].split(" s")[0])
    assert stop.t_s == t_dop
    # Everything before the stop stayed above the re-entry altitude.
    good = dop.value.partial.states
    assert np.linalg.norm(good[:, :3], axis=1).min() >= RE + 100e3
    # Through the CLI: one line, exit 2, nothing written.
    path = tmp_path / "decay.toml"
    path.write_text('kind = "propagation"\norbits = 5\noutput_step_s = 10.0\n[chief]\naltitude_m = 160000.0\n'
                    'e = 0.001\ninc_deg = 98.0\n[dynamics]\nstep_s = 1.0\ndrag = true\nballistic_coeff_kg_m2 = 1.0\n')
    res = subprocess.run([sys.executable, "-m", "formflight", "run", str(path), "--out", str(tmp_path / "o")],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 2 and res.stderr.strip().count("\n") == 0, res.stderr
    assert f"chief re-entered at t = {stop.t_s:.1f} s" in res.stderr
    assert not (tmp_path / "o" / "summary.json").exists()


def test_a_diverging_step_is_a_typed_stop_on_the_bound_orbit_rule(tmp_path):
    # B = 0.001 kg/m^2 at a 60 s step: h rho |v| / B passes RK4's 2.785 above 100 km, the
    # step diverges, and the energy rule stops it (the API has no checker in front).
    x0 = elements_to_state(RE + 300e3, 0.001, 1.7, 0.3, 0.5, 0.1)
    with pytest.raises(ff.SimulationStopped) as info:
        ff.propagate(x0, 30000.0, step=60.0, drag=ff.Drag(0.001))
    stop = info.value
    assert stop.reason == "spacecraft left every bound Earth orbit" and math.isfinite(stop.t_s)
    # The states kept are all on bound orbits (two-body energy < 0, the rule's own test)
    # and above the re-entry altitude: the stop came at the first step that broke it.
    st = stop.partial.states
    r = np.linalg.norm(st[:, :3], axis=1)
    energy = 0.5 * np.sum(st[:, 3:] ** 2, axis=1) - ff.Gravity.egm2008(6).mu / r
    assert energy.max() < 0 and r.min() >= RE + 100e3
    # The checker refuses the same settings in a file, naming the key.
    path = tmp_path / "tiny_b.toml"
    path.write_text('kind = "propagation"\norbits = 1\noutput_step_s = 60.0\n[chief]\naltitude_m = 300000.0\n'
                    '[dynamics]\nstep_s = 60.0\ndrag = true\nballistic_coeff_kg_m2 = 0.001\n')
    res = subprocess.run([sys.executable, "-m", "formflight", "validate", str(path)],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.startswith("dynamics.ballistic_coeff_kg_m2: value 0.001"), res.stderr
    # The bound: 60 s x rho(100 km) x (circular + rotation speed there) / 2.785.
    r100 = RE + 100e3
    b_min = 60.0 * 5.297e-7 * (math.sqrt(3.986004415e14 / r100) + 7.292115e-5 * r100) / 2.785
    assert f">= {b_min:.3g} kg/m^2" in res.stderr
