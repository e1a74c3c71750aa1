//! Statistics over runs.

use serde::Serialize;

/// Mean and standard deviation of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeanStd {
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1 in the denominator; 0 for a single value), as the
    /// paper's run-to-run spread.
    pub std: f64,
}

impl MeanStd {
    /// The mean and standard deviation of `values` (both 0 when empty).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let values: Vec<f64> = values.into_iter().collect();
        let n = values.len() as f64;
        if values.is_empty() {
            return Self {
                mean: 0.0,
                std: 0.0,
            };
        }
        let mean = values.iter().sum::<f64>() / n;
        let var = if values.len() < 2 {
            0.0
        } else {
            values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)
        };
        Self {
            mean,
            std: var.sqrt(),
        }
    }
}

impl std::fmt::Display for MeanStd {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = f.precision().unwrap_or(3);
        write!(f, "{:.p$} ± {:.p$}", self.mean, self.std)
    }
}

/// The paper's indicators over runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// L+ at the end of each run.
    pub l_plus: MeanStd,
    /// L- at the end of each run.
    pub l_minus: MeanStd,
    /// G at the end of each run.
    pub g: MeanStd,
    /// Net forward distance covered, mm.
    pub distance_mm: MeanStd,
}

impl Summary {
    /// The summary of a set of final indicators.
    pub fn of<'a>(runs: impl IntoIterator<Item = &'a qlearn::Indicators> + Clone) -> Self {
        let take = |f: fn(&qlearn::Indicators) -> f64| MeanStd::of(runs.clone().into_iter().map(f));
        Self {
            l_plus: take(|i| f64::from(i.l_plus())),
            l_minus: take(|i| f64::from(i.l_minus())),
            g: take(|i| f64::from(i.g())),
            distance_mm: take(|i| f64::from(i.distance_mm)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_sample_std() {
        let m = MeanStd::of([2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m.mean, 5.0);
        assert!((m.std - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!(
            MeanStd::of([3.0]),
            MeanStd {
                mean: 3.0,
                std: 0.0
            }
        );
        assert_eq!(
            MeanStd::of([]),
            MeanStd {
                mean: 0.0,
                std: 0.0
            }
        );
        assert_eq!(
            format!(
                "{:.2}",
                MeanStd {
                    mean: 0.5,
                    std: 0.126
                }
            ),
            "0.50 ± 0.13"
        );
    }
}
