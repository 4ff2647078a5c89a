"""Runner of `kind = "propagation"`: the chief and its deputies in free flight."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from formflight import Drag, Gravity, propagate
from formflight.errors import SimulationStopped
from formflight.frames import eci_from_rel_hill, rel_state_hill
from formflight.io.results import state_columns, write_ephemerides
from formflight.io.tables import write_table
from formflight.runners import register
from formflight.runners.chief_start import chief_start
from formflight.scenario.propagation import PropagationScenario

RELATIVE_FILE = "relative.parquet"


# RK4 histories come back one row per step; propagating in chunks of about this long keeps
# each returned block small (memory traffic, not arithmetic, limited two threads to ~1.6x
# with whole-run blocks) and gives the same states bit for bit, since the force model does
# not depend on time and every chunk is a whole number of steps.
_RK4_CHUNK_S = 3000.0


def _stop_of(body: str, t0: float, stop: SimulationStopped) -> SimulationStopped:
    """The core's stop of one chunk ("spacecraft re-entered at t = T s: ...") said of `body`
    at the run's time."""
    text = str(stop)
    detail = text.split(": ", 1)[1] if ": " in text else text
    what = stop.reason.removeprefix("spacecraft ")
    # The core's time of the step that broke the rule (the stop's t_s is the last good one).
    m = re.search(r" at t = ([-+0-9.eE]+) s", text)
    t_s = t0 + (float(m.group(1)) if m else float(stop.t_s))
    return SimulationStopped(f"{body} {what} at t = {t_s:.1f} s: {detail}", t_s=t_s, reason=f"{body} {what}")


def _trajectory(x0, duration, sc: PropagationScenario, gravity, drag, body: str = "chief"):
    if sc.integrator == "dop853":
        try:
            res = propagate(x0, duration, integrator="dop853", step=sc.output_step_s, rtol=sc.rtol,
                            gravity=gravity, drag=drag)
        except SimulationStopped as stop:
            raise _stop_of(body, 0.0, stop) from None
        return res.t, res.states
    h = sc.dynamics.step_s
    every = max(1, int(round(sc.output_step_s / h)))
    chunk = every * h * max(1, int(_RK4_CHUNK_S // (every * h)))
    times: list = [0.0]
    states = [np.asarray(x0, dtype=float)]
    t0, x = 0.0, np.asarray(x0, dtype=float)
    while duration - t0 > 1e-9 * max(1.0, duration):
        span = min(chunk, duration - t0)
        try:
            res = propagate(x, span, integrator="rk4", step=h, gravity=gravity, drag=drag)
        except SimulationStopped as stop:
            raise _stop_of(body, t0, stop) from None
        idx = np.arange(every, len(res.t), every)
        if len(idx) == 0 or idx[-1] != len(res.t) - 1:
            idx = np.append(idx, len(res.t) - 1)
        times.append(t0 + res.t[idx])
        states.append(res.states[idx])
        x = res.states[-1]
        t0 += span
    return np.concatenate([np.atleast_1d(t) for t in times]), np.vstack(states)


def run_propagation(sc: PropagationScenario, out_dir: Path, seed: int) -> dict:
    """Propagate the chief and each deputy in free flight for ``orbits`` Keplerian periods
    and write the ECI ephemerides and ``relative.parquet`` (each deputy's Hill relative
    state [m, m/s] and range [m], the chief's radius [m]).

    Each spacecraft is propagated on its own (RK4 in chunks of about 3000 s, output
    every ``output_step_s``, or DOP853), from the deputies' Hill offsets at the start.

    Parameters
    ----------
    sc : PropagationScenario
        The scenario.
    out_dir : pathlib.Path
        The directory (existing).
    seed : int
        Unused: free flight has no random streams (the runner signature).

    Returns
    -------
    dict
        ``duration_s`` [s], ``samples``, the chief's smallest and largest radius and final
        position [m] and its point-mass energy change [J/kg], and per deputy its final
        Hill position and smallest, largest and RMS range [m].

    Raises
    ------
    SimulationStopped
        A spacecraft re-entered or left orbit (named, with the run's time).
    FloatingPointError
        A state that is not finite.
    RuntimeError
        A deputy's output times differ from the chief's.

    Examples
    --------
    >>> import formflight as ff
    >>> run_propagation(ff.load("propagation_demo"), Path("out"), 0)  # doctest: +SKIP
    """
    gravity = Gravity.egm2008(sc.dynamics.gravity_degree)
    drag = Drag(sc.dynamics.ballistic_coeff_kg_m2) if sc.dynamics.drag else None
    start = chief_start(sc, gravity)
    a, chief0 = start.a_m, start.state_eci
    duration = sc.orbits * 2 * math.pi * math.sqrt(a**3 / gravity.mu)
    t, chief = _trajectory(chief0, duration, sc, gravity, drag)
    ephem = {"chief": chief}
    rel_cols: dict[str, np.ndarray] = {"t_s": t}
    deputies = {}
    for d in sc.deputies:
        dep0 = eci_from_rel_hill(chief0, np.array(d.vector()))
        td, dep = _trajectory(dep0, duration, sc, gravity, drag, f"deputy {d.name!r}")
        if len(td) != len(t) or not np.array_equal(td, t):
            raise RuntimeError(f"deputies.{d.name}: output times differ from the chief's")
        ephem[d.name] = dep
        rel = rel_state_hill(chief, dep)
        rng = np.linalg.norm(rel[:, :3], axis=1)
        rel_cols.update(state_columns(f"{d.name}_rel", "hill", rel))
        rel_cols[f"{d.name}_rel_range_m"] = rng
        deputies[d.name] = {
            "final_rel_pos_hill_x_m": rel[-1, 0], "final_rel_pos_hill_y_m": rel[-1, 1],
            "final_rel_pos_hill_z_m": rel[-1, 2], "min_range_m": float(rng.min()),
            "max_range_m": float(rng.max()), "rms_range_m": float(np.sqrt(np.mean(rng**2))),
        }
    r = np.linalg.norm(chief[:, :3], axis=1)
    rel_cols["chief_radius_m"] = r
    for name, st in ephem.items():
        if not np.all(np.isfinite(st)):
            bad = int(np.argmax(~np.all(np.isfinite(st), axis=1)))
            raise FloatingPointError(f"{name}: state not finite at t_s = {t[bad]:.3f}")
    write_ephemerides(out_dir, t, ephem)
    write_table(out_dir / RELATIVE_FILE, rel_cols)
    v = np.linalg.norm(chief[:, 3:], axis=1)
    energy = 0.5 * v**2 - gravity.mu / r
    return {
        "kind": "propagation",
        "duration_s": float(duration),
        "samples": int(len(t)),
        "chief": {"min_radius_m": float(r.min()), "max_radius_m": float(r.max()),
                  "final_pos_eci_x_m": chief[-1, 0], "final_pos_eci_y_m": chief[-1, 1],
                  "final_pos_eci_z_m": chief[-1, 2],
                  "point_mass_energy_change_j_kg": float(energy[-1] - energy[0])},
        "deputies": deputies,
    }


def _envelope_column(sc: PropagationScenario) -> str:
    # The first deputy's range shows how dispersed starts spread; without deputies, the radius.
    return f"{sc.deputies[0].name}_rel_range_m" if sc.deputies else "chief_radius_m"


register("propagation", run_propagation, envelope_file=RELATIVE_FILE, envelope_column=_envelope_column)
