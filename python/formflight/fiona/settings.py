"""Settings of a FIONA run, with the CanX-4&5 values of Eyer et al. (2010) as defaults.

Every quantity carries its unit in its name. `FionaConfig.core_dict()` produces the plain
dict that the Rust core builds its simulation from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from formflight._checks import finite_non_negative, finite_positive
from formflight.elements import elements_to_state
from formflight.fiona.lqr import paper_gain
from formflight.gravity import Drag, Gravity
from formflight.scenario.station_keeping import CANX45_PROPELLANT_KG

REFERENCE_CHOICES = ("auto", "paper", "circular", "elliptical", "elliptical_mean")
# Chief eccentricity above which the elliptical ATO reference beats the circular one
# (measured sweep, docs/validation.md, "Reference selection").
ATO_ELLIPTICAL_MIN_E = 0.007


@dataclass(frozen=True)
class FormationSpec:
    """One formation: kind "ato" or "pco", separation d_ref [m], phase alpha [deg], and
    the reference model:
    - "paper": the paper's choice (section 4.4), elliptical for ATO, circular for PCO;
    - "auto": circular for PCO; for ATO elliptical only when the chief's eccentricity is
      at least `ATO_ELLIPTICAL_MIN_E`, the crossover measured in docs/validation.md
      (below it the J2 noise on the osculating true anomaly costs more than the
      eccentricity the elliptical reference follows);
    - "circular" or "elliptical": forced."""

    kind: str = "ato"
    separation_m: float = 1000.0
    phase_deg: float = 0.0
    reference: str = "auto"

    def __post_init__(self):
        if self.kind not in ("ato", "pco"):
            raise ValueError(f"formation.kind = {self.kind!r}: must be \"ato\" or \"pco\"")
        finite_positive("formation.separation_m", self.separation_m)
        if not math.isfinite(self.phase_deg):
            raise ValueError(f"formation.phase_deg = {self.phase_deg!r}: must be finite")
        if self.reference not in REFERENCE_CHOICES:
            raise ValueError(f"formation.reference = {self.reference!r}: must be one of {', '.join(map(repr, REFERENCE_CHOICES))}")

    def reference_model(self, e: float) -> str:
        """The reference model flown for a chief of eccentricity e.

        Parameters
        ----------
        e : float
            The chief's eccentricity [-].

        Returns
        -------
        str
            "circular", "elliptical" or "elliptical_mean": the forced model if `reference`
            names one; otherwise "circular" for a PCO, and for an ATO "elliptical" under
            "paper", and under "auto" "elliptical" only for ``e >= ATO_ELLIPTICAL_MIN_E``.

        Examples
        --------
        >>> FormationSpec("ato", 1000.0).reference_model(0.001)
        'circular'
        >>> FormationSpec("ato", 1000.0, reference="paper").reference_model(0.001)
        'elliptical'
        """
        if self.reference in ("circular", "elliptical", "elliptical_mean"):
            return self.reference
        if self.kind == "pco":
            return "circular"
        if self.reference == "paper":
            return "elliptical"
        return "elliptical" if e >= ATO_ELLIPTICAL_MIN_E else "circular"


@dataclass(frozen=True)
class FionaConfig:
    """Chief orbit, force models, timing, thruster, attitude and controller settings.

    Every field carries its unit in its name: the chief's osculating elements at the start
    (altitude of the semi-major axis above the EGM2008 radius [m], eccentricity [-],
    angles [deg]), the zonal degrees of the truth and onboard gravity (1 point mass to 6,
    J2..J6), the periods [s] (integration step, GNC, PWM, thrust window, attitude
    prediction step, record period), the thruster (thrust [N], Isp [s], masses [kg],
    shortest on-time [s], 1-sigma magnitude error [fraction] and direction error [deg]),
    the attitude (slew rate [deg/s], firing tolerance [deg]), the LQR weight factors [-]
    and the random streams (`seed`, `run`). `truth` is the full truth force model's core
    dict (`formflight.scenario.truth.Truth.core_dict()`), None for the zonal truth.

    Raises
    ------
    ValueError
        On construction: a period, the thrust, Isp, mass, slew rate or weight factor not
        finite and > 0; an eccentricity outside [0, 1); a gravity degree outside 1..6; the
        propellant not below the wet mass; a thrust window longer than the PWM period; or a
        period that is not a whole multiple of the faster one it runs on.
    """

    # Chief orbit (osculating elements at the start).
    altitude_m: float = 650e3
    e: float = 0.001
    inc_deg: float = 98.0
    raan_deg: float = 0.0
    argp_deg: float = 0.0
    nu_deg: float = 0.0
    # Force models.
    gravity_degree: int = 6
    onboard_gravity_degree: int = 6
    drag_ballistic_coeff_kg_m2: float | None = None
    # Full truth forces (formflight.scenario.truth.Truth.core_dict()); None: the zonal truth.
    truth: dict | None = None
    # Timing.
    step_s: float = 1.0
    gnc_period_s: float = 5.0
    pwm_period_s: float = 65.0
    thrust_window_s: float = 15.0
    prediction_step_s: float = 25.0
    record_period_s: float = 5.0
    # Thruster (CNAPS).
    thrust_n: float = 0.005
    isp_s: float = 35.0
    wet_mass_kg: float = 7.0
    propellant_kg: float = CANX45_PROPELLANT_KG
    min_on_time_s: float = 0.02
    thrust_magnitude_sigma: float = 0.01
    thrust_direction_sigma_deg: float = 0.5
    # Attitude.
    slew_rate_deg_s: float = 3.0
    attitude_prediction: bool = True
    # A firing starts only with the thrust axis within this angle of its direction [deg].
    firing_tolerance_deg: float = 2.0
    # Controller (eq. 20 weights, scaled).
    lqr_q_scale: float = 1.0
    lqr_q_pos_scale: float = 1.0
    lqr_q_vel_scale: float = 1.0
    lqr_r_scale: float = 1.0
    seed: int = 0
    run: int = 0

    def __post_init__(self):
        for name in ("altitude_m", "step_s", "gnc_period_s", "pwm_period_s", "thrust_window_s",
                     "prediction_step_s", "record_period_s", "thrust_n", "isp_s", "wet_mass_kg",
                     "slew_rate_deg_s", "lqr_q_scale", "lqr_q_pos_scale", "lqr_q_vel_scale", "lqr_r_scale"):
            finite_positive(name, getattr(self, name))
        for name in ("propellant_kg", "min_on_time_s", "thrust_magnitude_sigma", "thrust_direction_sigma_deg"):
            finite_non_negative(name, getattr(self, name))
        if not (0.0 < self.firing_tolerance_deg <= 180.0):
            raise ValueError(f"firing_tolerance_deg = {self.firing_tolerance_deg!r}: must be in (0, 180] deg")
        if not (0.0 <= self.e < 1.0):
            raise ValueError(f"e = {self.e!r}: must satisfy 0 <= e < 1")
        for name in ("gravity_degree", "onboard_gravity_degree"):
            v = getattr(self, name)
            if not isinstance(v, int) or not 1 <= v <= 6:
                raise ValueError(f"{name} = {v!r}: must be a whole number from 1 (point mass) to 6 (J2..J6)")
        if self.propellant_kg >= self.wet_mass_kg:
            raise ValueError(f"propellant_kg = {self.propellant_kg!r}: must be less than wet_mass_kg = {self.wet_mass_kg}")
        if self.thrust_window_s > self.pwm_period_s:
            raise ValueError(f"thrust_window_s = {self.thrust_window_s!r}: must not exceed pwm_period_s = {self.pwm_period_s}")
        def multiple(name, slow, fast_name, fast):
            k = slow / fast
            if abs(k - round(k)) > 1e-9 or round(k) < 1:
                raise ValueError(f"{name} = {slow!r}: must be a whole multiple of {fast_name} = {fast}")
        multiple("gnc_period_s", self.gnc_period_s, "step_s", self.step_s)
        multiple("pwm_period_s", self.pwm_period_s, "gnc_period_s", self.gnc_period_s)
        multiple("record_period_s", self.record_period_s, "gnc_period_s", self.gnc_period_s)
        if self.thrust_window_s < self.pwm_period_s:
            multiple("pwm_period_s - thrust_window_s", self.pwm_period_s - self.thrust_window_s,
                     "gnc_period_s", self.gnc_period_s)
        for name in ("seed", "run"):
            v = getattr(self, name)
            if not isinstance(v, int) or v < 0:
                raise ValueError(f"{name} = {v!r}: must be a whole number >= 0")

    def replace(self, **kw) -> FionaConfig:
        """A copy with some fields changed (checked again).

        Parameters
        ----------
        **kw
            Field names and their new values (units as the field names say).

        Returns
        -------
        FionaConfig
            The new settings.

        Examples
        --------
        >>> FionaConfig().replace(pwm_period_s=130.0).pwm_period_s
        130.0
        """
        return replace(self, **kw)

    @property
    def gravity(self) -> Gravity:
        """The truth gravity: EGM2008 zonal terms up to `gravity_degree`."""
        return Gravity.egm2008(self.gravity_degree)

    def chief_state0(self) -> np.ndarray:
        """The chief's ECI state at the start, from its osculating elements.

        Returns
        -------
        numpy.ndarray
            Shape (6,): position [m] and velocity [m/s], ECI, with the semi-major axis
            ``gravity.radius + altitude_m`` and the mu of `gravity`.

        Examples
        --------
        >>> x = FionaConfig().chief_state0()
        >>> x.shape
        (6,)
        """
        g = self.gravity
        a = g.radius + self.altitude_m
        return elements_to_state(a, self.e, math.radians(self.inc_deg), math.radians(self.raan_deg),
                                 math.radians(self.argp_deg), math.radians(self.nu_deg), gravity=g)

    @property
    def a_m(self) -> float:
        """Semi-major axis [m]: the EGM2008 radius plus `altitude_m`."""
        return self.gravity.radius + self.altitude_m

    @property
    def mean_motion_rad_s(self) -> float:
        """Keplerian mean motion sqrt(mu / a^3) [rad/s]."""
        return math.sqrt(self.gravity.mu / self.a_m**3)

    @property
    def period_s(self) -> float:
        """Keplerian orbital period 2 pi / n [s]."""
        return 2 * math.pi / self.mean_motion_rad_s

    def gain(self) -> np.ndarray:
        """The LQR gain of the paper's weights scaled by the `lqr_*_scale` fields, at the
        Keplerian mean motion.

        Returns
        -------
        numpy.ndarray
            K, shape (3, 6), from the Hill relative state [m, m/s] to the commanded
            acceleration [m/s^2].

        Examples
        --------
        >>> FionaConfig().gain().shape
        (3, 6)
        """
        return paper_gain(self.mean_motion_rad_s, self.lqr_q_scale, self.lqr_r_scale, self.lqr_q_pos_scale,
                          self.lqr_q_vel_scale)

    def core_dict(self, gain: np.ndarray | None = None) -> dict:
        """The plain dict the Rust core builds its formation simulation from.

        Angles are converted to radians (``direction_sigma_rad``, ``slew_rate_rad_s``,
        ``firing_tolerance_rad``); `navigation` is None (the caller adds
        `NavigationConfig.core_dict`); drag is set only with `drag_ballistic_coeff_kg_m2`.

        Parameters
        ----------
        gain : array_like, shape (3, 6), optional
            The LQR gain [m/s^2 per m, m/s]; default `gain()`.

        Returns
        -------
        dict
            Gravity (``mu`` [m^3/s^2], ``radius_m`` [m], truth and onboard zonal
            coefficients), timing [s], thruster, attitude, the gain flattened row-major
            (``lqr_gain``, 18 values), ``seed``, ``run`` and ``truth``.

        Examples
        --------
        >>> len(FionaConfig().core_dict()["lqr_gain"])
        18
        """
        g = self.gravity
        k = self.gain() if gain is None else np.asarray(gain, dtype=float)
        drag = None
        if self.drag_ballistic_coeff_kg_m2 is not None:
            drag = Drag(self.drag_ballistic_coeff_kg_m2).to_core()
        return dict(
            mu=g.mu, radius_m=g.radius, zonal=list(g.zonal), drag=drag,
            onboard_zonal=list(Gravity.egm2008(self.onboard_gravity_degree).zonal),
            step_s=self.step_s, gnc_period_s=self.gnc_period_s, prediction_step_s=self.prediction_step_s,
            pwm_period_s=self.pwm_period_s, thrust_window_s=self.thrust_window_s,
            min_on_time_s=self.min_on_time_s, thrust_n=self.thrust_n, isp_s=self.isp_s,
            wet_mass_kg=self.wet_mass_kg, propellant_kg=self.propellant_kg,
            magnitude_sigma=self.thrust_magnitude_sigma,
            direction_sigma_rad=math.radians(self.thrust_direction_sigma_deg),
            slew_rate_rad_s=math.radians(self.slew_rate_deg_s),
            firing_tolerance_rad=math.radians(self.firing_tolerance_deg),
            attitude_prediction=bool(self.attitude_prediction),
            lqr_gain=[float(v) for v in k.reshape(-1)], record_period_s=self.record_period_s,
            seed=int(self.seed), run=int(self.run), navigation=None, truth=self.truth,
        )
