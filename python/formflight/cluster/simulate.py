"""Run a cluster simulation in the Rust core and derive the formation metrics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from formflight import _core
from formflight.scenario.cluster import ClusterScenario


class FailedSatellite(NamedTuple):
    """The chaser that stops navigating: its index and the time [s]."""

    satellite: int
    t_s: float


@dataclass(frozen=True)
class ClusterResults:
    """Histories of a cluster run, one row per planning instant (and the final time).

    t_s (K,) [s]; states (K, N, 6) ECI [m, m/s], before that row's impulses;
    dv_eci_m_s (K, N, 3) impulses [m/s]; dv_cum_m_s (K, N) cumulative |dv| [m/s];
    step_eci_m / peak_eci_m (K, N, 3) intermediate and final target relative to each
    chaser [m] (field guidance); working_spacing_m (K, N) [m]; ignored_count (K, N)
    satellites ignored by the guard; phase (K, N) guidance phase (0 gather, 1 wait,
    2 coast on a planned arc, 3 field); planned_dv_m_s (N,) each planned rendezvous'
    two-impulse cost; replans (N,) (hold: corrections); safety_vetoes (N,) hold corrections
    the collision-risk check refused; arrived_t_s (N,) when each fuel-aware chaser reached
    its slot at the end of its planned rendezvous [s] (NaN: no plan, or handed to the field
    before it); min_distance_m (smallest distance between any two
    satellites, checked at every truth step) with its time and pair; error (why the run
    stopped early, or None).
    """

    scenario: ClusterScenario
    seed: int
    names: tuple[str, ...]
    lead: int
    t_s: np.ndarray
    states: np.ndarray
    dv_eci_m_s: np.ndarray
    dv_cum_m_s: np.ndarray
    step_eci_m: np.ndarray
    peak_eci_m: np.ndarray
    working_spacing_m: np.ndarray
    ignored_count: np.ndarray
    phase: np.ndarray
    planned_dv_m_s: np.ndarray
    replans: np.ndarray
    min_distance_m: float
    min_distance_t_s: float
    min_distance_pair: tuple[int, int]
    error: str | None
    failure: FailedSatellite | None = None
    safety_vetoes: np.ndarray | None = None
    arrived_t_s: np.ndarray | None = None

    @property
    def n_satellites(self) -> int:
        return len(self.names)

    @property
    def spacing_m(self) -> float:
        return float(self.scenario.spacing_m)

    @property
    def keep_out_m(self) -> float:
        return float(self.scenario.keep_out_m)

    @property
    def ridge_length_m(self) -> float | None:
        return self.scenario.field.ridge_length_m

    @property
    def dv_total_m_s(self) -> np.ndarray:
        """Total |dv| per satellite [m/s], (N,)."""
        return self.dv_cum_m_s[-1].copy()

    def pairwise_distances(self) -> np.ndarray:
        """Distances between every pair of satellites at every history row.

        Returns
        -------
        numpy.ndarray
            Shape (K, N, N) [m].
        """
        p = self.states[:, :, :3]
        return np.linalg.norm(p[:, :, None, :] - p[:, None, :, :], axis=-1)

    def nearest_neighbour_distances(self, satellites=None) -> np.ndarray:
        """Distance from each satellite to its nearest other one.

        Parameters
        ----------
        satellites : array_like of int, optional
            Indices of the satellites considered (default: all).

        Returns
        -------
        numpy.ndarray
            Shape (K, M) [m], the nearest among `satellites` only.
        """
        idx = np.arange(self.states.shape[1]) if satellites is None else np.asarray(satellites)
        d = self.pairwise_distances()[:, idx][:, :, idx]
        k = np.arange(len(idx))
        d[:, k, k] = np.inf
        return d.min(axis=2)

    def formation_error(self, satellites=None) -> np.ndarray:
        """Largest relative deviation of a nearest-neighbour distance from the spacing.

        Parameters
        ----------
        satellites : array_like of int, optional
            Indices of the satellites considered (default: all).

        Returns
        -------
        numpy.ndarray
            max |nearest-neighbour distance / spacing - 1| per history row, shape (K,) [-].
        """
        nn = self.nearest_neighbour_distances(satellites)
        return np.max(np.abs(nn / self.spacing_m - 1.0), axis=1)

    def orbit_period_s(self) -> float:
        """The lead's orbital period from its angular rate at the start.

        2 pi r^2 / |r x v|: exact for a circular orbit, under J2 too, where the two-body
        period is not.

        Returns
        -------
        float
            The period [s].
        """
        s = self.states[0, self.lead]
        return float(2.0 * np.pi * (s[:3] @ s[:3]) / np.linalg.norm(np.cross(s[:3], s[3:])))

    def dv_per_orbit_m_s(self) -> np.ndarray:
        """The |dv| each satellite spent in each whole orbit of the lead.

        Orbits are of the period of `orbit_period_s`, counted from t = 0.

        Returns
        -------
        numpy.ndarray
            (M, N) dV per orbit and satellite [m/s]; M = 0 for runs under one orbit.
        """
        period = self.orbit_period_s()
        m = int(self.t_s[-1] // period + 1e-9)
        cum = np.vstack([np.zeros(self.n_satellites), self.dv_cum_m_s])
        # Row k's impulse is applied at t_s[k]: the spend up to time t is cum[rows with t_s < t].
        idx = np.searchsorted(self.t_s, period * np.arange(m + 1), side="left")
        return np.diff(cum[idx], axis=0)

    def time_to_converge(self, tol: float = 0.05, satellites=None) -> float | None:
        """First time after which the formation error stays within a tolerance.

        Parameters
        ----------
        tol : float
            Tolerance on `formation_error` [-].
        satellites : array_like of int, optional
            Indices of the satellites considered (default: all).

        Returns
        -------
        float or None
            The time [s], or None if the run ends outside the tolerance.
        """
        err = self.formation_error(satellites)
        bad = np.flatnonzero(err > tol)
        if bad.size == 0:
            return float(self.t_s[0])
        if bad[-1] == len(err) - 1:
            return None
        return float(self.t_s[bad[-1] + 1])


def run_cluster(scenario: ClusterScenario, seed: int = 0) -> ClusterResults:
    """Run a checked cluster scenario in the Rust core (GIL released).

    Parameters
    ----------
    scenario : ClusterScenario
        The scenario.
    seed : int
        Run seed, 0 <= seed < 2**64.

    Returns
    -------
    ClusterResults
        Histories of states, dV, peaks and distances.

    Raises
    ------
    ValueError
        Not a cluster scenario, or a bad seed.
    """
    if not isinstance(scenario, ClusterScenario):
        raise ValueError(f"scenario = {scenario!r}: must be a formflight.scenario.ClusterScenario")
    if not isinstance(seed, int) or seed < 0 or seed >= 2**64:
        raise ValueError(f"seed = {seed!r}: must be a whole number 0 <= seed < 2**64")
    out = _core.cluster_run(scenario.core_json(), seed)
    failed = out["failed"]
    return ClusterResults(
        scenario=scenario, seed=seed, names=tuple(out["names"]), lead=int(out["lead"]), t_s=out["t_s"],
        states=out["states"], dv_eci_m_s=out["dv_eci_m_s"], dv_cum_m_s=out["dv_cum_m_s"],
        step_eci_m=out["step_eci_m"], peak_eci_m=out["peak_eci_m"], working_spacing_m=out["working_spacing_m"],
        ignored_count=out["ignored_count"], phase=out["phase"], planned_dv_m_s=out["planned_dv_m_s"],
        replans=np.asarray(out["replans"]), min_distance_m=float(out["min_distance_m"]),
        min_distance_t_s=float(out["min_distance_t_s"]),
        min_distance_pair=tuple(int(i) for i in out["min_distance_pair"]), error=out["error"],
        failure=None if failed is None else FailedSatellite(int(failed), float(scenario.failure.t_s)),
        safety_vetoes=np.asarray(out["safety_vetoes"]), arrived_t_s=np.asarray(out["arrived_t_s"]),
    )


def field_constants(spacing_m: float, keep_out_m: float, ridge_length_m: float | None = None) -> dict:
    """Field constants derived from the spacing and keep-out radius.

    Parameters
    ----------
    spacing_m : float
        Spacing d of the formation [m].
    keep_out_m : float
        Keep-out radius [m].
    ridge_length_m : float, optional
        Length of the field's ridge [m] (default: from the spacing).

    Returns
    -------
    dict
        ``lambda`` (L/d), ``c`` (dimensionless valley constant), ``a_m6`` (eq. 2's a for
        k = 1 [m^6]), ``ridge_length_m`` [m], ``reach`` (distance out to which the ridge
        attracts, in spacings).
    """
    return dict(_core.cluster_field_constants(float(spacing_m), float(keep_out_m), ridge_length_m))


def field(points_m, sources_m, spacing_m: float, keep_out_m: float, ridge_length_m: float | None = None,
          working_spacing_m: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Net field value and gradient at points, of satellites at sources.

    Parameters
    ----------
    points_m : array_like
        Points, shape (M, 3) [m].
    sources_m : array_like
        Satellite positions, shape (S, 3) [m].
    spacing_m : float
        Spacing d of the formation [m].
    keep_out_m : float
        Keep-out radius [m].
    ridge_length_m : float, optional
        Length of the field's ridge [m] (default: from the spacing).
    working_spacing_m : float, optional
        Spacing the field is scaled to [m] (default: `spacing_m`).

    Returns
    -------
    value : numpy.ndarray
        Field value, shape (M,) [-].
    gradient : numpy.ndarray
        Its gradient, shape (M, 3) [1/m].
    """
    from formflight._checks import float_array

    pts = float_array("points_m", points_m, (None, 3))
    src = float_array("sources_m", sources_m, (None, 3))
    return _core.cluster_field(pts, src, float(spacing_m), float(keep_out_m), ridge_length_m, working_spacing_m)


