//! A run as a sequence of phases (separation, coasts, formations, maneuvers), flown by
//! one [`FormationSim`] so the state, the propellant and the records carry over.

use super::formation_config::{FormationSegment, PlannedBurn, SegmentSummary};
use super::formation_sim::FormationSim;
use crate::error::FfResult;
use crate::Vec3;
use rayon::prelude::*;

#[derive(Debug, Clone)]
pub enum Phase {
    /// Instantaneous velocity changes of both spacecraft in the chief's Hill frame [m/s].
    Separation {
        dv_chief_hill: Vec3,
        dv_deputy_hill: Vec3,
        /// The deputy's body rates the springs leave, body frame [rad/s] (rigid body only).
        tip_off_rate_body_rad_s: Vec3,
    },
    /// Free drift [s].
    Coast { duration_s: f64 },
    /// Station keeping; tracking statistics start `settle_s` after the phase start.
    StationKeeping {
        segment: FormationSegment,
        settle_s: f64,
    },
    /// Planned burns, then coast to the end of `duration_s`.
    Maneuver {
        burns: Vec<PlannedBurn>,
        duration_s: f64,
    },
}

/// Fly every phase in order. On an error the summaries so far and the error are
/// returned together, and the records stay in `sim`.
pub fn run_phases(
    sim: &mut FormationSim,
    phases: &[Phase],
) -> (Vec<SegmentSummary>, Option<crate::FfError>) {
    run_phases_indexed(sim, phases, 0)
}

/// [`run_phases`] with the recorded phase index of the first phase set to `first_index`
/// (a sequencer that flies one phase at a time).
pub fn run_phases_indexed(
    sim: &mut FormationSim,
    phases: &[Phase],
    first_index: usize,
) -> (Vec<SegmentSummary>, Option<crate::FfError>) {
    let mut out = Vec::with_capacity(phases.len());
    for (k, p) in phases.iter().enumerate() {
        sim.set_phase_index(first_index + k);
        let r = match p {
            Phase::Separation {
                dv_chief_hill,
                dv_deputy_hill,
                tip_off_rate_body_rad_s,
            } => {
                let t = sim.t_s();
                sim.apply_impulses_hill(dv_chief_hill, dv_deputy_hill);
                sim.apply_tip_off(tip_off_rate_body_rad_s)
                    .map(|()| SegmentSummary {
                        start_s: t,
                        end_s: t,
                        ..Default::default()
                    })
            }
            Phase::Coast { duration_s } => sim.coast(*duration_s),
            Phase::StationKeeping { segment, settle_s } => {
                sim.run_station_keeping(segment, *settle_s)
            }
            Phase::Maneuver { burns, duration_s } => sim.run_maneuver(burns, *duration_s),
        };
        match r {
            Ok(s) => out.push(s),
            Err(e) => return (out, Some(e)),
        }
    }
    (out, None)
}

/// A copy of `cfg` for flights whose history nobody reads (planning candidates): one
/// record period spans the whole `duration_s`, so only the first row is kept. The
/// dynamics and the GNC do not depend on the record period.
pub fn unrecorded_config(
    cfg: &super::formation_config::FormationConfig,
    duration_s: f64,
) -> super::formation_config::FormationConfig {
    let mut c = cfg.clone();
    let g = cfg.gnc_period_s;
    if g > 0.0 && duration_s.is_finite() && duration_s > 0.0 {
        c.record_period_s = ((duration_s / g).ceil() + 1.0) * g;
    }
    c
}

/// Final relative states (chief Hill frame) of many candidate maneuvers flown from the
/// same initial states, in parallel. `make_sim` builds a fresh simulation per candidate;
/// it starts with the thrust axis `axis0_eci` (that of the simulation planned for, so a
/// burn waits for its slew as it will in flight), or, without one, already turned onto
/// the candidate's first burn.
pub fn evaluate_maneuvers<F>(
    make_sim: F,
    candidates: &[Vec<PlannedBurn>],
    duration_s: f64,
    axis0_eci: Option<crate::Vec3>,
) -> Vec<FfResult<(crate::State6, f64)>>
where
    F: Fn() -> FfResult<FormationSim> + Sync,
{
    candidates
        .par_iter()
        .map(|burns| {
            let mut sim = make_sim()?;
            match (axis0_eci, burns.first()) {
                (Some(a), _) => sim.set_axis_eci(&a)?,
                (None, Some(b)) => sim.point_axis_hill(&b.direction_hill),
                (None, None) => {}
            }
            let s = sim.run_maneuver(burns, duration_s)?;
            Ok((sim.rel_hill(), s.dv_m_s))
        })
        .collect()
}
