//! `khepera compare`'s arguments.

use std::path::PathBuf;

use clap::Args;

use khepera_lab::compare::Horizon;
use khepera_lab::settings::{CompareSettings, CriterionSettings};

use super::readings::{LearnerReadingArgs, RoundingArg, SimArgs};

/// `khepera compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The learners: `all`, or a comma-separated list of names (qtable, hamming1, hamming2,
    /// cluster, dyna, qcon, mlp, som, som-qvec).
    #[arg(long, default_value = "all", value_name = "all|LIST")]
    pub learners: String,
    /// A built-in arena (see `khepera arenas`) or the path of an arena TOML file.
    #[arg(long, default_value = khepera_lab::settings::DEFAULT_ARENA, value_name = "NAME|PATH")]
    pub arena: String,
    /// Test frozen in this arena instead (a built-in name or a TOML file): every learner learns
    /// in --arena, and the criterion's tests, the travel reference and the Braitenberg and
    /// random rows run from this arena's start poses, where no learner has been.
    #[arg(long, value_name = "NAME|PATH")]
    pub test_arena: Option<String>,
    /// Seeds per learner; run k uses seed + k.
    #[arg(long, default_value_t = CompareSettings::default().runs, value_parser = clap::value_parser!(u32).range(1..=i64::from(khepera_lab::settings::MAX_RUNS)))]
    pub runs: u32,
    /// Maximum real learning moves per run; a learner that has not passed a test by then has
    /// "never" learned.
    #[arg(long, default_value_t = CompareSettings::default().budget, value_parser = clap::value_parser!(u32).range(1..))]
    pub budget: u32,
    /// Seed of the first run.
    #[arg(long, default_value_t = CompareSettings::default().seed)]
    pub seed: u64,
    /// Real learning moves between two tests (E). Default 50.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub every: Option<u32>,
    /// Avoidance moves of each test from each start pose of the arena (T). Default 50.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub test_moves: Option<u32>,
    /// A test passes only if its L- (collisions per avoidance move) is at most this. Default 0.02.
    #[arg(long, value_name = "L-")]
    pub max_collisions: Option<f32>,
    /// A test passes only if its L+ (rewarded avoidance moves) is at least this. Default 0.05.
    #[arg(long, value_name = "L+")]
    pub min_positive: Option<f32>,
    /// A test passes only if the robot's mean net forward distance per test run (signed
    /// odometry along its heading: backing off counts negative, so a shuttle scores about 0) is
    /// at least this share of the Braitenberg vehicle's in the same test sessions. 0 drops the
    /// requirement: the criterion of L- and L+ alone. Default 0.5.
    #[arg(long, value_name = "SHARE")]
    pub min_travel: Option<f32>,
    /// Where each learner's exploration fades to zero.
    #[arg(long, value_enum, default_value_t = Horizon::Paper)]
    pub horizon: Horizon,
    /// Print one JSON object instead of tables (the wall time goes to stderr).
    #[arg(long)]
    pub json: bool,
    /// Write one CSV row per (learner, seed) to this file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the SVG figures (learning curves, G, learning times, distances, traces) here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also record every run as an MCAP file for Foxglove, in DIR/mcap/NAME-seedK.mcap (needs
    /// --out): a learner's learning session (the tests run in sessions of their own and are
    /// not recorded), a reference's test from the first start pose of the test arena.
    /// Recorded while the comparison runs; the results are the same as without it.
    #[arg(long, requires = "out")]
    pub mcap: bool,
    #[command(flatten)]
    pub readings: LearnerReadingArgs,
    #[command(flatten)]
    pub remedies: super::remedy::RemedyArgs,
    #[command(flatten)]
    pub suite: super::suite::SuiteTestArgs,
    /// How the Braitenberg reference's real-valued speeds (figure 3) become whole units.
    #[arg(long, value_enum, default_value_t = RoundingArg::Nearest)]
    pub braitenberg_rounding: RoundingArg,
    #[command(flatten)]
    pub sim: SimArgs,
}

impl CompareArgs {
    /// The settings these arguments select (the learners are `compare`'s subject, not a
    /// setting); a flag left out is the settings' default.
    pub fn settings(&self) -> CompareSettings {
        let defaults = CompareSettings::default();
        let test = defaults.criterion;
        CompareSettings {
            arena: self.arena.clone(),
            test_arena: self.test_arena.clone(),
            runs: self.runs,
            budget: self.budget,
            seed: self.seed,
            every: self.every.unwrap_or(defaults.every),
            criterion: CriterionSettings {
                test_moves: self.test_moves.unwrap_or(test.test_moves),
                max_collisions: self.max_collisions.unwrap_or(test.max_collisions),
                min_positive: self.min_positive.unwrap_or(test.min_positive),
                min_travel: self.min_travel.unwrap_or(test.min_travel),
            },
            horizon: self.horizon,
            // The figures and a suite need the curves and the learners the cells keep.
            curves: self.out.is_some() || self.suite.test_suite.is_some(),
            braitenberg_rounding: self.braitenberg_rounding.into(),
            readings: self.readings.settings(),
            sim: self.sim.settings(),
            remedies: self.remedies.to_settings(),
            ..defaults
        }
    }
}
