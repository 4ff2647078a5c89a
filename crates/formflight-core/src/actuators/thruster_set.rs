//! The nozzles behind the thrust: one on the thrust axis, or CNAPS's four in a cruciform on
//! one face (Eyer 2010, section 2), each with a magnitude bias and a misalignment drawn
//! once per run, an impulse-bit error per pulse, and the torque about the centre of mass
//! that the wheels absorb. With four nozzles the flight software off-pulses them (shortens
//! some nozzles' pulses) so that, as far as its calibration knows, the thrust passes
//! through the centre of mass.
//!
//! Body frame as in attitude_dynamics.rs: the thrust along +x, the nozzles on the -x face.

use crate::error::{require_non_negative, FfError, FfResult};
use crate::Vec3;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NozzleLayout {
    /// One nozzle on the thrust axis.
    Single,
    /// Four nozzles at +-arm along body y and z, each a quarter of the thrust.
    Cruciform,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterSetSettings {
    pub layout: NozzleLayout,
    /// Distance of each cruciform nozzle from the face centre [m].
    pub nozzle_arm_m: f64,
    /// Distance of the thrust face from the body centre, along -x [m].
    pub face_offset_m: f64,
    /// Centre of mass from the body centre, body frame [m].
    pub com_offset_body_m: Vec3,
    /// 1-sigma magnitude bias of each nozzle, drawn per run [-].
    pub bias_sigma_frac: f64,
    /// 1-sigma misalignment of each nozzle per transverse axis, drawn per run [rad].
    pub misalignment_sigma_rad: f64,
    /// 1-sigma impulse error of each nozzle's pulse, independent of its length [N s].
    pub impulse_bit_sigma_n_s: f64,
    /// Trim the transverse torque by off-pulsing (cruciform only).
    pub off_pulsing: bool,
    /// Fraction of each nozzle's bias and misalignment its calibration leaves unknown
    /// (1: uncalibrated, the flight software assumes nominal nozzles) [-].
    pub calibration_residual_frac: f64,
}

impl ThrusterSetSettings {
    pub fn validate(&self) -> FfResult<()> {
        require_non_negative("thruster.nozzles.arm_m", self.nozzle_arm_m)?;
        require_non_negative("thruster.nozzles.face_offset_m", self.face_offset_m)?;
        require_non_negative("thruster.nozzles.bias_sigma_frac", self.bias_sigma_frac)?;
        // The key is in degrees.
        require_non_negative(
            "thruster.nozzles.misalignment_sigma_deg",
            self.misalignment_sigma_rad.to_degrees(),
        )?;
        require_non_negative(
            "thruster.nozzles.impulse_bit_sigma_n_s",
            self.impulse_bit_sigma_n_s,
        )?;
        if !(0.0..=1.0).contains(&self.calibration_residual_frac) {
            return Err(FfError::invalid(
                "thruster.nozzles.calibration_residual_frac",
                self.calibration_residual_frac,
                "between 0 and 1",
            ));
        }
        if self.layout == NozzleLayout::Cruciform {
            if self.nozzle_arm_m <= 0.0 {
                return Err(FfError::invalid(
                    "thruster.nozzles.arm_m",
                    self.nozzle_arm_m,
                    "> 0 for the cruciform",
                ));
            }
            // Off-pulsing can put the thrust through the centre of mass only when the
            // centre of mass lies inside the nozzles' cross.
            let c = &self.com_offset_body_m;
            if c.y.abs() + c.z.abs() >= self.nozzle_arm_m {
                return Err(FfError::invalid(
                    "thruster.nozzles.com_offset_body_m",
                    format!("[{}, {}, {}]", c.x, c.y, c.z),
                    "|y| + |z| below thruster.nozzles.arm_m (the centre of mass inside the nozzles' cross)",
                ));
            }
        }
        Ok(())
    }
}

/// One nozzle: where it sits, its thrust direction and relative magnitude.
#[derive(Debug, Clone, Copy)]
struct Nozzle {
    pos_body_m: Vec3,
    dir_body: Vec3,
    /// Share of the total thrust (1/N nominal, times 1 + bias).
    share: f64,
}

/// What one firing of the set delivers, per unit of the total nominal thrust.
#[derive(Debug, Clone, Copy)]
pub struct SetFiring {
    /// Net force over the nominal thrust, body frame (x ~ the delivered fraction) [-].
    pub force_body: Vec3,
    /// The force the flight software expects, body frame [-].
    pub known_force_body: Vec3,
    /// Torque about the centre of mass per newton of nominal thrust, body frame [m].
    pub torque_body_m: Vec3,
    /// Relative impulse error of this pulse from the nozzles' impulse bits, at the
    /// firing's length, before the flight software's stretch [-].
    pub impulse_bit_frac: f64,
}

/// The set during a run: its nozzles as they are and as the flight software knows them,
/// and the off-pulsing duties that follow.
#[derive(Debug, Clone)]
pub struct ThrusterSet {
    pub settings: ThrusterSetSettings,
    truth: Vec<Nozzle>,
    known: Vec<Nozzle>,
    duty: Vec<f64>,
    /// Net force and torque of the nozzles as they are, and the force the flight
    /// software expects: fixed for the run (duties, nozzles and centre of mass are).
    force_body: Vec3,
    torque_body_m: Vec3,
    known_force_body: Vec3,
}

fn nozzle_positions(s: &ThrusterSetSettings) -> Vec<Vec3> {
    let x = -s.face_offset_m;
    match s.layout {
        NozzleLayout::Single => vec![Vec3::new(x, 0.0, 0.0)],
        NozzleLayout::Cruciform => {
            let a = s.nozzle_arm_m;
            vec![
                Vec3::new(x, a, 0.0),
                Vec3::new(x, -a, 0.0),
                Vec3::new(x, 0.0, a),
                Vec3::new(x, 0.0, -a),
            ]
        }
    }
}

impl ThrusterSet {
    /// The nozzles of `settings` with their biases and misalignments drawn from `rng`.
    pub fn new<R: Rng>(settings: ThrusterSetSettings, rng: &mut R) -> FfResult<Self> {
        settings.validate()?;
        let pos = nozzle_positions(&settings);
        let n = pos.len() as f64;
        let res = settings.calibration_residual_frac;
        let (mut truth, mut known) = (Vec::new(), Vec::new());
        for p in pos {
            let zb: f64 = StandardNormal.sample(rng);
            let zy: f64 = StandardNormal.sample(rng);
            let zz: f64 = StandardNormal.sample(rng);
            let (b, ty, tz) = (
                settings.bias_sigma_frac * zb,
                settings.misalignment_sigma_rad * zy,
                settings.misalignment_sigma_rad * zz,
            );
            // A small tilt of the nozzle toward body y and z.
            let dir = |f: f64| Vec3::new(1.0, (f * ty).tan(), (f * tz).tan()).normalize();
            truth.push(Nozzle {
                pos_body_m: p,
                dir_body: dir(1.0),
                share: (1.0 + b).max(0.0) / n,
            });
            // What the calibration leaves unknown is assumed nominal.
            known.push(Nozzle {
                pos_body_m: p,
                dir_body: dir(1.0 - res),
                share: (1.0 + (1.0 - res) * b).max(0.0) / n,
            });
        }
        let duty = if settings.layout == NozzleLayout::Cruciform && settings.off_pulsing {
            trim_duties(&known, &settings.com_offset_body_m)
        } else {
            vec![1.0; truth.len()]
        };
        let mut set = ThrusterSet {
            settings,
            truth,
            known,
            duty,
            force_body: Vec3::zeros(),
            torque_body_m: Vec3::zeros(),
            known_force_body: Vec3::zeros(),
        };
        (set.force_body, set.torque_body_m) = set.net(&set.truth);
        set.known_force_body = set.net(&set.known).0;
        Ok(set)
    }

    /// Each nozzle's duty (fraction of the pulse it fires).
    pub fn duties(&self) -> &[f64] {
        &self.duty
    }

    fn net(&self, nozzles: &[Nozzle]) -> (Vec3, Vec3) {
        let c = self.settings.com_offset_body_m;
        let (mut f, mut t) = (Vec3::zeros(), Vec3::zeros());
        for (nz, w) in nozzles.iter().zip(&self.duty) {
            let fi = nz.dir_body * (nz.share * w);
            f += fi;
            t += (nz.pos_body_m - c).cross(&fi);
        }
        (f, t)
    }

    /// The net force the flight software expects, over the nominal thrust, body frame.
    pub fn known_force_body(&self) -> Vec3 {
        self.known_force_body
    }

    /// One firing of `on_time_s` at `thrust_n` total nominal thrust; the impulse-bit
    /// errors drawn from `rng` (only when they are on, so other streams are unchanged).
    pub fn fire<R: Rng>(&self, thrust_n: f64, on_time_s: f64, rng: &mut R) -> SetFiring {
        let (force, torque, known) = (self.force_body, self.torque_body_m, self.known_force_body);
        let mut bit = 0.0;
        let sigma = self.settings.impulse_bit_sigma_n_s;
        if sigma > 0.0 && on_time_s > 0.0 {
            let mut d_impulse = 0.0;
            for w in &self.duty {
                if *w > 0.0 {
                    let z: f64 = StandardNormal.sample(rng);
                    d_impulse += sigma * z;
                }
            }
            bit = d_impulse / (thrust_n * force.norm().max(1e-12) * on_time_s);
        }
        SetFiring {
            force_body: force,
            known_force_body: known,
            torque_body_m: torque,
            impulse_bit_frac: bit,
        }
    }
}

/// Duties in [0, 1] that maximize the thrust along +x with no torque about body y and z
/// from the nozzles as `nozzles` describes them (an LP of four unknowns and two equality
/// rows: its optimum is a vertex, found by trying every pair of free duties with the others
/// at a bound). All ones when nothing better balances.
fn trim_duties(nozzles: &[Nozzle], com: &Vec3) -> Vec<f64> {
    let n = nozzles.len();
    let gain: Vec<f64> = nozzles.iter().map(|z| z.dir_body.x * z.share).collect();
    let rows: Vec<[f64; 2]> = nozzles
        .iter()
        .map(|z| {
            let t = (z.pos_body_m - com).cross(&(z.dir_body * z.share));
            [t.y, t.z]
        })
        .collect();
    let mut best: Option<(f64, Vec<f64>)> = None;
    for i in 0..n {
        for j in (i + 1)..n {
            let others: Vec<usize> = (0..n).filter(|k| *k != i && *k != j).collect();
            for mask in 0..(1u32 << others.len()) {
                let mut w = vec![0.0; n];
                for (b, k) in others.iter().enumerate() {
                    w[*k] = f64::from((mask >> b) & 1);
                }
                // rows_i w_i + rows_j w_j = -sum_others rows_k w_k
                let mut rhs = [0.0, 0.0];
                for k in &others {
                    rhs[0] -= rows[*k][0] * w[*k];
                    rhs[1] -= rows[*k][1] * w[*k];
                }
                let det = rows[i][0] * rows[j][1] - rows[j][0] * rows[i][1];
                if det.abs() < 1e-18 {
                    continue;
                }
                let wi = (rhs[0] * rows[j][1] - rows[j][0] * rhs[1]) / det;
                let wj = (rows[i][0] * rhs[1] - rhs[0] * rows[i][1]) / det;
                let tol = 1e-12;
                if !(-tol..=1.0 + tol).contains(&wi) || !(-tol..=1.0 + tol).contains(&wj) {
                    continue;
                }
                w[i] = wi.clamp(0.0, 1.0);
                w[j] = wj.clamp(0.0, 1.0);
                let g: f64 = w.iter().zip(&gain).map(|(a, b)| a * b).sum();
                if best.as_ref().is_none_or(|(bg, _)| g > *bg) {
                    best = Some((g, w));
                }
            }
        }
    }
    match best {
        Some((g, w)) if g > 0.0 => w,
        _ => vec![1.0; n],
    }
}

#[cfg(test)]
#[path = "thruster_set_tests.rs"]
mod tests;
