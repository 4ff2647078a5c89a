"""Property: a scenario `validate` accepts never fails at run time on its inputs. Generated
files of every kind (short runs, every default on: the hand-off of station keeping, the
planned transfers of missions) with values over and past what the checker allows: either
the checker refuses them, or the run completes with finite figures, or it ends in a typed
stop documented in docs/models/resource_limits.md ("Stops": a spacecraft below the
surface, re-entered under drag, or off every bound orbit) with its time and reason. A
transfer or hand-off no plan can serve is flown as far as the thruster allows, with a
warning (tests/test_mission_unreachable.py), never a stop."""

from __future__ import annotations

import math
import re
import tomllib

from formflight.errors import SimulationStopped
from formflight.montecarlo.campaign import flatten
from formflight.runners import campaign_run, run_scenario
from formflight.scenario import ScenarioError, validate_scenario
from formflight.scenario.loader import builtin_text
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

SETTINGS = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])



def mostly(common, edge):
    """Three draws in four from the common range, one from past the checker's limits."""
    return st.one_of(common, common, common, edge)


chief = st.fixed_dictionaries({
    "altitude_m": mostly(st.floats(min_value=300e3, max_value=1500e3), st.floats(min_value=50e3, max_value=2.5e6)),
    "e": mostly(st.floats(min_value=0.0, max_value=0.02), st.floats(min_value=0.0, max_value=0.2)),
    "inc_deg": st.floats(min_value=0.0, max_value=180.0),
    "raan_deg": st.floats(min_value=-360.0, max_value=360.0),
    "nu_deg": st.floats(min_value=-360.0, max_value=360.0),
})
# Relative starts from metres to past the Earth's radius, and speeds up to past escape.
rel_pos = mostly(st.floats(min_value=-5e3, max_value=5e3), st.floats(min_value=-8e6, max_value=8e6))
rel_vel = mostly(st.floats(min_value=-2.0, max_value=2.0), st.floats(min_value=-5e3, max_value=5e3))
rel_state = st.fixed_dictionaries({}, optional={
    "rel_pos_hill_x_m": rel_pos, "rel_pos_hill_y_m": rel_pos, "rel_pos_hill_z_m": rel_pos,
    "rel_vel_hill_x_m_s": rel_vel, "rel_vel_hill_y_m_s": rel_vel, "rel_vel_hill_z_m_s": rel_vel})
epoch = st.builds(lambda y, m, d, h: f"{y:04d}-{m:02d}-{d:02d}T{h:02d}:00:00", st.integers(1990, 2040),
                  mostly(st.integers(1, 12), st.integers(1, 13)), mostly(st.integers(1, 28), st.integers(0, 31)),
                  mostly(st.integers(0, 23), st.integers(0, 24)))


# The reasons a run may stop (SimulationStopped.reason), each documented.
STOP_REASONS = re.compile(r"^(\w+|deputy '\w+') (below the surface|re-entered|left every bound Earth orbit)$"
                          r"|^non-finite state$")


def run_or_refused(data: dict, out_dir) -> str:
    """"refused", "completed" or "stopped"; anything else fails the property."""
    try:
        model = validate_scenario(data)
    except ScenarioError:
        return "refused"
    try:
        with campaign_run():  # tables only: the property is about the run, not its figures
            summary = run_scenario(model, out_dir, seed=3)
    except SimulationStopped as stop:
        assert STOP_REASONS.match(stop.reason), (stop.reason, str(stop), data)
        assert math.isfinite(stop.t_s) and stop.t_s >= 0, (stop.t_s, str(stop), data)
        return "stopped"
    bad = {k: v for k, v in flatten(summary).items() if not math.isfinite(v)}
    assert not bad, (bad, data)
    return "completed"


def _run_or_refused(data: dict, tmp_path_factory) -> None:
    run_or_refused(data, tmp_path_factory.mktemp("run"))


propagation = st.fixed_dictionaries({
    "kind": st.just("propagation"), "orbits": st.just(1), "epoch": epoch, "chief": chief,
    "integrator": st.sampled_from(["rk4", "dop853"]),
    "output_step_s": st.sampled_from([60.0, 120.0]),
    "dynamics": st.fixed_dictionaries({"gravity_degree": st.integers(1, 6), "step_s": st.sampled_from([10.0, 30.0, 60.0]),
                                       "drag": st.booleans()}),
    "deputies": st.lists(rel_state, max_size=2).map(
        lambda ds: [{"name": f"d{i}", **d} for i, d in enumerate(ds)]),
})


