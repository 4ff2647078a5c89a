//! Configurations for the cluster's unit tests: Kimmich (2009) Table 1, keys as in
//! `scenarios/kimmich2009.toml`.

use super::cluster_config::*;

fn sat(name: &str, role: Role, x_m: f64, y_m: f64) -> SatelliteConfig {
    SatelliteConfig {
        name: name.into(),
        role,
        pos_x_m: x_m,
        pos_y_m: y_m,
        pos_z_m: 0.0,
        vel_x_m_s: None,
        vel_y_m_s: None,
        vel_z_m_s: None,
        slot_hill_x_m: None,
        slot_hill_y_m: None,
        slot_hill_z_m: None,
        ballistic_coeff_kg_m2: None,
    }
}

fn slotted(mut s: SatelliteConfig, x_m: f64, y_m: f64) -> SatelliteConfig {
    s.slot_hill_x_m = Some(x_m);
    s.slot_hill_y_m = Some(y_m);
    s.slot_hill_z_m = Some(0.0);
    s
}

/// Table 1 with the paper-mode field settings of the scenario file and two-body truth.
pub fn table1(mode: GuidanceMode) -> ClusterConfig {
    ClusterConfig {
        dims: 2,
        duration_s: 10000.0,
        spacing_m: 1000.0,
        keep_out_m: 200.0,
        t_f_s: 200.0,
        replan_s: 30.0,
        orbit_normal_eci_x: 0.0,
        orbit_normal_eci_y: 0.0,
        orbit_normal_eci_z: 1.0,
        dynamics: ClusterDynamics {
            gravity_degree: 1,
            drag: false,
            ballistic_coeff_kg_m2: 80.0,
            step_s: 1.0,
        },
        satellites: vec![
            sat("lead", Role::Lead, 6678e3, 0.0),
            slotted(sat("chaser1", Role::Chaser, 6970e3, 20e3), 500.0, 866.0),
            slotted(sat("chaser2", Role::Chaser, 6480e3, 50e3), -500.0, 866.0),
        ],
        random: None,
        sensing: SensingConfig {
            gps_pos_sigma_m: 5.0,
            gps_vel_sigma_m_s: 0.05,
            rel_pos_sigma_m: 1.0,
            range_m: None,
        },
        field: FieldConfig {
            ridge_length_m: None,
            continuation_ratio: 2.0,
            continuation_anchor: ContinuationAnchor::Lead,
            max_step_m: 200e3,
            max_approach_speed_m_s: Some(120.0),
            target_velocity: TargetVelocity::Natural,
        },
        guidance: GuidanceConfig {
            mode,
            field_range_m: 5000.0,
            replan_error_m: 100.0,
            fit_samples: 2,
            settle_s: 2000.0,
            search_step_s: 120.0,
            max_revolutions: 1,
            onboard_gravity_degree: 1,
            safety_n_sigma: 0.0,
        },
        failure: None,
        guard: None,
        monitor: None,
        formation: None,
        truth: None,
        epoch: None,
        time_scale: None,
        eop_file: None,
    }
}
