"""Scenario files: one pydantic model per kind, loaded from TOML and checked.

    load_scenario("canx45")            # a built-in scenario
    load_scenario("my_case.toml")      # a file
    validate_scenario({...})           # a parsed table; ScenarioError lists every problem
"""

from formflight.scenario.base import ScenarioBase
from formflight.scenario.cluster import ClusterScenario, Satellite
from formflight.scenario.common import ChiefOrbit, Dynamics, Problem, RelativeState
from formflight.scenario.loader import (
                                        KINDS,
                                        Scenario,
                                        ScenarioError,
                                        builtin_names,
                                        get_path,
                                        json_schema,
                                        load_scenario,
                                        loads_scenario,
                                        set_path,
                                        validate_scenario,
)
from formflight.scenario.montecarlo_table import Dispersion, MonteCarlo
from formflight.scenario.propagation import DeputyStart, PropagationScenario
from formflight.scenario.station_keeping import (
                                        PWM_STABILITY_LIMIT_S,
                                        Formation,
                                        FormationPhase,
                                        Gnc,
                                        MissionScenario,
                                        Navigation,
                                        ReconfigurationPhase,
                                        SeparationPhase,
                                        StationKeepingScenario,
)

__all__ = ["ScenarioBase", "ClusterScenario", "Satellite", "ChiefOrbit", "Dynamics", "Problem", "RelativeState",
           "KINDS", "Scenario", "ScenarioError", "builtin_names", "get_path", "json_schema", "load_scenario",
           "loads_scenario", "set_path", "validate_scenario", "Dispersion", "MonteCarlo", "DeputyStart",
           "PropagationScenario", "PWM_STABILITY_LIMIT_S", "Formation", "FormationPhase", "Gnc", "MissionScenario",
           "Navigation", "ReconfigurationPhase", "SeparationPhase", "StationKeepingScenario"]
