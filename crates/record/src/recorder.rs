//! The recorder: one MCAP file per recorded run.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{Seek, Write};
use std::path::Path;

use khepera_lab::Phase;
use khepera_sim::{Arena, Pose, SimConfig};
use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use qlearn::{Behaviour, Indicators, Reward, Situation, WheelCommand};
use serde::Serialize;

use crate::foxglove::{
    self, ARENA_FRAME, FoxPose, FrameTransform, PoseInFrame, ROBOT_FRAME, RobotScene, Time,
};
use crate::{Error, METADATA_NAME, schemas, topics};

/// What the avoidance module was after a step (the `/learner` channel).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LearnerState<'a> {
    /// Learner or controller name (`qtable`, `som`, `braitenberg`, ...).
    pub name: &'a str,
    /// The phase.
    pub phase: Phase,
    /// Real moves learned from so far.
    pub iterations: u32,
    /// Learning updates so far.
    pub updates: u64,
    /// Whether exploration was on.
    pub explore: bool,
    /// The Q value the learner holds for the performed command in the step's situation, after
    /// the step's learning update ([`qlearn::Learner::assess`]); none for fixed controllers
    /// and the competitive MLP.
    pub q_value: Option<f32>,
    /// Where that Q value is held: Q-KOHON's winning neurone (0-15), QCON's network per
    /// action (0-24), a table's entry (`25 · situation code + action`).
    pub unit: Option<u32>,
}

impl<'a> LearnerState<'a> {
    /// The state of a fixed controller named `name`.
    pub fn fixed(name: &'a str) -> Self {
        Self {
            name,
            phase: Phase::Run,
            iterations: 0,
            updates: 0,
            explore: false,
            q_value: None,
            unit: None,
        }
    }
}

/// One control step to record, wherever it came from (the simulator or a robot).
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Robot time at the end of the step, ns.
    pub end_ns: u64,
    /// The readings the step acted on.
    pub situation: &'a Situation,
    /// The command executed.
    pub command: WheelCommand,
    /// The behaviour that acted.
    pub behaviour: Behaviour,
    /// The reinforcement of the move.
    pub reward: Reward,
    /// The robot's pose after the step, when it is known (the simulator's; a robot without
    /// a pose estimate records none, and `/tf` and `/robot/pose` stay silent).
    pub pose: Option<&'a Pose>,
    /// The running indicators after the step.
    pub indicators: &'a Indicators,
    /// The avoidance module's state after the step.
    pub learner: LearnerState<'a>,
}

/// What a recording says about itself (the `khepera` metadata record).
#[derive(Debug, Clone, Copy)]
pub struct RecordingInfo<'a> {
    /// The arena (written in full to the metadata, and drawn on `/arena`).
    pub arena: &'a Arena,
    /// The simulator's parameters: the control step and the sensors drawn on `/robot`.
    pub sim: &'a SimConfig,
    /// The full configuration of the run, as JSON.
    pub config: &'a serde_json::Value,
    /// The seed of the recorded run.
    pub seed: u64,
    /// The program's version.
    pub version: &'a str,
    /// The command that made the recording (`run`, `train`, `control`, ...).
    pub command: &'a str,
    /// What the recording holds, in one sentence.
    pub note: &'a str,
}

/// How the file is written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordOptions {
    /// Target uncompressed chunk size, bytes. Small chunks complete often, so a killed run
    /// loses little.
    pub chunk_size: u64,
    /// Also close the chunk and flush the file every this many control steps (0: never).
    pub flush_every_steps: u32,
    /// zstd level (1, the fastest, by default; 0: zstd's default, 3).
    pub compression_level: u32,
    /// Compress the chunks (zstd). Off only to measure what compression costs.
    pub compress: bool,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            chunk_size: 32 * 1024,
            flush_every_steps: 50,
            compression_level: 1,
            compress: true,
        }
    }
}

/// What [`Recorder::finish`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordSummary {
    /// Control steps recorded.
    pub steps: u64,
    /// Messages written, on every channel.
    pub messages: u64,
    /// Chunks written.
    pub chunks: usize,
}

/// The channel ids, in [`topics::ALL`] order.
#[derive(Debug, Clone, Copy)]
struct Channels {
    arena: u16,
    robot: u16,
    tf: u16,
    pose: u16,
    sensors: u16,
    command: u16,
    reward: u16,
    behaviour: u16,
    learner: u16,
    indicators: u16,
}

#[derive(Serialize)]
struct SensorsMsg<'a> {
    readings: &'a [f32; 8],
    max: f32,
    detected: bool,
}

#[derive(Serialize)]
struct CommandMsg {
    left: i16,
    right: i16,
}

#[derive(Serialize)]
struct RewardMsg {
    value: i8,
    name: &'static str,
    counted: bool,
}

#[derive(Serialize)]
struct BehaviourMsg {
    behaviour: &'static str,
    avoidance: u8,
}

