//! The rows of a comparison: moves to learn over seeds, never-learned counted as +infinity,
//! and the speed-ups over look-up-table Q-learning.

use qlearn::Memory;
use serde::Serialize;

use super::cell::{Cell, Subject};
use super::config::CompareConfig;
use super::criterion::Pooled;
use super::travel_class::TravelClasses;
use crate::stats::{MeanStd, Quartiles, quantile, share_never};

/// The after-learning indicators over seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct After {
    /// Pooled L+.
    pub l_plus: MeanStd,
    /// Pooled L-.
    pub l_minus: MeanStd,
    /// Pooled G.
    pub g: MeanStd,
    /// Distance covered per test run (T avoidance moves), mm.
    pub distance_mm: MeanStd,
    /// The Braitenberg vehicle's distance per run in the same tests, mm.
    pub reference_mm: MeanStd,
    /// With a reflex: the share of the tests' avoidance moves it chose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_share: Option<MeanStd>,
}

/// One row of the comparison table, over seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The learner or controller.
    pub subject: Subject,
    /// Seeds run.
    pub runs: usize,
    /// Real moves to learn.
    pub moves_to_learn: Quartiles,
    /// The share of seeds that never learned (for a reference: that fail the criterion).
    pub never: f64,
    /// Median learning updates of the seeds that learned (`None` if none did).
    pub updates: Option<f64>,
    /// Median memory figure (non-null % or connections) of the seeds that learned, or of every
    /// seed if none did (`None` for a reference).
    pub memory: Option<f64>,
    /// Whether `memory` is a table percentage (else connections).
    pub memory_is_table: bool,
    /// Median learning time, robot seconds (`None` = never).
    pub learning_time_s: Option<f64>,
    /// After learning (the passing test, or the last one), over every seed.
    pub after: After,
    /// The seeds in each behaviour class of figure 47, after learning.
    pub classes: TravelClasses,
}

impl Row {
    /// The row of `cells` (all of one subject).
    pub fn of(subject: Subject, cells: &[&Cell], config: &CompareConfig) -> Self {
        let moves: Vec<Option<f64>> = cells
            .iter()
            .map(|c| c.moves_to_learn.map(f64::from))
            .collect();
        let learned: Vec<&&Cell> = cells
            .iter()
            .filter(|c| c.moves_to_learn.is_some())
            .collect();
        let median = |v: Vec<f64>| quantile(&v.into_iter().map(Some).collect::<Vec<_>>(), 0.5);
        let updates = if learned.is_empty() {
            None
        } else {
            median(learned.iter().map(|c| c.updates as f64).collect())
        };
        let memory_of = |cs: &mut dyn Iterator<Item = &Cell>| {
            median(
                cs.filter_map(|c| c.memory)
                    .map(|m| f64::from(m.figure()))
                    .collect(),
            )
        };
        let memory = if learned.is_empty() {
            memory_of(&mut cells.iter().copied())
        } else {
            memory_of(&mut learned.iter().map(|c| **c))
        };
        let memory_is_table = cells
            .iter()
            .find_map(|c| c.memory)
            .is_some_and(|m| matches!(m, Memory::Table { .. }));
        let take =
            |f: fn(&Pooled) -> f32| MeanStd::of(cells.iter().map(|c| f64::from(f(&c.after))));
        let quartiles = Quartiles::of(&moves);
        let never = match subject {
            Subject::Learner(_) => share_never(&moves),
            Subject::Reference(_) => {
                cells.iter().filter(|c| !c.passed).count() as f64 / cells.len().max(1) as f64
            }
        };
        Self {
            subject,
            runs: cells.len(),
            moves_to_learn: quartiles,
            never,
            updates,
            memory,
            memory_is_table,
            learning_time_s: quartiles.median.map(|m| m * config.seconds_per_move),
            after: After {
                l_plus: take(Pooled::l_plus),
                l_minus: take(Pooled::l_minus),
                g: take(Pooled::g),
                distance_mm: take(Pooled::distance_per_run_mm),
                reference_mm: MeanStd::of(cells.iter().map(|c| f64::from(c.reference_mm))),
                reflex_share: cells
                    .iter()
                    .map(|c| c.after.reflex_share().map(f64::from))
                    .collect::<Option<Vec<f64>>>()
                    .filter(|v| !v.is_empty())
                    .map(MeanStd::of),
            },
            classes: TravelClasses::of(cells.iter().map(|c| c.class)),
        }
    }
}

/// A learner's speed-up over look-up-table Q-learning: median moves of `qtable` over the
/// learner's median moves (figure 46).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum SpeedUp {
    /// Both medians are finite.
    Factor(f64),
    /// `qtable`'s median is "never": the factor is at least budget / the learner's median.
    AtLeast(f64),
    /// The learner's median is "never": the factor is at most `qtable`'s median / budget.
    AtMost(f64),
    /// Both are "never".
    Unknown,
}

impl SpeedUp {
    /// The speed-up of a learner of median `learner` over a `qtable` median, within `budget`.
    pub fn of(qtable: Option<f64>, learner: Option<f64>, budget: u32) -> Self {
        let budget = f64::from(budget);
        match (qtable, learner) {
            (Some(q), Some(l)) => Self::Factor(q / l.max(1.0)),
            (None, Some(l)) => Self::AtLeast(budget / l.max(1.0)),
            (Some(q), None) => Self::AtMost(q / budget),
            (None, None) => Self::Unknown,
        }
    }
}

impl std::fmt::Display for SpeedUp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Factor(x) => write!(f, "{x:.2}x"),
            Self::AtLeast(x) => write!(f, ">= {x:.2}x"),
            Self::AtMost(x) => write!(f, "<= {x:.2}x"),
            Self::Unknown => write!(f, "n/a (both never)"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_ups_bound_what_never_hides() {
        assert_eq!(
            SpeedUp::of(Some(4000.0), Some(100.0), 5000),
            SpeedUp::Factor(40.0)
        );
        assert_eq!(SpeedUp::of(None, Some(100.0), 5000), SpeedUp::AtLeast(50.0));
        assert_eq!(SpeedUp::of(Some(1000.0), None, 5000), SpeedUp::AtMost(0.2));
        assert_eq!(SpeedUp::of(None, None, 5000), SpeedUp::Unknown);
    }
}
