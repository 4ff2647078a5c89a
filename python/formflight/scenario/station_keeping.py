"""Station keeping (one formation) and the whole mission (phases), with the CanX-4&5 settings
of Eyer et al. (2010) as defaults."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Annotated, Literal

from pydantic import Field

from formflight.gravity import STANDARD_GRAVITY_M_S2
from formflight.scenario.base import ScenarioBase
from formflight.scenario.chief_sources import (
    Chief,
    default_chief,
    scenario_epoch_utc,
    source_of,
    source_state_gcrf,
)
from formflight.scenario.common import (
    ChiefOrbit,
    Dynamics,
    Problem,
    Real,
    RealPair,
    RealTriple,
    RelativeState,
    Strict,
    Whole,
    core_problems,
    join,
)
from formflight.scenario.truth import Truth

# Rocket equation: the propellant that gives 14.22 m/s (section 2.2) to a 7 kg deputy at Isp 35 s.
CANX45_PROPELLANT_KG = 7.0 * (1.0 - math.exp(-14.22 / (35.0 * STANDARD_GRAVITY_M_S2)))

# Eyer 2010, section 6: the PWM approximation breaks down above this period (the rule
# itself is the core's, config/spacecraft.rs).
PWM_STABILITY_LIMIT_S = 155.0

# The tables and keys of a chief-deputy scenario that the core configuration reads.
SPACECRAFT_TABLES = ("chief", "dynamics", "deputy", "thruster", "gnc", "attitude", "lqr", "navigation", "truth",
                     "handoff", "epoch", "time_scale", "eop_file")
_GCRF_KEYS = ("pos_gcrf_x_m", "pos_gcrf_y_m", "pos_gcrf_z_m", "vel_gcrf_x_m_s", "vel_gcrf_y_m_s", "vel_gcrf_z_m_s")


def _chief_elements_only(d: dict) -> dict:
    """The tables with the chief's elements only (the cross-key checks: a source's state
    is resolved, and checked, by formflight.scenario.chief_sources)."""
    d["chief"] = {k: v for k, v in d["chief"].items() if k in ChiefOrbit.model_fields}
    return d


def _with_resolved_chief(sc: SpacecraftScenario, d: dict) -> dict:
    """The tables with a source-given chief (TLE, GCRF state, OEM/OPM) as the GCRF state it
    resolves to at the scenario epoch, under the `[chief.gcrf]` keys."""
    d = _chief_elements_only(d)
    if source_of(sc.chief) is not None:
        epoch_utc = scenario_epoch_utc(sc)
        x = source_state_gcrf(sc.chief, epoch_utc)
        d["chief"]["gcrf"] = {**{k: float(v) for k, v in zip(_GCRF_KEYS, x)}, "epoch_utc": epoch_utc}
    return d


class Deputy(Strict):
    """The thrusting spacecraft."""

    wet_mass_kg: Real = Field(7.0, gt=0, description="Deputy mass with its propellant at the start [kg].")
    initial: RelativeState | None = Field(None, description=(
        "Initial relative state; default: on the reference (station keeping, and a mission that begins in a "
        "formation). A mission that begins with a separation starts joined and takes none."))


class Nozzles(Strict):
    """The nozzles behind the thrust (docs/models/thruster_nozzles.md)."""

    layout: Literal["ideal", "single", "cruciform"] = Field("ideal", description=(
        "ideal: one error-free nozzle on the thrust axis; single: one nozzle with the errors below; cruciform: "
        "CNAPS's four, each a quarter of thruster.thrust_n, at +-arm_m along body y and z."))
    arm_m: Real = Field(0.07, ge=0, le=1, description="Distance of each cruciform nozzle from the face centre [m].")
    face_offset_m: Real = Field(0.1, ge=0, le=1, description="Distance of the thrust face from the body centre [m].")
    com_offset_body_m: RealTriple = Field([0.0, 0.0, 0.0], description=(
        "Centre of mass from the body centre, body frame (x the thrust axis, z the antenna) [m]."))
    bias_sigma_frac: Real = Field(0.0, ge=0, le=0.5, description="1-sigma magnitude bias of each nozzle, drawn per run [-].")
    misalignment_sigma_deg: Real = Field(0.0, ge=0, le=10, description=(
        "1-sigma misalignment of each nozzle per transverse axis, drawn per run [deg]."))
    impulse_bit_sigma_n_s: Real = Field(0.0, ge=0, le=1, description=(
        "1-sigma impulse error of each nozzle's pulse, whatever its length (relative error grows as 1/on-time) [N s]."))
    off_pulsing: bool = Field(True, description="Cruciform: shorten nozzles' pulses so the thrust passes the centre of mass.")
    calibration_residual_frac: Real = Field(1.0, ge=0, le=1, description=(
        "Fraction of each nozzle's bias and misalignment its calibration leaves unknown (1: uncalibrated) [-]."))


class Thruster(Strict):
    """Constant-thrust cold-gas thruster fired by pulse-width modulation."""

    thrust_n: Real = Field(0.005, gt=0, le=10, description="Thrust when on [N].")
    isp_s: Real = Field(35.0, gt=0, le=10000, description="Specific impulse [s].")
    min_on_time_s: Real = Field(0.02, ge=0, description="Shortest firing; shorter commands are dropped [s].")
    propellant_kg: Real = Field(CANX45_PROPELLANT_KG, ge=0, description=(
        "Propellant on board at the start [kg]; the default gives the paper's 14.22 m/s on 7 kg at Isp 35 s."))
    magnitude_error_sigma_frac: Real = Field(0.01, ge=0, le=1, description="1-sigma thrust magnitude error [fraction of thrust].")
    direction_error_sigma_deg: Real = Field(0.5, ge=0, le=90, description="1-sigma thrust direction error [deg].")
    nozzles: Nozzles = Field(default_factory=Nozzles)


class Gnc(Strict):
    """Rates of the flight software."""

    gnc_period_s: Real = Field(5.0, gt=0, description="Navigation/guidance/control step [s].")
    pwm_period_s: Real = Field(65.0, gt=0, description="PWM cycle [s]; a multiple of gnc_period_s below 155 s.")
    allow_unstable_pwm: bool = Field(False, description="Accept pwm_period_s >= 155 s (for stability sweeps only).")
    record_period_s: Real | None = Field(None, gt=0, description=(
        "Period of the recorded history rows [s]; a whole multiple of gnc_period_s (default: gnc_period_s). "
        "The flight does not depend on it; phases are rounded up to whole record periods."))


class AttitudeDynamics(Strict):
    """The deputy as a rigid body with three reaction wheels and an eigenaxis slew controller
    (docs/models/attitude_dynamics.md); used with ``model = "dynamics"``, checked always. Defaults:
    CanX-4&5's 7 kg, 20 cm cube and nanosatellite wheels of its class."""

    inertia_kg_m2: list[RealTriple] = Field(
        default_factory=lambda: [[7 * 0.04 / 6, 0.0, 0.0], [0.0, 7 * 0.04 / 6, 0.0], [0.0, 0.0, 7 * 0.04 / 6]],
        min_length=3, max_length=3, description=(
            "Inertia about the centre of mass in the body frame (+x thrust axis, +z GPS antenna), rows; "
            "symmetric positive definite [kg m^2]. Default: a uniform 7 kg, 20 cm cube, m a^2 / 6."))
    wheel_torque_max_n_m: Real = Field(2e-3, gt=0, description="Largest torque of each wheel [N m].")
    wheel_momentum_max_n_m_s: Real = Field(30e-3, gt=0, description="Largest momentum of each wheel [N m s].")
    bandwidth_rad_s: Real = Field(0.5, gt=0, description=(
        "Natural frequency of the critically damped small-error loop [rad/s]."))
    control_period_s: Real = Field(0.5, gt=0, le=1.0, description=(
        "ADCS control period (zero-order hold and integration step) [s]."))
    knowledge_sigma_deg: Real = Field(0.3, ge=0, le=10, description=(
        "Attitude knowledge error, 1-sigma per body axis (Gauss-Markov) [deg]."))
    knowledge_tau_s: Real = Field(600.0, gt=0, description="Correlation time of the knowledge error [s].")


