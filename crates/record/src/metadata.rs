//! What a recording says about the run it holds, typed: [`RunDescription`] is the `config`
//! entry of the `khepera` metadata record (as JSON), the same for every command but for its
//! own settings ([`CommandSettings`], tagged by `command`).
//!
//! Readers that take the record as strings and JSON (`khepera_rl.recording`, the official
//! MCAP reader) see the keys every recording has always had: `config.arena`, `config.seed`,
//! `config.sim`, `config.arbiter`, `config.reward`, `config.command` and the command's own
//! keys beside them.

use std::collections::BTreeMap;

use khepera_lab::compare::CompareConfig;
use khepera_lab::experiment::{RunConfig, TrainConfig};
use khepera_lab::report::ModelReport;
use khepera_sim::{Pose, RobotModel, SimConfig};
use qlearn::{Arbiter, RewardConfig};
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::recorder::RecordingInfo;

/// The full configuration of a recorded run (the metadata's `config`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunDescription {
    /// The arena's name (the arena itself is the metadata's `arena`).
    pub arena: String,
    /// The seed of the recorded run.
    pub seed: u64,
    /// The simulator's parameters (none for a serial robot).
    pub sim: Option<SimConfig>,
    /// The arbitration between the avoidance module and the forward behaviour.
    pub arbiter: Arbiter,
    /// The reinforcement function.
    pub reward: RewardConfig,
    /// The command that made the recording, and its own settings.
    #[serde(flatten)]
    pub command: CommandSettings,
}

impl RunDescription {
    /// The description of a run of `config` made by `command`: the command's own settings
    /// plus the arena, the seed, the simulator, the arbitration and the reinforcement function.
    pub fn of_run(config: &RunConfig, command: CommandSettings) -> Self {
        Self {
            arena: config.arena.name.clone(),
            seed: config.seed,
            sim: Some(config.sim.clone()),
            arbiter: config.arbiter,
            reward: config.reward,
            command,
        }
    }
}

/// The recording command's own settings, tagged by `command`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "command", rename_all = "kebab-case")]
pub enum CommandSettings {
    /// `khepera run --mcap`: the first seed's run.
    Run {
        /// `braitenberg`, `random` or `model`.
        controller: String,
        /// The saved model a `model` controller runs.
        model: Option<ModelReport>,
        /// Control steps per run.
        steps: u32,
        /// Runs (seeds) of the command; the recording holds the first.
        runs: usize,
    },
    /// `khepera train --mcap`: the first seed's learning and test.
    Train {
        /// The learner's name.
        learner: String,
        /// The training.
        train: TrainConfig,
        /// Runs (seeds) of the command; the recording holds the first.
        runs: usize,
    },
    /// `khepera compare --out DIR --mcap`: one cell.
    Compare {
        /// The learner or reference of the cell.
        subject: String,
        /// The comparison's settings.
        compare: CompareConfig,
    },
    /// `khepera control --mcap`: the real-time loop's scored moves.
    Control(ControlSettings),
    /// `khepera bench-record`: the measured run.
    BenchRecord {
        /// Control steps.
        steps: u32,
    },
}

impl CommandSettings {
    /// The command's name, as the metadata's `command` gives it.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Run { .. } => "run",
            Self::Train { .. } => "train",
            Self::Compare { .. } => "compare",
            Self::Control(_) => "control",
            Self::BenchRecord { .. } => "bench-record",
        }
    }
}

/// `khepera control`'s settings in a recording.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControlSettings {
    /// The robot, as `--robot` names it.
    pub robot: String,
    /// The robot whose geometry the odometry and the simulator use (absent from recordings
    /// made before it was written).
    #[serde(default)]
    pub robot_model: Option<RobotModel>,
    /// The control period, ms.
    pub period_ms: f64,
    /// What the recording's time is.
    pub time: String,
    /// Where the pose comes from.
    pub pose: PoseSource,
    /// `braitenberg`, `random` or `model`.
    pub controller: String,
    /// The saved model a `model` controller runs.
    pub model: Option<ModelReport>,
    /// Whether the avoidance module learns online.
    pub learn: bool,
    /// The cycles asked for, if bounded.
    pub cycles: Option<u64>,
}

/// The pose of a `control` recording: odometry, dead-reckoned from the wheels' counters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseSource {
    /// `odometry`.
    pub source: String,
    /// The pose odometry starts from.
    pub start: Pose,
    /// Where that start comes from, in words.
    pub start_from: String,
    /// The wheel base it integrates with, mm.
    pub wheel_base_mm: f32,
    /// The wheel travel per encoder count, mm.
    pub mm_per_pulse: f32,
}

/// What [`crate::METADATA_NAME`] holds beyond the configuration: units of the channels.
const UNITS: &str = "foxglove topics in metres and radians; /step.indicators distance in mm";

/// The `khepera` metadata record of `info`: `config` ([`RunDescription`]), `arena` and `sim`
/// as JSON, `seed`, `version`, `command`, `note` and `units`.
pub(crate) fn record(info: &RecordingInfo<'_>) -> Result<BTreeMap<String, String>, Error> {
    let mut metadata = BTreeMap::new();
    metadata.insert("config".to_string(), serde_json::to_string(info.config)?);
    metadata.insert("arena".to_string(), serde_json::to_string(info.arena)?);
    metadata.insert("sim".to_string(), serde_json::to_string(info.sim)?);
    metadata.insert("seed".to_string(), info.config.seed.to_string());
    metadata.insert("version".to_string(), info.version.to_string());
    metadata.insert(
        "command".to_string(),
        info.config.command.name().to_string(),
    );
    metadata.insert("note".to_string(), info.note.to_string());
    metadata.insert("units".to_string(), UNITS.into());
    Ok(metadata)
}
