//! The command line, as clap types. Parsing only: [`crate::commands`] turns these into
//! settings.

pub mod arenas;
pub mod compare;
pub mod control;
pub mod inspect;
pub mod live;
pub mod readings;
pub mod remedy;
pub mod suite;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use khepera_lab::learners::LearnerKind;
use khepera_lab::settings::{CriterionSettings, RunSettings, TrainCommandSettings, TrainSettings};
use readings::{LearnerReadingArgs, RoundingArg, SimArgs};

/// Reproduce Touzet's "Neural reinforcement learning for behaviour synthesis" with a
/// simulated (or real) Khepera robot.
///
/// The robot moves forward while no sensor reads 0.2 or more; otherwise an avoidance module
/// acts: the Braitenberg vehicle, a random baseline, or a learner. Every move of the avoidance
/// module is reinforced (+1 avoiding, -1 collision, 0 otherwise) and counted in the paper's
/// indicators L+, L-, G and the distance covered.
#[derive(Debug, Parser)]
#[command(
    name = "khepera",
    version,
    propagate_version = true,
    max_term_width = 100
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a fixed controller (or a saved model) and print the paper's indicators.
    ///
    /// Example: `khepera run --controller braitenberg --arena a4 --runs 7 --trace a4.svg`
    Run(RunArgs),
    /// Train a learner in the simulator, test it with exploration off, and save it.
    ///
    /// Example: `khepera train --learner som` (Q-KOHON, 100 learning moves, 7 runs; then the
    /// better of som and som-qvec under `--recipe forward`, beside the Braitenberg vehicle and
    /// the random controller, in a4, maze and table).
    Train(TrainArgs),
    /// Drive a robot in real time: every period read the sensors, move forward or avoid,
    /// (optionally) learn, and command the wheels; then print the timing and the indicators.
    ///
    /// Example: `khepera control --robot serial:/dev/ttyUSB0@38400 --controller braitenberg`
    Control(control::ControlArgs),
    /// Serve the simulator as a virtual Khepera speaking the robot's serial protocol on a
    /// pseudo-terminal (its path is the first line printed).
    ///
    /// Example: `khepera serve --pty --lockstep`, then `khepera control --robot serial:PATH`
    Serve(control::ServeArgs),
    /// List the built-in arenas and the styles of generated ones, or show one arena.
    ///
    /// Example: `khepera arenas gen:rooms:3 --svg rooms-3.svg`
    Arenas(arenas::ArenasArgs),
    /// Show the simulated IR sensors' response: the paper's figure 2 (a pen rotating 2 cm
    /// from the body) and each sensor's reading versus the distance of a wall.
    SensorResponse(SensorResponseArgs),
    /// Measure the simulator's speed: the Braitenberg vehicle in `a4`, then in a 2 x 2 m
    /// generated arena, control steps per second of wall clock and of CPU time (on a loaded
    /// machine the CPU figure is the steadier).
    BenchSim(BenchSimArgs),
    /// Measure what recording costs on this machine: the Braitenberg vehicle in `a4` run
    /// plainly and recorded to an MCAP file (`--mcap`), alternately, wall and CPU time.
    ///
    /// The project's target for recordings is a recorded run within 2x of the plain run (not
    /// met at full simulator speed: docs/PERFORMANCE.md says why). Prints each median, the
    /// ratios, the CPU of the control loop and of the recorder's writer thread, and the floor
    /// the CPU time sets on the wall time on this machine's cores.
    ///
    /// Example: `khepera bench-record --steps 5000 --repeats 9`
    BenchRecord(BenchRecordArgs),
    /// Compare every learner under one objective learning criterion (figures 25, 45, 46):
    /// real moves until a frozen test passes, updates, memory, learning time, the behaviour
    /// after learning, and each learner's speed-up over look-up-table Q-learning.
    ///
    /// Example: `khepera compare --runs 30 --out figures/`
    Compare(compare::CompareArgs),
    /// Draw the path of a recording (from the `--mcap` of `run`, `train`, `control` or
    /// `compare`) over its arena, like the paper's figures 5, 12 and 40: from the recorded data,
    /// not from a re-run.
    ///
    /// Example: `khepera trace a4.mcap --svg a4.svg`
    Trace(TraceArgs),
    /// Print what a model file (from `khepera train --save`) holds: the learner, its learned
    /// moves and memory, then its table (the greedy action per situation seen), a map learner's
    /// 4 x 4 map (each neurone's sensor weights, action and Q) or the networks' weights.
    ///
    /// Example: `khepera inspect som.kmodel --svg som-map.svg` (figure 42 for Q-KOHON).
    Inspect(inspect::InspectArgs),
}

