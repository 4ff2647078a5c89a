//! Seeded random streams: one independent generator per (seed, run, component).
//!
//! The three integers are mixed by SplitMix64 finalizers into one 64-bit seed of a PCG
//! generator, so the same scenario and seed give bit-identical draws whatever the number
//! of threads, and adding a component never shifts the draws of another.
//!
//! Uniform integers come from `uniform_u32_inclusive` / `uniform_i64` here rather than from
//! `rand`'s ranges: `rand` 0.9 changed its integer sampler, and these keep the one the
//! validated figures were drawn with (outage counts, GNSS ambiguities and slips).

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64Mcg;

/// Components that draw random numbers (stable numbering: never reorder).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Component {
    ThrustErrors = 1,
    GpsNoise = 2,
    Outages = 3,
    ClusterSensors = 4,
    InitialDispersion = 5,
    GnssChiefReceiver = 6,
    GnssDeputyReceiver = 7,
    GnssSignalInSpace = 8,
    GnssNavigationInputs = 9,
    AttitudeKnowledge = 10,
    ThrusterBias = 11,
    ImpulseBits = 12,
}

fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Generator for one component of one run.
pub fn stream(seed: u64, run: u64, component: u64) -> Pcg64Mcg {
    let s =
        splitmix(splitmix(splitmix(seed) ^ run.wrapping_mul(0xD6E8_FEB8_6659_FD93)) ^ component);
    Pcg64Mcg::seed_from_u64(s)
}

/// A uniform integer in [low, high] (low <= high) from 32-bit draws: a draw times the
/// range is kept when its low word lies in the zone (the range shifted up to the top bit,
/// minus one), its high word is the offset from `low` (Lemire's multiply-and-reject with
/// the approximate zone of `rand` 0.8, so the draws are those of `gen_range` there).
pub fn uniform_u32_inclusive<R: Rng + ?Sized>(rng: &mut R, low: u32, high: u32) -> u32 {
    debug_assert!(low <= high, "uniform_u32_inclusive: {low} > {high}");
    let range = high.wrapping_sub(low).wrapping_add(1);
    if range == 0 {
        return rng.next_u32();
    }
    let zone = (range << range.leading_zeros()).wrapping_sub(1);
    loop {
        let m = u64::from(rng.next_u32()) * u64::from(range);
        if (m as u32) <= zone {
            return low.wrapping_add((m >> 32) as u32);
        }
    }
}

/// A uniform integer in [low, high) (low < high) from 64-bit draws, by the same rule as
/// `uniform_u32_inclusive`.
pub fn uniform_i64<R: Rng + ?Sized>(rng: &mut R, low: i64, high: i64) -> i64 {
    debug_assert!(low < high, "uniform_i64: {low} >= {high}");
    let range = (high - 1).wrapping_sub(low).wrapping_add(1) as u64;
    if range == 0 {
        return rng.next_u64() as i64;
    }
    let zone = (range << range.leading_zeros()).wrapping_sub(1);
    loop {
        let m = u128::from(rng.next_u64()) * u128::from(range);
        if (m as u64) <= zone {
            return low.wrapping_add((m >> 64) as u64 as i64);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(stream(7, 0, 1), |r, _| Some(r.random::<f64>()))
            .collect();
        let b: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(stream(7, 0, 1), |r, _| Some(r.random::<f64>()))
            .collect();
        let c: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(stream(7, 0, 2), |r, _| Some(r.random::<f64>()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn regression_pin_integer_draws_are_those_of_rand_0_8() {
        // Printed by rand 0.8.8 `gen_range` on rand_pcg 0.3.1 `Pcg64Mcg::seed_from_u64(1)`,
        // the versions the validated figures were made with.
        let mut r = Pcg64Mcg::seed_from_u64(1);
        let big: Vec<i64> = (0..8)
            .map(|_| uniform_i64(&mut r, -1_000_000, 1_000_000))
            .collect();
        assert_eq!(
            big,
            [713434, -59077, 452499, -260313, 114306, -216310, 478732, -686852]
        );
        assert_eq!(r.next_u64(), 7565975755989358869);
        let mut r = Pcg64Mcg::seed_from_u64(1);
        let small: Vec<i64> = (0..8).map(|_| uniform_i64(&mut r, 1, 20)).collect();
        assert_eq!(small, [17, 8, 11, 8, 15, 2, 8, 17]);
        let mut r = Pcg64Mcg::seed_from_u64(1);
        let counts: Vec<u32> = (0..8)
            .map(|_| uniform_u32_inclusive(&mut r, 1, 3))
            .collect();
        assert_eq!(counts, [3, 1, 3, 3, 1, 3, 2, 1]);
    }

    #[test]
    fn integer_draws_are_uniform_over_their_range() {
        // Chi-square against the flat distribution: 6 bins (5 dof), 60000 draws each;
        // 25 is beyond the 99.99 % point (20.5) of chi-square(5).
        let chi2 = |counts: &[u64], n: u64| -> f64 {
            let e = n as f64 / counts.len() as f64;
            counts.iter().map(|&c| (c as f64 - e).powi(2) / e).sum()
        };
        let n = 60_000;
        let mut r = stream(3, 0, 1);
        let mut c = [0u64; 6];
        for _ in 0..n {
            c[uniform_u32_inclusive(&mut r, 10, 15) as usize - 10] += 1;
        }
        assert!(chi2(&c, n) < 25.0, "{c:?}");
        let mut c = [0u64; 6];
        for _ in 0..n {
            c[(uniform_i64(&mut r, -3, 3) + 3) as usize] += 1;
        }
        assert!(chi2(&c, n) < 25.0, "{c:?}");
        // One value: always it; the full range: any value.
        assert!((0..100).all(|_| uniform_u32_inclusive(&mut r, 7, 7) == 7));
        let _ = uniform_u32_inclusive(&mut r, 0, u32::MAX);
    }
}
