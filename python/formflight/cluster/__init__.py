"""Decentralized cluster navigation (Kimmich 2009): potential-field guidance with
Clohessy-Wiltshire two-impulse targeting for N satellites, in 2D or 3D."""

from formflight.cluster.config import ClusterConfig, FailureSpec, circular_state
from formflight.cluster.simulate import (
                                         ClusterResults,
                                         field,
                                         field_constants,
                                         field_peak,
                                         random_starts,
                                         run_cluster,
)

__all__ = ["ClusterConfig", "ClusterResults", "FailureSpec", "circular_state", "field",
           "field_constants", "field_peak", "random_starts", "run_cluster"]
from formflight.cluster.scenario import cluster_config, load_config, run_scenario  # noqa: E402

__all__ += ["cluster_config", "load_config", "run_scenario"]