/// The arena, seeds and repetitions shared by the experiment commands.
#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// A built-in arena (see `khepera arenas`), the path of an arena TOML file, or a generated
    /// arena's spec (`gen:STYLE:SEED[:WxH]`, e.g. `gen:clutter:7`).
    #[arg(long, default_value = khepera_lab::settings::DEFAULT_ARENA, value_name = "NAME|PATH")]
    pub arena: String,
    /// Seed of the first run; run k uses seed + k. Every random choice derives from it.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Number of independent runs, averaged (the paper averages 5 to 7).
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=i64::from(khepera_lab::settings::MAX_RUNS)))]
    pub runs: u32,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub sim: SimArgs,
}

impl ExperimentArgs {
    /// The arena `--arena` names.
    pub fn resolve_arena(&self) -> anyhow::Result<khepera_sim::Arena> {
        resolve_arena("arena", &self.arena)
    }
}

/// The arena `name` (built-in or a TOML file) of `what` (`arena`, `--test-arena`), or an error
/// naming both.
pub fn resolve_arena(what: &str, name: &str) -> anyhow::Result<khepera_sim::Arena> {
    use anyhow::Context;
    khepera_sim::Arena::resolve(name).with_context(|| format!("cannot use {what} `{name}`"))
}

/// A setting out of its range, named as its flag is (`min-travel` for `min_travel`).
pub fn flag_error(e: khepera_lab::settings::SettingsError) -> anyhow::Error {
    anyhow::anyhow!(
        "invalid setting `{}`: {}",
        e.field.replace('_', "-"),
        e.reason
    )
}

/// `khepera run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The avoidance controller.
    #[arg(long, value_enum, default_value_t = ControllerArg::Braitenberg)]
    pub controller: ControllerArg,
    /// The model file to run with `--controller model` (written by `khepera train --save`).
    #[arg(long, value_name = "FILE")]
    pub model: Option<PathBuf>,
    /// Control steps per run (200 ms of robot time each).
    #[arg(long, default_value_t = RunSettings::default().steps, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Draw the first run's path over the arena as an SVG, like the paper's figure 5.
    #[arg(long, value_name = "SVG")]
    pub trace: Option<PathBuf>,
    /// Record the first run (its seed) as an MCAP file for Foxglove: arena, pose, sensors,
    /// command, reward, behaviour, indicators, at robot time. Recorded as it runs; the results
    /// are the same as without it.
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// The first run, live (see --live).
    #[command(flatten)]
    pub live: live::SimLiveArgs,
    /// How the Braitenberg vehicle's real-valued speeds (figure 3) become whole units.
    #[arg(long, value_enum, default_value_t = RoundingArg::Nearest)]
    pub braitenberg_rounding: RoundingArg,
    /// Run a `--model` learned for another robot than `--robot-model` (refused otherwise).
    #[arg(long)]
    pub allow_other_robot: bool,
    #[command(flatten)]
    pub remedies: remedy::RemedyArgs,
    #[command(flatten)]
    pub experiment: ExperimentArgs,
}

impl RunArgs {
    /// The settings these arguments select, for the runs of `seeds` (`--seed` and `--runs`).
    pub fn settings(&self, seeds: Vec<u64>) -> RunSettings {
        RunSettings {
            arena: self.experiment.arena.clone(),
            seeds: Some(seeds),
            steps: self.steps,
            braitenberg_rounding: self.braitenberg_rounding.into(),
            sim: self.experiment.sim.settings(),
            remedies: self.remedies.to_settings(),
            ..RunSettings::default()
        }
    }
}

/// The controllers `run` can drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ControllerArg {
    /// The Braitenberg vehicle of figure 3 (the paper's benchmark).
    Braitenberg,
    /// A uniformly random choice among the 25 tabular actions (figure 14's baseline).
    Random,
    /// A saved learner (see --model), run greedily without learning.
    Model,
}

