"""Separation and reconfiguration maneuvers (paper sections 3 and 8): two-burn plans
from eq. 28 with SQP-optimized burn times, checked in the J2..J6 propagation, and the
impulsive HCW baseline."""

from formflight.maneuvers.mission_plans import MissionManeuvers, plan_mission_maneuvers
from formflight.maneuvers.plans import (
                                                  POSITION_TOLERANCE_M,
                                                  VELOCITY_TOLERANCE_M_S,
                                                  Burn,
                                                  ManeuverPlan,
)
from formflight.maneuvers.reconfiguration import (
                                                  MISSION_FORMATIONS,
                                                  MISSION_RECONFIGURATIONS,
                                                  default_duration_s,
                                                  formation_start_states,
                                                  plan_reconfiguration,
                                                  states_after_formation,
)
from formflight.maneuvers.separation import (
                                                  SeparationPlan,
                                                  plan_separation,
                                                  separation_impulses,
                                                  separation_plan,
)
from formflight.maneuvers.transfer import TransferProblem, transfer_problem

__all__ = ["MissionManeuvers", "plan_mission_maneuvers", "POSITION_TOLERANCE_M", "VELOCITY_TOLERANCE_M_S", "Burn", "ManeuverPlan", "MISSION_FORMATIONS",
           "MISSION_RECONFIGURATIONS", "default_duration_s", "formation_start_states", "plan_reconfiguration", "states_after_formation",
           "SeparationPlan", "plan_separation", "separation_impulses", "separation_plan", "TransferProblem",
           "transfer_problem"]