class Attitude(Strict):
    """The thrust axis pointed by a finite-rate slew (kinematic) or by a rigid body with wheels."""

    slew_rate_deg_s: Real = Field(3.0, gt=0, le=180, description="Maximum slew rate [deg/s].")
    prediction: bool = Field(True, description="Point for the state predicted horizon_s ahead (Eyer 2010, 6.1).")
    horizon_s: Real = Field(50.0, gt=0, description="Prediction horizon [s]; shorter than the PWM period.")
    firing_tolerance_deg: Real = Field(2.0, gt=0, le=180, description=(
        "A firing starts only with the thrust axis within this angle of its direction [deg]: twice the "
        "CanX-4&5 pointing accuracy (Eyer 2010, 2.4); 180 fires whatever the pointing."))
    initial_thrust_axis_hill: RealTriple = Field([-1.0, 0.0, 0.0], description=(
        "The deputy's thrust axis at the start, in the chief's Hill frame (normalized; not zero) [-]: "
        "horizontal puts the GPS antenna, on a face orthogonal to it, at the zenith."))
    model: Literal["kinematic", "dynamics"] = Field("kinematic", description=(
        "kinematic: the axis turns along the great circle at slew_rate_deg_s; dynamics: a rigid body with "
        "wheels, slew controller and knowledge error ([attitude.dynamics]) points it, firing through the body."))
    dynamics: AttitudeDynamics = Field(default_factory=AttitudeDynamics, description=(
        "The rigid body, wheels and ADCS of model = \"dynamics\"."))


