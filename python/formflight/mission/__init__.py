"""The CanX-4&5 mission end to end: separation, formations and reconfigurations flown in
one simulation, summarized per orbit as in Table 1 of Eyer et al. (2010)."""

from formflight.mission.runner import MissionResult, run_mission
from formflight.mission.spec import (
           FormationPhase,
           MissionSpec,
           ReconfigurationPhase,
           SeparationPhase,
           canx45_mission,
)

__all__ = ["FormationPhase", "MissionResult", "MissionSpec", "ReconfigurationPhase", "SeparationPhase",
           "canx45_mission", "run_mission"]
