"""Runner of `kind = "cluster"`: decentralized cluster navigation (Kimmich 2009).

`formflight.cluster.scenario.run_model` writes the ECI ephemerides (`ephemeris.parquet`,
what export-oem reads), the pairwise distances and the guidance history, the figures and
the ECI animation; a campaign keeps the smallest pairwise distance over time as its
envelope (the keep-out margin) and writes no figures (its scratch directory is dropped)."""

from __future__ import annotations

from formflight.cluster.scenario import DISTANCES_FILE, run_model
from formflight.runners import register

register("cluster", run_model, envelope_file=DISTANCES_FILE, envelope_column="min_pair_distance_m")