class Formation(Strict):
    """Reference trajectory: along-track (ATO) or projected circular (PCO)."""

    kind: Literal["ato", "pco"] = Field("ato", description="ato: along-track orbit; pco: projected circular orbit.")
    separation_m: Real = Field(1000.0, gt=0, le=100e3, description="ATO along-track separation or PCO radius [m].")
    phase_deg: Real = Field(0.0, ge=-360, le=360, description="PCO phase angle at the epoch [deg].")
    reference: Literal["circular", "elliptical", "elliptical_mean", "auto", "paper"] = Field(
        "auto", description=("HCW circular or Lawden elliptical reference; elliptical_mean: Lawden on the chief's "
                             "one-orbit mean eccentricity vector (no J2 short-period terms); paper: elliptical for ATO, "
                             "circular for PCO (Eyer 2010, 4.4); auto: as paper, but ATO elliptical only for chief "
                             "e >= 0.007 (measured crossover, docs/validation.md)."))

    def resolved_reference(self, e: float) -> str:
        """The reference model flown for a chief of eccentricity e
        (`FormationSpec.reference_model`).

        Parameters
        ----------
        e : float
            The chief's eccentricity [-].

        Returns
        -------
        str
            "circular", "elliptical" or "elliptical_mean".

        Examples
        --------
        >>> Formation(kind="ato", reference="auto").resolved_reference(0.01)
        'elliptical'
        """
        return self.spec().reference_model(e)

    def spec(self):
        """The formation as the FIONA code's `FormationSpec`.

        Returns
        -------
        FormationSpec
            Kind, separation [m], phase [deg] and reference rule.

        Examples
        --------
        >>> Formation(kind="pco", separation_m=50.0).spec().separation_m
        50.0
        """
        from formflight.fiona.settings import FormationSpec

        return FormationSpec(self.kind, self.separation_m, self.phase_deg, self.reference)


class Lqr(Strict):
    """Scalings of the paper's weights Q = diag(w^2, w^2, w^2, 1, 1, 1), R = 0.01/w^2 I (eq. 20)."""

    q_pos_scale: Real = Field(1.0, gt=0, description="Factor on the position weights [-].")
    q_vel_scale: Real = Field(1.0, gt=0, description="Factor on the velocity weights [-].")
    r_scale: Real = Field(1.0, gt=0, description="Factor on the control weight [-].")


