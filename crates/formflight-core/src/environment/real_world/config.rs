//! The scenario settings the real-world environment is built from (the same keys as the
//! scenario file: `epoch`, `time_scale`, `eop_file`).

use super::eop::EopTable;
use super::provider::RealWorldEnvironment;
use super::time_scales::SimEpoch;
use crate::error::FfResult;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Where a run sits in absolute time and which Earth orientation data it uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentConfig {
    /// ISO 8601 `YYYY-MM-DDThh:mm:ss[.f…]` in `time_scale`.
    pub epoch: String,
    /// "UTC", "TAI", "TT", "GPS" or "TDB".
    pub time_scale: String,
    /// IERS finals2000A file; `None`: zero EOP with UT1 = UTC.
    #[serde(default)]
    pub eop_file: Option<String>,
}

impl Default for EnvironmentConfig {
    fn default() -> Self {
        EnvironmentConfig {
            epoch: "2010-01-01T00:00:00".into(),
            time_scale: "UTC".into(),
            eop_file: None,
        }
    }
}

impl EnvironmentConfig {
    /// The provider for a run of `duration_s` seconds; errors name `epoch`, `time_scale`,
    /// `eop_file` or `duration_s`.
    pub fn build(&self, duration_s: f64) -> FfResult<RealWorldEnvironment> {
        let epoch = SimEpoch::parse(&self.epoch, &self.time_scale)?;
        let eop = match &self.eop_file {
            Some(p) => EopTable::from_finals_file(Path::new(p))?,
            None => EopTable::zeros(),
        };
        RealWorldEnvironment::new(epoch, eop, duration_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::EnvironmentProvider;

    #[test]
    fn builds_from_scenario_keys_and_names_bad_ones() {
        let dir =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../validation/erfa");
        let cfg = EnvironmentConfig {
            epoch: "2016-12-31T23:59:60".into(),
            time_scale: "UTC".into(),
            eop_file: Some(
                dir.join("finals2000A_2016-06_2017-06.txt")
                    .display()
                    .to_string(),
            ),
        };
        let env = cfg.build(86_400.0).unwrap();
        assert_eq!(env.at(0.0), env.direct(0.0));
        let late = EnvironmentConfig {
            epoch: "2017-06-30T00:00:00".into(),
            ..cfg.clone()
        };
        let e = late.build(2.0 * 86_400.0).unwrap_err().to_string();
        assert!(
            e.starts_with("epoch = run end 2017-07-02T00:00:00") && e.contains("eop_file"),
            "{e}"
        );
        let missing = EnvironmentConfig {
            eop_file: Some("no/such/finals.all".into()),
            ..cfg
        };
        assert!(missing
            .build(1.0)
            .unwrap_err()
            .to_string()
            .starts_with("eop_file = \"no/such/finals.all\""));
    }
}
