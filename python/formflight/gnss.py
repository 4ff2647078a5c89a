"""Receiver-level GNSS: the GPS constellation and relative navigation from carrier phase.

Two GPS receivers (chief and deputy) track the SPS Performance Standard's nominal 24-slot
constellation through their antennas (elevation mask, Earth blockage); their pseudorange and
carrier-phase observables carry receiver clocks, Gauss-Markov multipath, elevation-dependent
thermal noise, a thin-shell ionosphere and new ambiguities at every (re)acquisition. A relative
filter on single-differenced carrier phase estimates the deputy-minus-chief position and
velocity in GCRF with float ambiguities (and optional sigma-gated integer fixing). The model
and its defaults are described in docs/models/gnss_receiver.md and
docs/models/carrier_phase_relative_navigation.md.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import UTC, datetime

import numpy as np

from formflight import _core

#: Epoch of the SPS PS nominal constellation's slot table.
CONSTELLATION_EPOCH = datetime(1993, 7, 1, tzinfo=UTC)


def constellation_offset_s(epoch: datetime) -> float:
    """Seconds from the constellation's reference epoch (1993-07-01T00:00Z) to `epoch`.

    Leap seconds are not counted: the nominal slots are a design, not an ephemeris, so a
    constant offset only rotates them.

    Parameters
    ----------
    epoch : datetime.datetime
        Timezone-aware datetime (a naive one is taken as UTC).

    Returns
    -------
    float
        Offset [s].
    """
    if epoch.tzinfo is None:
        epoch = epoch.replace(tzinfo=UTC)
    return (epoch - CONSTELLATION_EPOCH).total_seconds()


def nominal_constellation_gcrf(t_s: float) -> np.ndarray:
    """GCRF positions of the 24-slot nominal GPS constellation.

    Parameters
    ----------
    t_s : float
        Seconds after 1993-07-01T00:00Z [s].

    Returns
    -------
    numpy.ndarray
        Positions, shape (24, 3) [m].
    """
    return _core.gnss_nominal_constellation_gcrf(float(t_s))


@dataclass(frozen=True)
class RelativeGnssRun:
    """Per-epoch results of a relative-navigation run (all GCRF, deputy minus chief).

    t_s (N,); rel_pos_est_gcrf_m, rel_pos_true_gcrf_m (N, 3) [m];
    rel_vel_est_gcrf_m_s, rel_vel_true_gcrf_m_s (N, 3) [m/s]; cov6 (N, 6, 6) covariance of
    [position, velocity]; n_common, n_ambiguities, n_fixed, chief_tracked, deputy_tracked (N,)
    counts of satellites.
    """

    t_s: np.ndarray
    rel_pos_est_gcrf_m: np.ndarray
    rel_vel_est_gcrf_m_s: np.ndarray
    rel_pos_true_gcrf_m: np.ndarray
    rel_vel_true_gcrf_m_s: np.ndarray
    cov6: np.ndarray
    n_common: np.ndarray
    n_ambiguities: np.ndarray
    n_fixed: np.ndarray
    chief_tracked: np.ndarray
    deputy_tracked: np.ndarray

    @property
    def pos_error_m(self) -> np.ndarray:
        """Relative position estimation error (N, 3) [m]."""
        return self.rel_pos_est_gcrf_m - self.rel_pos_true_gcrf_m

    def rms_pos_error_m(self, after_s: float = 0.0) -> float:
        """3D RMS of the relative position error after a time.

        Parameters
        ----------
        after_s : float
            Only epochs later than this count [s].

        Returns
        -------
        float
            RMS error [m].
        """
        m = self.t_s > after_s
        return float(np.sqrt(np.mean(np.sum(self.pos_error_m[m] ** 2, axis=1))))

    def nees_pos(self) -> np.ndarray:
        """Normalized estimation error squared of the relative position (3 dof).

        Returns
        -------
        numpy.ndarray
            NEES per epoch, shape (N,).
        """
        e = self.pos_error_m
        p = self.cov6[:, :3, :3]
        return np.einsum("ni,ni->n", e, np.linalg.solve(p, e[..., None])[..., 0])

    def reconvergence_times_s(self, threshold_m: float = 0.10) -> list[tuple[float, float]]:
        """Reconvergence after each gap in common view.

        A gap is an interval with fewer than 4 satellites shared.

        Parameters
        ----------
        threshold_m : float
            Position error the filter must stay below [m].

        Returns
        -------
        list of tuple of (float, float)
            For each gap: the time it ended [s] and the time after it until the error stays below
            `threshold_m` [s] (infinity if it never does).
        """
        ok = self.n_common >= 4
        err = np.linalg.norm(self.pos_error_m, axis=1)
        out = []
        k = 1
        while k < len(ok):
            if ok[k] and not ok[k - 1]:
                end = self.t_s[k]
                below = err[k:] < threshold_m
                # First epoch from which the error stays below threshold until the next gap.
                nxt = k + int(np.argmax(~ok[k:])) if (~ok[k:]).any() else len(ok)
                seg = below[: nxt - k]
                if seg.size and seg[-1]:
                    last_above = np.flatnonzero(~seg)
                    j = 0 if last_above.size == 0 else last_above[-1] + 1
                    out.append((float(end), float(self.t_s[k + j] - end)))
                else:
                    out.append((float(end), float("inf")))
            k += 1
        return out


def relative_navigation(
    t_s: np.ndarray,
    chief_states: np.ndarray,
    deputy_states: np.ndarray,
    *,
    epoch: datetime = datetime(2010, 1, 1, tzinfo=UTC),
    seed: int = 0,
    run: int = 0,
    receiver: dict[str, float] | None = None,
    filter: dict[str, float] | None = None,
    chief_pos_sigma_m: float = 3.0,
    chief_boresight: np.ndarray | None = None,
    deputy_boresight: np.ndarray | None = None,
) -> RelativeGnssRun:
    """Relative navigation from carrier phase over given truth states.

    Parameters
    ----------
    t_s : numpy.ndarray
        Epochs [s since `epoch`], shape (N,).
    chief_states : numpy.ndarray
        Chief GCRF states, shape (N, 6) [m, m/s].
    deputy_states : numpy.ndarray
        Deputy GCRF states, shape (N, 6) [m, m/s].
    epoch : datetime.datetime
        Epoch of t_s = 0.
    seed : int
        Root seed of the random streams.
    run : int
        Run index within the seed.
    receiver : dict of str to float, optional
        Overrides of the receiver settings (keys of docs/models/gnss_receiver.md, e.g.
        ``{"mask_angle_deg": 10.0}``).
    filter : dict of str to float, optional
        Overrides of the relative filter: ``accel_psd_m2_s3``, ``init_pos_sigma_m``,
        ``init_vel_sigma_m_s``, ``fix_ambiguities`` (0/1), ``fix_sigma_cycles``,
        ``fix_max_fraction``.
    chief_pos_sigma_m : float
        1-sigma per axis of the chief's absolute position known onboard [m].
    chief_boresight : numpy.ndarray, optional
        Chief antenna unit vectors in GCRF, shape (N, 3) (default zenith).
    deputy_boresight : numpy.ndarray, optional
        Deputy antenna unit vectors in GCRF, shape (N, 3) (default zenith).

    Returns
    -------
    RelativeGnssRun
        Estimates, truth, covariances and tracking counts per epoch.

    Raises
    ------
    ValueError
        An unknown setting or a bad shape, naming it.
    """
    t = np.ascontiguousarray(t_s, dtype=float)
    d = _core.gnss_relative_run(
        t,
        np.ascontiguousarray(chief_states, dtype=float),
        np.ascontiguousarray(deputy_states, dtype=float),
        constellation_offset_s(epoch),
        int(seed),
        int(run),
        {k: float(v) for k, v in (receiver or {}).items()},
        {k: float(v) for k, v in (filter or {}).items()},
        float(chief_pos_sigma_m),
        None if chief_boresight is None else np.ascontiguousarray(chief_boresight, dtype=float),
        None if deputy_boresight is None else np.ascontiguousarray(deputy_boresight, dtype=float),
    )
    return RelativeGnssRun(t_s=t, **d)