class Gps(Strict):
    """GPS noise (1-sigma per axis) and blackouts (Eyer 2010, sections 2.3 and 7); the noise
    defaults are the middle of the paper's ranges (2-5 m, 5-10 cm/s, 2-5 cm, 1-3 cm/s)."""

    measurement_period_s: Real = Field(5.0, gt=0, description="Time between GPS fixes [s].")
    abs_pos_sigma_m: Real = Field(3.5, ge=0, description="Absolute position noise [m].")
    abs_vel_sigma_m_s: Real = Field(0.075, ge=0, description="Absolute velocity noise [m/s].")
    rel_pos_sigma_m: Real = Field(0.035, ge=0, description="Carrier-phase relative position noise [m].")
    rel_vel_sigma_m_s: Real = Field(0.02, ge=0, description="Relative velocity noise [m/s].")
    outages: bool = Field(True, description="Simulate GPS blackouts.")
    outages_per_orbit_min: Whole = Field(20, ge=0, description="Fewest outages per orbit [-].")
    outages_per_orbit_max: Whole = Field(50, ge=0, description="Most outages per orbit [-].")
    outage_duration_min_s: Real = Field(5.0, ge=0, description="Shortest outage [s].")
    outage_duration_max_s: Real = Field(360.0, ge=0, description="Longest outage [s].")
    warm_start_s: Real = Field(30.0, ge=0, description="Time to reacquire lock after an outage [s].")
    outage_model: Literal["random", "slews", "geometry"] = Field("random", description=(
        "random: the paper's statistics (counts and durations above, random times); slews: an outage at every "
        "slew larger than slew_threshold_deg; geometry: no data while the deputy's antenna, on a face orthogonal "
        "to the thrust axis and turned as near the zenith as the axis allows, is more than antenna_mask_deg off "
        "the zenith, then the warm start (docs/models/gps_outages.md)."))
    slew_threshold_deg: Real = Field(30.0, gt=0, le=180, description=(
        "With outage_model = \"slews\": a slew larger than this starts an outage lasting the slew plus the warm "
        "start [deg]."))
    antenna_mask_deg: Real = Field(70.0, ge=0, le=90, description=(
        "With outage_model = \"geometry\": the antenna boresight's largest angle off the zenith that keeps lock "
        "on four satellites in common view with the chief [deg]; 70: four or more in 90 % of epochs "
        "(validation/gps_antenna_mask/derive_mask.py)."))
    scheduled_outages_s: list[RealPair] = Field(
        default_factory=list, description=(
        "Blackouts at given times besides the random ones, [start_s, end_s] from the run's start "
        "(the 360 s test of Eyer 2010 section 7) [s]."))


class Ekf(Strict):
    """Extended Kalman filter on both inertial states (12 states), docs/models/formation_ekf.md."""

    chief_accel_noise_m_s2_per_sqrt_hz: Real = Field(1e-8, ge=0, description=(
        "White unmodelled acceleration of the chief, density [m/s^2/sqrt(Hz)]."))
    deputy_accel_noise_m_s2_per_sqrt_hz: Real = Field(1e-8, ge=0, description=(
        "White unmodelled acceleration of the deputy, density [m/s^2/sqrt(Hz)]."))
    accel_noise_correlation: Real = Field(0.0, ge=0, le=1, description=(
        "Correlation of the chief's and the deputy's white accelerations [-]: a model error both feel alike "
        "gives the relative state q_c^2 + q_d^2 - 2 rho q_c q_d instead of the sum (docs/models/formation_ekf.md)."))
    burn_error_sigma_frac: Real = Field(0.01, ge=0, le=1, description=(
        "Execution error the filter assumes for known burns, per axis [fraction of the burn's dV]."))
    measurement_noise_scale: Real = Field(1.0, gt=0, description=(
        "Factor on the GPS sigmas the filter assumes (> 1 trusts the propagator more) [-]."))
    initial_pos_sigma_m: Real = Field(1.0, ge=0, description="Initial position error, 1-sigma per axis [m].")
    initial_vel_sigma_m_s: Real = Field(0.01, ge=0, description="Initial velocity error, 1-sigma per axis [m/s].")
    propagator_step_s: Real = Field(5.0, gt=0, le=60, description="Onboard propagator RK4 step [s].")


