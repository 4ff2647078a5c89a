"""Collision-risk check under navigation uncertainty (docs/models/natural_formations.md,
"Safety under uncertainty"): a Monte Carlo of navigation errors over close encounters,
the check's misses against the Gaussian tail bound and its false alarms."""

from __future__ import annotations

import math

import pytest
from formflight import _core

KEEP_OUT_M = 200.0


def _campaign(n_sigma: float, seed: int = 7) -> dict:
    # The hold scenarios' navigation: 20 relative positions 30 s apart, 1 m per axis;
    # 3000 s predictions, checked every 10 s.
    return _core.cluster_collision_monte_carlo(KEEP_OUT_M, n_sigma, 1.0, 20, 30.0, 3000.0, 10.0, 200, 20, seed)


@pytest.mark.parametrize("n_sigma", [0.0, 1.0, 2.0, 3.0])
def test_misses_stay_under_the_gaussian_tail(n_sigma):
    # A truly unsafe encounter passes only if the estimate errs outward by more than N
    # sigma along the line of sight at the closest approach: at most the one-sided tail
    # Phi(-N) of the checks (plus three binomial standard deviations).
    c = _campaign(n_sigma)
    assert c["unsafe_total"] > 500 and c["safe_total"] > 2000
    tail = 0.5 * math.erfc(n_sigma / math.sqrt(2.0))
    bound = tail + 3.0 * math.sqrt(tail * (1 - tail) / c["unsafe_total"])
    assert c["unsafe_passed"] / c["unsafe_total"] <= bound, c


def test_three_sigma_check_never_passes_a_true_approach_and_rarely_flags_a_safe_one():
    # The must-show: no true approach inside the keep-out when the check passed; the
    # false alarms (close encounters, within 3 keep-out radii, flagged though safe) are
    # few, and the margin is what separates it from the bare estimate (N = 0 misses).
    c3, c0 = _campaign(3.0), _campaign(0.0)
    assert c3["unsafe_passed"] == 0
    assert c0["unsafe_passed"] > 0
    assert c3["safe_flagged"] / c3["safe_total"] < 0.05, c3


def test_collision_table_script_prints_the_documented_table():
    # validation/cluster_collision/collision_table.py regenerates the table both docs quote.
    import importlib.util
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("collision_table", root / "validation/cluster_collision/collision_table.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    table = mod.rows()
    for doc in ("docs/models/natural_formations.md", "docs/validation/cluster_navigation.md"):
        lines = (root / doc).read_text().splitlines()
        start = lines.index(table[0])
        assert lines[start:start + len(table)] == table, doc
