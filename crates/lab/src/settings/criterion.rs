//! The frozen test of the learning criterion, as `compare` and `judge` run it.

use serde::{Deserialize, Serialize};

use super::SettingsError;
use crate::compare::{CompareConfig, CriterionConfig};

/// `test_moves`, `max_collisions`, `min_positive`, `min_travel` (the criterion's `every` is
/// `compare`'s alone).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CriterionSettings {
    /// Avoidance moves of each test from each start pose of the arena (T).
    pub test_moves: u32,
    /// A test passes only if its L- is at most this.
    pub max_collisions: f32,
    /// A test passes only if its L+ is at least this.
    pub min_positive: f32,
    /// A test passes only if its mean net forward distance per run is at least this share of
    /// the Braitenberg vehicle's; 0 drops the requirement.
    pub min_travel: f32,
}

impl Default for CriterionSettings {
    fn default() -> Self {
        let c = CriterionConfig::default();
        Self {
            test_moves: c.test_moves,
            max_collisions: c.max_collisions,
            min_positive: c.min_positive,
            min_travel: c.min_travel,
        }
    }
}

impl CriterionSettings {
    /// Checks each setting's range, naming the first out of it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        SettingsError::positive("test_moves", self.test_moves)?;
        let share = |field, value: f32, what: &str| match (0.0..=1.0).contains(&value) {
            true => Ok(()),
            false => Err(SettingsError::new(
                field,
                format!("must be within [0, 1]{what}, not {value}"),
            )),
        };
        share("max_collisions", self.max_collisions, "")?;
        share("min_positive", self.min_positive, "")?;
        share(
            "min_travel",
            self.min_travel,
            " (a share of the Braitenberg vehicle's travel)",
        )
    }

    /// The criterion as `compare` runs it (a test every `compare`'s default `every` moves),
    /// every other setting of the comparison `compare`'s default.
    pub fn compare_config(&self) -> Result<CompareConfig, SettingsError> {
        let defaults = CompareConfig::default();
        Ok(CompareConfig {
            criterion: self.resolve(defaults.criterion.every)?,
            ..defaults
        })
    }

    /// The criterion, a test every `every` real learning moves.
    pub fn resolve(&self, every: u32) -> Result<CriterionConfig, SettingsError> {
        self.validate()?;
        SettingsError::positive("every", every)?;
        Ok(CriterionConfig {
            every,
            test_moves: self.test_moves,
            max_collisions: self.max_collisions,
            min_positive: self.min_positive,
            min_travel: self.min_travel,
        })
    }
}