class Handoff(Strict):
    """Hand-off of errors too large for the LQR to a planned correction
    (docs/models/saturation_station_keeping.md)."""

    enabled: bool = Field(True, description="Hand large errors to a planned correction; false leaves them to the LQR.")
    saturation_ratio: Real = Field(2.0, gt=0, le=1000, description=(
        "Hand off when the LQR command exceeds the PWM authority U_max T_w / T by this factor at a PWM period start [-]."))
    transfer_orbits: Real = Field(2.0, gt=0, le=10, description="Window of the planned correction [orbits].")
    max_transfer_orbits: Real = Field(3.0, gt=0, le=20, description=(
        "Longest window a correction the thrust cannot make in transfer_orbits may be widened to [orbits]."))
    max_handoffs: Whole = Field(3, ge=0, le=100, description="Hand-offs per formation phase, at most [-].")

    def options(self) -> dict | None:
        """The hand-off settings as keyword arguments of
        `formflight.fiona.handoff.fly_supervised_formation`.

        Returns
        -------
        dict or None
            ``handoff_ratio`` [-], ``transfer_orbits``, ``max_transfer_orbits`` [orbits]
            and ``max_handoffs``; None when disabled.

        Examples
        --------
        >>> Handoff().options()["handoff_ratio"], Handoff(enabled=False).options()
        (2.0, None)
        """
        if not self.enabled:
            return None
        return dict(handoff_ratio=self.saturation_ratio, transfer_orbits=self.transfer_orbits,
                    max_transfer_orbits=self.max_transfer_orbits, max_handoffs=self.max_handoffs)


class Navigation(Strict):
    """Where the controller's relative state comes from."""

    mode: Literal["perfect", "gps", "hybrid", "ekf"] = Field(
        "perfect", description="perfect: truth; gps: GPS only; hybrid: GPS position + EKF velocity (eq. 27); ekf: EKF only.")
    gps: Gps = Field(default_factory=Gps)
    ekf: Ekf = Field(default_factory=Ekf)


class SpacecraftScenario(ScenarioBase):
    """Settings shared by station keeping and the mission."""

    chief: Chief = Field(default_factory=default_chief)
    dynamics: Dynamics = Field(default_factory=Dynamics)
    truth: Truth | None = Field(None, description=(
        "Truth force model of the simulated world (absent: the [dynamics] zonal model, the onboard one)."))
    deputy: Deputy = Field(default_factory=Deputy)
    thruster: Thruster = Field(default_factory=Thruster)
    gnc: Gnc = Field(default_factory=Gnc)
    attitude: Attitude = Field(default_factory=Attitude)
    lqr: Lqr = Field(default_factory=Lqr)
    navigation: Navigation = Field(default_factory=Navigation)
    handoff: Handoff = Field(default_factory=Handoff)
    dv_budget_m_s: Real | None = Field(None, gt=0, description=(
        "Delta-v budget for the warning [m/s]; default: the rocket equation of thruster.propellant_kg (14.22 m/s)."))

    def to_core(self) -> dict:
        """The core configuration of this scenario, keys as in the file.

        Returns
        -------
        dict
            The tables the core's configuration of this kind reads (`config/spacecraft.rs`,
            `config/formation.rs`), a chief given by a TLE, a GCRF state or an OEM/OPM as
            the GCRF state [m, m/s] it gives at the scenario epoch (`chief.gcrf`).

        Examples
        --------
        >>> import formflight as ff
        >>> ff.load("sk_pco100").to_core()["gnc"]["pwm_period_s"]
        65.0
        """
        return _with_resolved_chief(self, self.model_dump(include=set(SPACECRAFT_TABLES)))

    def problems(self, path: str) -> Iterator[Problem]:
        # The rules across keys live in the core (config/spacecraft.rs); the chief's own
        # are reported by its table.
        tables = _chief_elements_only(self.model_dump(include=set(SPACECRAFT_TABLES)))
        yield from core_problems(tables, path, skip="chief.")


class StationKeepingScenario(SpacecraftScenario):
    """One formation held for a whole number of orbits."""

    kind: Literal["station_keeping"] = Field("station_keeping", description="Scenario kind (selects the model and the runner).")
    formation: Formation = Field(default_factory=Formation)
    orbits: Whole = Field(50, ge=2, le=100_000, description="Chief orbital periods to simulate [-]; the first is settling time.")

    def to_core(self) -> dict:
        """The core's station-keeping configuration: the spacecraft tables, `formation`
        and `orbits` (see `SpacecraftScenario.to_core`).

        Returns
        -------
        dict
            The tables, keys as in the file (SI units as the key names say), a
            source-given chief as its GCRF state [m, m/s] at the scenario epoch.

        Examples
        --------
        >>> StationKeepingScenario().to_core()["orbits"]
        50
        """
        return _with_resolved_chief(self, self.model_dump(include=set(SPACECRAFT_TABLES) | {"formation", "orbits"}))


