//! `khepera control --mcap`: the control loop's scored moves, recorded as they happen.
//!
//! The recording is an [`Observer`] of the loop, so it sees exactly the moves the loop
//! scored, from the thread that runs it, after each cycle's speed command. Its time is robot
//! time: move `k` ends at `k × period` (the cycle grid, not wall time; a cycle that overran
//! still counts one period). Its pose is odometry: dead-reckoned from the wheels' position
//! counters ([`Odometry`]), from the simulator's start pose for a simulated robot (so the
//! path is drawn over its arena) and from the origin of an empty arena frame for a serial one
//! (the real robot has no absolute pose, and its surroundings are unknown).

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;
use khepera_lab::report::ModelReport;
use khepera_record::{
    CommandSettings, LiveOptions, Phase, PoseSource, RecordSummary, Recorder, RecordingInfo,
    RunDescription, ScoredMove,
};
use khepera_robot::Odometry;
use khepera_robot::control::{CycleRecord, ObserverError};
use khepera_sim::{Arena, Pose, RobotModel, SimConfig};
use qlearn::{Arbiter, Learner, Observer, RewardConfig};

/// The program's version, as written in recordings.
const VERSION: &str = env!("CARGO_PKG_VERSION");

/// What the recording says about the run, besides the loop's own configuration.
pub struct RecordedRun<'a> {
    /// The robot, as `--robot` names it.
    pub robot: &'a str,
    /// The arena the pose is drawn in: the simulated robot's, or an empty one.
    pub arena: &'a Arena,
    /// The simulator's parameters, for a simulated robot.
    pub sim: Option<&'a SimConfig>,
    /// Where the odometry starts.
    pub start: Pose,
    /// The robot whose wheel base and encoder the odometry integrates with.
    pub model: RobotModel,
    /// The control period.
    pub period: Duration,
    /// The learner or controller on `/step.learner` (`qtable`, `braitenberg`, ...).
    pub name: &'a str,
    /// The seed.
    pub seed: u64,
    /// `braitenberg`, `random` or `model`.
    pub controller: &'a str,
    /// The saved model a `model` controller runs.
    pub model_file: Option<ModelReport>,
    /// Whether the avoidance module learns online.
    pub learn: bool,
    /// The cycles asked for, if bounded.
    pub cycles: Option<u64>,
    /// The loop's arbitration.
    pub arbiter: Arbiter,
    /// The loop's reinforcement function.
    pub reward: RewardConfig,
}

/// The arena of a serial robot's recording: no walls, no obstacles (its surroundings are
/// unknown), one start at the origin, heading +x.
pub fn unknown_arena() -> Arena {
    Arena {
        name: "unknown".to_owned(),
        walls: Vec::new(),
        obstacles: Vec::new(),
        starts: vec![Pose::new(0.0, 0.0, 0.0)],
    }
}

/// A recording in progress: the recorder, the odometry and the first error it met.
pub struct ControlRecording {
    recorder: Recorder,
    /// The file (none for a live view alone).
    path: Option<PathBuf>,
    name: String,
    start: Pose,
    /// The robot's wheel base and wheel travel per encoder count (mm).
    geometry: (f64, f64),
    odometry: Option<Odometry>,
    moves: u64,
    failed: Option<String>,
}

