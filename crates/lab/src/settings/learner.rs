//! `Learner`'s settings: what a learner is built with besides its kind, seed and horizon.

use khepera_sim::RobotModel;
use qlearn::Rounding;
use serde::{Deserialize, Serialize};

use super::{ReadingSettings, RemedySettings};
use crate::readings::Readings;
use crate::recipe::{self, Recipe};
use crate::reflex::Reflex;

/// The readings a learner follows, its reflex, its recipe and its robot.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LearnerSettings {
    /// The learners' readings.
    #[serde(flatten)]
    pub readings: ReadingSettings,
    /// The reflex it starts from, replacing the recipe's; `None`: the recipe's.
    pub reflexes: Option<Reflex>,
    /// The recipe of its reflex and drift fixes, and of its training's remedies.
    pub recipe: Recipe,
    /// The robot it learns for.
    pub robot_model: RobotModel,
}

impl LearnerSettings {
    /// The readings of the learner (its reflex's Braitenberg vehicle rounds to the nearest
    /// unit).
    pub fn readings(&self) -> Readings {
        self.readings.resolve(Rounding::default(), self.robot_model)
    }

    /// The recipe's settings with the reflex given (the recipe's forbidden sequences and
    /// reward rule are its training's, not the learner's).
    pub fn recipe(&self) -> recipe::Settings {
        RemedySettings {
            recipe: self.recipe,
            reflexes: self.reflexes,
            ..RemedySettings::default()
        }
        .resolve()
    }
}