class SeparationPhase(Strict):
    """Spring separation (Eyer 2010, section 3) and the stop maneuver into the first formation."""

    kind: Literal["separation"] = Field("separation", description="Phase kind.")
    name: str = Field("Separation", description="Label of the phase in the summary.")
    dv_each_m_s: Real = Field(0.08, gt=0, le=10, description="Spring delta-v of each spacecraft, opposite directions [m/s].")
    along_track_m_s: Real = Field(0.026, ge=0, le=10, description=(
        "Along-track part of dv_each_m_s (the deputy's backward); the rest is along the orbit normal [m/s]."))
    radial_tilt_deg: Real = Field(0.0, ge=-90, le=90, description=(
        "Spring direction error: both impulses turned by this angle toward the radial, the deputy's "
        "toward +x Hill [deg]; a Monte Carlo disperses it with dv_each_m_s and along_track_m_s."))
    tip_off_rate_deg_s: RealTriple = Field([0.0, 0.0, 0.0], description=(
        "The deputy's body rates the springs leave, body frame (x the thrust axis, z the antenna) [deg/s]; "
        "non-zero needs attitude.model = \"dynamics\", whose wheels damp them."))
    coast_orbits: Real = Field(1.0, gt=0, le=50, description="Drift before the stop maneuver [orbits].")
    transfer_orbits: Real = Field(1.0, gt=0, le=50, description="Duration of the stop maneuver [orbits].")
    optimize: bool = Field(True, description="SQP-optimized burn times (else the impulsive HCW baseline).")
    max_overshoot_m: Real = Field(10.0, gt=0, description="Arrival position error above which the summary warns [m].")
    midcourse_correction: bool = Field(True, description="Re-plan the stop maneuver once halfway between its burns (optimized plans).")
    aim_point_correction: bool = Field(True, description=(
        "Correct the aim point of eq. 28 by the predicted miss when that is cheaper or no start times meet the "
        "constraints (optimized plans); false: the paper's start-time optimization only."))

    def problems(self, path: str) -> Iterator[Problem]:
        if self.along_track_m_s > self.dv_each_m_s:
            yield Problem(join(path, "along_track_m_s"), self.along_track_m_s, f"<= dv_each_m_s ({self.dv_each_m_s!r})")


class FormationPhase(Strict):
    """Station keeping in one formation."""

    kind: Literal["formation"] = Field("formation", description="Phase kind.")
    name: str = Field("", description="Label of the phase in the summary.")
    formation: Formation = Field(default_factory=Formation)
    orbits: Whole = Field(50, ge=1, le=100_000, description="Orbits held [-].")
    settle_orbits: Real = Field(1.0, ge=0, description=(
        "Orbits at the phase start left out of the tracking statistics while the deputy settles onto the "
        "reference [-]; 0: every orbit (the paper's Table 1). At most orbits; as many as orbits leaves the phase "
        "without tracking statistics."))

    def problems(self, path: str) -> Iterator[Problem]:
        if self.settle_orbits > self.orbits:
            yield Problem(join(path, "settle_orbits"), self.settle_orbits, f"<= orbits ({self.orbits!r})")


class ReconfigurationPhase(Strict):
    """Two-burn STM transfer to the next formation, burn times optimized by SQP (eqs. 28-29)."""

    kind: Literal["reconfiguration"] = Field("reconfiguration", description="Phase kind.")
    name: str = Field("", description="Label of the phase in the summary.")
    transfer_orbits: Real = Field(1.0, gt=0, le=50, description="Duration of the transfer [orbits].")
    max_overshoot_m: Real = Field(2.5, gt=0, description="Arrival position error above which the summary warns [m].")
    optimize: bool = Field(True, description="SQP-optimized burn times (else the impulsive HCW baseline, flown open loop).")
    midcourse_correction: bool = Field(True, description="Re-plan once halfway between the burns (optimized plans).")
    aim_point_correction: bool = Field(True, description=(
        "Correct the aim point of eq. 28 by the predicted miss when that is cheaper or no start times meet the "
        "constraints (optimized plans); false: the paper's start-time optimization only."))


