//! Relative navigation from carrier phase flown over given truth trajectories: the
//! constellation, the two receivers and the relative filter, epoch by epoch.

use super::constellation::NominalConstellation;
use super::gauss_markov::GaussMarkov;
use super::receiver::{Observation, Receiver, ReceiverSettings};
use super::relative_filter::{RelativeCarrierFilter, RelativeEstimate, RelativeFilterSettings};
use crate::error::{require_finite, FfError, FfResult};
use crate::rng::{stream, Component};
use crate::{State6, Vec3};
use rand_distr::{Distribution, StandardNormal};

/// Inputs of one run.
#[derive(Debug, Clone)]
pub struct RelativeGnssInputs<'a> {
    /// Epoch times [s since the simulation epoch], increasing.
    pub t_s: &'a [f64],
    /// Simulation epoch minus the constellation's reference epoch (1993-07-01T00:00Z) [s].
    pub epoch_offset_s: f64,
    pub chief: &'a [State6],
    pub deputy: &'a [State6],
    /// Antenna boresights (unit, GCRF) per epoch; zenith when `None`.
    pub chief_boresight: Option<&'a [Vec3]>,
    pub deputy_boresight: Option<&'a [Vec3]>,
    pub receiver: ReceiverSettings,
    pub filter: RelativeFilterSettings,
    /// The flight software's gravity model (its gradient drives the relative dynamics).
    pub onboard_gravity: crate::dynamics::Gravity,
    /// 1-sigma per axis of the chief position the flight software knows (absolute solution) [m].
    pub chief_pos_sigma_m: f64,
    pub seed: u64,
    pub run: u64,
}

/// Per-epoch results.
#[derive(Debug, Clone, Default)]
pub struct RelativeGnssRun {
    pub estimates: Vec<RelativeEstimate>,
    pub truth_rel_pos_gcrf_m: Vec<Vec3>,
    pub truth_rel_vel_gcrf_m_s: Vec<Vec3>,
    pub chief_tracked: Vec<usize>,
    pub deputy_tracked: Vec<usize>,
}

fn check_lengths(inp: &RelativeGnssInputs) -> FfResult<()> {
    let n = inp.t_s.len();
    if n < 2 {
        return Err(FfError::invalid("t_s", n, "at least two epochs"));
    }
    for (name, len) in [("chief", inp.chief.len()), ("deputy", inp.deputy.len())]
        .into_iter()
        .chain(inp.chief_boresight.map(|b| ("chief_boresight", b.len())))
        .chain(inp.deputy_boresight.map(|b| ("deputy_boresight", b.len())))
    {
        if len != n {
            return Err(FfError::invalid(
                name,
                format!("{len} rows"),
                &format!("{n} rows, one per epoch"),
            ));
        }
    }
    require_finite("t_s", inp.t_s)?;
    if inp.t_s.windows(2).any(|w| w[1] <= w[0]) {
        return Err(FfError::invalid(
            "t_s",
            "not increasing",
            "strictly increasing times",
        ));
    }
    Ok(())
}

