//! Statistics over runs and seeds: mean and standard deviation, quantiles with never-learned
//! counted as +infinity, and the paper's indicators summarised.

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

/// The `p`-quantile (0 ≤ p ≤ 1) of `values` with never-learned (`None`) counted as +infinity,
/// by linear interpolation between order statistics (Hyndman and Fan's type 7, the default of
/// R and numpy). `None` when the quantile is infinite ("never") or `values` is empty.
pub fn quantile(values: &[Option<f64>], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted: Vec<f64> = values.iter().map(|v| v.unwrap_or(f64::INFINITY)).collect();
    sorted.sort_by(f64::total_cmp);
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    let frac = h - lo as f64;
    let (a, b) = (sorted[lo], sorted[hi]);
    let q = if frac == 0.0 || a == b {
        a
    } else {
        a + frac * (b - a)
    };
    q.is_finite().then_some(q)
}

/// Median and quartiles of the moves to learn, never-learned counted as +infinity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quartiles {
    /// First quartile; `None` = never.
    pub q1: Option<f64>,
    /// Median; `None` = never.
    pub median: Option<f64>,
    /// Third quartile; `None` = never.
    pub q3: Option<f64>,
}

impl Quartiles {
    /// The quartiles of `values`.
    pub fn of(values: &[Option<f64>]) -> Self {
        Self {
            q1: quantile(values, 0.25),
            median: quantile(values, 0.5),
            q3: quantile(values, 0.75),
        }
    }
}

/// The share (0 to 1) of `values` that never learned.
pub fn share_never(values: &[Option<f64>]) -> f64 {
    if values.is_empty() {
        0.0
    } else {
        values.iter().filter(|v| v.is_none()).count() as f64 / values.len() as f64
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
    pub fn of<'a>(runs: impl IntoIterator<Item = &'a qlearn::Indicators>) -> Self {
        let reports: Vec<qlearn::IndicatorReport> = runs.into_iter().map(Into::into).collect();
        Self::of_reports(&reports)
    }

    /// The summary of a set of reported final indicators.
    pub fn of_reports<'a>(
        runs: impl IntoIterator<Item = &'a qlearn::IndicatorReport> + Clone,
    ) -> Self {
        let take = |f: fn(&qlearn::IndicatorReport) -> f32| {
            MeanStd::of(runs.clone().into_iter().map(|i| f64::from(f(i))))
        };
        Self {
            l_plus: take(|i| i.rates.l_plus),
            l_minus: take(|i| i.rates.l_minus),
            g: take(|i| i.rates.g),
            distance_mm: take(|i| i.rates.distance_mm),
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

    #[test]
    fn quartiles_count_never_as_infinity() {
        let v = |xs: &[Option<f64>]| xs.to_vec();
        let all = v(&[
            Some(100.0),
            Some(200.0),
            Some(300.0),
            Some(400.0),
            Some(500.0),
        ]);
        assert_eq!(
            Quartiles::of(&all),
            Quartiles {
                q1: Some(200.0),
                median: Some(300.0),
                q3: Some(400.0)
            }
        );
        // Two of five never: the median is still finite, the third quartile is not.
        let some = v(&[Some(100.0), None, Some(300.0), None, Some(200.0)]);
        assert_eq!(
            Quartiles::of(&some),
            Quartiles {
                q1: Some(200.0),
                median: Some(300.0),
                q3: None
            }
        );
        assert!((share_never(&some) - 0.4).abs() < 1e-12);
        // Half never with an even count: the median interpolates towards infinity, so "never".
        let half = v(&[Some(100.0), None, Some(300.0), None]);
        assert_eq!(quantile(&half, 0.5), None);
        assert_eq!(quantile(&half, 0.25), Some(250.0)); // 100 + 0.75 x (300 - 100)
        assert_eq!(Quartiles::of(&[None, None]).median, None);
        assert_eq!(share_never(&[None, None]), 1.0);
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(share_never(&[]), 0.0);
        assert_eq!(quantile(&v(&[Some(100.0), Some(200.0)]), 0.5), Some(150.0));
    }
}