Phase = Annotated[SeparationPhase | FormationPhase | ReconfigurationPhase, Field(discriminator="kind")]


def _default_phases() -> list:
    ato = lambda s: FormationPhase(formation=Formation(kind="ato", separation_m=s), name=f"{s:g} m ATO")  # noqa: E731
    pco = lambda s: FormationPhase(formation=Formation(kind="pco", separation_m=s), name=f"{s:g} m PCO")  # noqa: E731
    return [SeparationPhase(), ato(1000.0), ReconfigurationPhase(name="ATO -> ATO"), ato(500.0),
            ReconfigurationPhase(name="ATO -> PCO"), pco(50.0), ReconfigurationPhase(name="PCO -> PCO"), pco(100.0)]


class MissionScenario(SpacecraftScenario):
    """Separation, formations and the reconfigurations between them."""

    kind: Literal["mission"] = Field("mission", description="Scenario kind (selects the model and the runner).")
    phases: list[Phase] = Field(default_factory=_default_phases, min_length=1, max_length=1000)

    def to_core(self) -> dict:
        """The core's mission configuration: the spacecraft tables and `phases` (see
        `SpacecraftScenario.to_core`).

        Returns
        -------
        dict
            The tables and the phase list, keys as in the file.

        Examples
        --------
        >>> [p["kind"] for p in MissionScenario().to_core()["phases"]][:3]
        ['separation', 'formation', 'reconfiguration']
        """
        return _with_resolved_chief(self, self.model_dump(include=set(SPACECRAFT_TABLES) | {"phases"}))

    def problems(self, path: str) -> Iterator[Problem]:
        yield from super().problems(path)
        if self.deputy.initial is not None and isinstance(self.phases[0], SeparationPhase):
            # Both spacecraft sit at the chief until the springs part them.
            yield Problem(join(path, "deputy.initial"), "a relative state",
                          "none when phases.0 is a separation (the mission starts joined); a start off the "
                          "chief needs a formation as the first phase")
        for i, ph in enumerate(self.phases):
            p = f"phases.{i}"
            if isinstance(ph, SeparationPhase) and any(ph.tip_off_rate_deg_s) and self.attitude.model != "dynamics":
                yield Problem(join(p, "tip_off_rate_deg_s"), list(ph.tip_off_rate_deg_s),
                              "[0, 0, 0] under attitude.model = \"kinematic\" (the rigid body, attitude.model = "
                              "\"dynamics\", takes body rates)")
            if isinstance(ph, SeparationPhase) and i != 0:
                yield Problem(join(p, "kind"), ph.kind, "separation only as the first phase")
            if isinstance(ph, ReconfigurationPhase):
                prev = self.phases[i - 1] if i > 0 else None
                nxt = self.phases[i + 1] if i + 1 < len(self.phases) else None
                if not isinstance(nxt, FormationPhase):
                    yield Problem(join(p, "kind"), ph.kind, "a reconfiguration must lead into a formation phase")
                elif not isinstance(prev, (FormationPhase, SeparationPhase)):
                    yield Problem(join(p, "kind"), ph.kind, "a reconfiguration must follow a formation phase")
            if isinstance(ph, SeparationPhase) and not (i + 1 < len(self.phases) and isinstance(self.phases[i + 1], FormationPhase)):
                yield Problem(join(p, "kind"), ph.kind, "separation must be followed by a formation phase")

    def total_orbits(self) -> float:
        """The mission's length in orbits: each formation phase's ``orbits`` and each
        maneuver's ``transfer_orbits`` (a separation's coast is not counted).

        Returns
        -------
        float
            Orbits [-].

        Examples
        --------
        >>> MissionScenario().total_orbits()  # 4 x 50 formation orbits, 4 one-orbit maneuvers
        204.0
        """
        n = 0.0
        for ph in self.phases:
            n += ph.orbits if isinstance(ph, FormationPhase) else ph.transfer_orbits
        return n


__all__ = ["StationKeepingScenario", "MissionScenario", "Formation", "Thruster", "Nozzles", "Gnc", "Attitude",
           "Lqr", "Navigation", "Gps", "Ekf", "Deputy", "SeparationPhase", "FormationPhase",
           "ReconfigurationPhase", "PWM_STABILITY_LIMIT_S"]
