"""Navigation settings: GPS noise, blackouts, the EKF and the control state (section 7).

Defaults are the middle of the paper's ranges: absolute position 3.5 m and velocity
7.5 cm/s, relative position 3.5 cm and velocity 2 cm/s (RMS per axis), 20-50 outages an
orbit lasting 5-360 s with a 30 s warm start, hybrid control state (eq. 27).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace

from formflight._checks import finite_non_negative, finite_positive
from formflight.scenario.station_keeping import Ekf, Gps

CONTROL_STATES = ("gps", "hybrid", "ekf")


def _d(table, key: str):
    # One set of defaults: the scenario model's (formflight.scenario.station_keeping).
    return table.model_fields[key].default


@dataclass(frozen=True)
class NavigationConfig:
    """GPS noise and outages, EKF tuning and the control state of a FIONA run.

    Defaults are those of the scenario model (`formflight.scenario.station_keeping.Gps`
    and `Ekf`). Sigmas are 1-sigma per axis: absolute and relative position [m] and
    velocity [m/s]; outage counts are per orbit [-] and durations [s]; the EKF's
    white-acceleration densities [m/s^2/sqrt(Hz)], its assumed burn execution error
    [fraction of the burn's dV], measurement-noise factor [-], initial sigmas [m, m/s] and
    propagator step [s]. `control_state` is "gps", "hybrid" (GPS position, EKF velocity,
    eq. 27) or "ekf"; `scheduled_outages` holds ``(start_s, end_s)`` pairs [s] on top of
    the random outages; `slew_threshold_deg` > 0 makes outages follow slews larger than it
    [deg] instead of the random process.

    Raises
    ------
    ValueError
        On construction: a negative or non-finite sigma, a duration or step <= 0, counts
        that are not whole numbers >= 0 or whose minimum exceeds the maximum, a scheduled
        outage not ``0 <= start_s < end_s``, or an unknown `control_state`.
    """

    abs_pos_sigma_m: float = _d(Gps, "abs_pos_sigma_m")
    abs_vel_sigma_m_s: float = _d(Gps, "abs_vel_sigma_m_s")
    rel_pos_sigma_m: float = _d(Gps, "rel_pos_sigma_m")
    rel_vel_sigma_m_s: float = _d(Gps, "rel_vel_sigma_m_s")
    outages: bool = _d(Gps, "outages")
    outage_count_min: int = _d(Gps, "outages_per_orbit_min")
    outage_count_max: int = _d(Gps, "outages_per_orbit_max")
    outage_duration_min_s: float = _d(Gps, "outage_duration_min_s")
    outage_duration_max_s: float = _d(Gps, "outage_duration_max_s")
    warm_start_s: float = _d(Gps, "warm_start_s")
    # > 0: outages follow slews larger than this instead of the random process [deg].
    slew_threshold_deg: float = 0.0
    # EKF tuning: white-acceleration densities [m/s^2/sqrt(Hz)], assumed burn execution
    # error (relative), and the factor on the measurement sigmas the filter assumes.
    chief_accel_psd: float = _d(Ekf, "chief_accel_noise_m_s2_per_sqrt_hz")
    deputy_accel_psd: float = _d(Ekf, "deputy_accel_noise_m_s2_per_sqrt_hz")
    burn_error_sigma: float = _d(Ekf, "burn_error_sigma_frac")
    r_scale: float = _d(Ekf, "measurement_noise_scale")
    control_state: str = "hybrid"
    init_pos_sigma_m: float = _d(Ekf, "initial_pos_sigma_m")
    init_vel_sigma_m_s: float = _d(Ekf, "initial_vel_sigma_m_s")
    propagator_step_s: float = _d(Ekf, "propagator_step_s")
    # Outages at given times, ((start_s, end_s), ...), on top of the random ones.
    scheduled_outages: tuple = ()

    def __post_init__(self):
        for name in ("abs_pos_sigma_m", "abs_vel_sigma_m_s", "rel_pos_sigma_m", "rel_vel_sigma_m_s",
                     "warm_start_s", "slew_threshold_deg", "chief_accel_psd", "deputy_accel_psd",
                     "burn_error_sigma", "init_pos_sigma_m", "init_vel_sigma_m_s"):
            finite_non_negative(f"navigation.{name}", getattr(self, name))
        for name in ("outage_duration_min_s", "outage_duration_max_s", "r_scale", "propagator_step_s"):
            finite_positive(f"navigation.{name}", getattr(self, name))
        for name in ("outage_count_min", "outage_count_max"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 0:
                raise ValueError(f"navigation.{name} = {v!r}: must be a whole number >= 0")
        if self.outage_count_min > self.outage_count_max:
            raise ValueError(f"navigation.outage_count_min = {self.outage_count_min}: must not exceed outage_count_max = {self.outage_count_max}")
        if self.outage_duration_min_s > self.outage_duration_max_s:
            raise ValueError(f"navigation.outage_duration_min_s = {self.outage_duration_min_s}: must not exceed outage_duration_max_s = {self.outage_duration_max_s}")
        sched = []
        for k, iv in enumerate(self.scheduled_outages):
            try:
                a, b = (float(v) for v in iv)
            except (TypeError, ValueError):
                raise ValueError(f"navigation.scheduled_outages[{k}] = {iv!r}: must be (start_s, end_s)") from None
            if not (math.isfinite(a) and math.isfinite(b) and 0 <= a < b):
                raise ValueError(f"navigation.scheduled_outages[{k}] = {iv!r}: must satisfy 0 <= start_s < end_s")
            sched.append((a, b))
        object.__setattr__(self, "scheduled_outages", tuple(sched))
        if self.control_state not in CONTROL_STATES:
            raise ValueError(f"navigation.control_state = {self.control_state!r}: must be one of {', '.join(map(repr, CONTROL_STATES))}")

    def replace(self, **kw) -> NavigationConfig:
        """A copy with some fields changed (checked again).

        Parameters
        ----------
        **kw
            Field names and their new values (units as the field names say).

        Returns
        -------
        NavigationConfig
            The new settings.

        Examples
        --------
        >>> NavigationConfig().replace(control_state="ekf").control_state
        'ekf'
        """
        return replace(self, **kw)

    def core_dict(self, orbit_period_s: float, horizon_s: float) -> dict:
        """The plain dict of the core's navigation settings.

        Every field as is, except `slew_threshold_deg`, given as ``slew_threshold_rad``
        [rad], and `scheduled_outages` as a list of ``(start_s, end_s)`` tuples [s].

        Parameters
        ----------
        orbit_period_s : float
            The chief's orbital period [s] (the outage counts are per orbit).
        horizon_s : float
            Time span over which the core draws the random outages [s].

        Returns
        -------
        dict
            The settings, plus ``orbit_period_s`` and ``horizon_s`` [s].

        Examples
        --------
        >>> d = NavigationConfig(slew_threshold_deg=180.0).core_dict(5800.0, 6e4)
        >>> round(d["slew_threshold_rad"], 6), d["horizon_s"]
        (3.141593, 60000.0)
        """
        d = asdict(self)
        d["slew_threshold_rad"] = math.radians(d.pop("slew_threshold_deg"))
        d["orbit_period_s"] = float(orbit_period_s)
        d["horizon_s"] = float(horizon_s)
        d["scheduled_outages"] = [tuple(iv) for iv in self.scheduled_outages]
        return d