def field_peak(start_m, sources_m, spacing_m: float, keep_out_m: float, ridge_length_m: float | None = None,
               working_spacing_m: float | None = None, planar: bool = False) -> np.ndarray:
    """The peak reached by climbing the field from a start.

    Parameters
    ----------
    start_m : array_like
        Start, shape (3,) [m].
    sources_m : array_like
        Satellite positions, shape (S, 3) [m].
    spacing_m : float
        Spacing d of the formation [m].
    keep_out_m : float
        Keep-out radius [m].
    ridge_length_m : float, optional
        Length of the field's ridge [m] (default: from the spacing).
    working_spacing_m : float, optional
        Spacing the field is scaled to [m] (default: `spacing_m`).
    planar : bool
        Climb in the x-y plane only.

    Returns
    -------
    numpy.ndarray
        The peak, shape (3,) [m].
    """
    from formflight._checks import float_array

    st = float_array("start_m", start_m, (3,))
    src = float_array("sources_m", sources_m, (None, 3))
    return _core.cluster_field_peak(st, src, float(spacing_m), float(keep_out_m), ridge_length_m,
                                    working_spacing_m, bool(planar))


def random_starts(lead_state, count: int, radius_m: float, min_separation_m: float, *, planar: bool = False,
                  mu: float | None = None, seed: int = 0) -> np.ndarray:
    """Random starts around a lead, each on a circular orbit through its position.

    Parameters
    ----------
    lead_state : array_like
        Lead ECI state, shape (6,) [m, m/s].
    count : int
        Satellites to place besides the lead.
    radius_m : float
        Radius of the ball (disk if planar) around the lead [m].
    min_separation_m : float
        Smallest distance between any two [m].
    planar : bool
        Place them in the lead's orbit plane.
    mu : float, optional
        Gravitational parameter [m^3/s^2] (default EGM2008's).
    seed : int
        Seed of the draw.

    Returns
    -------
    numpy.ndarray
        ECI states, shape (count + 1, 6) [m, m/s], the lead first.
    """
    from formflight._checks import finite_non_negative, finite_positive, float_array
    from formflight.gravity import Gravity

    lead = float_array("lead_state", lead_state, (6,))
    if not isinstance(count, int) or count < 1:
        raise ValueError(f"count = {count!r}: must be a whole number >= 1")
    return _core.cluster_random_starts(lead, count, finite_positive("radius_m", radius_m),
                                       finite_non_negative("min_separation_m", min_separation_m), bool(planar),
                                       Gravity.point_mass().mu if mu is None else finite_positive("mu", mu), int(seed))


def circular_state(position_m, normal=(0.0, 0.0, 1.0), mu: float | None = None) -> np.ndarray:
    """ECI state of the circular orbit through a position, velocity along normal x r.

    Parameters
    ----------
    position_m : array_like
        Position, shape (3,) [m].
    normal : array_like
        Orbit normal, shape (3,) (any length > 0, not parallel to the position).
    mu : float, optional
        Gravitational parameter [m^3/s^2] (default EGM2008's).

    Returns
    -------
    numpy.ndarray
        State, shape (6,) [m, m/s].
    """
    from formflight._checks import finite_positive, float_array
    from formflight.gravity import Gravity

    r = float_array("position_m", position_m, (3,))
    n = float_array("normal", normal, (3,))
    return _core.cluster_circular_state(r.tolist(), n.tolist(),
                                        Gravity.point_mass().mu if mu is None else finite_positive("mu", mu))
