//! The mission (`kind = "mission"`): the spacecraft tables and the phases, as the scenario
//! file has them. `build()` returns the one simulation the mission flies phase after
//! phase; the maneuvers between the formations are planned by the scenario layer's
//! sequencer (formflight.mission) from the states the simulation reaches.

use super::formation::{FormationTable, RunInputs};
use super::spacecraft::{take, SpacecraftConfig};
use crate::error::{FfError, FfResult};
use crate::sim::formation_sim::FormationSim;
use serde::Deserialize;

/// Orbits beyond the formation phases the random outages are laid out over (the
/// separation, its coast and the transfers take a few).
pub const MISSION_OUTAGE_MARGIN_ORBITS: f64 = 8.0;

/// One phase of `phases`, told apart by its `kind`.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum MissionPhaseTable {
    Separation {
        name: String,
        dv_each_m_s: f64,
        along_track_m_s: f64,
        /// Spring direction error toward the radial [deg] (the sequencer draws the impulses).
        #[serde(default)]
        radial_tilt_deg: f64,
        /// The deputy's body rates the springs leave, body frame [deg/s].
        #[serde(default)]
        tip_off_rate_deg_s: [f64; 3],
        coast_orbits: f64,
        transfer_orbits: f64,
        optimize: bool,
        max_overshoot_m: f64,
        midcourse_correction: bool,
        aim_point_correction: bool,
    },
    Formation {
        name: String,
        formation: FormationTable,
        orbits: u32,
        /// Orbits at the phase start left out of the tracking statistics (the
        /// sequencer turns them into the station-keeping phase's `settle_s`).
        settle_orbits: f64,
    },
    Reconfiguration {
        name: String,
        transfer_orbits: f64,
        max_overshoot_m: f64,
        optimize: bool,
        midcourse_correction: bool,
        /// Differential correction of the eq. 28 aim point by the predicted miss
        /// (the sequencer's planner; off: the paper's times-only optimization).
        aim_point_correction: bool,
    },
}

impl MissionPhaseTable {
    /// Orbits the phase lasts as the file gives them (a transfer's window for the
    /// maneuvers; a separation's coast and stop maneuver).
    fn orbits(&self) -> f64 {
        match self {
            MissionPhaseTable::Formation { orbits, .. } => *orbits as f64,
            MissionPhaseTable::Separation {
                coast_orbits,
                transfer_orbits,
                ..
            } => coast_orbits + transfer_orbits,
            MissionPhaseTable::Reconfiguration {
                transfer_orbits, ..
            } => *transfer_orbits,
        }
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(try_from = "serde_json::Value")]
pub struct MissionConfig {
    pub spacecraft: SpacecraftConfig,
    pub phases: Vec<MissionPhaseTable>,
}

impl TryFrom<serde_json::Value> for MissionConfig {
    type Error = String;
    fn try_from(v: serde_json::Value) -> Result<Self, String> {
        let (spacecraft, mut own) = SpacecraftConfig::split(v, &["phases"])?;
        Ok(MissionConfig {
            spacecraft,
            phases: take(&mut own, "phases")?,
        })
    }
}

impl MissionConfig {
    /// Orbits of the formation phases and of every transfer, in the file's order.
    pub fn total_orbits(&self) -> f64 {
        self.phases.iter().fold(0.0, |n, p| n + p.orbits())
    }

    /// The simulation the mission flies: both spacecraft at the chief's start (the
    /// separation parts them) or, when it begins in a formation, the deputy at
    /// `deputy.initial`; outages drawn over the formation phases and a margin.
    pub fn build(&self, inputs: &RunInputs) -> FfResult<FormationSim> {
        if self.phases.is_empty() {
            return Err(FfError::invalid("phases", "[]", "at least one phase"));
        }
        for (i, p) in self.phases.iter().enumerate() {
            if let MissionPhaseTable::Formation {
                orbits,
                settle_orbits,
                ..
            } = p
            {
                // Settling through the whole phase leaves it without statistics (a
                // one-orbit phase at the default), not an error.
                if !(settle_orbits.is_finite()
                    && *settle_orbits >= 0.0
                    && *settle_orbits <= *orbits as f64)
                {
                    return Err(FfError::invalid(
                        &format!("phases.{i}.settle_orbits"),
                        settle_orbits,
                        &format!(">= 0 and <= orbits ({orbits})"),
                    ));
                }
            }
        }
        let mut sc = self.spacecraft.clone();
        // A mission that begins with a separation starts joined (the scenario layer refuses
        // deputy.initial there); one that begins in a formation starts at deputy.initial, or
        // at the chief to be placed on the reference by its first phase.
        if matches!(
            self.phases.first(),
            Some(MissionPhaseTable::Separation { .. })
        ) {
            sc.deputy.initial = None;
        }
        let period = sc.chief.period_s();
        let formation_orbits: u32 = self
            .phases
            .iter()
            .map(|p| match p {
                MissionPhaseTable::Formation { orbits, .. } => *orbits,
                _ => 0,
            })
            .sum();
        let nav_horizon_s =
            formation_orbits as f64 * period + MISSION_OUTAGE_MARGIN_ORBITS * period;
        sc.build(
            inputs,
            nav_horizon_s,
            sc.world_duration_s(self.total_orbits()),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phases_are_told_apart_by_kind_and_unknown_keys_refused() {
        let p: Vec<MissionPhaseTable> = serde_json::from_str(
            r#"[{"kind": "separation", "name": "s", "dv_each_m_s": 0.08, "along_track_m_s": 0.026,
                 "coast_orbits": 1.0, "transfer_orbits": 1.0, "optimize": true, "max_overshoot_m": 10.0,
                 "midcourse_correction": true, "aim_point_correction": true},
                {"kind": "formation", "name": "f", "orbits": 50, "settle_orbits": 1.0, "formation":
                 {"kind": "ato", "separation_m": 1000.0, "phase_deg": 0.0, "reference": "auto"}},
                {"kind": "reconfiguration", "name": "r", "transfer_orbits": 1.5, "max_overshoot_m": 2.5,
                 "optimize": true, "midcourse_correction": true, "aim_point_correction": true}]"#,
        )
        .unwrap();
        let total: f64 = p.iter().map(|x| x.orbits()).sum();
        assert_eq!(total, 53.5);
        let e = serde_json::from_str::<MissionPhaseTable>(
            r#"{"kind": "coast", "name": "c", "orbits": 1}"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("unknown variant `coast`"), "{e}");
        let e = serde_json::from_str::<MissionPhaseTable>(
            r#"{"kind": "formation", "name": "f", "orbits": 5, "settle_orbits": 1.0, "orbit": 5, "formation":
                {"kind": "ato", "separation_m": 1000.0, "phase_deg": 0.0, "reference": "auto"}}"#,
        )
        .unwrap_err();
        assert!(e.to_string().contains("unknown field `orbit`"), "{e}");
    }
}
