"""Fuel-aware cluster guidance on Kimmich (2009) Table 1 (issue 19, "Must show"): the
triangle forms (sides within 5 % of the spacing, no keep-out violation) and each chaser
spends at most 1.2 times the best two-impulse rendezvous of the same 10 000 s window. The
yardstick is the independent Lambert scan stored under validation/cluster_lambert/
(lamberthub's Izzo solver on closed-form circular orbits)."""

import json
from pathlib import Path

import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.scenario import load_scenario

SCAN = json.loads((Path(__file__).resolve().parents[1] / "validation" / "cluster_lambert" /
                   "lambert_scan.json").read_text())
YARDSTICK_M_S = {name: c["best_dv_m_s"] for name, c in SCAN["chasers"].items()}
FACTOR = 1.2  # the bound


@pytest.fixture(scope="module")
def runs():
    sc = load_scenario("kimmich2009_fuel")
    return sc, [run_cluster(sc, seed) for seed in range(10)]


def test_yardstick_is_the_reviewed_lambert_optimum():
    # The stored scan reproduces the figures of the fidelity review (361.4 / 266.7 m/s,
    # both departing at t = 0 with 3500 / 3600 s flights), and sits between the Hohmann
    # transfer (163.6 / 117.0 m/s, no phasing constraint) and the paper-mode guidance.
    assert YARDSTICK_M_S["chaser1"] == pytest.approx(361.4, abs=0.05)
    assert YARDSTICK_M_S["chaser2"] == pytest.approx(266.7, abs=0.05)
    assert (SCAN["chasers"]["chaser1"]["t_depart_s"], SCAN["chasers"]["chaser1"]["tof_s"]) == (0.0, 3500.0)
    assert (SCAN["chasers"]["chaser2"]["t_depart_s"], SCAN["chasers"]["chaser2"]["tof_s"]) == (0.0, 3600.0)


def test_triangle_forms_within_five_percent_without_keep_out_violation(runs):
    sc, results = runs
    for seed, res in enumerate(results):
        assert res.error is None, (seed, res.error)
        d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
        assert np.all(np.abs(d / sc.spacing_m - 1.0) < 0.05), (seed, d)
        assert res.min_distance_m > sc.keep_out_m, (seed, res.min_distance_m, res.min_distance_pair)


def test_each_chaser_within_1_2_times_the_best_two_impulse_rendezvous(runs):
    _, results = runs
    for seed, res in enumerate(results):
        for i, name in ((1, "chaser1"), (2, "chaser2")):
            assert res.dv_total_m_s[i] <= FACTOR * YARDSTICK_M_S[name], (seed, name, res.dv_total_m_s[i])
        assert res.dv_total_m_s[0] == 0.0  # the lead never maneuvers


def test_planned_rendezvous_costs_the_scan_optimum_one_cycle_late(runs):
    # The chasers plan at t = 30 s, after two sensed positions of the lead. The scan's
    # cost of departing later rises by about 12 and 8 m/s per 100 s (chaser1, chaser2),
    # so a plan at 30 s must cost the t = 0 optimum plus about a third of that, within
    # the navigation error and the 30 s arrival grid.
    _, results = runs
    slope = {n: (c["best_dv_by_departure"][1][1] - c["best_dv_by_departure"][0][1]) / 100.0
             for n, c in SCAN["chasers"].items()}
    for res in results:
        for i, name in ((1, "chaser1"), (2, "chaser2")):
            expect = YARDSTICK_M_S[name] + 30.0 * slope[name]
            assert res.planned_dv_m_s[i] == pytest.approx(expect, rel=0.01), (name, res.planned_dv_m_s[i], expect)


def test_paper_mode_is_kept_and_costs_more(runs):
    # The same start with the paper's field guidance from t = 0 (kimmich2009.toml).
    _, results = runs
    paper = run_cluster(load_scenario("kimmich2009"), 0)
    for i in (1, 2):
        assert paper.dv_total_m_s[i] > 1.5 * results[0].dv_total_m_s[i], (i, paper.dv_total_m_s[i])
