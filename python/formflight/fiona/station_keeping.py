"""Station keeping in one formation: the deputy tracks its reference for whole orbits."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from formflight import _core
from formflight.errors import SimulationStopped
from formflight.fiona.navigation import NavigationConfig
from formflight.fiona.settings import FionaConfig, FormationSpec


@dataclass
class StationKeepingResult:
    """Time histories (`history`: column name -> array, unit-suffixed, one row per record
    period), the firing log (`firings`), the phase summary (`summary`), and the config."""

    config: FionaConfig
    formation: FormationSpec
    orbits: int
    history: dict
    firings: dict
    summary: dict
    error: str | None = None

    @property
    def t_s(self) -> np.ndarray:
        """Record times (N,) [s] from the start."""
        return self.history["t_s"]

    @property
    def dv_per_orbit_m_s(self) -> float:
        """Total dV over the orbits flown [m/s per orbit]."""
        return self.summary["dv_m_s"] / self.orbits

    def rel_pos_hill_m(self) -> np.ndarray:
        """The deputy's true position relative to the chief at each record.

        Returns
        -------
        numpy.ndarray
            Shape (N, 3) [m], chief Hill frame (x radial, y along track, z orbit normal).

        Examples
        --------
        >>> r = run_station_keeping(orbits=2)  # doctest: +SKIP
        >>> r.rel_pos_hill_m().shape[1]  # doctest: +SKIP
        3
        """
        h = self.history
        return np.column_stack([h["rel_pos_hill_x_m"], h["rel_pos_hill_y_m"], h["rel_pos_hill_z_m"]])

    def ref_pos_hill_m(self) -> np.ndarray:
        """The reference position the deputy tracks at each record.

        Returns
        -------
        numpy.ndarray
            Shape (N, 3) [m], chief Hill frame.

        Examples
        --------
        >>> r = run_station_keeping(orbits=2)  # doctest: +SKIP
        >>> err = r.rel_pos_hill_m() - r.ref_pos_hill_m()  # doctest: +SKIP
        """
        h = self.history
        return np.column_stack([h["ref_pos_hill_x_m"], h["ref_pos_hill_y_m"], h["ref_pos_hill_z_m"]])


def formation_phase(formation: FormationSpec, e: float, duration_s: float, settle_s: float,
                    start_on_reference: bool) -> dict:
    """The core's description of a station-keeping phase.

    Parameters
    ----------
    formation : FormationSpec
        The formation held.
    e : float
        The chief's eccentricity [-], which resolves the formation's reference model.
    duration_s : float
        Length of the phase [s].
    settle_s : float
        Time at the phase start left out of the tracking statistics [s].
    start_on_reference : bool
        Put the deputy on the reference when the phase starts.

    Returns
    -------
    dict
        ``kind = "station_keeping"``, the formation's kind, ``separation_m`` [m],
        ``phase_rad`` [rad], ``reference`` (the resolved model), ``duration_s``,
        ``start_on_reference`` and ``settle_s`` [s].

    Examples
    --------
    >>> formation_phase(FormationSpec("pco", 50.0), 0.001, 600.0, 0.0, True)["reference"]
    'circular'
    """
    return dict(kind="station_keeping", formation=formation.kind, separation_m=float(formation.separation_m),
                phase_rad=math.radians(formation.phase_deg), reference=formation.reference_model(e),
                duration_s=float(duration_s), start_on_reference=bool(start_on_reference), settle_s=float(settle_s))


def run_station_keeping(config: FionaConfig | None = None, formation: FormationSpec | None = None,
                        orbits: int = 50, *, settle_orbits: float = 1.0, gain=None,
                        navigation: NavigationConfig | None = None,
                        initial_rel_hill=None, handoff: dict | None = None) -> StationKeepingResult:
    """Fly `orbits` whole orbits of station keeping, starting on the reference.

    The phase lasts `orbits` Keplerian periods rounded up to a whole record period. The
    tracking statistics in `summary` (RMS and maximum 3D error, truth against the
    reference) skip the first `settle_orbits` orbits, as the deputy settles into its
    controlled limit cycle.

    Parameters
    ----------
    config : FionaConfig, optional
        Chief, forces, timing, thruster and controller (default: the paper's).
    formation : FormationSpec, optional
        The formation held (default: the 1000 m ATO).
    orbits : int
        Orbits flown [-], >= 1.
    settle_orbits : float
        Orbits left out of the statistics [-], ``0 <= settle_orbits < orbits``.
    gain : array_like, shape (3, 6), optional
        LQR gain [m/s^2 per m, m/s]; default `config.gain()`.
    navigation : NavigationConfig, optional
        GPS and EKF settings; None: the controller sees the true states.
    initial_rel_hill : array_like, shape (6,), optional
        Start of the deputy relative to the chief [m, m/s], chief Hill frame; default: on
        the reference.
    handoff : dict, optional
        Keyword arguments of `formflight.fiona.handoff.fly_supervised_formation`: hands
        errors too large for the LQR to planned corrections; None leaves every error to
        the LQR.

    Returns
    -------
    StationKeepingResult
        The histories, the firing log and the phase summary (dV [m/s], RMS and maximum
        tracking error [m], firings; with `handoff` the hand-offs, propellant [kg] and
        on-time [s]); `error` holds the core's message if the run stopped early (or, with
        `handoff`, a planning error).

    Raises
    ------
    ValueError
        `orbits` or `settle_orbits` out of range, or a configuration the core rejects.
    SimulationStopped
        With `handoff`: a run that could not go on, its records in `.partial`.

    Examples
    --------
    >>> r = run_station_keeping(orbits=3)  # doctest: +SKIP
    >>> r.summary["rms_tracking_error_m"] < 1.0  # doctest: +SKIP
    True
    """
    config = FionaConfig() if config is None else config
    formation = FormationSpec() if formation is None else formation
    if not isinstance(orbits, (int, np.integer)) or isinstance(orbits, bool) or orbits < 1:
        raise ValueError(f"orbits = {orbits!r}: must be a whole number >= 1")
    if not (math.isfinite(settle_orbits) and 0 <= settle_orbits < orbits):
        raise ValueError(f"settle_orbits = {settle_orbits!r}: must be >= 0 and less than orbits = {orbits}")
    period = config.period_s
    # A whole number of record periods keeps the phase end on the tick grid.
    duration = math.ceil(orbits * period / config.record_period_s) * config.record_period_s
    chief0 = config.chief_state0()
    if initial_rel_hill is None:
        deputy0 = chief0.copy()
    else:
        from formflight._checks import float_array
        from formflight.frames import eci_from_rel_hill

        deputy0 = eci_from_rel_hill(chief0, float_array("initial_rel_hill", initial_rel_hill, (6,)))
    phase = formation_phase(formation, config.e, duration, settle_orbits * period, initial_rel_hill is None)
    cfg = config.core_dict(gain)
    if navigation is not None:
        cfg["navigation"] = navigation.core_dict(period, duration + 10 * period)
    if handoff is not None:
        return _run_supervised(config, formation, orbits, cfg, chief0, deputy0, duration, settle_orbits * period,
                               initial_rel_hill is None, handoff)
    out = _core.run_formation(cfg, chief0, deputy0, [phase])
    if not out["phases"] and out["error"]:
        # Nothing ran: a configuration the core rejects.
        raise ValueError(out["error"])
    summary = out["phases"][0] if out["phases"] else {}
    return StationKeepingResult(config=config, formation=formation, orbits=int(orbits), history=out["history"],
                                firings=out["firings"], summary=summary, error=out["error"])


def _run_supervised(config, formation, orbits, cfg, chief0, deputy0, duration, settle_s, on_reference,
                    handoff) -> StationKeepingResult:
    """Station keeping with hand-offs (formflight.fiona.handoff), one phase at a time."""
    from formflight.fiona.handoff import fly_supervised_formation

    try:
        sim = _core.FormationSimulation(cfg, chief0, deputy0)
    except ValueError as e:
        raise ValueError(str(e)) from None
    error, summary = None, {}
    try:
        s = fly_supervised_formation(sim, config, formation, duration, settle_s, start_on_reference=on_reference,
                                     **handoff)
        summary = s.as_dict()
    except ValueError as e:
        error = str(e)
    except SimulationStopped as stop:
        # A hand-off that found no correction: the records up to then come with the stop.
        if stop.partial is None:
            history, firings = sim.records()
            stop.with_partial({"history": history, "firings": firings, "summary": summary})
        raise
    history, firings = sim.records()
    if summary:
        summary["propellant_kg"] = config.wet_mass_kg - float(sim.mass_kg())
        summary["on_time_s"] = float(np.sum(firings.get("on_time_s", [])))
    return StationKeepingResult(config=config, formation=formation, orbits=int(orbits), history=history,
                                firings=firings, summary=summary, error=error)
