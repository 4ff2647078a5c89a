//! The records of a formation simulation: one row struct per table, whose fields and
//! column names come from one list, so a column can be neither misplaced nor misnamed.
//!
//! Column names carry frame and unit: a `state` field `chief_eci` gives
//! `chief_pos_eci_{x,y,z}_m` and `chief_vel_eci_{x,y,z}_m_s`; a `vec3` field `axis_eci`
//! with unit `"_m"` gives `axis_eci_{x,y,z}_m`; a `scalar` or `flag` (1 or 0) field its
//! own name.

use super::recorder::Recorder;
use crate::{State6, Vec3};

/// Defines a record row: the struct, its column names in order, and its values in the same
/// order. Each field is `name: kind [args]` with kind `scalar`, `flag`, `vec3 [unit]` or
/// `state [body, frame]`.
macro_rules! record_row {
    (
        $(#[$meta:meta])*
        pub struct $row:ident {
            $( $(#[doc = $doc:literal])* $field:ident : $kind:ident [$($arg:literal),*] ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $row {
            $( $(#[doc = $doc])* pub $field: record_row!(@ty $kind), )*
        }

        impl $row {
            /// Number of columns.
            pub const WIDTH: usize = 0 $( + record_row!(@width $kind) )*;

            /// Column names, in the order of [`Self::values`].
            pub fn columns() -> Vec<&'static str> {
                let mut names = Vec::with_capacity(Self::WIDTH);
                $( names.extend_from_slice(&record_row!(@names $kind $field [$($arg),*])); )*
                names
            }

            /// The row's values, in the order of [`Self::columns`].
            pub fn values(&self) -> [f64; Self::WIDTH] {
                let mut out = [0.0; Self::WIDTH];
                let mut k = 0;
                $( record_row!(@put $kind self.$field, out, k); )*
                debug_assert_eq!(k, Self::WIDTH);
                out
            }

            /// An empty recorder with this row's columns.
            pub fn recorder() -> Recorder {
                Recorder::new(&Self::columns())
            }

            /// Append this row to a recorder made by [`Self::recorder`].
            pub fn push_to(&self, rec: &mut Recorder) {
                rec.push(&self.values());
            }
        }
    };
    (@ty scalar) => { f64 };
    (@ty flag) => { bool };
    (@ty vec3) => { Vec3 };
    (@ty state) => { State6 };
    (@width scalar) => { 1 };
    (@width flag) => { 1 };
    (@width vec3) => { 3 };
    (@width state) => { 6 };
    (@names scalar $field:ident []) => { [stringify!($field)] };
    (@names flag $field:ident []) => { [stringify!($field)] };
    (@names vec3 $field:ident [$unit:literal]) => {
        [
            concat!(stringify!($field), "_x", $unit),
            concat!(stringify!($field), "_y", $unit),
            concat!(stringify!($field), "_z", $unit),
        ]
    };
    (@names state $field:ident [$body:literal, $frame:literal]) => {
        [
            concat!($body, "_pos_", $frame, "_x_m"),
            concat!($body, "_pos_", $frame, "_y_m"),
            concat!($body, "_pos_", $frame, "_z_m"),
            concat!($body, "_vel_", $frame, "_x_m_s"),
            concat!($body, "_vel_", $frame, "_y_m_s"),
            concat!($body, "_vel_", $frame, "_z_m_s"),
        ]
    };
    (@put scalar $v:expr, $out:ident, $k:ident) => {
        $out[$k] = $v;
        $k += 1;
    };
    (@put flag $v:expr, $out:ident, $k:ident) => {
        $out[$k] = if $v { 1.0 } else { 0.0 };
        $k += 1;
    };
    (@put vec3 $v:expr, $out:ident, $k:ident) => {
        for c in 0..3 {
            $out[$k + c] = $v[c];
        }
        $k += 3;
    };
    (@put state $v:expr, $out:ident, $k:ident) => {
        for c in 0..6 {
            $out[$k + c] = $v[c];
        }
        $k += 6;
    };
}

record_row! {
    /// One row of the time history, per record tick (SI units; `hill` is the true chief's
    /// frame for truth and reference, the estimated chief's for estimates).
    pub struct HistoryRow {
        t_s: scalar [],
        /// Index of the mission phase flown.
        phase_index: scalar [],
        chief_eci: state ["chief", "eci"],
        deputy_eci: state ["deputy", "eci"],
        /// Truth relative state.
        rel_hill: state ["rel", "hill"],
        /// Reference state the flight software tracks.
        ref_hill: state ["ref", "hill"],
        /// Relative state handed to the controller.
        est_rel_hill: state ["est_rel", "hill"],
        /// Commanded acceleration [m/s^2].
        u_cmd_hill: vec3 ["_m_s2"],
        /// Thrust axis as pointed (unit vector).
        axis_eci: vec3 [""],
        /// Attitude target (unit vector).
        target_eci: vec3 [""],
        /// Distance of the truth relative position from the truth reference [m].
        tracking_error_m: scalar [],
        /// Velocity change delivered so far [m/s].
        dv_m_s: scalar [],
        mass_kg: scalar [],
        thrusting: flag [],
        gps_available: flag [],
        nees: scalar [],
        est_rel_pos_sigma_m: scalar [],
        est_err_rel_pos_eci: vec3 ["_m"],
        est_err_rel_vel_eci: vec3 ["_m_s"],
        residual_rel_pos_eci: vec3 ["_m"],
        est_sigma_rel_pos_eci: vec3 ["_m"],
        est_sigma_rel_vel_eci: vec3 ["_m_s"],
        est_chief_eci: state ["est_chief", "eci"],
        est_deputy_eci: state ["est_deputy", "eci"],
    }
}

record_row! {
    /// One row of the firing log, per firing.
    pub struct FiringRow {
        t_start_s: scalar [],
        on_time_s: scalar [],
        phase_index: scalar [],
        /// Thrust direction as flown, errors included (unit vector).
        dir_eci: vec3 [""],
        /// Command the firing answers [m/s^2].
        cmd_hill: vec3 ["_m_s2"],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression pin: the history columns as they were listed by hand before the row
    /// struct existed (files written since then keep these names and this order).
    #[test]
    fn regression_pin_column_names_and_order() {
        const HISTORY: [&str; 75] = [
            "t_s",
            "phase_index",
            "chief_pos_eci_x_m",
            "chief_pos_eci_y_m",
            "chief_pos_eci_z_m",
            "chief_vel_eci_x_m_s",
            "chief_vel_eci_y_m_s",
            "chief_vel_eci_z_m_s",
            "deputy_pos_eci_x_m",
            "deputy_pos_eci_y_m",
            "deputy_pos_eci_z_m",
            "deputy_vel_eci_x_m_s",
            "deputy_vel_eci_y_m_s",
            "deputy_vel_eci_z_m_s",
            "rel_pos_hill_x_m",
            "rel_pos_hill_y_m",
            "rel_pos_hill_z_m",
            "rel_vel_hill_x_m_s",
            "rel_vel_hill_y_m_s",
            "rel_vel_hill_z_m_s",
            "ref_pos_hill_x_m",
            "ref_pos_hill_y_m",
            "ref_pos_hill_z_m",
            "ref_vel_hill_x_m_s",
            "ref_vel_hill_y_m_s",
            "ref_vel_hill_z_m_s",
            "est_rel_pos_hill_x_m",
            "est_rel_pos_hill_y_m",
            "est_rel_pos_hill_z_m",
            "est_rel_vel_hill_x_m_s",
            "est_rel_vel_hill_y_m_s",
            "est_rel_vel_hill_z_m_s",
            "u_cmd_hill_x_m_s2",
            "u_cmd_hill_y_m_s2",
            "u_cmd_hill_z_m_s2",
            "axis_eci_x",
            "axis_eci_y",
            "axis_eci_z",
            "target_eci_x",
            "target_eci_y",
            "target_eci_z",
            "tracking_error_m",
            "dv_m_s",
            "mass_kg",
            "thrusting",
            "gps_available",
            "nees",
            "est_rel_pos_sigma_m",
            "est_err_rel_pos_eci_x_m",
            "est_err_rel_pos_eci_y_m",
            "est_err_rel_pos_eci_z_m",
            "est_err_rel_vel_eci_x_m_s",
            "est_err_rel_vel_eci_y_m_s",
            "est_err_rel_vel_eci_z_m_s",
            "residual_rel_pos_eci_x_m",
            "residual_rel_pos_eci_y_m",
            "residual_rel_pos_eci_z_m",
            "est_sigma_rel_pos_eci_x_m",
            "est_sigma_rel_pos_eci_y_m",
            "est_sigma_rel_pos_eci_z_m",
            "est_sigma_rel_vel_eci_x_m_s",
            "est_sigma_rel_vel_eci_y_m_s",
            "est_sigma_rel_vel_eci_z_m_s",
            "est_chief_pos_eci_x_m",
            "est_chief_pos_eci_y_m",
            "est_chief_pos_eci_z_m",
            "est_chief_vel_eci_x_m_s",
            "est_chief_vel_eci_y_m_s",
            "est_chief_vel_eci_z_m_s",
            "est_deputy_pos_eci_x_m",
            "est_deputy_pos_eci_y_m",
            "est_deputy_pos_eci_z_m",
            "est_deputy_vel_eci_x_m_s",
            "est_deputy_vel_eci_y_m_s",
            "est_deputy_vel_eci_z_m_s",
        ];
        assert_eq!(HistoryRow::WIDTH, HISTORY.len());
        assert_eq!(HistoryRow::columns(), HISTORY);
        assert_eq!(
            FiringRow::columns(),
            [
                "t_start_s",
                "on_time_s",
                "phase_index",
                "dir_eci_x",
                "dir_eci_y",
                "dir_eci_z",
                "cmd_hill_x_m_s2",
                "cmd_hill_y_m_s2",
                "cmd_hill_z_m_s2"
            ]
        );
    }

    /// A value lands in the column named for it.
    #[test]
    fn values_land_under_their_names() {
        let row = FiringRow {
            t_start_s: 10.0,
            on_time_s: 0.5,
            phase_index: 2.0,
            dir_eci: Vec3::new(1.0, 2.0, 3.0),
            cmd_hill: Vec3::new(4.0, 5.0, 6.0),
        };
        let mut rec = FiringRow::recorder();
        row.push_to(&mut rec);
        assert_eq!(rec.column("dir_eci_y"), Some(&[2.0][..]));
        assert_eq!(rec.column("cmd_hill_z_m_s2"), Some(&[6.0][..]));
        assert_eq!(rec.column("on_time_s"), Some(&[0.5][..]));
    }
}
