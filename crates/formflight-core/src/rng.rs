//! Seeded random streams: one independent generator per (seed, run, component).
//!
//! The three integers are mixed by SplitMix64 finalizers into one 64-bit seed of a PCG
//! generator, so the same scenario and seed give bit-identical draws whatever the number
//! of threads, and adding a component never shifts the draws of another.

use rand::SeedableRng;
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(stream(7, 0, 1), |r, _| Some(r.gen::<f64>()))
            .collect();
        let b: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(stream(7, 0, 1), |r, _| Some(r.gen::<f64>()))
            .collect();
        let c: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(stream(7, 0, 2), |r, _| Some(r.gen::<f64>()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
