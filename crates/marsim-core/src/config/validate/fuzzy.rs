//! Validation of the fuzzy rule base's table (`[collision]`, Figure 3):
//! its distance and direction terms and the rules over them.

use super::{count, limits, num};
use crate::config::{Config, ConfigError};

impl Config {
    pub(super) fn validate_fuzzy(&self) -> Result<(), ConfigError> {
        let c = &self.collision;
        let increasing =
            |v: &[f64]| v.windows(2).all(|w| w[0] < w[1]) && v.iter().all(|x| x.is_finite());
        count(
            "collision.distance_peaks",
            c.distance_peaks.len(),
            1,
            limits::FUZZY_TERMS,
        )?;
        if !increasing(&c.distance_peaks) || c.distance_peaks[0] < 0.0 {
            return Err(ConfigError::invalid(
                "collision.distance_peaks",
                format!("{:?}", c.distance_peaks),
                "finite, non-negative and strictly increasing",
            ));
        }
        count(
            "collision.direction_peaks_deg",
            c.direction_peaks_deg.len(),
            1,
            limits::FUZZY_TERMS,
        )?;
        let d = &c.direction_peaks_deg;
        if !increasing(d) || d[0] <= -180.0 || d[d.len() - 1] > 180.0 {
            return Err(ConfigError::invalid(
                "collision.direction_peaks_deg",
                format!("{d:?}"),
                "strictly increasing degrees in (−180, 180]",
            ));
        }
        let shape = format!("{} rows of {} numbers", c.distance_peaks.len(), d.len());
        if c.rules.len() != c.distance_peaks.len() {
            return Err(ConfigError::invalid(
                "collision.rules",
                format!("{} rows", c.rules.len()),
                shape,
            ));
        }
        for (i, row) in c.rules.iter().enumerate() {
            let key = format!("collision.rules[{i}]");
            if row.len() != d.len() {
                return Err(ConfigError::invalid(
                    key,
                    format!("{} numbers", row.len()),
                    shape,
                ));
            }
            for (j, v) in row.iter().enumerate() {
                num(
                    &format!("collision.rules[{i}][{j}]"),
                    *v,
                    -180.0,
                    false,
                    180.0,
                    false,
                )?;
            }
        }
        Ok(())
    }
}
