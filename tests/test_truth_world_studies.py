"""The flight software's EKF under the full truth (issue 13): the unmodelled acceleration
measured against a second method, the filter's consistency and the 360 s blackout drift.
Small versions of validation/truth_world/*.py; the full figures are in docs/validation.md
("Full truth: filter consistency and blackout drift")."""

from __future__ import annotations

import sys
from pathlib import Path

import erfa
import formflight as ff
import numpy as np
import pytest
from formflight import _core

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation" / "truth_world"))
from _common import CHIEF_POS, columns, scenario  # noqa: E402
from accel_budget import PARTS, accel_difference, budget, white_psd  # noqa: E402
from blackout_drift import drift  # noqa: E402
from ekf_consistency import RULE_Q_REL, campaign, rule_correlation  # noqa: E402

REL_POS_REQUIREMENT_M = 0.10  # CanX-4&5 relative position determination
PAPER_BLACKOUT_DRIFT_M = 0.40


def test_budget_method_vanishes_when_truth_is_the_onboard_model():
    # Same model in truth and on board: the finite-step difference must be the round-off floor.
    rows = budget("sk_ato1000", 2, full_truth=False)
    for part in ("chief", "deputy", "differential"):
        assert rows[part]["rms_3d_m_s2"] < 1e-10


def test_tuning_rule_of_a_sinusoid_and_a_gauss_markov_process():
    # Closed forms: the autocorrelation of A sin(2 pi t / P) is cos(2 pi tau / P), whose
    # integral to its first zero is P / (2 pi); sigma = A / sqrt(2). The estimate from a
    # record of N samples carries an oscillating term of relative size ~ 1/(omega dt N).
    dt, period = 5.0, 5400.0
    t = np.arange(0.0, 100 * period, dt)
    sigma, tau, q = white_psd(1e-5 * np.sin(2 * np.pi * t / period)[:, None], dt)
    assert sigma == pytest.approx(1e-5 / np.sqrt(2), rel=1e-3)
    assert tau == pytest.approx(period / (2 * np.pi), rel=0.003)
    assert q == pytest.approx(np.sqrt(2 * sigma ** 2 * tau), rel=1e-12)
    # First-order Gauss-Markov of time constant 300 s: autocorrelation exp(-tau/300).
    rng = np.random.default_rng(1)
    phi = np.exp(-dt / 300.0)
    x = np.zeros(200_000)
    w = rng.standard_normal(x.size) * np.sqrt(1 - phi ** 2)
    for k in range(1, x.size):
        x[k] = phi * x[k - 1] + w[k]
    assert white_psd(x[:, None], dt)[1] == pytest.approx(300.0, rel=0.1)


def test_pole_offset_acceleration_matches_erfa():
    # J2..J6 about the ITRF pole in the truth, about GCRF z on board: the difference is the
    # zonal field rotated by ERFA's GCRS->CIRS matrix (IAU 2006/2000A, CIP pole; the zonal
    # field does not see the Earth rotation angle) minus the unrotated one.
    sc = scenario("sk_ato1000", full_truth=True, orbits=2, mode="perfect", truth=PARTS["J2..J6 about the ITRF pole"])
    h = ff.run(sc, seed=0).history
    d = accel_difference(h)
    r = columns(h, CHIEF_POS)
    at = r[:-1] + (r[1:] - r[:-1]) / 3  # the samples stand at t + h/3
    tai = erfa.utctai(*erfa.dtf2d("UTC", 2010, 1, 1, 0, 0, 0.0))
    tt1, tt2 = erfa.taitt(*tai)
    m = erfa.c2i06a(tt1, tt2 + d["t_s"] / 86400.0)
    g = ff.Gravity.egm2008(6)
    zonal = list(g.zonal)
    rotated = np.asarray(_core.gravity_accel(np.einsum("nij,nj->ni", m, at), g.mu, g.radius, zonal))
    expected = np.einsum("nji,nj->ni", m, rotated) - np.asarray(_core.gravity_accel(at, g.mu, g.radius, zonal))
    rms = float(np.sqrt(np.mean(expected ** 2)))
    assert rms > 1e-5  # the ~1 mrad pole offset of 2010 against J2's 1e-2 m/s^2
    assert float(np.sqrt(np.mean((d["chief"] - expected) ** 2))) < 1e-4 * rms


pytestmark_slow = pytest.mark.slow


@pytest.fixture(scope="module")
def consistency():
    return {k: campaign(runs=10, orbits=3, **kw) for k, kw in {
        "j2j6": dict(full_truth=False),
        "full": dict(full_truth=True),
        "full_rule": dict(full_truth=True, accel_psd=1.7e-3),
        "full_rule_correlated": dict(full_truth=True, accel_psd=1.7e-3,
                                     correlation=rule_correlation(1.7e-3, RULE_Q_REL)),
    }.items()}


