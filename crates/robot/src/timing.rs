//! Per-cycle timing samples and their percentiles.

use std::time::Duration;

/// p50, p99 and the maximum of a set of durations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Percentiles {
    /// Median.
    pub p50: Duration,
    /// 99th percentile (nearest rank).
    pub p99: Duration,
    /// Largest sample.
    pub max: Duration,
    /// Number of samples.
    pub samples: usize,
}

/// Samples of one per-cycle quantity.
#[derive(Debug, Clone, Default)]
pub struct Samples {
    values: Vec<Duration>,
}

impl Samples {
    /// Room for `n` samples, so that recording never allocates in the loop.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            values: Vec::with_capacity(n),
        }
    }

    /// Adds one sample.
    pub fn push(&mut self, d: Duration) {
        self.values.push(d);
    }

    /// The percentiles (all zero without samples).
    pub fn percentiles(&self) -> Percentiles {
        let mut v = self.values.clone();
        v.sort_unstable();
        let rank = |q: f64| -> Duration {
            if v.is_empty() {
                return Duration::ZERO;
            }
            // Nearest rank: the smallest sample with at least q of the samples at or below it.
            let k = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
            v[k - 1]
        };
        Percentiles {
            p50: rank(0.50),
            p99: rank(0.99),
            max: v.last().copied().unwrap_or_default(),
            samples: v.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let mut s = Samples::default();
        assert_eq!(s.percentiles(), Percentiles::default());
        for us in 1..=100 {
            s.push(Duration::from_micros(us));
        }
        let p = s.percentiles();
        assert_eq!(p.p50, Duration::from_micros(50));
        assert_eq!(p.p99, Duration::from_micros(99));
        assert_eq!(p.max, Duration::from_micros(100));
        assert_eq!(p.samples, 100);
    }
}
