"""Campaign cases the Monte Carlo tests run, one per scenario kind that has a runner.

Each case is a scenario table with a [montecarlo] table, sized so that a run takes tens of
milliseconds. Add a kind here (e.g. a 10-orbit 1000 m ATO with navigation for
"station_keeping") and every campaign test runs it too."""

from __future__ import annotations


def propagation_case() -> dict:
    # A deputy 1000 m behind the chief, its start dispersed in all six components, plus the
    # chief's altitude: every run's figures differ, so a mix-up of runs cannot go unseen.
    return {
        "schema_version": 1, "kind": "propagation", "name": "mc-propagation", "orbits": 2,
        "integrator": "rk4", "output_step_s": 20.0,
        "chief": {"altitude_m": 650e3, "e": 0.001, "inc_deg": 98.0},
        "dynamics": {"gravity_degree": 6, "step_s": 1.0},
        "deputies": [{"name": "deputy", "rel_pos_hill_y_m": -1000.0}],
        "montecarlo": {
            "root_seed": 424242, "runs": 100, "envelope_points": 50,
            "dispersions": [
                {"parameter": "deputies.0.rel_pos_hill_x_m", "distribution": "normal", "sigma": 2.0},
                {"parameter": "deputies.0.rel_pos_hill_y_m", "distribution": "normal", "sigma": 5.0},
                {"parameter": "deputies.0.rel_pos_hill_z_m", "distribution": "normal", "sigma": 2.0},
                {"parameter": "deputies.0.rel_vel_hill_x_m_s", "distribution": "normal", "sigma": 0.002},
                {"parameter": "deputies.0.rel_vel_hill_y_m_s", "distribution": "uniform", "low": -0.002, "high": 0.002},
                {"parameter": "deputies.0.rel_vel_hill_z_m_s", "distribution": "normal", "sigma": 0.002},
                {"parameter": "chief.altitude_m", "distribution": "normal", "sigma": 1000.0},
            ],
        },
    }


def station_keeping_case() -> dict:
    # FIONA station keeping of a 1000 m ATO with GPS noise, outages and the EKF, 3 orbits a
    # run; the deputy's start, its mass, the thrust errors and the relative GPS noise are
    # dispersed, and every run draws its own noise and outages from its seed.
    return {
        "schema_version": 1, "kind": "station_keeping", "name": "mc-station-keeping", "orbits": 3,
        "chief": {"altitude_m": 650e3, "e": 0.001, "inc_deg": 98.0},
        "deputy": {"wet_mass_kg": 7.0, "initial": {"rel_pos_hill_y_m": 1000.0}},
        "formation": {"kind": "ato", "separation_m": 1000.0},
        "navigation": {"mode": "hybrid"},
        "montecarlo": {
            "root_seed": 777, "runs": 100, "envelope_points": 50,
            "dispersions": [
                {"parameter": "deputy.initial.rel_pos_hill_x_m", "distribution": "normal", "sigma": 0.5},
                {"parameter": "deputy.initial.rel_pos_hill_y_m", "distribution": "normal", "sigma": 1.0},
                {"parameter": "deputy.initial.rel_vel_hill_z_m_s", "distribution": "normal", "sigma": 0.001},
                {"parameter": "deputy.wet_mass_kg", "distribution": "uniform", "low": 6.9, "high": 7.1},
                {"parameter": "thruster.magnitude_error_sigma_frac", "distribution": "uniform", "low": 0.0, "high": 0.02},
                {"parameter": "navigation.gps.rel_pos_sigma_m", "distribution": "uniform", "low": 0.02, "high": 0.05},
            ],
        },
    }
def cluster_case() -> dict:
    # Kimmich (2009) Table 1 as shipped (its [montecarlo] table disperses the chasers'
    # starts and the sensor noise levels), without figures, 100 runs of ~10 ms each.
    import tomllib

    from formflight.scenario.loader import builtin_text
    data = tomllib.loads(builtin_text("kimmich2009"))
    data.update(name="mc-cluster", figures=False, animation_frames=0)
    data["montecarlo"].update(root_seed=20091, runs=100, envelope_points=50)
    return data


CASES = {
    "propagation": propagation_case,
    "station_keeping": station_keeping_case,
    "cluster": cluster_case,
}
