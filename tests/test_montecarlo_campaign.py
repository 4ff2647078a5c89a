"""Campaign machinery: seeds, dispersions, the same figures serially and on threads,
failed runs recorded, statistics and plots; per kind in montecarlo_cases.CASES."""

from __future__ import annotations

import math

import numpy as np
import pyarrow.parquet as pq
import pytest
from formflight.io.results import read_json
from formflight.montecarlo import CampaignMismatch, execute_run, read_runs, run_campaign, run_seeds
from formflight.scenario import validate_scenario
from montecarlo_cases import CASES

KINDS = sorted(CASES)


def figures_of(records):
    return [(r["run"], r["seed"], r["status"], r["dispersions"], r["figures"], r["envelope"]) for r in records]


@pytest.fixture(scope="module", params=KINDS)
def serial(request, tmp_path_factory):
    kind = request.param
    model = validate_scenario(CASES[kind]())
    out = tmp_path_factory.mktemp(f"serial-{kind}")
    res = run_campaign(model, out, threads=1)
    return kind, model, out, res


def test_serial_campaign_completes(serial):
    kind, model, out, res = serial
    assert res.completed == res.runs == model.montecarlo.runs
    assert res.failed == 0, read_json(out / "statistics.json")["errors"]
    man = read_json(out / "manifest.json")
    assert man["status"] == "complete" and man["root_seed"] == model.montecarlo.root_seed
    assert len(list((out / "runs").glob("run_*.parquet"))) == res.runs


def test_threads_give_bit_identical_figures(serial, tmp_path):
    kind, model, out, _ = serial
    res = run_campaign(model, tmp_path, threads=2)
    assert res.completed == res.runs
    assert figures_of(read_runs(tmp_path)) == figures_of(read_runs(out))


def test_drawn_dispersions_follow_the_seed_rule(serial):
    # Recompute run i's draws straight from numpy: SeedSequence(root, spawn_key=(i,)),
    # child 0 -> PCG64 -> one standard normal (or uniform) per dispersion, in table order.
    kind, model, out, _ = serial
    mc = model.montecarlo
    nominal = model.model_dump()
    from formflight.scenario import get_path

    for rec in read_runs(out)[:10]:
        child = np.random.SeedSequence(mc.root_seed, spawn_key=(rec["run"],)).spawn(2)
        g = np.random.Generator(np.random.PCG64(child[0]))
        for d in mc.dispersions:
            x = d.mean + d.sigma * g.standard_normal() if d.distribution == "normal" else d.low + (d.high - d.low) * g.random()
            want = x if d.apply == "set" else (get_path(nominal, d.parameter) + x if d.apply == "add" else get_path(nominal, d.parameter) * x)
            assert rec["dispersions"][d.parameter] == want
        assert rec["seed"] == int(child[1].generate_state(1, dtype=np.uint64)[0])


def test_a_run_does_not_depend_on_the_campaign_size(serial):
    kind, model, out, _ = serial
    rec = execute_run(model.model_dump(mode="json"), 7, model.montecarlo.root_seed, model.montecarlo.envelope_points)
    ref = next(r for r in read_runs(out) if r["run"] == 7)
    assert figures_of([rec]) == figures_of([ref])
    assert run_seeds(1, 3)[1] != run_seeds(1, 4)[1] != run_seeds(2, 3)[1]


