"""Decentralized cluster navigation (Kimmich 2009): potential-field guidance with
Clohessy-Wiltshire two-impulse targeting for N satellites, in 2D or 3D, and a fuel-aware
mode that plans a two-impulse rendezvous to each chaser's slot.

A run is configured by its scenario model, `formflight.scenario.ClusterScenario`; the runner
(`formflight.runners.cluster_runner`) writes its tables and figures."""

from formflight.cluster.simulate import (
    ClusterResults,
    FailedSatellite,
    circular_state,
    field,
    field_constants,
    field_peak,
    random_starts,
    run_cluster,
)

__all__ = ["ClusterResults", "FailedSatellite", "circular_state", "field", "field_constants", "field_peak",
           "random_starts", "run_cluster"]
