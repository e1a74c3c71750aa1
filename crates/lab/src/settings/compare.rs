//! `compare`'s settings: every learner under one objective learning criterion.

use khepera_sim::Arena;
use qlearn::Rounding;
use serde::{Deserialize, Serialize};

use super::{
    CriterionSettings, ReadingSettings, RemedySettings, SettingsError, SimSettings, base_run, seeds,
};
use crate::compare::{CompareConfig, Horizon};
use crate::error::LabError;
use crate::experiment::RunConfig;
use crate::recipe;

/// Everything `compare` takes but its learners.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CompareSettings {
    /// The learning arena: built-in, a TOML file or a generated spec.
    pub arena: String,
    /// The arena of the frozen tests and the references, if not `arena`.
    pub test_arena: Option<String>,
    /// Seeds per learner.
    pub runs: u32,
    /// Maximum real learning moves per run.
    pub budget: u32,
    /// Seed of the first run; run k uses seed + k.
    pub seed: u64,
    /// Real learning moves between two tests (E).
    pub every: u32,
    /// The criterion's frozen test.
    #[serde(flatten)]
    pub criterion: CriterionSettings,
    /// Where each learner's exploration fades to zero.
    pub horizon: Horizon,
    /// A phase gives up after this many control steps per requested avoidance move.
    pub max_steps_per_move: u32,
    /// Robot seconds per real move, for the learning time.
    pub seconds_per_move: f64,
    /// Keep each cell's learning curve and final learner.
    pub curves: bool,
    /// How the Braitenberg vehicle's real-valued speeds become whole units.
    pub braitenberg_rounding: Rounding,
    /// The learners' readings.
    #[serde(flatten)]
    pub readings: ReadingSettings,
    /// The robot and the simulator's noise.
    #[serde(flatten)]
    pub sim: SimSettings,
    /// Section 8's remedies and the recipe.
    #[serde(flatten)]
    pub remedies: RemedySettings,
}

impl Default for CompareSettings {
    fn default() -> Self {
        let config = CompareConfig::default();
        Self {
            arena: super::DEFAULT_ARENA.to_owned(),
            test_arena: None,
            runs: 30,
            budget: config.budget,
            seed: 1,
            every: config.criterion.every,
            criterion: CriterionSettings::default(),
            horizon: config.horizon,
            max_steps_per_move: config.max_steps_per_move,
            seconds_per_move: config.seconds_per_move,
            curves: true,
            braitenberg_rounding: Rounding::default(),
            readings: ReadingSettings::default(),
            sim: SimSettings::default(),
            remedies: RemedySettings::default(),
        }
    }
}

/// What [`CompareSettings`] resolve to.
#[derive(Debug, Clone)]
pub struct CompareSetup {
    /// Every cell's run but its seed.
    pub base: RunConfig,
    /// The seeds, one run per learner each.
    pub seeds: Vec<u64>,
    /// The comparison.
    pub config: CompareConfig,
    /// The recipe's settings, the remedies given replacing its own.
    pub recipe: recipe::Settings,
}

impl CompareSettings {
    /// Checks each setting's range, naming the first out of it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.checked().map(|_| ())
    }

    /// The seeds and the comparison, every setting's range checked.
    fn checked(&self) -> Result<(Vec<u64>, CompareConfig), SettingsError> {
        SettingsError::within("runs", self.runs, 1, super::MAX_RUNS)?;
        let seeds = seeds(self.seed, self.runs)?;
        let config = self.config()?;
        self.sim.validate()?;
        Ok((seeds, config))
    }

    /// The comparison's configuration.
    pub fn config(&self) -> Result<CompareConfig, SettingsError> {
        SettingsError::positive("budget", self.budget)?;
        SettingsError::positive("max_steps_per_move", self.max_steps_per_move)?;
        if !(self.seconds_per_move.is_finite() && self.seconds_per_move > 0.0) {
            return Err(SettingsError::new(
                "seconds_per_move",
                format!("must be a positive number, not {}", self.seconds_per_move),
            ));
        }
        Ok(CompareConfig {
            criterion: self.criterion.resolve(self.every)?,
            budget: self.budget,
            horizon: self.horizon,
            max_steps_per_move: self.max_steps_per_move,
            seconds_per_move: self.seconds_per_move,
            keep_details: self.curves,
        })
    }

    /// The comparison, its arenas resolved here.
    pub fn resolve(&self) -> Result<CompareSetup, LabError> {
        let checked = self.checked()?;
        let arena = Arena::resolve(&self.arena)?;
        let test_arena = self.test_arena.as_deref().map(Arena::resolve).transpose()?;
        self.setup(checked, arena, test_arena)
    }

    /// The comparison in `arena`, tested in `test_arena` (the arenas `arena` and `test_arena`
    /// name, resolved by the caller); a forbidden-sequence file is read here.
    pub fn resolve_in(
        &self,
        arena: Arena,
        test_arena: Option<Arena>,
    ) -> Result<CompareSetup, LabError> {
        self.setup(self.checked()?, arena, test_arena)
    }

    /// The comparison of the `checked` settings in `arena`, tested in `test_arena`.
    fn setup(
        &self,
        (seeds, config): (Vec<u64>, CompareConfig),
        arena: Arena,
        test_arena: Option<Arena>,
    ) -> Result<CompareSetup, LabError> {
        let (mut base, recipe) = base_run(
            arena,
            seeds[0],
            self.braitenberg_rounding,
            &self.readings,
            &self.sim,
            &self.remedies,
        )?;
        base.test_arena = test_arena;
        Ok(CompareSetup {
            base,
            seeds,
            config,
            recipe,
        })
    }
}