@settings(max_examples=30, **SETTINGS)
@given(propagation)
def test_accepted_propagations_run(tmp_path_factory, data):
    _run_or_refused(data, tmp_path_factory)


station_keeping = st.fixed_dictionaries({
    "kind": st.just("station_keeping"), "orbits": mostly(st.just(2), st.just(1)), "epoch": epoch, "chief": chief,
    "formation": st.fixed_dictionaries({"kind": st.sampled_from(["ato", "pco"]),
                                        "separation_m": st.floats(min_value=10.0, max_value=100e3),
                                        "reference": st.sampled_from(["circular", "elliptical", "auto"])}),
    "navigation": st.fixed_dictionaries({"mode": st.sampled_from(["perfect", "gps", "hybrid", "ekf"])}),
    "deputy": st.fixed_dictionaries({"wet_mass_kg": st.floats(min_value=1.0, max_value=20.0)},
                                    optional={"initial": rel_state}),
    "dynamics": st.fixed_dictionaries({"gravity_degree": st.integers(1, 6), "step_s": st.sampled_from([1.0, 5.0])}),
})


@settings(max_examples=20, **SETTINGS)
@given(station_keeping)
def test_accepted_station_keeping_runs(tmp_path_factory, data):
    _run_or_refused(data, tmp_path_factory)


formation = st.fixed_dictionaries({"kind": st.sampled_from(["ato", "pco"]),
                                   "separation_m": mostly(st.floats(min_value=50.0, max_value=2000.0),
                                                          st.floats(min_value=10.0, max_value=100e3))})


def _phases(first, second, separation, transfer_orbits, optimize):
    phases = [{"kind": "separation"}] if separation else []
    return phases + [{"kind": "formation", "orbits": 1, "formation": first},
                     {"kind": "reconfiguration", "transfer_orbits": transfer_orbits, "optimize": optimize},
                     {"kind": "formation", "orbits": 1, "formation": second}]


mission = st.fixed_dictionaries({
    "kind": st.just("mission"), "epoch": epoch, "chief": chief,
    "navigation": st.fixed_dictionaries({"mode": st.sampled_from(["perfect", "gps", "hybrid", "ekf"])}),
    "deputy": st.fixed_dictionaries({"wet_mass_kg": st.floats(min_value=1.0, max_value=20.0)},
                                    optional={"initial": rel_state}),
    "dynamics": st.fixed_dictionaries({"gravity_degree": st.integers(1, 6), "step_s": st.sampled_from([1.0, 5.0])}),
    "phases": st.builds(_phases, formation, formation, st.booleans(),
                        mostly(st.floats(min_value=1.0, max_value=2.0), st.floats(min_value=0.05, max_value=1.0)),
                        st.booleans()),
})


@settings(max_examples=12, **SETTINGS)
@given(mission)
def test_accepted_missions_run(tmp_path_factory, data):
    _run_or_refused(data, tmp_path_factory)


def _cluster(normal, moves, duration_s):
    data = tomllib.loads(builtin_text("kimmich2009"))
    data.pop("montecarlo", None)
    data.update(figures=False, animation_frames=0, duration_s=duration_s,
                orbit_normal_eci_x=normal[0], orbit_normal_eci_y=normal[1], orbit_normal_eci_z=normal[2])
    for sat, (dx, dy) in zip(data["satellites"], moves):
        sat["pos_x_m"] += dx
        sat["pos_y_m"] += dy
    return data


cluster = st.builds(
    _cluster,
    st.sampled_from([(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 1.0, 0.0), (0.0, 0.0, -1.0)]),
    st.lists(st.tuples(st.floats(min_value=-4e5, max_value=4e5), st.floats(min_value=-4e5, max_value=4e5)),
             min_size=3, max_size=3),
    st.sampled_from([300.0, 600.0]),
)


@settings(max_examples=20, **SETTINGS)
@given(cluster)
def test_accepted_clusters_run(tmp_path_factory, data):
    _run_or_refused(data, tmp_path_factory)
