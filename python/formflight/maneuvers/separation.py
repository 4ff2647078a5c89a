"""The separation sequence (paper section 3, Fig. 5).

The separation springs give each spacecraft `dv_each_m_s` (about 8 cm/s) in opposite
directions. Of it, `along_track_each_m_s` (2.6 cm/s) is along the negative along-track
axis for the deputy (positive for the chief) and the rest along the orbit normal, so the
deputy drifts ahead (+y) and oscillates out of plane. After `coast_orbits` (one) orbit
the drift has carried the deputy some 900 m ahead, back in the orbit plane
(z = 0 after a whole period), and the deputy stops the drift and drops into the 1000 m
ATO's starting conditions: a two-burn reconfiguration planned like the others, from the
state the coast actually reaches to the ATO reference at its end.

Under HCW an along-track relative impulse dv_y moves the deputy by -6 pi dv_y / n along
track per orbit; the two spacecraft together give a relative dv_y of twice the single
value, and a relative out-of-plane velocity that the stop has to cancel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from formflight import _core
from formflight._checks import finite_non_negative, finite_positive, float_array
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.maneuvers.plans import ManeuverPlan
from formflight.maneuvers.reconfiguration import (
    MISSION_FORMATIONS,
    PLAN_METHODS,
    default_duration_s,
    plan_reconfiguration,
)
from formflight.maneuvers.transfer import planning_core_dict


@dataclass
class SeparationPlan:
    """The separation impulses [m/s, chief Hill frame] of both spacecraft, the coast [s]
    that follows, and the stop maneuver into the first formation."""

    dv_chief_hill_m_s: np.ndarray
    dv_deputy_hill_m_s: np.ndarray
    coast_s: float
    stop: ManeuverPlan

    def phases(self) -> list[dict]:
        """The core's phases: separation, coast, stop maneuver.

        Returns
        -------
        list of dict
            The separation (both impulses [m/s, chief Hill frame]), the coast
            (``duration_s`` [s]) and the stop (`ManeuverPlan.to_phase`).

        Examples
        --------
        >>> sep = separation_plan(FionaConfig())  # doctest: +SKIP
        >>> [p["kind"] for p in sep.phases()]  # doctest: +SKIP
        ['separation', 'coast', 'maneuver']
        """
        return [dict(kind="separation", dv_chief_hill_m_s=[float(v) for v in self.dv_chief_hill_m_s],
                     dv_deputy_hill_m_s=[float(v) for v in self.dv_deputy_hill_m_s]),
                dict(kind="coast", duration_s=float(self.coast_s)),
                self.stop.to_phase()]

    def to_dict(self) -> dict:
        """The plan as JSON-ready values (the inverse of `from_dict`).

        Returns
        -------
        dict
            ``dv_chief_hill_m_s``, ``dv_deputy_hill_m_s`` [m/s] (lists of 3),
            ``coast_s`` [s] and ``stop`` (`ManeuverPlan.to_dict`).

        Examples
        --------
        >>> d = separation_plan(FionaConfig()).to_dict()  # doctest: +SKIP
        """
        return dict(dv_chief_hill_m_s=[float(v) for v in self.dv_chief_hill_m_s],
                    dv_deputy_hill_m_s=[float(v) for v in self.dv_deputy_hill_m_s],
                    coast_s=float(self.coast_s), stop=self.stop.to_dict())

    @classmethod
    def from_dict(cls, d: dict) -> SeparationPlan:
        """The plan of a `to_dict` dict.

        Parameters
        ----------
        d : dict
            As `to_dict` writes it.

        Returns
        -------
        SeparationPlan
            The plan.

        Raises
        ------
        ValueError
            Impulses not of 3 finite values, or a stop plan failing its checks.

        Examples
        --------
        >>> sep = SeparationPlan.from_dict(separation_plan(FionaConfig()).to_dict())  # doctest: +SKIP
        """
        return cls(dv_chief_hill_m_s=float_array("dv_chief_hill_m_s", d["dv_chief_hill_m_s"], (3,)),
                   dv_deputy_hill_m_s=float_array("dv_deputy_hill_m_s", d["dv_deputy_hill_m_s"], (3,)),
                   coast_s=float(d["coast_s"]), stop=ManeuverPlan.from_dict(d["stop"]))


def separation_impulses(dv_each_m_s: float = 0.08, along_track_each_m_s: float = 0.026,
                        radial_tilt_deg: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """The spring impulses of both spacecraft: equal and opposite, |dv| = `dv_each_m_s`,
    the deputy's along-track component -`along_track_each_m_s` and the rest along the
    orbit normal (+z), then both turned by `radial_tilt_deg` toward the radial (the
    deputy's toward +x): a spring direction error; |dv| is kept.

    Parameters
    ----------
    dv_each_m_s : float
        Spring delta-v of each spacecraft [m/s], > 0.
    along_track_each_m_s : float
        Its along-track part [m/s], ``0 <= along_track_each_m_s <= dv_each_m_s``.
    radial_tilt_deg : float
        Tilt toward the radial [deg], in [-90, 90].

    Returns
    -------
    chief : numpy.ndarray
        Shape (3,) [m/s], chief Hill frame.
    deputy : numpy.ndarray
        Shape (3,) [m/s], chief Hill frame; minus the chief's.

    Raises
    ------
    ValueError
        A parameter out of range.

    Examples
    --------
    >>> chief, deputy = separation_impulses(0.08, 0.026)
    >>> deputy.round(4).tolist()
    [0.0, -0.026, 0.0757]
    """
    dv = finite_positive("dv_each_m_s", dv_each_m_s)
    a = finite_non_negative("along_track_each_m_s", along_track_each_m_s)
    if a > dv:
        raise ValueError(f"along_track_each_m_s = {a!r}: must not exceed dv_each_m_s = {dv}")
    tilt = float(radial_tilt_deg)
    if not (math.isfinite(tilt) and -90.0 <= tilt <= 90.0):
        raise ValueError(f"radial_tilt_deg = {radial_tilt_deg!r}: must be in [-90, 90] deg")
    c, s = math.cos(math.radians(tilt)), math.sin(math.radians(tilt))
    deputy = np.array([dv * s, -a * c, math.sqrt(dv * dv - a * a) * c])
    return -deputy, deputy


def plan_separation(config: FionaConfig, chief0=None, *, dv_each_m_s: float = 0.08, along_track_each_m_s: float = 0.026,
                    coast_orbits: float = 1.0, stop_orbits: float = 1.0, target: FormationSpec | None = None,
                    method: str = "optimized", **options) -> tuple[tuple[np.ndarray, np.ndarray], float, ManeuverPlan]:
    """Plan the separation from the joined spacecraft: the spring impulses (no radial
    tilt), the coast, and the stop maneuver planned from the state the coast reaches in the
    planning propagation (thrust errors off).

    Parameters
    ----------
    config : FionaConfig
        The settings.
    chief0 : array_like, shape (6,), optional
        ECI state of both spacecraft at the separation [m, m/s]; default
        `config.chief_state0()`.
    dv_each_m_s, along_track_each_m_s : float
        The springs' delta-v and its along-track part [m/s] (`separation_impulses`).
    coast_orbits : float
        Drift before the stop [orbits], rounded up to a whole GNC period.
    stop_orbits : float
        Duration of the stop maneuver [orbits], rounded up to a whole GNC period.
    target : FormationSpec, optional
        The first formation (default the 1000 m ATO).
    method : str
        "optimized", "baseline" or "multi_arc".
    **options
        Keyword arguments of the method's planner (`plan_reconfiguration`).

    Returns
    -------
    impulses : tuple of numpy.ndarray
        (chief, deputy) impulses, each shape (3,) [m/s], chief Hill frame.
    coast_s : float
        The coast [s].
    stop : ManeuverPlan
        The stop into `target`; `info` also holds ``separation_start_rel_hill`` (the
        relative state where the stop starts [m, m/s]).

    Raises
    ------
    ValueError
        An unknown method, a parameter out of range, or no plan the method can make.

    Examples
    --------
    >>> (dv_c, dv_d), coast_s, stop = plan_separation(FionaConfig())  # doctest: +SKIP
    """
    if method not in PLAN_METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(map(repr, PLAN_METHODS))}")
    c0 = config.chief_state0() if chief0 is None else float_array("chief0", chief0, (6,))
    target = MISSION_FORMATIONS[0] if target is None else target
    dv_c, dv_d = separation_impulses(dv_each_m_s, along_track_each_m_s)
    coast = default_duration_s(config, finite_positive("coast_orbits", coast_orbits))
    phases = [dict(kind="separation", dv_chief_hill_m_s=list(dv_c), dv_deputy_hill_m_s=list(dv_d)),
              dict(kind="coast", duration_s=coast)]
    end = _core.maneuver_final_states(planning_core_dict(config), c0, c0.copy(), phases)
    stop = plan_reconfiguration(config, end["chief"], end["deputy"], target, method,
                                duration_s=default_duration_s(config, finite_positive("stop_orbits", stop_orbits)),
                                axis_eci=end["axis_eci"], **options)
    stop.info["separation_start_rel_hill"] = [float(v) for v in end["rel_hill"]]
    return (dv_c, dv_d), coast, stop


def separation_plan(config: FionaConfig, chief0=None, **kw) -> SeparationPlan:
    """`plan_separation` packed as a SeparationPlan (with its core phases).

    Parameters
    ----------
    config : FionaConfig
        The settings.
    chief0 : array_like, shape (6,), optional
        ECI state at the separation [m, m/s]; default `config.chief_state0()`.
    **kw
        Keyword arguments of `plan_separation`.

    Returns
    -------
    SeparationPlan
        The impulses [m/s, Hill], the coast [s] and the stop plan.

    Examples
    --------
    >>> separation_plan(FionaConfig()).coast_s  # doctest: +SKIP
    """
    (dv_c, dv_d), coast, stop = plan_separation(config, chief0, **kw)
    return SeparationPlan(dv_chief_hill_m_s=dv_c, dv_deputy_hill_m_s=dv_d, coast_s=coast, stop=stop)
