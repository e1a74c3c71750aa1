//! The learned criterion's verdict on one trained learner, outside a comparison.

use serde::Serialize;

use super::cell::{test_frozen, travel_reference};
use super::config::CompareConfig;
use super::criterion::Pooled;
use super::travel_class::TravelClass;
use crate::error::LabError;
use crate::experiment::RunConfig;
use crate::learners::AnyLearner;

/// What the criterion's frozen test says of a learner: the test a comparison's cell of the
/// same seed would run on it (in [`RunConfig::tested_in`]), beside the Braitenberg vehicle's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Verdict {
    /// Whether the test passes the criterion.
    pub passed: bool,
    /// The test's pooled indicators.
    pub test: Pooled,
    /// The Braitenberg vehicle's mean net forward distance per run in the same sessions, mm.
    pub reference_mm: f32,
    /// The test's behaviour class (figure 47).
    pub class: TravelClass,
    /// Control steps of the learner's test.
    pub steps: u64,
}

impl Verdict {
    /// Tests a frozen clone of `learner` as a comparison's cell of seed `seed` is tested.
    pub fn of(
        base: &RunConfig,
        seed: u64,
        config: &CompareConfig,
        learner: &AnyLearner,
    ) -> Result<Self, LabError> {
        config.criterion.validate()?;
        let (test, steps) = test_frozen(base, seed, config, learner)?;
        let reference_mm = travel_reference(base, seed, config)?;
        Ok(Self {
            passed: config.criterion.passes(&test, reference_mm),
            test,
            reference_mm,
            class: TravelClass::of(&test, reference_mm),
            steps,
        })
    }
}
