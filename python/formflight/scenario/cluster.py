"""A co-planar (2D) or 3D cluster navigating by potential fields and CW targeting
(Kimmich 2009). Positions are ECI metres in files (the paper's Table 1 gives km)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Literal

import numpy as np
from pydantic import Field

from formflight.scenario.base import ScenarioBase
from formflight.scenario.common import Dynamics, Problem, Real, Strict, Whole
from formflight.scenario.truth import Truth

#: Keys of a cluster scenario that do not reach the simulation: those every scenario has
#: (file, campaign) but the sky a [truth] world flies in (epoch, time_scale, eop_file),
#: its kind and its figures.
SKY = frozenset({"epoch", "time_scale", "eop_file"})
NOT_SIMULATED = (frozenset(ScenarioBase.model_fields) - SKY) | {"kind", "figures", "animation_frames"}

_NAME = r"^[A-Za-z][A-Za-z0-9_]{0,31}$"


class ClusterDynamics(Dynamics):
    """Truth dynamics of the cluster: two-body by default, as in the paper; drag (Vallado's table) optional."""

    gravity_degree: Whole = Field(1, ge=1, le=6, description="Zonal degree: 1 point mass (paper), up to 6 (J2..J6) [-].")


class Satellite(Strict):
    """One cluster member; velocity defaults to the circular velocity at its position."""

    name: str = Field(..., pattern=_NAME, description="Satellite name (column prefix).")
    role: Literal["lead", "chaser"] = Field("chaser", description="lead: flies its orbit, never maneuvers; chaser: navigates.")
    pos_x_m: Real = Field(..., description="ECI position x [m].")
    pos_y_m: Real = Field(..., description="ECI position y [m].")
    pos_z_m: Real = Field(0.0, description="ECI position z [m].")
    vel_x_m_s: Real | None = Field(None, description="ECI velocity x [m/s]; all three or none (circular orbit).")
    vel_y_m_s: Real | None = Field(None, description="ECI velocity y [m/s].")
    vel_z_m_s: Real | None = Field(None, description="ECI velocity z [m/s].")
    slot_hill_x_m: Real | None = Field(None, description="Fuel-aware guidance: slot in the lead's Hill frame, x (radial) "
                                       "[m]; all three or none (one spacing from the lead toward the chaser's start).")
    slot_hill_y_m: Real | None = Field(None, description="Slot, Hill y (along-track) [m].")
    slot_hill_z_m: Real | None = Field(None, description="Slot, Hill z (orbit normal) [m].")
    ballistic_coeff_kg_m2: Real | None = Field(None, gt=0, description="This satellite's ballistic coefficient "
                                               "m/(C_D A) under dynamics.drag [kg/m^2]; left out = "
                                               "dynamics.ballistic_coeff_kg_m2.")


class RandomCluster(Strict):
    """Chasers placed at random (from the run seed) around the listed lead."""

    count: Whole = Field(..., ge=1, le=1000, description="Random chasers added to the listed satellites [-].")
    radius_m: Real = Field(50e3, gt=0, le=1000e3, description="Within this distance of the lead [m].")
    min_separation_m: Real = Field(1000.0, ge=0, description="At least this far from the lead and each other [m].")


class Sensing(Strict):
    """Each chaser's own GPS and its relative-position sensor for the others (1-sigma per axis)."""

    gps_pos_sigma_m: Real = Field(5.0, ge=0, description="Own GPS position noise [m].")
    gps_vel_sigma_m_s: Real = Field(0.05, ge=0, description="Own GPS velocity noise [m/s].")
    rel_pos_sigma_m: Real = Field(1.0, ge=0, description="Relative position sensor noise [m].")
    range_m: Real | None = Field(None, gt=0, description="Sensing range [m]; left out = unlimited.")


class PotentialField(Strict):
    """Guidance field: valley -a/r^6 plus ridge k exp(-r/L) per satellite (eqs. 1-3), its
    constants derived from spacing_m and keep_out_m."""

    ridge_length_m: Real | None = Field(None, gt=0, description="Ridge decay length L [m]; left out = spacing / 4.")
    continuation_ratio: Real = Field(1.3, ge=0, description="Working spacing max(d, anchor distance / ratio); 0 = off [-].")
    continuation_anchor: Literal["lead", "farthest"] = Field(
        "lead", description="Distance that sets the working spacing: to the lead, or to the farthest satellite.")
    max_step_m: Real = Field(100e3, gt=0, description="Cap on the distance to the intermediate target [m].")
    max_approach_speed_m_s: Real | None = Field(
        None, gt=0, description="Approach-speed limit v_max: CW transfer time = step / v_max, between t_f_s and half "
        "an orbit, and the step ends at the peak's projection on the gradient; left out = t_f_s fixed [m/s].")
    target_velocity: Literal["comoving", "circular", "natural"] = Field(
        "comoving", description="Intermediate target velocity: moving with the cluster, circular at its radius (eq. 4), "
        "or natural (circular far from the lead, blending into comoving as the working spacing shrinks to spacing_m).")


class Guidance(Strict):
    """Which guidance the chasers fly: the paper's field from the start, or a planned
    two-impulse rendezvous to each chaser's slot with the field for the last kilometres."""

    mode: Literal["field", "fuel_aware", "hold"] = Field(
        "field", description="field: the paper's potential-field guidance; fuel_aware: Lambert rendezvous to the slot, "
        "then the field; hold: station keeping of the [formation] table's shape from the start.")
    field_range_m: Real = Field(5000.0, gt=0, description="Another satellite this close hands a chaser not on a "
                                "planned arc over to the field [m]; > spacing_m.")
    replan_error_m: Real = Field(100.0, gt=0, description="Re-plan when the sensed lead is this far from the plan's "
                                 "prediction [m]; also the margin the arc keeps beyond the keep-out radius.")
    fit_samples: Whole = Field(2, ge=2, le=100, description="Lead positions in the orbit fit (one per replan_s) [-].")
    settle_s: Real = Field(2000.0, ge=0, description="Arrive at the slot at least this long before the end [s].")
    search_step_s: Real = Field(120.0, gt=0, description="Grid of the departure / flight-time search [s]; a multiple "
                                "of replan_s.")
    max_revolutions: Whole = Field(1, ge=0, le=5, description="Whole revolutions of the transfer arcs searched [-].")
    onboard_gravity_degree: Whole = Field(1, ge=1, le=2, description="The fuel-aware chasers' onboard model (orbit fits, "
                                          "predictions, arcs): 1 two-body, 2 J2 (arcs corrected to arrive under J2) [-].")
    safety_n_sigma: Real = Field(0.0, ge=0, description="The fuel-aware clearance step: an arc must also keep the "
                                 "keep-out radius at this many sigma of the orbit fits' covariances, or is re-timed "
                                 "(or handed to the field); 0 = the deterministic margin only [-].")


class Formation(Strict):
    """The formation held under guidance.mode = "hold" (docs/models/natural_formations.md): the
    satellites, lead first in phase, on passive relative orbits designed with the onboard J2
    model, or at fixed slots; each chaser corrects with two impulses past a deadband."""

    shape: Literal["circular", "ei_separated", "rigid"] = Field(
        "circular", description="circular: one circle about a virtual centre, phased 360/N deg (constant sides); "
        "ei_separated: 2:1 ellipses with parallel e/i vectors (sides d to sqrt(5) d, passively safe); "
        "rigid: fixed slots (slot_hill_*_m of every chaser), held by thrust.")
    phase_deg: Real = Field(0.0, description="The lead's phase on the natural shapes at t = 0 [deg].")
    control_period_s: Real = Field(600.0, gt=0, description="Interval between deadband checks [s]; a multiple of replan_s.")
    deadband_m: Real = Field(10.0, gt=0, description="Largest predicted position error left uncorrected [m].")
    correction_time_s: Real = Field(1200.0, gt=0, description="First impulse to second of a correction [s]; a multiple "
                                    "of replan_s, at most 0.4 of the lead's period.")
    fit_samples: Whole = Field(20, ge=3, le=200, description="Sensed positions in each relative-state fit (one per "
                               "replan_s) [-].")
    onboard_gravity_degree: Whole = Field(2, ge=1, le=2, description="The chasers' onboard model: 1 point mass, 2 J2 [-].")
    safety_n_sigma: Real = Field(3.0, ge=0, description="A correction arc must keep the keep-out radius from the lead "
                                 "and the others' predictions at this many sigma of their fits, or is not flown; "
                                 "0 = no check [-].")


class Failure(Strict):
    """A chaser that stops maneuvering (the paper's conclusion), and whose orbit may decay."""

    satellite: str = Field(..., pattern=_NAME, description="Name of the failing chaser.")
    t_s: Real = Field(..., ge=0, description="Time it stops maneuvering [s].")
    dv_hill_x_m_s: Real = Field(0.0, description="Last impulse at the failure, its Hill x (radial) [m/s].")
    dv_hill_y_m_s: Real = Field(0.0, description="Last impulse, Hill y (along-track; < 0 starts a decay) [m/s].")
    dv_hill_z_m_s: Real = Field(0.0, description="Last impulse, Hill z (normal) [m/s].")
    ballistic_coeff_kg_m2: Real | None = Field(None, gt=0, description="Its ballistic coefficient from t_s on, under "
                                               "dynamics.drag (a deployed panel or sail: its orbit decays) [kg/m^2]; "
                                               "left out = unchanged.")


class Monitor(Strict):
    """Detecting a failed member from its residual: each chaser predicts every watched member's
    offset from the lead (the mean over a window that ended one window ago) and excludes one whose
    sensed offset misses it by more than residual_m twice in a row."""

    residual_m: Real = Field(60.0, gt=0, description="Residual between the sensed and the predicted offset that "
                             "counts as a miss [m].")
    window_s: Real = Field(300.0, gt=0, description="Window the prediction averages, and its lag [s]; a multiple of "
                           "replan_s, at least 2 x replan_s.")


class Guard(Strict):
    """Not following a failed chaser: ignore a satellite that came near the lead and left."""

    bound_m: Real = Field(..., gt=0, description="Distance from the lead beyond which a returned satellite is ignored [m].")


class ClusterScenario(ScenarioBase):
    """Decentralized cluster navigation."""

    kind: Literal["cluster"] = Field("cluster", description="Scenario kind (selects the model and the runner).")
    dims: Literal[2, 3] = Field(2, description="2: co-planar guidance (paper); 3: spatial.")
    duration_s: Real = Field(10_000.0, gt=0, le=10 * 86400, description="Simulated time [s].")
    spacing_m: Real = Field(1000.0, gt=0, description="Designed distance between neighbours [m].")
    keep_out_m: Real = Field(200.0, gt=0, description="No two satellites closer than this [m] (paper: 0.2 km); < spacing_m / 2.")
    t_f_s: Real = Field(200.0, gt=0, description="CW transfer time to the intermediate target [s].")
    replan_s: Real = Field(30.0, gt=0, description="Re-planning interval [s]; a whole multiple of dynamics.step_s; one history row per plan.")
    figures: bool = Field(True, description="Write the figures (fields, distances) with the run's histories.")
    animation_frames: Whole = Field(30, ge=0, le=1000, description="Frames of the ECI animation GIF; 0 = no animation [-].")
    orbit_normal_eci_x: Real = Field(0.0, description="Orbit normal of circular starts, ECI x [-].")
    orbit_normal_eci_y: Real = Field(0.0, description="Orbit normal, ECI y [-].")
    orbit_normal_eci_z: Real = Field(1.0, description="Orbit normal, ECI z [-] (paper: the x-y plane).")
    dynamics: ClusterDynamics = Field(default_factory=ClusterDynamics)
    satellites: list[Satellite] = Field(default_factory=list, max_length=1000)
    random: RandomCluster | None = Field(None, description="Random chasers around the lead, in addition to the listed satellites.")
    sensing: Sensing = Field(default_factory=Sensing)
    field: PotentialField = Field(default_factory=PotentialField)
    failure: Failure | None = Field(None, description="A chaser that stops navigating (its orbit decaying when it gets a ballistic coefficient).")
    guard: Guard | None = Field(None, description="Guidance that does not follow a failed chaser.")
    monitor: Monitor | None = Field(None, description="Excluding a member whose sensed offset leaves its prediction.")

    guidance: Guidance = Field(default_factory=Guidance)
    formation: Formation | None = Field(None, description="The formation held under guidance.mode = \"hold\".")
    truth: Truth | None = Field(None, description=(
        "Truth force model every satellite flies, in the sky of `epoch` (absent: the [dynamics] zonal truth); "
        "with it dynamics.gravity_degree = 1 and dynamics.drag = false, the onboard models unchanged."))

    def lead_index(self) -> int:
        """Index of the lead among the satellites.

        Returns
        -------
        int
            Position of the satellite whose role is "lead".
        """
        return next(i for i, s in enumerate(self.satellites) if s.role == "lead")

    def core_json(self) -> str:
        """The scenario as the core's cluster configuration reads it (its keys, SI).

        Returns
        -------
        str
            JSON text.
        """
        return json.dumps(self.model_dump(mode="json", exclude=set(NOT_SIMULATED)))

    def initial_states_eci(self, seed: int = 0) -> np.ndarray:
        """ECI states of every satellite at the start.

        The listed satellites first, then the ``[random]`` chasers; a satellite without a
        velocity is on the circular orbit through its position about the orbit normal.

        Parameters
        ----------
        seed : int
            Run seed (draws the random chasers).

        Returns
        -------
        numpy.ndarray
            States, shape (N, 6) [m, m/s].
        """
        from formflight import _core

        return _core.cluster_initial_states(self.core_json(), int(seed))[0]

    def satellite_names(self, seed: int = 0) -> list[str]:
        """Names of every satellite, in the order of `initial_states_eci`.

        Parameters
        ----------
        seed : int
            Run seed (the random chasers are named by their draw).

        Returns
        -------
        list of str
            The names.
        """
        from formflight import _core

        return list(_core.cluster_initial_states(self.core_json(), int(seed))[1])

    def formation_design(self) -> dict:
        """The `[formation]` design for the lead's listed start.

        Returns
        -------
        dict
            `states` (N, 6) ECI starts on the designed relative orbits [m, m/s], `rates`
            (omega, kappa, nu) [rad/s], `size_m` [m], and `ei_separation_m` (N, N), each
            pair's smallest radial/cross-track distance [m].
        """
        from formflight import _core

        return dict(_core.cluster_formation_design(self.core_json()))

    def problems(self, path: str) -> Iterator[Problem]:
        # The rules across keys live in the core (ClusterConfig::validate), once.
        """The rules across keys of a cluster scenario (the core's ClusterConfig checks).

        Parameters
        ----------
        path : str
            Dotted location of this table in the scenario file ("" at the top).

        Yields
        ------
        Problem
            Each rule broken: the key's path, its value and what is allowed.
        """
        from formflight import _core

        found = _core.cluster_check(self.core_json())
        if found is not None:
            field, value, allowed = found
            yield Problem(field, _parse(value), allowed)


def _parse(value: str):
    try:
        return json.loads(value)
    except ValueError:
        return value
