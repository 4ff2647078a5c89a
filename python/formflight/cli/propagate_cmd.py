"""`formflight propagate`: propagate one orbit from elements and write the trajectory."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import typer


def propagate_cmd(
    altitude_m: float = typer.Option(650e3, help="Altitude of the circular-equivalent semi-major axis above the equatorial radius [m]."),
    e: float = typer.Option(0.001, help="Eccentricity [-], 0 <= e < 1."),
    inc_deg: float = typer.Option(98.0, help="Inclination [deg]."),
    raan_deg: float = typer.Option(0.0, help="RAAN [deg]."),
    argp_deg: float = typer.Option(0.0, help="Argument of periapsis [deg]."),
    nu_deg: float = typer.Option(0.0, help="True anomaly [deg]."),
    orbits: float = typer.Option(1.0, help="Duration in orbital periods [-]."),
    integrator: str = typer.Option("rk4", help="rk4 or dop853."),
    step_s: float = typer.Option(10.0, help="RK4 step, or DOP853 output interval [s]."),
    degree: int = typer.Option(6, help="Zonal gravity degree: 1 (point mass) to 6 (J2..J6)."),
    out: Path = typer.Option(None, help="Write the trajectory to this .csv or .parquet file."),
) -> None:
    """Propagate an orbit from Keplerian elements and print a short table."""
    from rich.console import Console
    from rich.table import Table

    from formflight import Gravity
    from formflight.cli.errors import fail
    from formflight.elements import elements_to_state

    # Checked here so that the messages name the flags, not the library's arguments.
    for flag, value in (("--orbits", orbits), ("--step-s", step_s)):
        if not (math.isfinite(value) and value > 0):
            fail(f"{flag} = {value!r}: allowed: a finite number > 0")
    if not 0.0 <= e < 1.0:
        fail(f"--e = {e!r}: allowed: 0 <= e < 1 (closed orbits)")
    if integrator not in ("rk4", "dop853"):
        fail(f"--integrator = {integrator!r}: allowed: rk4 or dop853")
    if not 1 <= degree <= 6:
        fail(f"--degree = {degree!r}: allowed: a whole number from 1 to 6")
    if not (math.isfinite(altitude_m) and (6378136.3 + altitude_m) * (1.0 - e) > 6378136.3):
        fail(f"--altitude-m = {altitude_m!r}: allowed: an orbit whose perigee (with --e = {e!r}) is above "
             "the equatorial radius 6378136.3 m")
    try:
        grav = Gravity.egm2008(degree)
        a = grav.radius + altitude_m
        x0 = elements_to_state(a, e, math.radians(inc_deg), math.radians(raan_deg),
                               math.radians(argp_deg), math.radians(nu_deg), gravity=grav)
        period = 2 * math.pi * math.sqrt(a**3 / grav.mu)
        duration = orbits * period
        rows = duration / step_s if step_s > 0 else 0.0
        if rows > _MAX_ROWS:
            fail(f"--orbits = {orbits}: {rows:.3g} output rows at --step-s = {step_s}; "
                 f"at most {_MAX_ROWS:,} rows (fewer orbits or a larger step)")
        if out is not None and out.suffix not in (".csv", ".parquet"):
            fail(f"--out = {str(out)!r}: the file must end in .csv or .parquet")
        res = _propagate_with_progress(x0, duration, integrator, step_s, grav)
    except ValueError as exc:
        fail(str(exc))
        return
    table = Table(title=f"{integrator}, J2..J{degree}" if degree > 1 else f"{integrator}, point mass")
    for col in ("t_s", "pos_eci_x_m", "pos_eci_y_m", "pos_eci_z_m", "radius_m"):
        table.add_column(col, justify="right")
    idx = np.unique(np.linspace(0, len(res.t) - 1, 6).astype(int))
    for i in idx:
        s = res.states[i]
        table.add_row(f"{res.t[i]:.1f}", f"{s[0]:.3f}", f"{s[1]:.3f}", f"{s[2]:.3f}", f"{np.linalg.norm(s[:3]):.3f}")
    Console().print(table)
    if out is not None:
        from formflight.io.tables import write_table

        cols = {"t_s": res.t}
        for k, name in enumerate(("pos_eci_x_m", "pos_eci_y_m", "pos_eci_z_m",
                                  "vel_eci_x_m_s", "vel_eci_y_m_s", "vel_eci_z_m_s")):
            cols[name] = res.states[:, k]
        write_table(out, cols)
        typer.echo(f"wrote {out} ({len(res.t)} rows)")


# Above this many output rows the run is split into chunks (whole numbers of steps, so
# RK4 takes the same steps) and a progress bar advances after each chunk.
_LONG_RUN_ROWS = 200_000
# A trajectory is held in memory (48 bytes a row): refuse runs that would not fit.
_MAX_ROWS = 50_000_000
_CHUNKS = 50


def _propagate_with_progress(x0, duration, integrator, step_s, gravity):
    from formflight import Propagation, propagate

    rows = duration / step_s if step_s > 0 else 0
    if not rows > _LONG_RUN_ROWS:
        return propagate(x0, duration, integrator=integrator, step=step_s, gravity=gravity)
    from rich.progress import Progress

    chunk = math.ceil(rows / _CHUNKS) * step_s
    ts, xs, evals = [np.zeros(1)], [np.asarray(x0, dtype=float)[None, :]], 0
    t0, x = 0.0, x0
    with Progress(transient=True) as prog:
        task = prog.add_task("propagating", total=duration)
        while t0 < duration:
            span = min(chunk, duration - t0)
            part = propagate(x, span, integrator=integrator, step=step_s, gravity=gravity)
            ts.append(t0 + part.t[1:])
            xs.append(part.states[1:])
            evals += part.evaluations
            t0 = t0 + span if span < chunk else t0 + chunk
            x = part.states[-1]
            prog.update(task, completed=min(t0, duration))
    return Propagation(t=np.concatenate(ts), states=np.concatenate(xs), evaluations=evals)
