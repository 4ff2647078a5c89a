"""Runners of `kind = "station_keeping"` and `kind = "mission"`: scenario models to FIONA
settings, the run, and its files (histories, ephemerides for OEM export, figures,
report)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from formflight.fiona.navigation import NavigationConfig
from formflight.fiona.settings import FionaConfig
from formflight.fiona.station_keeping import run_station_keeping
from formflight.io.results import write_ephemerides
from formflight.io.tables import write_table
from formflight.mission import spec as mspec
from formflight.runners import figures_wanted, register, report_progress
from formflight.scenario import station_keeping as sk

_CHIEF = [f"chief_{q}_eci_{a}_{u}" for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"]
_DEPUTY = [c.replace("chief_", "deputy_") for c in _CHIEF]


def fiona_config(sc: sk.SpacecraftScenario, seed: int, run: int = 0) -> FionaConfig:
    """The FIONA settings a station-keeping or mission scenario describes."""
    o, d, t, g, a = sc.chief, sc.dynamics, sc.thruster, sc.gnc, sc.attitude
    altitude = o.semi_major_axis_m() - 6378136.3
    q_pos, q_vel = sc.lqr.q_pos_scale, sc.lqr.q_vel_scale
    return FionaConfig(
        altitude_m=altitude, e=o.e, inc_deg=o.inc_deg, raan_deg=o.raan_deg, argp_deg=o.argp_deg, nu_deg=o.nu_deg,
        gravity_degree=d.gravity_degree, onboard_gravity_degree=d.gravity_degree,
        drag_ballistic_coeff_kg_m2=d.ballistic_coeff_kg_m2 if d.drag else None,
        step_s=d.step_s, gnc_period_s=g.gnc_period_s, pwm_period_s=g.pwm_period_s,
        thrust_window_s=g.pwm_period_s - a.horizon_s, record_period_s=g.record_period_s or g.gnc_period_s,
        thrust_n=t.thrust_n, isp_s=t.isp_s, wet_mass_kg=sc.deputy.wet_mass_kg, propellant_kg=t.propellant_kg,
        min_on_time_s=t.min_on_time_s, thrust_magnitude_sigma=t.magnitude_error_sigma_frac,
        thrust_direction_sigma_deg=t.direction_error_sigma_deg, slew_rate_deg_s=a.slew_rate_deg_s,
        attitude_prediction=a.prediction, lqr_q_pos_scale=q_pos, lqr_q_vel_scale=q_vel, lqr_r_scale=sc.lqr.r_scale,
        seed=int(seed), run=int(run))


def navigation_config(sc: sk.SpacecraftScenario) -> NavigationConfig | None:
    n = sc.navigation
    if n.mode == "perfect":
        return None
    gp, ek = n.gps, n.ekf
    return NavigationConfig(
        abs_pos_sigma_m=gp.abs_pos_sigma_m, abs_vel_sigma_m_s=gp.abs_vel_sigma_m_s, rel_pos_sigma_m=gp.rel_pos_sigma_m,
        rel_vel_sigma_m_s=gp.rel_vel_sigma_m_s, outages=gp.outages, outage_count_min=gp.outages_per_orbit_min,
        outage_count_max=gp.outages_per_orbit_max, outage_duration_min_s=max(gp.outage_duration_min_s, 1e-3),
        outage_duration_max_s=max(gp.outage_duration_max_s, gp.outage_duration_min_s, 1e-3),
        warm_start_s=gp.warm_start_s, slew_threshold_deg=gp.slew_threshold_deg if gp.tie_to_slews else 0.0,
        chief_accel_psd=ek.chief_accel_noise_m_s2_per_sqrt_hz, deputy_accel_psd=ek.deputy_accel_noise_m_s2_per_sqrt_hz,
        burn_error_sigma=ek.burn_error_sigma_frac, r_scale=ek.measurement_noise_scale, control_state=n.mode,
        init_pos_sigma_m=ek.initial_pos_sigma_m, init_vel_sigma_m_s=ek.initial_vel_sigma_m_s,
        propagator_step_s=ek.propagator_step_s)


def _ephemerides(out: Path, history: dict) -> None:
    t = history["t_s"]
    chief = np.column_stack([history[c] for c in _CHIEF])
    deputy = np.column_stack([history[c] for c in _DEPUTY])
    write_ephemerides(out, t, {"chief": chief, "deputy": deputy})


def run_station_keeping_scenario(sc: sk.StationKeepingScenario, out_dir: Path, seed: int) -> dict:
    cfg = fiona_config(sc, seed)
    nav = navigation_config(sc)
    report_progress(0, 1, f"{sc.orbits} orbits of station keeping")
    r = run_station_keeping(cfg, sc.formation.spec(), sc.orbits, navigation=nav,
                            initial_rel_hill=None if sc.deputy.initial is None else list(sc.deputy.initial.vector()),
                            handoff=sc.handoff.options())
    report_progress(1, 1, "writing results")
    if r.error:
        raise RuntimeError(r.error)
    out = Path(out_dir)
    if figures_wanted():
        write_table(out / "history.parquet", r.history, metadata={"frames": "eci, hill (chief's: x radial, z normal)"})
        write_table(out / "firings.parquet", r.firings)
        _ephemerides(out, r.history)
    else:
        # A campaign run keeps only its envelope column.
        write_table(out / "history.parquet", {k: r.history[k] for k in ("t_s", "tracking_error_m")})
    s = r.summary
    return {
        "formation": sc.formation.kind, "separation_m": sc.formation.separation_m,
        "reference": sc.formation.resolved_reference(sc.chief.e), "orbits": sc.orbits,
        "navigation": sc.navigation.mode, "dv_m_s": s["dv_m_s"], "dv_per_orbit_m_s": s["dv_m_s"] / sc.orbits,
        "rms_tracking_error_m": s["rms_tracking_error_m"], "max_tracking_error_m": s["max_tracking_error_m"],
        "propellant_used_kg": s["propellant_kg"], "on_time_s": s["on_time_s"], "firings": s["firings"],
        "handoffs": s.get("handoffs", []),
    }


def mission_spec(sc: sk.MissionScenario) -> mspec.MissionSpec:
    phases = []
    for ph in sc.phases:
        if isinstance(ph, sk.SeparationPhase):
            phases.append(mspec.SeparationPhase(name=ph.name, dv_each_m_s=ph.dv_each_m_s,
                                                along_track_m_s=ph.along_track_m_s, coast_orbits=ph.coast_orbits,
                                                method="optimized" if ph.optimize else "baseline",
                                                transfer_orbits=ph.transfer_orbits, max_overshoot_m=ph.max_overshoot_m))
        elif isinstance(ph, sk.FormationPhase):
            phases.append(mspec.FormationPhase(ph.formation.spec(), ph.orbits, ph.name))
        else:
            phases.append(mspec.ReconfigurationPhase(method="optimized" if ph.optimize else "baseline", name=ph.name,
                                                     transfer_orbits=ph.transfer_orbits,
                                                     midcourse=ph.midcourse_correction,
                                                     max_overshoot_m=ph.max_overshoot_m))
    return mspec.MissionSpec(sc.name or "mission", tuple(phases))


def run_mission_scenario(sc: sk.MissionScenario, out_dir: Path, seed: int) -> dict:
    from formflight.mission import run_mission
    from formflight.mission.outputs import write_mission_outputs

    cfg = fiona_config(sc, seed)
    spec = mission_spec(sc)
    n = len(spec.phases)
    r = run_mission(spec, cfg, navigation_config(sc), dv_budget_m_s=sc.dv_budget_m_s, handoff=sc.handoff.options(),
                    progress=lambda k, total, name: report_progress(k, total + 1, name))
    report_progress(n, n + 1, "figures and report")
    if figures_wanted():
        write_mission_outputs(r, out_dir)
    else:
        write_table(Path(out_dir) / "history.parquet", {k: r.history[k] for k in ("t_s", "tracking_error_m")})
    _ephemerides(Path(out_dir), r.history)
    report_progress(n + 1, n + 1, "done")
    return r.summary()


def _print_mission(summary: dict) -> None:
    from formflight.mission.table import print_table

    print_table(summary)


register("station_keeping", run_station_keeping_scenario, envelope_file="history.parquet",
         envelope_column="tracking_error_m")
register("mission", run_mission_scenario, envelope_file="history.parquet", envelope_column="tracking_error_m",
         printer=_print_mission)