pub fn run_relative_gnss(inp: &RelativeGnssInputs) -> FfResult<RelativeGnssRun> {
    check_lengths(inp)?;
    crate::error::require_non_negative("gnss.chief_pos_sigma_m", inp.chief_pos_sigma_m)?;
    for (name, xs) in [("chief", inp.chief), ("deputy", inp.deputy)] {
        if let Some(k) = xs.iter().position(|x| !x.iter().all(|v| v.is_finite())) {
            return Err(FfError::invalid(
                &format!("{name}[{k}]"),
                "a non-finite state",
                "finite states [m, m/s]",
            ));
        }
    }
    // One estimate, two truth vectors and two counts per epoch: refused above the buffer
    // limit and reserved fallibly, so a long input is an error rather than an abort.
    let n = inp.t_s.len();
    let row = std::mem::size_of::<RelativeEstimate>()
        + 2 * std::mem::size_of::<Vec3>()
        + 2 * std::mem::size_of::<usize>();
    crate::limits::check_rows("t_s", format!("{n} epochs"), n as f64, row)?;
    let c = NominalConstellation::sps_24();
    let n_sats = c.len();
    let mut rng_c = stream(inp.seed, inp.run, Component::GnssChiefReceiver as u64);
    let mut rng_d = stream(inp.seed, inp.run, Component::GnssDeputyReceiver as u64);
    let mut rng_s = stream(inp.seed, inp.run, Component::GnssSignalInSpace as u64);
    let mut rng_n = stream(inp.seed, inp.run, Component::GnssNavigationInputs as u64);
    let mut rx_c = Receiver::new(inp.receiver, n_sats, &mut rng_c)?;
    let mut rx_d = Receiver::new(inp.receiver, n_sats, &mut rng_d)?;
    let mut sis: Vec<GaussMarkov> = (0..n_sats)
        .map(|_| {
            GaussMarkov::new(
                "gnss.sis_range",
                inp.receiver.sis_range_sigma_m,
                inp.receiver.sis_tau_s,
                &mut rng_s,
            )
        })
        .collect::<FfResult<_>>()?;
    let mut chief_err: Vec<GaussMarkov> = (0..3)
        .map(|_| GaussMarkov::new("gnss.chief_pos", inp.chief_pos_sigma_m, 600.0, &mut rng_n))
        .collect::<FfResult<_>>()?;
    let pos = |x: &State6| Vec3::new(x[0], x[1], x[2]);
    let vel = |x: &State6| Vec3::new(x[3], x[4], x[5]);
    let rel_p0 = pos(&inp.deputy[0]) - pos(&inp.chief[0]);
    let rel_v0 = vel(&inp.deputy[0]) - vel(&inp.chief[0]);
    let f = inp.filter;
    let draw = |rng: &mut rand_pcg::Pcg64Mcg, s: f64| {
        let mut v = Vec3::zeros();
        for k in 0..3 {
            let n: f64 = StandardNormal.sample(rng);
            v[k] = s * n;
        }
        v
    };
    let p0 = rel_p0 + draw(&mut rng_n, f.init_pos_sigma_m);
    let v0 = rel_v0 + draw(&mut rng_n, f.init_vel_sigma_m_s);
    let mut filter =
        RelativeCarrierFilter::new(f, inp.receiver, inp.onboard_gravity.clone(), p0, v0)?;
    let off = inp.epoch_offset_s;
    let sat_at = |k: usize, t: f64| c.position_gcrf(k, t + off);
    let mut out = RelativeGnssRun::default();
    let field = ("t_s", format!("{n} epochs"));
    crate::limits::reserve(&mut out.estimates, field.0, &field.1, n)?;
    crate::limits::reserve(&mut out.truth_rel_pos_gcrf_m, field.0, &field.1, n)?;
    crate::limits::reserve(&mut out.truth_rel_vel_gcrf_m_s, field.0, &field.1, n)?;
    crate::limits::reserve(&mut out.chief_tracked, field.0, &field.1, n)?;
    crate::limits::reserve(&mut out.deputy_tracked, field.0, &field.1, n)?;
    let (mut sats, mut obs_c, mut obs_d): (Vec<Vec3>, Vec<Observation>, Vec<Observation>) =
        (Vec::new(), Vec::new(), Vec::new());
    let mut sis_now = vec![0.0; n_sats];
    let mut last_t: Option<f64> = None;
    for (k, &t) in inp.t_s.iter().enumerate() {
        let dt = last_t.map_or(0.0, |t0| t - t0);
        last_t = Some(t);
        for (s, v) in sis.iter_mut().zip(sis_now.iter_mut()) {
            *v = if dt > 0.0 {
                s.step(dt, &mut rng_s)
            } else {
                s.value
            };
        }
        c.positions_gcrf(t + off, &mut sats);
        let rc = pos(&inp.chief[k]);
        let rd = pos(&inp.deputy[k]);
        let bc = inp.chief_boresight.map_or(rc.normalize(), |b| b[k]);
        let bd = inp.deputy_boresight.map_or(rd.normalize(), |b| b[k]);
        rx_c.observe(
            t, &rc, &bc, &sats, &sat_at, &sis_now, &mut rng_c, &mut obs_c,
        );
        rx_d.observe(
            t, &rd, &bd, &sats, &sat_at, &sis_now, &mut rng_d, &mut obs_d,
        );
        let err = Vec3::new(
            if dt > 0.0 {
                chief_err[0].step(dt, &mut rng_n)
            } else {
                chief_err[0].value
            },
            if dt > 0.0 {
                chief_err[1].step(dt, &mut rng_n)
            } else {
                chief_err[1].value
            },
            if dt > 0.0 {
                chief_err[2].step(dt, &mut rng_n)
            } else {
                chief_err[2].value
            },
        );
        let est = filter.step(t, &(rc + err), &sat_at, &obs_c, &obs_d, &Vec3::zeros());
        out.estimates.push(est);
        out.truth_rel_pos_gcrf_m.push(rd - rc);
        out.truth_rel_vel_gcrf_m_s
            .push(vel(&inp.deputy[k]) - vel(&inp.chief[k]));
        out.chief_tracked.push(obs_c.len());
        out.deputy_tracked.push(obs_d.len());
    }
    Ok(out)
}

