"""The chief's initial state and osculating elements, whatever the scenario gives: elements,
a TLE, a GCRF state or a CCSDS file (see formflight.scenario.chief_sources)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from formflight.elements import elements_to_state, state_to_elements
from formflight.gravity import Gravity
from formflight.scenario.chief_sources import (
    scenario_epoch_utc,
    source_frame,
    source_of,
    source_state_gcrf,
)


@dataclass(frozen=True)
class ChiefStart:
    """The chief's start: its state (6,) [m, m/s] in the simulation's inertial frame, its
    osculating elements (semi-major axis [m], eccentricity [-], angles [deg]), the source
    that gave it ("elements", "tle", "gcrf" or "ndm") and the frame realisation it is
    given in."""

    state_eci: np.ndarray
    a_m: float
    e: float
    inc_deg: float
    raan_deg: float
    argp_deg: float
    nu_deg: float
    source: str
    frame: str

    def manifest(self) -> dict[str, Any]:
        """The start as manifest.json records it (``chief_start``).

        Returns
        -------
        dict
            ``source``, ``frame``, ``a_m`` and ``altitude_m`` (above 6378136.3 m) [m],
            ``e``, the angles [deg] and ``state_eci`` (6 floats [m, m/s]).

        Examples
        --------
        >>> import formflight as ff
        >>> sc = ff.load("sk_pco100")
        >>> chief_start(sc, Gravity.egm2008(sc.dynamics.gravity_degree)).manifest()["source"]
        'elements'
        """
        return {"source": self.source, "frame": self.frame, "a_m": self.a_m, "altitude_m": self.a_m - 6378136.3, "e": self.e,
                "inc_deg": self.inc_deg, "raan_deg": self.raan_deg, "argp_deg": self.argp_deg,
                "nu_deg": self.nu_deg, "state_eci": [float(v) for v in self.state_eci]}


def chief_start(scenario: Any, gravity: Gravity) -> ChiefStart:
    """The chief's start of a scenario, whatever gives it: its osculating elements
    (converted to a state with `gravity`'s mu), or the GCRF state of its TLE, GCRF or
    CCSDS source at the scenario epoch (the elements then osculating under that mu).

    Parameters
    ----------
    scenario : scenario model
        A scenario with a ``chief`` table (and ``epoch``).
    gravity : Gravity
        The gravity whose mu (and radius) the conversion between elements and state uses.

    Returns
    -------
    ChiefStart
        The state [m, m/s], the elements, the source and the frame.

    Examples
    --------
    >>> import formflight as ff
    >>> sc = ff.load("sk_pco100")
    >>> s = chief_start(sc, Gravity.egm2008(sc.dynamics.gravity_degree))
    >>> s.state_eci.shape
    (6,)
    """
    o = scenario.chief
    src = source_of(o)
    if src is None:
        a = o.semi_major_axis_m()
        x = elements_to_state(a, o.e, math.radians(o.inc_deg), math.radians(o.raan_deg),
                              math.radians(o.argp_deg), math.radians(o.nu_deg), gravity=gravity)
        return ChiefStart(np.asarray(x, dtype=float), a, o.e, o.inc_deg, o.raan_deg, o.argp_deg, o.nu_deg,
                          "elements", source_frame(o, scenario_epoch_utc(scenario)))
    x = np.asarray(source_state_gcrf(o, scenario_epoch_utc(scenario)), dtype=float)
    el = state_to_elements(x, gravity=gravity)
    return ChiefStart(x, el.a_m, el.e, math.degrees(el.inc), math.degrees(el.raan), math.degrees(el.argp),
                      math.degrees(el.nu), src, source_frame(o, scenario_epoch_utc(scenario)))
