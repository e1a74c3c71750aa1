//! One row per subject (learner or reference) of a comparison: its summary over the seeds.

use serde::Serialize;

use crate::compare::{self, Comparison, Row, SpeedUp};

/// `learner` or `reference`.
pub(super) fn kind(s: compare::Subject) -> &'static str {
    match s {
        compare::Subject::Learner(_) => "learner",
        compare::Subject::Reference(_) => "reference",
    }
}

/// A subject's summary ([`compare::Row`] flattened), as Python's comparison rows table holds
/// it. Moves and times of "never" are +infinity; a missing median is NaN.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Subject {
    /// The learner's or reference's name.
    pub learner: &'static str,
    /// `learner` or `reference`.
    pub kind: &'static str,
    /// Seeds run.
    pub runs: u32,
    /// Median real moves to learn over the seeds, never counted as +infinity.
    pub median: f64,
    /// Their first quartile.
    pub q1: f64,
    /// Their third quartile.
    pub q3: f64,
    /// Share of seeds that never learned (for a reference: that fail the criterion).
    pub share_never: f64,
    /// Median robot seconds to learn, +infinity for never.
    pub learning_time_s: f64,
    /// Median updates at the passing test of the seeds that learned.
    pub updates: Option<f64>,
    /// Median memory figure at that test.
    pub memory: Option<f64>,
    /// Whether the memory is a look-up table's (a % of entries) rather than connections.
    pub memory_is_table: bool,
    /// Mean L+ over every seed, after learning.
    pub l_plus_mean: f64,
    /// Its standard deviation.
    pub l_plus_std: f64,
    /// Mean L- over every seed.
    pub l_minus_mean: f64,
    /// Its standard deviation.
    pub l_minus_std: f64,
    /// Mean G over every seed.
    pub g_mean: f64,
    /// Its standard deviation.
    pub g_std: f64,
    /// Mean distance per test run over every seed, mm.
    pub distance_mm_mean: f64,
    /// Its standard deviation.
    pub distance_mm_std: f64,
    /// The Braitenberg vehicle's mean distance per run in the same tests, mm.
    pub reference_mm_mean: f64,
    /// Its standard deviation.
    pub reference_mm_std: f64,
    /// Seeds whose test moves mostly forward (figure 47).
    pub class_forward: u32,
    /// Seeds whose test moves mostly backward.
    pub class_backward: u32,
    /// Seeds whose test moves in small movements.
    pub class_small: u32,
    /// Seeds whose test changes policy half-way.
    pub class_changes: u32,
    /// Speed-up over `qtable` (figure 46); missing for a reference, without qtable, or when
    /// both never learned.
    pub speed_up: Option<f64>,
    /// `factor`, `at_least`, `at_most`, `unknown`, or empty with no speed-up.
    pub speed_up_kind: &'static str,
}

fn never(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::INFINITY)
}

impl Subject {
    /// The row of `row`, with its speed-up over qtable if it has one.
    pub fn of(row: &Row, speed_up: Option<SpeedUp>) -> Self {
        let q = row.moves_to_learn;
        let a = &row.after;
        let (speed_up, speed_up_kind) = match speed_up {
            Some(SpeedUp::Factor(v)) => (Some(v), "factor"),
            Some(SpeedUp::AtLeast(v)) => (Some(v), "at_least"),
            Some(SpeedUp::AtMost(v)) => (Some(v), "at_most"),
            Some(SpeedUp::Unknown) => (None, "unknown"),
            None => (None, ""),
        };
        Self {
            learner: row.subject.name(),
            kind: kind(row.subject),
            runs: u32::try_from(row.runs).unwrap_or(u32::MAX),
            median: never(q.median),
            q1: never(q.q1),
            q3: never(q.q3),
            share_never: row.never,
            learning_time_s: never(row.learning_time_s),
            updates: row.updates,
            memory: row.memory,
            memory_is_table: row.memory_is_table,
            l_plus_mean: a.l_plus.mean,
            l_plus_std: a.l_plus.std,
            l_minus_mean: a.l_minus.mean,
            l_minus_std: a.l_minus.std,
            g_mean: a.g.mean,
            g_std: a.g.std,
            distance_mm_mean: a.distance_mm.mean,
            distance_mm_std: a.distance_mm.std,
            reference_mm_mean: a.reference_mm.mean,
            reference_mm_std: a.reference_mm.std,
            class_forward: row.classes.forward,
            class_backward: row.classes.backward,
            class_small: row.classes.small,
            class_changes: row.classes.changes,
            speed_up,
            speed_up_kind,
        }
    }

    /// The rows of every subject of `c`, in its order.
    pub fn all(c: &Comparison) -> Vec<Self> {
        c.rows
            .iter()
            .map(|row| {
                let speed_up = match row.subject {
                    compare::Subject::Learner(k) => {
                        c.speedups.iter().find(|(l, _)| *l == k).map(|(_, s)| *s)
                    }
                    compare::Subject::Reference(_) => None,
                };
                Self::of(row, speed_up)
            })
            .collect()
    }
}
