//! The settings of `run`, `train`, `compare` and `judge`, declared once for the `khepera`
//! command line (whose arguments build them) and the Python package (whose keyword arguments
//! deserialise into them): each field's name is its keyword, its default is the command's
//! default, [`validate`](CompareSettings::validate) checks its range and names it, and
//! `resolve` turns a whole set into the experiment's configuration types
//! ([`crate::experiment::RunConfig`], [`crate::compare::CompareConfig`], ...).
//!
//! The sets: [`RunSettings`], [`CompareSettings`], [`JudgeSettings`], the command line's
//! [`TrainCommandSettings`] (`khepera train`), and Python's [`LearnerSettings`] (a `Learner`'s
//! construction) and [`LearnerTrainSettings`] (`Learner.train`). Where the command line and Python
//! differ, the type's default is Python's and the command's flag gives its own (`run`'s seeds
//! are `--seed` and `--runs`; `compare` keeps its curves only for `--out` and suites).
//!
//! A set is flat, as keyword arguments are: the pieces several commands share
//! ([`ReadingSettings`], [`SimSettings`], [`RemedySettings`], [`CriterionSettings`],
//! [`TrainSettings`]) are `#[serde(flatten)]`ed into the commands' sets. serde refuses
//! `deny_unknown_fields` on a flattened piece (it would refuse its siblings' fields), so only
//! the commands' sets deny unknown fields; the pieces are never deserialised alone.

mod compare;
mod criterion;
mod error;
mod judge;
mod learner;
mod learner_train;
mod readings;
mod remedies;
mod run;
mod sim;
mod train;
mod train_command;

pub use compare::{CompareSettings, CompareSetup};
pub use criterion::CriterionSettings;
pub use error::SettingsError;
pub use judge::{JudgeSettings, JudgeSetup};
pub use learner::LearnerSettings;
pub use learner_train::{LearnerTrainSettings, LearnerTrainSetup, Trainee};
pub use readings::ReadingSettings;
pub use remedies::RemedySettings;
pub use run::{RunSettings, RunSetup};
pub use sim::SimSettings;
pub use train::TrainSettings;
pub use train_command::{TrainCommandSettings, TrainCommandSetup};

/// The arena `run`, `train`, `compare` and `judge` learn in unless told otherwise.
pub const DEFAULT_ARENA: &str = "a4";

/// The most seeds (runs) one command takes.
pub const MAX_RUNS: u32 = 10_000;

/// `runs` seeds from `seed` (run k uses seed + k), or an error naming `seed` when the last
/// would pass `u64::MAX` (it would silently wrap around to 0).
pub fn seeds(seed: u64, runs: u32) -> Result<Vec<u64>, SettingsError> {
    let last = u64::MAX - u64::from(runs.max(1) - 1);
    if seed > last {
        return Err(SettingsError::new(
            "seed",
            format!(
                "{seed} with {runs} runs would pass the largest seed, {}: run k uses seed + k, \
                 so seed must be at most {last}",
                u64::MAX
            ),
        ));
    }
    Ok((0..u64::from(runs)).map(|k| seed + k).collect())
}

/// The run every seed of `run`, `compare` and `khepera train` starts from, in `arena` with the first seed: the
/// simulator, the readings and the remedies as set (a forbidden-sequence file read here),
/// with the recipe they resolve to. (The four pieces stay fields of each command's set: serde
/// flattens a piece of pieces, but then refuses their fields as unknown to the set.)
fn base_run(
    arena: khepera_sim::Arena,
    seed: u64,
    rounding: qlearn::Rounding,
    readings: &ReadingSettings,
    sim: &SimSettings,
    remedies: &RemedySettings,
) -> Result<(crate::experiment::RunConfig, crate::recipe::Settings), crate::error::LabError> {
    let mut base = crate::experiment::RunConfig::new(arena, seed);
    base.sim = sim.resolve()?;
    base.readings = readings.resolve(rounding, sim.robot_model);
    let recipe = remedies.resolve();
    recipe.apply(&mut base)?;
    Ok((base, recipe))
}

#[cfg(test)]
mod tests;
