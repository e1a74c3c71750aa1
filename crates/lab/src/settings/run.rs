//! `run`'s settings: seeded runs of a controller, or trainings of a learner.

use khepera_sim::Arena;
use qlearn::Rounding;
use serde::{Deserialize, Serialize};

use super::{ReadingSettings, RemedySettings, SettingsError, SimSettings, TrainSettings, base_run};
use crate::error::LabError;
use crate::experiment::RunConfig;
use crate::recipe;

/// Everything `run` takes but its controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunSettings {
    /// The arena.
    pub arena: String,
    /// One run per seed; `None`: seeds 0 to 4.
    pub seeds: Option<Vec<u64>>,
    /// Control steps per run of a controller.
    pub steps: u32,
    /// A learner's training (a learner named as the controller is trained, then tested).
    #[serde(flatten)]
    pub train: TrainSettings,
    /// Keep every pose of the runs.
    pub record_trace: bool,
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

/// The seeds of a [`RunSettings`] without any.
const DEFAULT_SEEDS: std::ops::Range<u64> = 0..5;

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            arena: super::DEFAULT_ARENA.to_owned(),
            seeds: None,
            steps: 1_000,
            train: TrainSettings::default(),
            record_trace: false,
            braitenberg_rounding: Rounding::default(),
            readings: ReadingSettings::default(),
            sim: SimSettings::default(),
            remedies: RemedySettings::default(),
        }
    }
}

/// What [`RunSettings`] resolve to.
#[derive(Debug, Clone)]
pub struct RunSetup {
    /// Every run's configuration but its seed (the first seed's).
    pub base: RunConfig,
    /// The seeds, one run each.
    pub seeds: Vec<u64>,
    /// The recipe's settings, the remedies given replacing its own.
    pub recipe: recipe::Settings,
}

impl RunSettings {
    /// The seeds.
    pub fn seeds(&self) -> Vec<u64> {
        self.seeds
            .clone()
            .unwrap_or_else(|| DEFAULT_SEEDS.collect())
    }

    /// Checks each setting's range, naming the first out of it.
    pub fn validate(&self) -> Result<(), SettingsError> {
        if self.seeds().is_empty() {
            return Err(SettingsError::new("seeds", "must name at least one run"));
        }
        self.train.validate()?;
        self.sim.validate()
    }

    /// The runs, the arena resolved here.
    pub fn resolve(&self) -> Result<RunSetup, LabError> {
        self.validate()?;
        self.resolve_in(Arena::resolve(&self.arena)?)
    }

    /// The runs in `arena` (the arena `arena` names, resolved by the caller); a
    /// forbidden-sequence file is read here.
    pub fn resolve_in(&self, arena: Arena) -> Result<RunSetup, LabError> {
        self.validate()?;
        let seeds = self.seeds();
        let (mut base, recipe) = base_run(
            arena,
            seeds[0],
            self.braitenberg_rounding,
            &self.readings,
            &self.sim,
            &self.remedies,
        )?;
        base.record_trace = self.record_trace;
        Ok(RunSetup {
            base,
            seeds,
            recipe,
        })
    }
}
