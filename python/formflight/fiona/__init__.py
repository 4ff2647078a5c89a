"""FIONA, the CanX-4&5 formation-flying algorithm: LQR station keeping with PWM thrusting,
attitude prediction, GPS/EKF navigation and reconfiguration maneuvers (Eyer et al. 2010)."""

from formflight.fiona.lqr import hcw_a_matrix, lqr_gain, paper_weights
from formflight.fiona.navigation import NavigationConfig
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.fiona.station_keeping import StationKeepingResult, run_station_keeping

__all__ = ["FionaConfig", "NavigationConfig", "FormationSpec", "StationKeepingResult", "hcw_a_matrix", "lqr_gain",
           "paper_weights", "run_station_keeping"]