#[derive(Serialize)]
struct IndicatorsMsg {
    l_plus: f32,
    l_minus: f32,
    g: f32,
    distance_mm: f32,
    avoidance_moves: u32,
    steps: u32,
    positive: u32,
    negative: u32,
    encounters: u32,
}

/// The name of a reward on `/reward`.
pub fn reward_name(reward: Reward) -> &'static str {
    match reward {
        Reward::Negative => "negative",
        Reward::Zero => "zero",
        Reward::Positive => "positive",
    }
}

/// Records a run, one control step at a time, into an MCAP file (chunked, zstd-compressed,
/// JSON messages with JSON Schemas). Call [`Recorder::finish`] at the end: it writes the summary
/// and the footer; a file whose recorder was never finished (a killed run) still holds every
/// chunk completed before.
pub struct Recorder<W: Write + Seek = File> {
    writer: Writer<W>,
    channels: Channels,
    robot: RobotScene,
    /// The ray levels last published on `/robot`.
    lit: Option<[u8; 8]>,
    detection_threshold: f32,
    step_ns: u64,
    options: RecordOptions,
    steps: u64,
    messages: u64,
    sequence: u32,
    buffer: Vec<u8>,
}

impl Recorder<File> {
    /// Creates `path` and starts a recording with the default options.
    pub fn create(path: &Path, info: &RecordingInfo<'_>) -> Result<Self, Error> {
        Self::create_with(path, info, RecordOptions::default())
    }

    /// Creates `path` and starts a recording with `options`.
    pub fn create_with(
        path: &Path,
        info: &RecordingInfo<'_>,
        options: RecordOptions,
    ) -> Result<Self, Error> {
        let file = File::create(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        Self::new(file, info, options)
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// Starts a recording into `w`: the metadata, the schemas and channels, and the arena scene
    /// at time 0.
    pub fn new(w: W, info: &RecordingInfo<'_>, options: RecordOptions) -> Result<Self, Error> {
        let mut writer = WriteOptions::new()
            .compression(options.compress.then_some(Compression::Zstd))
            .compression_level(options.compression_level)
            .compression_threads(0)
            .chunk_size(Some(options.chunk_size))
            .profile("")
            .library(format!("khepera-record {}", env!("CARGO_PKG_VERSION")))
            .create(w)?;
        let mut metadata = BTreeMap::new();
        metadata.insert("config".to_string(), serde_json::to_string(info.config)?);
        metadata.insert("arena".to_string(), serde_json::to_string(info.arena)?);
        metadata.insert("sim".to_string(), serde_json::to_string(info.sim)?);
        metadata.insert("seed".to_string(), info.seed.to_string());
        metadata.insert("version".to_string(), info.version.to_string());
        metadata.insert("command".to_string(), info.command.to_string());
        metadata.insert("note".to_string(), info.note.to_string());
        metadata.insert(
            "units".to_string(),
            "foxglove topics in metres and radians; /indicators distance in mm".into(),
        );
        writer.write_metadata(&Metadata {
            name: METADATA_NAME.to_string(),
            metadata,
        })?;
        let mut ids = [0u16; topics::ALL.len()];
        for (k, (topic, schema_name)) in topics::ALL.iter().enumerate() {
            let schema = schemas::by_name(schema_name).expect("every topic's schema is embedded");
            let schema_id = writer.add_schema(schema_name, "jsonschema", schema.as_bytes())?;
            ids[k] = writer.add_channel(schema_id, topic, "json", &BTreeMap::new())?;
        }
        let channels = Channels {
            arena: ids[0],
            robot: ids[1],
            tf: ids[2],
            pose: ids[3],
            sensors: ids[4],
            command: ids[5],
            reward: ids[6],
            behaviour: ids[7],
            learner: ids[8],
            indicators: ids[9],
        };
        let step_ns = ((f64::from(info.sim.control_step_s) * 1e6).round() as u64) * 1_000;
        let mut recorder = Self {
            writer,
            channels,
            robot: RobotScene::new(info.sim.body.radius_mm, &info.sim.sensor),
            lit: None,
            detection_threshold: qlearn::Arbiter::default().detection_threshold,
            step_ns,
            options,
            steps: 0,
            messages: 0,
            sequence: 0,
            buffer: Vec::with_capacity(4096),
        };
        if let Some(threshold) = info
            .config
            .pointer("/arbiter/detection_threshold")
            .and_then(|v| v.as_f64())
        {
            recorder.detection_threshold = threshold as f32;
        }
        let scene = foxglove::arena_scene(info.arena, Time::from_ns(0));
        recorder.write(recorder.channels.arena, 0, &scene)?;
        Ok(recorder)
    }

    /// The robot time of one control step, ns (the simulator's `control_step_s`, to the µs).
    pub fn step_ns(&self) -> u64 {
        self.step_ns
    }

    fn write<T: Serialize>(
        &mut self,
        channel_id: u16,
        log_time: u64,
        message: &T,
    ) -> Result<(), Error> {
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, message)?;
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        self.writer.write_to_known_channel(&header, &self.buffer)?;
        self.messages += 1;
        Ok(())
    }

    fn write_pose(&mut self, ns: u64, pose: &Pose) -> Result<(), Error> {
        let timestamp = Time::from_ns(ns);
        let fox = FoxPose::of_robot(pose);
        let tf = FrameTransform {
            timestamp,
            parent_frame_id: ARENA_FRAME,
            child_frame_id: ROBOT_FRAME,
            translation: fox.position,
            rotation: fox.orientation,
        };
        self.write(self.channels.tf, ns, &tf)?;
        self.write(
            self.channels.pose,
            ns,
            &PoseInFrame {
                timestamp,
                frame_id: ARENA_FRAME,
                pose: fox,
            },
        )
    }

    /// Records the start at robot time `ns` (usually 0): the robot on `/robot` (its body,
    /// entity `robot`, and its unlit rays, entity `rays`) and, when it is known, its pose on
    /// `/tf` and `/robot/pose`.
    pub fn record_start(&mut self, ns: u64, pose: Option<&Pose>) -> Result<(), Error> {
        if let Some(pose) = pose {
            self.write_pose(ns, pose)?;
        }
        let scene = self.robot.body(Time::from_ns(ns));
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, scene)?;
        self.write_buffer(self.channels.robot, ns)?;
        self.write_rays(ns, [0; 8])
    }