@pytestmark_slow
def test_filter_consistent_when_truth_is_the_onboard_model(consistency):
    c = consistency["j2j6"]
    assert c["fraction_inside"] > 0.9
    assert c["rel_pos_rms_m"] < REL_POS_REQUIREMENT_M


@pytestmark_slow
def test_default_process_noise_is_overconfident_under_the_full_truth(consistency):
    # 1e-8 m/s^2/sqrt(Hz) against ~1e-4 m/s^2 of unmodelled field: the ANEES leaves its bounds
    # by orders of magnitude, while the relative estimate still meets 10 cm over 3 orbits.
    c = consistency["full"]
    assert c["fraction_inside"] == 0.0 and c["anees_mean"] > 1e3 * c["upper"]
    assert c["rel_pos_rms_m"] < REL_POS_REQUIREMENT_M
    assert c["abs_pos_rms_m"] > 10.0  # far beyond the 3.5 m GPS noise: the filter ignores GPS


@pytestmark_slow
def test_rule_density_removes_overconfidence_but_costs_the_relative_estimate(consistency):
    # The density sqrt(2 sigma^2 tau) of the absolute budget, applied to each spacecraft
    # independently (the EKF's Q has no chief-deputy correlation), makes the filter
    # conservative and lets GPS fix the absolute state; the relative state then gets the
    # sum of two absolute densities instead of the 1e4 times smaller differential one.
    c, ref = consistency["full_rule"], consistency["full"]
    assert c["anees_mean"] < c["upper"]
    assert c["abs_pos_rms_m"] < 2 * 3.5 * np.sqrt(3)
    assert c["rel_pos_rms_m"] > 3 * ref["rel_pos_rms_m"]


@pytestmark_slow
def test_correlated_rule_density_keeps_both_the_absolute_and_the_relative_estimate(consistency):
    # The same absolute density with the chief-deputy correlation that leaves the relative
    # state the budget's differential density: not overconfident, the absolute state on the
    # GPS fixes as with the uncorrelated rule, and the relative estimate within the 10 cm
    # requirement, no worse than under the default density.
    c, ref, uncorrelated = consistency["full_rule_correlated"], consistency["full"], consistency["full_rule"]
    assert c["anees_mean"] < c["upper"]
    assert c["abs_pos_rms_m"] < 2 * 3.5 * np.sqrt(3)
    assert c["rel_pos_rms_m"] < REL_POS_REQUIREMENT_M
    assert c["rel_pos_rms_m"] < ref["rel_pos_rms_m"] and c["rel_pos_rms_m"] < uncorrelated["rel_pos_rms_m"] / 10


@pytestmark_slow
@pytest.mark.parametrize("name", ["sk_ato1000", "sk_pco100"])
def test_blackout_drift_beside_the_papers_40_cm(name):
    j2j6 = drift(name, 3, full_truth=False)
    full = drift(name, 3, full_truth=True)
    # Relative drift: below the paper's 40 cm under both truths.
    assert j2j6["rel"].max() < PAPER_BLACKOUT_DRIFT_M and full["rel"].max() < PAPER_BLACKOUT_DRIFT_M
    # Absolute chief drift: below 40 cm only when the truth is the onboard model.
    assert j2j6["abs"].max() < PAPER_BLACKOUT_DRIFT_M < full["abs"].min()


def test_scheduled_blackout_is_checked_with_its_key():
    gps = ff.load("sk_ato1000").navigation.gps
    with pytest.raises(ValueError, match=r"navigation\.gps\.scheduled_outages_s\[1\].*0 <= start_s < end_s"):
        ff.load("sk_ato1000").model_copy(update={"navigation": ff.load("sk_ato1000").navigation.model_copy(
            update={"gps": gps.model_copy(update={"scheduled_outages_s": [(10.0, 20.0), (400.0, 300.0)]})})})


@pytestmark_slow
def test_cannonball_differential_drag_scales_with_the_mass_difference():
    # (1/m_c - 1/m_d): full tank 7.0 kg against the 6.5 kg chief, empty 6.716 kg, equal masses.
    from differential_drag import cases, differential_drag, fly

    c = cases(7.0)
    runs = {k: fly(400e3, *c[k], 3) for k in ("no drag (rest of the full truth)", "cannonball, full tank",
                                                "cannonball, empty tank", "cannonball, chief mass = deputy mass")}
    base = runs["no drag (rest of the full truth)"][1]
    along = {k: differential_drag(acc, base, v)[1] for k, (_, acc, v) in runs.items()}
    expected = (1 / 6.5 - 1 / 7.0) / (1 / 6.5 - 1 / (7.0 - 0.2840819558944744))
    assert along["cannonball, full tank"] / along["cannonball, empty tank"] == pytest.approx(expected, rel=0.03)
    assert abs(along["cannonball, chief mass = deputy mass"]) < 0.02 * along["cannonball, full tank"]