def test_statistics_match_the_table(serial):
    kind, model, out, _ = serial
    stats = read_json(out / "statistics.json")
    table = pq.read_table(out / "campaign.parquet").to_pydict()
    assert len(table["run"]) == model.montecarlo.runs
    checked = 0
    for k, d in stats["figures"].items():
        v = np.asarray(table["fig." + k], dtype=float)
        assert math.isclose(d["mean"], float(np.mean(v)), rel_tol=1e-12, abs_tol=1e-12)
        assert math.isclose(d["p95"], float(np.percentile(v, 95)), rel_tol=1e-12, abs_tol=1e-12)
        checked += 1
    assert checked > 3
    # Drawn normal dispersions: sample mean within 4 standard errors of nominal + mean, and
    # the sample standard deviation within 30 % of sigma (4 standard errors at 100 runs).
    from formflight.scenario import get_path

    for disp in model.montecarlo.dispersions:
        if disp.distribution == "normal" and disp.sigma > 0 and disp.apply == "add":
            v = np.asarray(table["disp." + disp.parameter])
            centre = get_path(model.model_dump(), disp.parameter) + disp.mean
            assert abs(v.mean() - centre) < 4 * disp.sigma / math.sqrt(len(v))
            assert np.std(v, ddof=1) == pytest.approx(disp.sigma, rel=0.3)
    env = stats["envelope"]
    runs = read_runs(out)
    median = np.median(np.array([r["envelope"] for r in runs]), axis=0)
    assert np.allclose(env["p50"], median, rtol=0, atol=1e-9)
    assert (out / "plots" / "envelope.png").stat().st_size > 1000
    assert any(p.startswith("plots/hist_") for p in stats["plots"])


def test_failed_runs_are_recorded_and_the_campaign_goes_on(tmp_path):
    # Dispersing the chief's altitude uniformly over 50-300 km: draws below the 100 km
    # perigee limit make invalid scenarios; those runs fail with the checker's message.
    data = CASES["propagation"]()
    data["orbits"] = 1
    data["montecarlo"] = {"root_seed": 5, "runs": 24, "dispersions": [
        {"parameter": "chief.altitude_m", "distribution": "uniform", "low": 50e3, "high": 300e3, "apply": "set"}]}
    model = validate_scenario(data)
    res = run_campaign(model, tmp_path, threads=2)
    recs = read_runs(tmp_path)
    assert len(recs) == 24 == res.completed
    r_eq = 6378136.3
    expect_fail = []
    for i in range(24):
        g = np.random.Generator(np.random.PCG64(np.random.SeedSequence(5, spawn_key=(i,)).spawn(2)[0]))
        alt = 50e3 + 250e3 * g.random()
        expect_fail.append((r_eq + alt) * (1 - 0.001) - r_eq < 100e3)
    assert [r["status"] == "failed" for r in recs] == expect_fail
    assert 0 < sum(expect_fail) < 24
    for r in recs:
        if r["status"] == "failed":
            assert "chief.altitude_m" in r["error"]
    stats = read_json(tmp_path / "statistics.json")
    assert stats["failed"] == sum(expect_fail) == res.failed


def test_resume_refuses_another_scenario(serial, tmp_path):
    kind, model, out, _ = serial
    run_campaign(model, tmp_path, runs=2)
    other = model.model_copy(update={"montecarlo": model.montecarlo.model_copy(update={"root_seed": 1})})
    with pytest.raises(CampaignMismatch):
        run_campaign(other, tmp_path, runs=2)


def test_resume_computes_only_missing_runs(serial, tmp_path):
    kind, model, out, _ = serial
    first = run_campaign(model, tmp_path, runs=10)
    assert first.executed == 10
    (tmp_path / "runs" / "run_000003.parquet").unlink()
    again = run_campaign(model, tmp_path, runs=12)
    assert again.executed == 3 and again.completed == 12
    ref = [r for r in read_runs(out) if r["run"] < 12]
    assert figures_of(read_runs(tmp_path)) == figures_of(ref)


def test_whole_number_keys_take_the_rounded_draw():
    # An outage count dispersed by a normal draw: the run uses, and records, the nearest
    # whole number, which the model accepts.
    from formflight.montecarlo.dispersions import apply_values

    nominal = validate_scenario({"kind": "station_keeping"}).model_dump(mode="json")
    data, used = apply_values(nominal, {"navigation.gps.outages_per_orbit_max": 41.6, "deputy.wet_mass_kg": 6.9})
    assert used == {"navigation.gps.outages_per_orbit_max": 42.0, "deputy.wet_mass_kg": 6.9}
    model = validate_scenario(data)
    assert model.navigation.gps.outages_per_orbit_max == 42 and model.deputy.wet_mass_kg == 6.9
