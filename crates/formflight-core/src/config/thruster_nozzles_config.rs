//! The `[thruster.nozzles]` table: which nozzles make the thrust and how they err
//! (actuators/thruster_set.rs). `layout = "ideal"`, the default, is one nozzle on the
//! thrust axis with no bias, misalignment, impulse-bit error or torque.

use super::spacecraft::Thruster;
use crate::actuators::thruster_set::{NozzleLayout, ThrusterSetSettings};
use crate::Vec3;
use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NozzleLayoutKey {
    #[default]
    Ideal,
    Single,
    Cruciform,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nozzles {
    pub layout: NozzleLayoutKey,
    pub arm_m: f64,
    pub face_offset_m: f64,
    pub com_offset_body_m: [f64; 3],
    pub bias_sigma_frac: f64,
    pub misalignment_sigma_deg: f64,
    pub impulse_bit_sigma_n_s: f64,
    pub off_pulsing: bool,
    pub calibration_residual_frac: f64,
}

impl Default for Nozzles {
    /// CanX-4&5's 20 cm cube: nozzles 7 cm from the centre of the thrust face (assumed).
    fn default() -> Self {
        Nozzles {
            layout: NozzleLayoutKey::Ideal,
            arm_m: 0.07,
            face_offset_m: 0.1,
            com_offset_body_m: [0.0; 3],
            bias_sigma_frac: 0.0,
            misalignment_sigma_deg: 0.0,
            impulse_bit_sigma_n_s: 0.0,
            off_pulsing: true,
            calibration_residual_frac: 1.0,
        }
    }
}

impl Thruster {
    /// The nozzle model's settings (None: the ideal nozzle).
    pub fn nozzle_settings(&self) -> Option<ThrusterSetSettings> {
        let n = &self.nozzles;
        let layout = match n.layout {
            NozzleLayoutKey::Ideal => return None,
            NozzleLayoutKey::Single => NozzleLayout::Single,
            NozzleLayoutKey::Cruciform => NozzleLayout::Cruciform,
        };
        let c = n.com_offset_body_m;
        Some(ThrusterSetSettings {
            layout,
            nozzle_arm_m: n.arm_m,
            face_offset_m: n.face_offset_m,
            com_offset_body_m: Vec3::new(c[0], c[1], c[2]),
            bias_sigma_frac: n.bias_sigma_frac,
            misalignment_sigma_rad: n.misalignment_sigma_deg.to_radians(),
            impulse_bit_sigma_n_s: n.impulse_bit_sigma_n_s,
            off_pulsing: n.off_pulsing,
            calibration_residual_frac: n.calibration_residual_frac,
        })
    }
}
