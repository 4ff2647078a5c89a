"""The CanX-4&5 mission end to end: separation, formations and reconfigurations flown in
one simulation, summarized per orbit as in Table 1 of Eyer et al. (2010). The mission is
a `formflight.scenario.MissionScenario` (e.g. `formflight.load("canx45")`)."""

from formflight.mission.runner import MissionResult, run_mission

__all__ = ["MissionResult", "run_mission"]
