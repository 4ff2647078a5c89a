"""The [truth] table: validation of its keys, and its path into the core's truth stepping."""

from __future__ import annotations

import numpy as np
import pytest
from formflight.fiona.station_keeping import run_station_keeping
from formflight.runners.fiona_runner import fiona_config
from formflight.scenario import StationKeepingScenario
from formflight.scenario.loader import ScenarioError, validate_scenario

POINT_MASS = dict(gravity_degree=0, gravity_order=0, sun=False, moon=False, drag="none", srp=False)


def _positions(result) -> np.ndarray:
    h = result.history
    return np.column_stack([h[f"deputy_pos_eci_{a}_m"] for a in "xyz"] + [h[f"chief_pos_eci_{a}_m"] for a in "xyz"])


def test_a_point_mass_truth_flies_like_the_point_mass_dynamics():
    # The truth world's field cut to its central term, evaluated in ITRF at the scenario
    # epoch, against the [dynamics] point mass in GCRF: the same physics by two paths (a
    # point mass does not see the Earth's orientation), with the controller on.
    base = StationKeepingScenario(orbits=2, dynamics={"gravity_degree": 1})
    cut = StationKeepingScenario(orbits=2, dynamics={"gravity_degree": 1}, truth=POINT_MASS)
    a = run_station_keeping(fiona_config(base, seed=0), orbits=2, settle_orbits=0.0)
    b = run_station_keeping(fiona_config(cut, seed=0), orbits=2, settle_orbits=0.0)
    assert a.error is None and b.error is None
    assert np.abs(_positions(a) - _positions(b)).max() < 1e-4


def test_full_truth_changes_the_flight_and_keeps_the_onboard_model():
    full = StationKeepingScenario(orbits=2, truth={})
    cfg = fiona_config(full, seed=0)
    assert cfg.truth["gravity_degree"] == 20 and cfg.truth["area_model"] == "cube"
    assert cfg.truth["epoch"] == full.epoch and cfg.truth["duration_s"] > full.orbits * 5000
    assert cfg.onboard_gravity_degree == 6  # the flight software keeps J2..J6
    a = run_station_keeping(fiona_config(StationKeepingScenario(orbits=2), seed=0), orbits=2, settle_orbits=0.0)
    b = run_station_keeping(cfg, orbits=2, settle_orbits=0.0)
    assert b.error is None
    # 20 x 20 tesserals, Sun, Moon, drag and SRP move the chief by metres to kilometres in an orbit.
    d = np.abs(_positions(a) - _positions(b))[:, 3:].max()
    assert 1.0 < d < 5e3, d


@pytest.mark.parametrize("truth, path, words", [
    (dict(gravity_degree=71), "truth.gravity_degree", "70"),
    (dict(gravity_degree=10, gravity_order=11), "truth.gravity_order", "gravity_degree (10)"),
    (dict(drag="msis"), "truth.drag", "harris_priester"),
    (dict(specular_reflectivity=0.8, diffuse_reflectivity=0.5), "truth.specular_reflectivity", "<= 1"),
    (dict(cube_edge_m=-0.2), "truth.cube_edge_m", "0"),
])
def test_bad_truth_settings_are_refused_by_key(truth, path, words):
    with pytest.raises(ScenarioError) as e:
        validate_scenario({"kind": "station_keeping", "truth": truth})
    text = str(e.value)
    assert path in text and words in text, text
