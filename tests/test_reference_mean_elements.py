"""The elliptical ATO reference on the chief's mean eccentricity vector
(formation.reference = "elliptical_mean"): J2's short-period terms leave the reference, and
with them the tracking floor of the osculating one (docs/validation.md, "The elliptical ATO
reference's J2 floor")."""

import formflight
import pytest


def _run(e: float, reference: str, orbits: int = 6):
    sc = formflight.load("sk_ato1000")
    sc = sc.model_copy(update={"orbits": orbits, "chief": sc.chief.model_copy(update={"e": e}),
                               "formation": sc.formation.model_copy(update={"reference": reference})})
    return formflight.run(sc, seed=1).summary


@pytest.fixture(scope="module")
def limit_cycle_m():
    """The PWM/LQR limit cycle alone: the circular reference at e = 0.001, where neither
    eccentricity nor osculating elements enter the reference."""
    return _run(0.001, "circular")["rms_tracking_error_m"]


@pytest.mark.parametrize("e", [0.001, 0.0275])
def test_mean_element_reference_tracks_at_the_limit_cycle(e, limit_cycle_m):
    s = _run(e, "elliptical_mean")
    assert s["reference"] == "elliptical_mean"
    assert s["rms_tracking_error_m"] == pytest.approx(limit_cycle_m, rel=0.15)


def test_regression_osculating_reference_keeps_its_j2_floor(limit_cycle_m):
    """Regression pin of the measured floor (0.45 m at e = 0.0275 over 10 orbits): the
    osculating reference carries J2's twice-per-orbit term of ~1.1 m into y = d R / p."""
    s = _run(0.0275, "elliptical")
    assert s["rms_tracking_error_m"] > 3.0 * limit_cycle_m
