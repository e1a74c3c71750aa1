//! `judge`'s settings: the criterion's frozen test of any policy.

use khepera_sim::Arena;
use serde::{Deserialize, Serialize};

use super::{CriterionSettings, SettingsError};
use crate::compare::CompareConfig;
use crate::error::LabError;
use crate::experiment::RunConfig;

/// Everything `judge` takes but its policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JudgeSettings {
    /// The arena of the test.
    pub arena: String,
    /// The test's seed.
    pub seed: u64,
    /// The criterion's frozen test.
    #[serde(flatten)]
    pub criterion: CriterionSettings,
    /// A test gives up after this many control steps per requested avoidance move.
    pub max_steps_per_move: u32,
}

impl Default for JudgeSettings {
    fn default() -> Self {
        Self {
            arena: super::DEFAULT_ARENA.to_owned(),
            seed: 1,
            criterion: CriterionSettings::default(),
            max_steps_per_move: CompareConfig::default().max_steps_per_move,
        }
    }
}

/// What [`JudgeSettings`] resolve to.
#[derive(Debug, Clone)]
pub struct JudgeSetup {
    /// The test's run.
    pub base: RunConfig,
    /// The test's seed.
    pub seed: u64,
    /// The criterion (and the steps a test may take), as `compare` runs it.
    pub config: CompareConfig,
}

impl JudgeSettings {
    /// Checks each setting's range, naming the first out of it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.config().map(|_| ())
    }

    /// The criterion as `compare` runs it, every other setting `compare`'s default.
    pub fn config(&self) -> Result<CompareConfig, SettingsError> {
        SettingsError::positive("max_steps_per_move", self.max_steps_per_move)?;
        Ok(CompareConfig {
            max_steps_per_move: self.max_steps_per_move,
            ..self.criterion.compare_config()?
        })
    }

    /// The test, its arena resolved here.
    pub fn resolve(&self) -> Result<JudgeSetup, LabError> {
        let config = self.config()?;
        Ok(JudgeSetup {
            base: RunConfig::new(Arena::resolve(&self.arena)?, self.seed),
            seed: self.seed,
            config,
        })
    }
}
