//! `Learner.train`'s settings: one learner trained in the simulator, then tested.

use khepera_sim::{Arena, RobotModel};
use qlearn::{RewardConfig, RewardRule};
use serde::{Deserialize, Serialize};

use super::{RemedySettings, SettingsError, TrainSettings};
use crate::error::LabError;
use crate::experiment::{RunConfig, TrainConfig};
use crate::learners::LearnerKind;
use crate::recipe::Recipe;

/// Everything `Learner.train` takes: the learner itself brings its seed, robot, readings,
/// reflex and recipe, which these settings may replace only where they say so.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LearnerTrainSettings {
    /// The arena of the learning.
    pub arena: String,
    /// The arena of the test, if not `arena`.
    pub test_arena: Option<String>,
    /// The simulator's seed; `None`: the learner's own.
    pub seed: Option<u64>,
    /// The training and its test.
    #[serde(flatten)]
    pub train: TrainSettings,
    /// Keep every pose of the training and the test.
    pub record_trace: bool,
    /// The forbidden sequences, replacing the recipe's (`none`, `shuttle` or a file).
    pub forbid: Option<String>,
    /// The reward rule, replacing the recipe's.
    pub reward: Option<RewardRule>,
    /// The recipe of the remedies; `None`: the learner's.
    pub recipe: Option<Recipe>,
}

impl Default for LearnerTrainSettings {
    fn default() -> Self {
        Self {
            arena: super::DEFAULT_ARENA.to_owned(),
            test_arena: None,
            seed: None,
            train: TrainSettings::default(),
            record_trace: false,
            forbid: None,
            reward: None,
            recipe: None,
        }
    }
}

/// What [`LearnerTrainSettings`] resolve to.
#[derive(Debug, Clone)]
pub struct LearnerTrainSetup {
    /// The run of the training and its test.
    pub config: RunConfig,
    /// The training.
    pub train: TrainConfig,
}

/// The learner trained: what it brings to its training.
#[derive(Debug, Clone, Copy)]
pub struct Trainee {
    /// Its kind, whose paper budget is the default of `iterations`.
    pub kind: LearnerKind,
    /// Its seed, the default of `seed`.
    pub seed: u64,
    /// The robot it learns for: the simulator's.
    pub robot: RobotModel,
    /// Its recipe, the default of `recipe`.
    pub recipe: Recipe,
}

impl LearnerTrainSettings {
    /// Checks each setting's range, naming the first out of it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.train.validate()
    }

    /// The training of `learner`, its arenas resolved and a forbidden-sequence file read here.
    /// The run's reflex is left out: the learner holds its own.
    pub fn resolve(&self, learner: Trainee) -> Result<LearnerTrainSetup, LabError> {
        self.validate()?;
        let mut config = RunConfig::new(
            Arena::resolve(&self.arena)?,
            self.seed.unwrap_or(learner.seed),
        );
        config.test_arena = self.test_arena.as_deref().map(Arena::resolve).transpose()?;
        config.record_trace = self.record_trace;
        config.readings.robot = learner.robot;
        config.sim = learner.robot.sim_config();
        let remedies = RemedySettings {
            recipe: self.recipe.unwrap_or(learner.recipe),
            forbid: self.forbid.clone(),
            reward: self.reward,
            reflexes: None,
        };
        config.reward = remedies
            .resolve()
            .remedies
            .reward(RewardConfig::default())?;
        Ok(LearnerTrainSetup {
            config,
            train: self.train.resolve(learner.kind)?,
        })
    }
}