/// `khepera train`.
#[derive(Debug, Args)]
pub struct TrainArgs {
    /// The learner.
    #[arg(long, value_parser = learner_parser())]
    pub learner: LearnerKind,
    /// Learning moves (avoidance moves learned from) per run; exploration fades to zero over
    /// them. Default: the paper's budget for the learner (qtable 4000, hamming/cluster 2000,
    /// dyna 1000, mlp 500, som and som-qvec 100, qcon 4000).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub iterations: Option<u32>,
    /// Avoidance moves of the test after learning (exploration off, learning frozen).
    #[arg(long, default_value_t = TrainSettings::default().test_moves, value_parser = clap::value_parser!(u32).range(1..))]
    pub test_moves: u32,
    /// Test frozen in this arena instead (a built-in name or a TOML file): the learner learns
    /// in --arena, then its test, and the learned criterion's test, start from this arena's
    /// start poses, where it has never been.
    #[arg(long, value_name = "NAME|PATH")]
    pub test_arena: Option<String>,
    /// The learned criterion (as `khepera compare`'s, reported after the test for each run) asks
    /// for a mean net forward distance per test run of at least this share of the Braitenberg
    /// vehicle's in the same sessions; 0 drops the requirement (L- and L+ alone). Default 0.5.
    #[arg(long, value_name = "SHARE")]
    pub min_travel: Option<f32>,
    /// Save the trained model here (with several runs, one file per run: NAME-run1.EXT, ...).
    #[arg(long, value_name = "FILE")]
    pub save: Option<PathBuf>,
    /// Record the first run's training and test (its seed) as an MCAP file for Foxglove, the
    /// learner's Q value and winning unit included. Recorded as it runs; the results are the
    /// same as without it.
    #[arg(long, value_name = "FILE")]
    pub mcap: Option<PathBuf>,
    /// The first run's training and test, live (see --live).
    #[command(flatten)]
    pub live: live::SimLiveArgs,
    /// Map learners only (som, som-qvec): record every neurone's Q after each learning move of
    /// every run (figures 43 and 44; som-qvec's Q of a neurone is that of its greedy action); with --json each run gets `neuron_q` (16 values per move) and `mean_q`.
    #[arg(long)]
    pub record_q: bool,
    #[command(flatten)]
    pub readings: LearnerReadingArgs,
    #[command(flatten)]
    pub remedies: remedy::RemedyArgs,
    #[command(flatten)]
    pub suite: suite::SuiteArgs,
    #[command(flatten)]
    pub experiment: ExperimentArgs,
}

impl TrainArgs {
    /// The settings these arguments select (the learner is `train`'s subject, not a
    /// setting); the learned criterion reported after the test is `compare`'s, with
    /// `--min-travel`.
    pub fn settings(&self) -> TrainCommandSettings {
        let e = &self.experiment;
        let criterion = CriterionSettings::default();
        TrainCommandSettings {
            arena: e.arena.clone(),
            test_arena: self.test_arena.clone(),
            seed: e.seed,
            runs: e.runs,
            train: TrainSettings {
                iterations: self.iterations,
                test_moves: self.test_moves,
                ..TrainSettings::default()
            },
            criterion: CriterionSettings {
                min_travel: self.min_travel.unwrap_or(criterion.min_travel),
                ..criterion
            },
            readings: self.readings.settings(),
            sim: e.sim.settings(),
            remedies: self.remedies.to_settings(),
        }
    }
}

/// The learner names `train` accepts, with their descriptions in `--help`: built from
/// [`LearnerKind`] itself, so that a new learner needs no second list here.
fn learner_parser() -> impl clap::builder::TypedValueParser<Value = LearnerKind> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        LearnerKind::ALL.map(|k| PossibleValue::new(k.name()).help(k.description())),
    )
    .try_map(|name| LearnerKind::from_name(&name).ok_or("unknown learner"))
}

/// `khepera sensor-response`.
#[derive(Debug, Args)]
pub struct SensorResponseArgs {
    /// Also draw figure 2 as an SVG.
    #[arg(long, value_name = "SVG")]
    pub svg: Option<PathBuf>,
    /// The robot simulated (khepera1 or epuck).
    #[arg(long, default_value = "khepera1", value_name = "MODEL", value_parser = readings::parse_robot_model)]
    pub robot_model: khepera_sim::RobotModel,
}

/// `khepera trace`.
#[derive(Debug, Args)]
pub struct TraceArgs {
    /// The recording (an MCAP file written by `--mcap`; a torn one reads up to its last
    /// completed chunk).
    #[arg(value_name = "FILE.mcap")]
    pub recording: PathBuf,
    /// The SVG to write.
    #[arg(long, value_name = "SVG")]
    pub svg: PathBuf,
    /// Draw only the first N recorded poses.
    #[arg(long, value_name = "N")]
    pub max_poses: Option<usize>,
}

/// `khepera bench-record`.
#[derive(Debug, Args)]
pub struct BenchRecordArgs {
    /// Control steps per run (the criterion bench `record` uses 5,000).
    #[arg(long, default_value_t = 5_000, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// Plain and recorded runs to time, each (after one untimed warm-up of each); the medians
    /// are printed.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeats: u32,
    /// Keep the last recording at this path (by default it is written to the temporary
    /// directory and removed).
    #[arg(long, value_name = "FILE")]
    pub keep: Option<PathBuf>,
}

/// `khepera bench-sim`.
#[derive(Debug, Args)]
pub struct BenchSimArgs {
    /// Control steps to time.
    #[arg(long, default_value_t = 200_000, value_parser = clap::value_parser!(u32).range(1..))]
    pub steps: u32,
    /// The robot simulated (khepera1 or epuck).
    #[arg(long, default_value = "khepera1", value_name = "MODEL", value_parser = readings::parse_robot_model)]
    pub robot_model: khepera_sim::RobotModel,
}
