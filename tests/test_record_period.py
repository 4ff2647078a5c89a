"""The history's record period thins the rows, not the flight: the same scenario recorded
at the GNC period and at four times it gives, at the common times, the same rows. (A record period that is not a whole
multiple of the GNC period is one of tests/data/bad_scenarios.)"""

import numpy as np
from formflight.io.tables import read_table
from formflight.runners import campaign_run, run_scenario
from formflight.scenario.loader import load_scenario


def _run(tmp_path, name, record_period_s):
    """(summary, history) of two orbits of the 1000 m ATO, no figures."""
    sc = load_scenario("sk_ato1000").model_copy(update={"orbits": 2})
    sc = sc.model_copy(update={"gnc": sc.gnc.model_copy(update={"record_period_s": record_period_s})})
    out = tmp_path / name
    with campaign_run():
        summary = run_scenario(sc, out)
    return summary, read_table(out / "history.parquet")


def test_record_period_changes_the_rows_not_the_flight(tmp_path):
    _, h_full = _run(tmp_path, "full", None)
    _, h_thin = _run(tmp_path, "thin", 20.0)
    gnc = load_scenario("sk_ato1000").gnc.gnc_period_s
    step = round(20.0 / gnc)
    # Phases end on whole record periods, so the thinned run may fly a few GNC steps
    # longer; over the common span its rows are every fourth row of the full history.
    n = min(len(h_thin["t_s"]), (len(h_full["t_s"]) - 1) // step + 1)
    assert n > 100
    np.testing.assert_array_equal(np.diff(h_thin["t_s"]), 20.0)
    for col in ("t_s", "tracking_error_m"):
        np.testing.assert_array_equal(h_thin[col][:n], h_full[col][::step][:n])
