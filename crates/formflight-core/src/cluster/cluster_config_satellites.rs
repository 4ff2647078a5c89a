//! The `satellites`, `[random]` and `[failure]` rules of a cluster scenario (a part of
//! `ClusterConfig::validate`, kept apart so each file stays short).

use super::cluster_config::{ClusterConfig, MAX_START_ALTITUDE_M, MIN_START_ALTITUDE_M};
use crate::error::{require_finite, require_non_negative, require_positive, FfError, FfResult};
use crate::Vec3;

fn sat_path(i: usize, key: &str) -> String {
    format!("satellites.{i}.{key}")
}

impl ClusterConfig {
    pub(super) fn validate_satellites(&self) -> FfResult<()> {
        if self.satellites.is_empty() {
            return Err(FfError::invalid(
                "satellites",
                "[]",
                "at least the lead satellite (with chasers, or a [random] table)",
            ));
        }
        let lead = self.lead_index()?;
        if self.random.is_none() && self.satellites.len() < 2 {
            return Err(FfError::invalid(
                "satellites",
                self.satellites.len(),
                "at least two satellites, or a [random] table",
            ));
        }
        let mut names: Vec<&str> = Vec::new();
        let random_names: Vec<String> = match &self.random {
            Some(r) => (1..=r.count).map(|k| format!("random{k}")).collect(),
            None => vec![],
        };
        let radius = self.gravity()?.radius_m;
        for (i, s) in self.satellites.iter().enumerate() {
            if names.contains(&s.name.as_str()) {
                return Err(FfError::invalid(
                    &sat_path(i, "name"),
                    &s.name,
                    "a name not used by another satellite",
                ));
            }
            if random_names.contains(&s.name) {
                return Err(FfError::invalid(
                    &sat_path(i, "name"),
                    &s.name,
                    "a name other than random1..randomN (the [random] chasers' names)",
                ));
            }
            names.push(&s.name);
            if let Some(b) = s.ballistic_coeff_kg_m2 {
                self.require_drag_coeff(&sat_path(i, "ballistic_coeff_kg_m2"), b)?;
            }
            let p = [s.pos_x_m, s.pos_y_m, s.pos_z_m];
            require_finite(&sat_path(i, "pos_m"), &p)?;
            let vel = [s.vel_x_m_s, s.vel_y_m_s, s.vel_z_m_s];
            if vel.iter().any(|v| v.is_none()) && vel.iter().any(|v| v.is_some()) {
                return Err(FfError::invalid(
                    &sat_path(i, "vel_x_m_s"),
                    format!("{:?}", s.vel_x_m_s),
                    "all of vel_x_m_s, vel_y_m_s, vel_z_m_s or none",
                ));
            }
            let slot = [s.slot_hill_x_m, s.slot_hill_y_m, s.slot_hill_z_m];
            if slot.iter().any(|v| v.is_none()) && slot.iter().any(|v| v.is_some()) {
                return Err(FfError::invalid(
                    &sat_path(i, "slot_hill_x_m"),
                    format!("{:?}", s.slot_hill_x_m),
                    "all of slot_hill_x_m, slot_hill_y_m, slot_hill_z_m or none",
                ));
            }
            if i == lead && slot.iter().any(|v| v.is_some()) {
                return Err(FfError::invalid(
                    &sat_path(i, "slot_hill_x_m"),
                    format!("{:?}", s.slot_hill_x_m),
                    "left out for the lead (slots are relative to it)",
                ));
            }
            if self.dims == 2 && (s.pos_z_m != 0.0 || s.vel_z_m_s.unwrap_or(0.0) != 0.0) {
                let (k, v) = if s.pos_z_m != 0.0 {
                    ("pos_z_m", s.pos_z_m)
                } else {
                    ("vel_z_m_s", s.vel_z_m_s.unwrap_or(0.0))
                };
                return Err(FfError::invalid(
                    &sat_path(i, k),
                    v,
                    "0 when dims = 2 (co-planar)",
                ));
            }
            let alt = Vec3::new(p[0], p[1], p[2]).norm() - radius;
            if !(MIN_START_ALTITUDE_M..=MAX_START_ALTITUDE_M).contains(&alt) {
                return Err(FfError::invalid(
                    &sat_path(i, "pos_x_m"),
                    s.pos_x_m,
                    &format!(
                        "a position {MIN_START_ALTITUDE_M:.0} to {MAX_START_ALTITUDE_M:.0} m above the surface (this one is at {alt:.0} m)"
                    ),
                ));
            }
        }
        if let Some(r) = &self.random {
            if r.count < 1 {
                return Err(FfError::invalid("random.count", r.count, ">= 1"));
            }
            require_positive("random.radius_m", r.radius_m)?;
            require_non_negative("random.min_separation_m", r.min_separation_m)?;
            if r.min_separation_m >= r.radius_m {
                return Err(FfError::invalid(
                    "random.min_separation_m",
                    r.min_separation_m,
                    &format!("< random.radius_m ({} m)", r.radius_m),
                ));
            }
        }
        if let Some(f) = &self.failure {
            match names.iter().position(|n| *n == f.satellite) {
                None => {
                    return Err(FfError::invalid(
                        "failure.satellite",
                        &f.satellite,
                        &format!("the name of a listed chaser ({})", names.join(", ")),
                    ))
                }
                Some(k) if k == lead => {
                    return Err(FfError::invalid(
                        "failure.satellite",
                        &f.satellite,
                        "a chaser, not the lead",
                    ))
                }
                Some(_) => {}
            }
            require_non_negative("failure.t_s", f.t_s)?;
            if let Some(b) = f.ballistic_coeff_kg_m2 {
                self.require_drag_coeff("failure.ballistic_coeff_kg_m2", b)?;
            }
            require_finite(
                "failure.dv_hill_m_s",
                &[f.dv_hill_x_m_s, f.dv_hill_y_m_s, f.dv_hill_z_m_s],
            )?;
        }
        Ok(())
    }

    /// A ballistic coefficient other than `[dynamics]`'s: only with drag on, and positive.
    fn require_drag_coeff(&self, key: &str, b: f64) -> FfResult<()> {
        if !self.dynamics.drag {
            return Err(FfError::invalid(
                key,
                b,
                "left out unless dynamics.drag = true (without drag it has no effect)",
            ));
        }
        require_positive(key, b).map(|_| ())
    }
}