    fn write_rays(&mut self, ns: u64, levels: [u8; 8]) -> Result<(), Error> {
        let scene = self.robot.rays(Time::from_ns(ns), &levels);
        self.buffer.clear();
        serde_json::to_writer(&mut self.buffer, scene)?;
        self.lit = Some(levels);
        self.write_buffer(self.channels.robot, ns)
    }

    fn write_buffer(&mut self, channel_id: u16, log_time: u64) -> Result<(), Error> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        self.writer.write_to_known_channel(&header, &self.buffer)?;
        self.messages += 1;
        Ok(())
    }

    /// Records one control step: what the step acted on (`/sensors`, `/behaviour`, `/command`)
    /// is stamped at the step's start, `end_ns` minus one control step; what it led to (`/tf`,
    /// `/robot/pose`, `/reward`, `/indicators`, `/learner`) at `end_ns`. On `/robot`, the `rays`
    /// entity (the rays lit by the readings, in tenths) is republished at the step's start only
    /// when a ray's level changes: entities persist in Foxglove until replaced.
    pub fn record_step(&mut self, step: &StepRecord<'_>) -> Result<(), Error> {
        let end = step.end_ns;
        let start = end.saturating_sub(self.step_ns);
        let c = self.channels;
        let max = step.situation.iter().copied().fold(0.0f32, f32::max);
        let detected = max >= self.detection_threshold;
        self.write(
            c.sensors,
            start,
            &SensorsMsg {
                readings: step.situation,
                max,
                detected,
            },
        )?;
        let avoidance = step.behaviour == Behaviour::Avoidance;
        let behaviour = BehaviourMsg {
            behaviour: if avoidance { "avoidance" } else { "forward" },
            avoidance: u8::from(avoidance),
        };
        self.write(c.behaviour, start, &behaviour)?;
        self.write(
            c.command,
            start,
            &CommandMsg {
                left: step.command.left,
                right: step.command.right,
            },
        )?;
        let levels = RobotScene::levels(step.situation);
        if self.lit != Some(levels) {
            self.write_rays(start, levels)?;
        }
        if let Some(pose) = step.pose {
            self.write_pose(end, pose)?;
        }
        let reward = RewardMsg {
            value: step.reward.sign(),
            name: reward_name(step.reward),
            counted: avoidance,
        };
        self.write(c.reward, end, &reward)?;
        let i = step.indicators;
        let msg = IndicatorsMsg {
            l_plus: i.l_plus(),
            l_minus: i.l_minus(),
            g: i.g(),
            distance_mm: i.distance_mm,
            avoidance_moves: i.avoidance_moves,
            steps: i.steps,
            positive: i.positive,
            negative: i.negative,
            encounters: i.encounters,
        };
        self.write(c.indicators, end, &msg)?;
        self.write(c.learner, end, &step.learner)?;
        self.steps += 1;
        let every = u64::from(self.options.flush_every_steps);
        if every > 0 && self.steps - every * (self.steps / every) == 0 {
            self.writer.flush()?;
        }
        Ok(())
    }

    /// Closes the current chunk and flushes the file: everything recorded so far survives a
    /// kill.
    pub fn flush(&mut self) -> Result<(), Error> {
        self.writer.flush()?;
        Ok(())
    }

    /// Writes the summary and the footer. Without it the file has no summary (readers that
    /// need one fail; linear readers still read every completed chunk).
    pub fn finish(mut self) -> Result<RecordSummary, Error> {
        let summary = self.writer.finish()?;
        let w = self.writer.into_inner();
        drop(w);
        Ok(RecordSummary {
            steps: self.steps,
            messages: self.messages,
            chunks: summary.chunk_indexes.len(),
        })
    }
}
