//! The thrust of a firing as it leaves the deputy: the nozzle set's force, its torque about
//! the centre of mass and its impulse-bit error (actuators/thruster_set.rs), then the
//! per-firing magnitude and direction errors of actuators/thruster.rs; and what the flight
//! software expects of it.

use super::formation_sim::FormationSim;
use crate::actuators::thruster::perpendicular_basis;
use crate::{Mat3, Vec3};

/// A firing's thrust, drawn when it starts.
#[derive(Debug, Clone, Copy)]
pub(super) struct DrawnThrust {
    /// Delivered thrust over the nominal [-] and its direction (ECI unit vector).
    pub magnitude_factor: f64,
    pub direction_eci: Vec3,
    /// The direction and fraction of the nominal thrust the flight software expects.
    pub known_dir_eci: Vec3,
    pub known_dir_body: Vec3,
    pub known_factor: f64,
    /// The on-time that delivers the commanded impulse at the expected thrust [s].
    pub on_time_s: f64,
    /// Torque about the centre of mass, body frame [N m].
    pub torque_body_n_m: Vec3,
}

/// Body axes (columns) of a kinematic attitude that knows only its thrust axis.
fn axis_frame(axis_eci: &Vec3) -> Mat3 {
    let (e1, e2) = perpendicular_basis(axis_eci);
    Mat3::from_columns(&[*axis_eci, e1, e2])
}

impl FormationSim {
    /// The thrust of a firing commanded for `on_time_s` [s] along the current axis.
    pub(super) fn draw_thrust(&mut self, on_time_s: f64) -> DrawnThrust {
        let axis = self.slew.axis_eci;
        let known_axis = self.known_axis_eci();
        let Some(set) = &self.nozzles else {
            let f = self.thruster.draw_firing(&axis, &mut self.thrust_rng);
            return DrawnThrust {
                magnitude_factor: f.magnitude_factor,
                direction_eci: f.direction_eci,
                known_dir_eci: known_axis,
                known_dir_body: Vec3::x(),
                known_factor: 1.0,
                on_time_s,
                torque_body_n_m: Vec3::zeros(),
            };
        };
        let thrust_n = self.cfg().thruster.thrust_n;
        let (truth_frame, known_frame) = match &self.body {
            Some(b) => (
                b.q_eci_from_body.to_rotation_matrix().into_inner(),
                b.estimated_q_eci_from_body()
                    .to_rotation_matrix()
                    .into_inner(),
            ),
            None => (axis_frame(&axis), axis_frame(&known_axis)),
        };
        let known = set.known_force_body();
        let k = known.norm();
        // The flight software fires longer by what it knows off-pulsing and calibration cost.
        let stretched = on_time_s / k;
        let sf = set.fire(thrust_n, stretched, &mut self.impulse_rng);
        let f = self.thruster.draw_firing(
            &(truth_frame * sf.force_body).normalize(),
            &mut self.thrust_rng,
        );
        let scale = f.magnitude_factor * (1.0 + sf.impulse_bit_frac);
        DrawnThrust {
            magnitude_factor: (scale * sf.force_body.norm()).max(0.0),
            direction_eci: f.direction_eci,
            known_dir_eci: (known_frame * known).normalize(),
            known_dir_body: known / k,
            known_factor: k,
            on_time_s: stretched,
            torque_body_n_m: sf.torque_body_m * (thrust_n * scale),
        }
    }
}
