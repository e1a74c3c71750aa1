//! The criterion's verdict on one policy, as a single row.

use serde::Serialize;

use crate::compare::{CriterionConfig, Pooled, TravelClass};

/// What a frozen test of the comparison's criterion found, with the criterion it was judged
/// by: the columns of a comparison's cell that a test alone has.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Verdict {
    /// Whether the test passes the criterion.
    pub passed: bool,
    /// Test runs (one per start pose).
    pub runs: u32,
    /// Pooled avoidance moves.
    pub test_moves: u32,
    /// Moves reinforced +1.
    pub positive: u32,
    /// Moves reinforced -1.
    pub negative: u32,
    /// Obstacle encounters.
    pub encounters: u32,
    /// Pooled L+.
    pub l_plus: f32,
    /// Pooled L-.
    pub l_minus: f32,
    /// Pooled G.
    pub g: f32,
    /// Mean net forward distance per test run, mm.
    pub distance_mm: f32,
    /// The Braitenberg vehicle's distance per run in the same sessions, mm.
    pub reference_mm: f32,
    /// The test's behaviour class (figure 47).
    pub class: &'static str,
    /// Control steps of the test.
    pub steps: u64,
    /// The criterion's largest pooled L-.
    pub max_collisions: f32,
    /// Its smallest pooled L+.
    pub min_positive: f32,
    /// Its smallest distance per run, as a share of the vehicle's.
    pub min_travel: f32,
}

impl Verdict {
    /// The verdict of `criterion` on the pooled test `test` of `steps` control steps, beside
    /// the vehicle's `reference_mm`.
    pub fn of(test: &Pooled, steps: u64, criterion: &CriterionConfig, reference_mm: f32) -> Self {
        Self {
            passed: criterion.passes(test, reference_mm),
            runs: test.runs,
            test_moves: test.avoidance_moves,
            positive: test.positive,
            negative: test.negative,
            encounters: test.encounters,
            l_plus: test.l_plus(),
            l_minus: test.l_minus(),
            g: test.g(),
            distance_mm: test.distance_per_run_mm(),
            reference_mm,
            class: TravelClass::of(test, reference_mm).name(),
            steps,
            max_collisions: criterion.max_collisions,
            min_positive: criterion.min_positive,
            min_travel: criterion.min_travel,
        }
    }
}
