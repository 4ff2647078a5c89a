"""The [truth] table: validation of its keys, and its path into the core's truth stepping."""

from __future__ import annotations

import formflight as ff
import numpy as np
import pytest
from formflight.scenario import StationKeepingScenario
from formflight.scenario.loader import ScenarioError, validate_scenario
from formflight.scenario.station_keeping import Handoff
from formflight.scenario.truth import Truth

POINT_MASS = dict(gravity_degree=0, gravity_order=0, sun=False, moon=False, drag="none", srp=False)


def _positions(result) -> np.ndarray:
    h = result.history
    return np.column_stack([h[f"deputy_pos_eci_{a}_m"] for a in "xyz"] + [h[f"chief_pos_eci_{a}_m"] for a in "xyz"])


def test_a_point_mass_truth_flies_like_the_point_mass_dynamics():
    # The truth world's field cut to its central term, evaluated in ITRF at the scenario
    # epoch, against the [dynamics] point mass in GCRF: the same physics by two paths (a
    # point mass does not see the Earth's orientation), with the controller on.
    base = StationKeepingScenario(orbits=2, dynamics={"gravity_degree": 1}, handoff=Handoff(enabled=False))
    cut = base.model_copy(update={"truth": Truth(**POINT_MASS)})
    a, b = ff.run(base), ff.run(cut)
    assert np.abs(_positions(a) - _positions(b)).max() < 1e-4


def test_full_truth_changes_the_flight_and_keeps_the_onboard_model():
    full = StationKeepingScenario(orbits=2, truth={})
    core = full.to_core()
    # The truth table reaches the core under the file's keys, beside the sky's.
    assert core["truth"]["gravity_degree"] == 20 and core["truth"]["area_model"] == "cube"
    assert core["epoch"] == full.epoch and core["time_scale"] == "UTC"
    assert core["dynamics"]["gravity_degree"] == 6  # the flight software keeps J2..J6
    a, b = ff.run(StationKeepingScenario(orbits=2)), ff.run(full)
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
