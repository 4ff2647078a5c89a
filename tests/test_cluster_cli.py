"""The cluster scenario through the framework: `formflight run kimmich2009` and
`formflight mc kimmich2009` (Kimmich 2009, Table 1)."""

from __future__ import annotations

import numpy as np
import pytest
from formflight.cli.main import app
from formflight.io.results import read_ephemerides, read_json
from formflight.io.tables import read_table
from typer.testing import CliRunner

NAMES = ("lead", "chaser1", "chaser2")


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-kimmich2009")
    res = CliRunner().invoke(app, ["run", "kimmich2009", "--out", str(out)])
    assert res.exit_code == 0, res.output
    return out


def test_run_writes_the_summary_with_the_table1_result(cli_run):
    s = read_json(cli_run / "summary.json")
    pairs = s["final_pairwise_distance_m"]
    assert set(pairs) == {"lead-chaser1", "lead-chaser2", "chaser1-chaser2"}
    sides = np.array(list(pairs.values()))
    # Issue bounds: an equilateral triangle, sides within 5 % of each other and within 10 %
    # of the designed 1000 m, never closer than the 200 m keep-out.
    assert sides.max() / sides.min() - 1.0 < 0.05
    assert np.all(np.abs(sides / 1000.0 - 1.0) < 0.10)
    assert s["min_distance_m"] > s["keep_out_m"] == 200.0 and s["keep_out_violated"] is False
    assert s["min_distance_pair"][0] in NAMES and s["min_distance_pair"][1] in NAMES
    assert 0.0 < s["time_to_converge_s"] < s["duration_s"]
    assert set(s["dv_m_s"]) == set(NAMES) and s["dv_m_s"]["lead"] == 0.0
    assert s["dv_m_s"]["chaser1"] > 0 and s["dv_m_s"]["chaser2"] > 0
    assert s["dv_total_m_s"] == pytest.approx(sum(s["dv_m_s"].values()), rel=1e-12)
    assert s["seed"] == 0 and s["scenario"] == "kimmich2009" and s["error"] is None
    # The final distances are those of the ephemerides' last row.
    t, eph = read_ephemerides(cli_run)
    d = np.linalg.norm(eph["lead"][-1, :3] - eph["chaser1"][-1, :3])
    assert pairs["lead-chaser1"] == pytest.approx(d, rel=1e-12)
    assert s["duration_s"] == t[-1]


def test_run_writes_histories_figures_and_manifest(cli_run):
    man = read_json(cli_run / "manifest.json")
    assert man["kind"] == "cluster" and man["seed"] == 0
    assert man["scenario"]["satellites"][1]["pos_x_m"] == 6970e3  # the scenario as run
    for f in ("summary.json", "ephemeris.parquet", "distances.parquet", "guidance.parquet", "field_single.png",
              "field_cluster.png", "distances.png", "eci_animation.gif"):
        assert f in man["files"] and (cli_run / f).stat().st_size > 0, f
    from PIL import Image

    with Image.open(cli_run / "eci_animation.gif") as im:
        assert im.n_frames == 30  # the scenario's animation_frames
    g = read_table(cli_run / "guidance.parquet")
    s = read_json(cli_run / "summary.json")
    for n in NAMES:
        assert g[f"{n}_dv_cum_m_s"][-1] == pytest.approx(s["dv_m_s"][n], rel=1e-12)


def test_run_results_export_as_oem(cli_run):
    # Every satellite's ephemeris in its own file, read back by the independent KVN reader,
    # to 1 mm at the samples (a segment starts at each impulse with the velocity after it,
    # so compare positions).
    from test_io_oem import parse_oem_kvn

    res = CliRunner().invoke(app, ["export-oem", str(cli_run)])
    assert res.exit_code == 0, res.output
    _, eph = read_ephemerides(cli_run)
    for n in NAMES:
        segs = parse_oem_kvn((cli_run / f"ephemeris_{n}.oem").read_text())
        assert {s["meta"]["OBJECT_NAME"] for s in segs} == {n.upper()}
        got = np.vstack([np.array(s["states"])[1 if i else 0:] for i, s in enumerate(segs)]) * 1000.0
        assert got.shape == eph[n].shape and np.max(np.abs(got[:, :3] - eph[n][:, :3])) < 1e-3


def test_mc_on_local_threads_disperses_starts_and_noise(tmp_path):
    res = CliRunner().invoke(app, ["mc", "kimmich2009", "--runs", "4", "--threads", "2", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    from formflight.montecarlo import execute_run, read_runs
    from formflight.scenario import load_scenario

    recs = read_runs(tmp_path)
    assert [r["run"] for r in recs] == [0, 1, 2, 3] and all(r["status"] == "ok" for r in recs)
    model = load_scenario("kimmich2009")
    keys = {"satellites.1.pos_x_m", "satellites.1.pos_y_m", "satellites.2.pos_x_m", "satellites.2.pos_y_m",
            "sensing.gps_pos_sigma_m", "sensing.rel_pos_sigma_m"}
    for r in recs:
        assert set(r["dispersions"]) == keys
        assert 0.8 * 5.0 <= r["dispersions"]["sensing.gps_pos_sigma_m"] < 1.2 * 5.0
        assert r["dispersions"]["satellites.1.pos_x_m"] != 6970e3
        f = r["figures"]
        sides = np.array([f[f"final_pairwise_distance_m.{p}"] for p in ("lead-chaser1", "lead-chaser2",
                                                                         "chaser1-chaser2")])
        assert sides.max() / sides.min() - 1.0 < 0.05 and np.all(np.abs(sides / 1000.0 - 1.0) < 0.10), sides
        assert f["min_distance_m"] > 200.0
        assert len(r["envelope"]) == model.montecarlo.envelope_points
        assert min(r["envelope"]) >= f["min_distance_m"] - 1e-9  # sampled at plans, min at every step
    # Distinct draws per run, and a run computed alone gives the same figures as on threads.
    assert len({r["dispersions"]["satellites.2.pos_y_m"] for r in recs}) == 4
    alone = execute_run(model.model_dump(mode="json"), 2, model.montecarlo.root_seed, model.montecarlo.envelope_points)
    assert alone["figures"] == recs[2]["figures"] and alone["seed"] == recs[2]["seed"]
    table = read_table(tmp_path / "campaign.parquet")
    assert len(table["run"]) == 4 and "fig.time_to_converge_s" in table
    assert read_json(tmp_path / "manifest.json")["envelope_column"] == "min_pair_distance_m"
    assert (tmp_path / "plots" / "envelope.png").stat().st_size > 0
