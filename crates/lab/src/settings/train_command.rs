//! `khepera train`'s settings: one learner trained on several seeds, each tested, then judged
//! by the learned criterion.

use khepera_sim::Arena;

use super::{
    CriterionSettings, ReadingSettings, RemedySettings, SettingsError, SimSettings, TrainSettings,
    base_run, seeds,
};
use crate::compare::CompareConfig;
use crate::error::LabError;
use crate::experiment::{RunConfig, TrainConfig};
use crate::learners::LearnerKind;
use crate::recipe;

/// Everything `khepera train` takes but its learner and its outputs (the command line's flags
/// give every field; it has no defaults of its own).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainCommandSettings {
    /// The arena of the learning.
    pub arena: String,
    /// The arena of the test and of the criterion's test, if not `arena`.
    pub test_arena: Option<String>,
    /// Seed of the first run; run k uses seed + k.
    pub seed: u64,
    /// Runs, one learner each.
    pub runs: u32,
    /// The training and its test.
    pub train: TrainSettings,
    /// The learned criterion reported after the test (its `every` is `compare`'s).
    pub criterion: CriterionSettings,
    /// The learners' readings.
    pub readings: ReadingSettings,
    /// The robot and the simulator's noise.
    pub sim: SimSettings,
    /// Section 8's remedies and the recipe.
    pub remedies: RemedySettings,
}

/// What [`TrainCommandSettings`] resolve to.
#[derive(Debug, Clone)]
pub struct TrainCommandSetup {
    /// Every run's configuration but its seed (the first seed's); a forbidden-sequence file
    /// read once, here.
    pub base: RunConfig,
    /// The seeds, one run each.
    pub seeds: Vec<u64>,
    /// The training of each run.
    pub train: TrainConfig,
    /// The learned criterion, as `compare` runs it.
    pub criterion: CompareConfig,
    /// The recipe's settings, the remedies given replacing its own.
    pub recipe: recipe::Settings,
}

impl TrainCommandSettings {
    /// The seeds, or an error naming the setting out of its range.
    pub fn seeds(&self) -> Result<Vec<u64>, SettingsError> {
        SettingsError::within("runs", self.runs, 1, super::MAX_RUNS)?;
        seeds(self.seed, self.runs)
    }

    /// The training of a `kind` learner in `arena`, tested in `test_arena` (the arenas
    /// `arena` and `test_arena` name, resolved by the caller).
    pub fn resolve_in(
        &self,
        kind: LearnerKind,
        arena: Arena,
        test_arena: Option<Arena>,
    ) -> Result<TrainCommandSetup, LabError> {
        let seeds = self.seeds()?;
        let criterion = self.criterion.compare_config()?;
        let train = self.train.resolve(kind)?;
        let rounding = qlearn::Rounding::default();
        let (mut base, recipe) = base_run(
            arena,
            seeds[0],
            rounding,
            &self.readings,
            &self.sim,
            &self.remedies,
        )?;
        base.test_arena = test_arena;
        Ok(TrainCommandSetup {
            base,
            seeds,
            train,
            criterion,
            recipe,
        })
    }
}