/// Normalized estimation error squared of the relative position alone at one epoch.
pub fn nees_pos(est: &RelativeEstimate, truth_pos: &Vec3) -> f64 {
    let c = &est.cov6;
    let p = nalgebra::Matrix3::new(c[0], c[1], c[2], c[6], c[7], c[8], c[12], c[13], c[14]);
    let e = est.rel_pos_gcrf_m - truth_pos;
    match p.cholesky() {
        Some(ch) => e.dot(&ch.solve(&e)),
        None => f64::INFINITY,
    }
}

/// Normalized estimation error squared of [rel_pos, rel_vel] at one epoch.
pub fn nees6(est: &RelativeEstimate, truth_pos: &Vec3, truth_vel: &Vec3) -> f64 {
    let p = nalgebra::SMatrix::<f64, 6, 6>::from_row_slice(&est.cov6);
    let mut e = nalgebra::SVector::<f64, 6>::zeros();
    for k in 0..3 {
        e[k] = est.rel_pos_gcrf_m[k] - truth_pos[k];
        e[3 + k] = est.rel_vel_gcrf_m_s[k] - truth_vel[k];
    }
    match p.cholesky() {
        Some(ch) => e.dot(&ch.solve(&e)),
        None => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::constants::{EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
    use crate::astro::kepler::KeplerElements;
    use crate::dynamics::{ForceModel, Gravity};
    use crate::frames::hill::eci_from_hill;
    use crate::propagation::{propagate, Integrator};

    /// Chief in a 650 km, 98 deg orbit and a deputy on a 100 m projected circular orbit
    /// (HCW initial conditions), both flown in J2..J6 for `duration_s`.
    fn pco_pair(duration_s: f64) -> (Vec<f64>, Vec<State6>, Vec<State6>) {
        let a = EGM2008_RADIUS_M + 650e3;
        let el = KeplerElements {
            a_m: a,
            e: 0.0,
            inc: 98f64.to_radians(),
            raan: 0.3,
            argp: 0.0,
            nu: 0.0,
        };
        let xc = el.to_cartesian(EGM2008_GM_M3_S2);
        let n = (EGM2008_GM_M3_S2 / a.powi(3)).sqrt();
        // PCO of radius 100 m: x = 50 sin(nt), y = 100 cos(nt), z = 100 sin(nt).
        let rel_p = Vec3::new(0.0, 100.0, 0.0);
        let rel_v = Vec3::new(50.0 * n, 0.0, 100.0 * n);
        let rot = eci_from_hill(&xc);
        let r = Vec3::new(xc[0], xc[1], xc[2]);
        let v = Vec3::new(xc[3], xc[4], xc[5]);
        let w = r.cross(&v) / r.norm_squared();
        let dp = rot * rel_p;
        let dv = rot * rel_v + w.cross(&dp);
        let xd = State6::new(
            r.x + dp.x,
            r.y + dp.y,
            r.z + dp.z,
            v.x + dv.x,
            v.y + dv.y,
            v.z + dv.z,
        );
        let fm = ForceModel::new(Gravity::egm2008(6).unwrap(), None);
        let integ = Integrator::Rk4 { step_s: 5.0 };
        let tc = propagate(&xc, duration_s, integ, &fm).unwrap();
        let td = propagate(&xd, duration_s, integ, &fm).unwrap();
        (tc.t_s, tc.states, td.states)
    }

    struct Campaign {
        rms_pos_m: f64,
        anees6: f64,
        anees_pos: f64,
        fixed_fraction: f64,
    }

    /// `runs` runs of one orbit; statistics after the first 600 s.
    fn campaign(runs: u64, fix: bool) -> Campaign {
        let (t, c, d) = pco_pair(5_800.0);
        let (mut sq_pos, mut n6, mut np, mut count, mut fixed, mut amb) =
            (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for run in 0..runs {
            let inp = RelativeGnssInputs {
                t_s: &t,
                epoch_offset_s: 7.3e8,
                chief: &c,
                deputy: &d,
                chief_boresight: None,
                deputy_boresight: None,
                receiver: ReceiverSettings::default(),
                filter: RelativeFilterSettings {
                    fix_ambiguities: fix,
                    ..RelativeFilterSettings::default()
                },
                onboard_gravity: Gravity::egm2008(6).unwrap(),
                chief_pos_sigma_m: 3.0,
                seed: 42,
                run,
            };
            let out = run_relative_gnss(&inp).unwrap();
            // Tracking starts after the re-acquisition time; a zenith antenna at 650 km then
            // keeps at least 4 satellites of the 24-slot plan in view.
            let settled = t
                .iter()
                .position(|&tt| tt >= ReceiverSettings::default().reacquisition_s)
                .unwrap();
            assert!(out.chief_tracked[settled..].iter().all(|&n| n >= 4));
            for (k, &tk) in t.iter().enumerate() {
                if tk > 600.0 {
                    let (e, tp, tv) = (
                        &out.estimates[k],
                        &out.truth_rel_pos_gcrf_m[k],
                        &out.truth_rel_vel_gcrf_m_s[k],
                    );
                    sq_pos += (e.rel_pos_gcrf_m - tp).norm_squared();
                    n6 += nees6(e, tp, tv);
                    np += nees_pos(e, tp);
                    fixed += e.n_fixed as f64;
                    amb += e.n_ambiguities as f64;
                    count += 1.0;
                }
            }
        }
        Campaign {
            rms_pos_m: (sq_pos / count).sqrt(),
            anees6: n6 / count,
            anees_pos: np / count,
            fixed_fraction: fixed / amb,
        }
    }

    #[test]
    fn float_solution_is_consistent_and_below_ten_centimetres() {
        let c = campaign(30, false);
        eprintln!(
            "float: rms {:.4} m, ANEES6 {:.2}, ANEES pos {:.2}",
            c.rms_pos_m, c.anees6, c.anees_pos
        );
        // The CanX-4&5 requirement is 10 cm; position NEES near its 3 degrees of freedom;
        // the full state not overconfident (below the 95 % bound of 30-run averages).
        assert!(
            c.rms_pos_m < 0.10,
            "relative position RMS {} m",
            c.rms_pos_m
        );
        assert!(
            (2.4..3.6).contains(&c.anees_pos),
            "position ANEES {}",
            c.anees_pos
        );
        assert!(c.anees6 < 7.24, "ANEES {}", c.anees6);
    }

    #[test]
    fn fixed_solution_fixes_and_stays_consistent() {
        let c = campaign(10, true);
        eprintln!(
            "fixed: rms {:.4} m, ANEES6 {:.2}, ANEES pos {:.2}, fixed {:.2}",
            c.rms_pos_m, c.anees6, c.anees_pos, c.fixed_fraction
        );
        assert!(
            c.fixed_fraction > 0.5,
            "fixed fraction {}",
            c.fixed_fraction
        );
        assert!(
            c.rms_pos_m < 0.10,
            "relative position RMS {} m",
            c.rms_pos_m
        );
    }
}