impl ControlRecording {
    /// Creates `path` and starts the live view `live` (one of them at least), and records the
    /// start (the arena, the robot at `run.start`), before the robot moves: an unwritable file
    /// or a busy port fails here. The live view gets every move, at the robot's pace.
    pub fn create(
        path: Option<&Path>,
        live: Option<&LiveOptions>,
        run: &RecordedRun<'_>,
    ) -> anyhow::Result<Self> {
        // The start as the odometry holds it: its heading in (-π, π].
        let start = Odometry::new(run.start, [0, 0]).pose();
        let (wheel_base_mm, mm_per_pulse) = (
            run.model.sim_config().drive.wheel_base_mm,
            run.model.mm_per_pulse(),
        );
        let period_ms = run.period.as_secs_f64() * 1e3;
        let simulated = run.sim.is_some();
        let origin = if simulated {
            "from the simulator's start pose (each cycle runs one simulator control step, \
             config.sim.control_step_s, whatever the period)"
        } else {
            "from the origin of an empty arena frame (heading +x): the real robot has no \
             absolute pose and its surroundings are unknown"
        };
        let note = format!(
            "khepera control on {}: every scored move at robot time (move k ends at k × \
             {period_ms} ms, the cycle grid, not wall time); the pose is dead-reckoned from the \
             wheels' position counters ({wheel_base_mm} mm wheel base, {mm_per_pulse} mm per \
             pulse) {origin}; odometry drifts, so it is the robot's belief, not where it went",
            run.robot
        );
        let config = RunDescription {
            arena: run.arena.name.clone(),
            seed: run.seed,
            sim: run.sim.cloned(),
            arbiter: run.arbiter,
            reward: run.reward,
            command: CommandSettings::Control(khepera_record::ControlSettings {
                robot: run.robot.to_owned(),
                robot_model: Some(run.model),
                period_ms,
                time: "robot time: move k ends at k × period_ms (not wall time)".to_owned(),
                pose: PoseSource {
                    source: "odometry".to_owned(),
                    start,
                    start_from: if simulated {
                        "the simulator's start pose"
                    } else {
                        "the origin"
                    }
                    .to_owned(),
                    wheel_base_mm,
                    mm_per_pulse,
                },
                controller: run.controller.to_owned(),
                model: run.model_file.clone(),
                learn: run.learn,
                cycles: run.cycles,
            }),
        };
        // The recorder stamps what a move acted on one control step before its end: here
        // that step is the period. The simulator's own parameters are in `config.sim`.
        let mut sim = run.sim.cloned().unwrap_or_default();
        sim.control_step_s = run.period.as_secs_f64() as f32;
        let info = RecordingInfo {
            arena: run.arena,
            sim: &sim,
            config: &config,
            version: VERSION,
            note: &note,
        };
        let what = path.map_or("the live view".into(), |p| p.display().to_string());
        let mut recorder = crate::commands::trace::recorder_of(path, live, &info)?;
        recorder
            .record_start(0, Some(&start))
            .and_then(|()| recorder.flush())
            .with_context(|| format!("cannot record to {what}"))?;
        Ok(Self {
            recorder,
            path: path.map(Path::to_path_buf),
            name: run.name.to_owned(),
            start,
            geometry: (f64::from(wheel_base_mm), f64::from(mm_per_pulse)),
            odometry: None,
            moves: 0,
            failed: None,
        })
    }

    /// The file, if any.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The file or the live view, for messages.
    fn what(&self) -> String {
        self.path
            .as_ref()
            .map_or("the live view".into(), |p| p.display().to_string())
    }

    /// Moves recorded.
    pub fn moves(&self) -> u64 {
        self.moves
    }

    /// The first error met while recording, if any.
    pub fn failed(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    /// Writes the summary and the footer, and renames the partial file over `--mcap`.
    pub fn finish(self) -> anyhow::Result<RecordSummary> {
        let what = self.what();
        self.recorder
            .finish()
            .with_context(|| format!("cannot finish the recording {what}"))
    }

    /// Writes the summary and the footer but leaves the recording in its partial file (a
    /// failed run: the file `--mcap` names stays as it was); returns that file's path.
    pub fn finish_kept_partial(self) -> anyhow::Result<(RecordSummary, Option<PathBuf>)> {
        let what = self.what();
        let (summary, partial) = self
            .recorder
            .finish_partial()
            .with_context(|| format!("cannot finish the recording {what}"))?;
        Ok((summary, partial.map(|p| p.path().to_path_buf())))
    }

    fn record(
        &mut self,
        r: &CycleRecord,
        learner: Option<&dyn Learner>,
    ) -> Result<(), khepera_record::Error> {
        let start = self.start;
        let (wheel_base_mm, mm_per_pulse) = self.geometry;
        let odometry = self.odometry.get_or_insert_with(|| {
            Odometry::with_geometry(start, r.counters[0], wheel_base_mm, mm_per_pulse)
        });
        let pose = odometry.update(r.counters[1]);
        let scored = ScoredMove {
            end_ns: r.end_ns,
            situation: &r.situation,
            command: r.command,
            behaviour: r.behaviour,
            reflex: None,
            reward: r.reward,
            pose: Some(&pose),
            indicators: &r.indicators,
            phase: if r.learning {
                Phase::Learning
            } else {
                Phase::Run
            },
            updates: r.updates,
            explore: r.learning,
        };
        self.recorder.record_move(&scored, &self.name, learner)
    }
}

impl Observer<CycleRecord> for ControlRecording {
    type Error = ObserverError;

    fn step(
        &mut self,
        r: &CycleRecord,
        learner: Option<&dyn Learner>,
    ) -> Result<(), ObserverError> {
        match self.record(r, learner) {
            Ok(()) => {
                self.moves += 1;
                Ok(())
            }
            Err(e) => {
                let message = format!("cannot record to {}: {e}", self.what());
                self.failed.get_or_insert_with(|| message.clone());
                Err(message.into())
            }
        }
    }
}
