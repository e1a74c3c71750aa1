//! How a learner is trained and then tested.

use serde::{Deserialize, Serialize};

use super::SettingsError;
use crate::experiment::TrainConfig;
use crate::learners::LearnerKind;

/// `iterations`, `test_moves`, `max_steps_per_move`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct TrainSettings {
    /// Learning moves; `None`: the learner's paper budget ([`LearnerKind::paper_budget`]).
    pub iterations: Option<u32>,
    /// Avoidance moves of the test after learning.
    pub test_moves: u32,
    /// A phase gives up after this many control steps per requested avoidance move.
    pub max_steps_per_move: u32,
}

impl Default for TrainSettings {
    fn default() -> Self {
        let c = TrainConfig::default();
        Self {
            iterations: None,
            test_moves: c.test_moves,
            max_steps_per_move: c.max_steps_per_move,
        }
    }
}

impl TrainSettings {
    /// Checks each setting's range, naming the first out of it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        SettingsError::positive("max_steps_per_move", self.max_steps_per_move)
    }

    /// The training of a `kind` learner.
    pub fn resolve(&self, kind: LearnerKind) -> Result<TrainConfig, SettingsError> {
        self.validate()?;
        Ok(TrainConfig {
            iterations: self.iterations.unwrap_or_else(|| kind.paper_budget()),
            test_moves: self.test_moves,
            max_steps_per_move: self.max_steps_per_move,
        })
    }
}
