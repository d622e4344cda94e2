//! Order statistics over seeds: medians and interquartile bands.

/// The `q`-quantile of values `v` sorted by `f64::total_cmp` (linear
/// interpolation between order statistics, R's type 7); NaN for no data.
fn quantile_of_sorted(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let h = (v.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    let frac = h - lo as f64;
    if frac == 0.0 || v[lo] == v[hi] {
        v[lo] // also keeps ∞ ("never reached") from turning into NaN
    } else if v[hi].is_infinite() {
        v[hi]
    } else {
        v[lo] + frac * (v[hi] - v[lo])
    }
}

/// Median and quartiles of one quantity across seeds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    pub q25: f64,
    pub median: f64,
    pub q75: f64,
}

/// The band of `xs`.
pub fn band(xs: &[f64]) -> Band {
    // One sort for the three.
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    Band {
        q25: quantile_of_sorted(&v, 0.25),
        median: quantile_of_sorted(&v, 0.5),
        q75: quantile_of_sorted(&v, 0.75),
    }
}

impl std::fmt::Display for Band {
    /// `median [q25–q75]`, with precision chosen by magnitude.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = if self.median.abs() >= 100.0 {
            0
        } else if self.median.abs() >= 10.0 {
            1
        } else {
            3
        };
        let num = |x: f64| {
            if x.is_infinite() {
                "never".to_string()
            } else {
                format!("{x:.p$}")
            }
        };
        write!(
            f,
            "{} [{}–{}]",
            num(self.median),
            num(self.q25),
            num(self.q75)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `q`-quantile of `xs`, in any order.
    fn quantile(xs: &[f64], q: f64) -> f64 {
        let mut v = xs.to_vec();
        v.sort_by(f64::total_cmp);
        quantile_of_sorted(&v, q)
    }

    #[test]
    fn quantiles_by_hand() {
        let xs = [4.0, 1.0, 3.0, 2.0];
        // sorted 1 2 3 4: h = 3q
        assert_eq!(quantile(&xs, 0.5), 2.5);
        assert_eq!(quantile(&xs, 0.25), 1.75);
        assert_eq!(quantile(&xs, 0.75), 3.25);
        assert_eq!(quantile(&xs, 0.0), 1.0);
        assert_eq!(quantile(&xs, 1.0), 4.0);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
        assert!(quantile(&[], 0.5).is_nan());
        // Runs that never reach a level count as ∞, never as NaN.
        let inf = f64::INFINITY;
        assert_eq!(quantile(&[5.0, inf, inf], 0.5), inf);
        assert_eq!(quantile(&[5.0, 7.0, inf, inf], 0.5), inf);
        assert_eq!(quantile(&[5.0, 7.0, 9.0, inf], 0.5), 8.0);
        assert_eq!(band(&[inf, inf]).to_string(), "never [never–never]");
        let b = band(&[1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!((b.q25, b.median, b.q75), (2.0, 3.0, 4.0));
        assert_eq!(b.to_string(), "3.000 [2.000–4.000]");
        // One sort serves the three quantiles, whatever the order given.
        let b = band(&xs);
        assert_eq!((b.q25, b.median, b.q75), (1.75, 2.5, 3.25));
    }
}
