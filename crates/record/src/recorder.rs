//! The recorder: one MCAP file per recorded run.

//!
//! The control loop only copies each step (a few hundred bytes, no allocation) into a batch;
//! a writer thread encodes the batches into JSON messages, builds the MCAP chunks, compresses
//! and writes them ([`Recorder`] says what a kill can lose).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{self, Seek, Write};
use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, Sender, SyncSender};
use std::thread::JoinHandle;

use khepera_lab::Phase;
use khepera_sim::{Arena, Pose, SimConfig};
use qlearn::{Behaviour, Indicators, Reward, Situation, WheelCommand};
use serde::Serialize;

use crate::encode::{fixed, float32, int, time, uint};
use crate::foxglove::{self, RobotScene, Time};
use crate::mcap_write::McapWriter;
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
    /// Largest uncompressed chunk, bytes: a chunk closes once its messages pass this. Small
    /// chunks complete often, so a killed run loses little; `flush_every_steps` closes them
    /// sooner.
    pub chunk_size: u64,
    /// Also close the chunk and flush the file every this many control steps (0: never). The
    /// control loop hands the steps to the writer thread in batches of this many, so this is
    /// also the batch size (64 when 0).
    pub flush_every_steps: u32,
    /// zstd level (1, the fastest, by default; 0: zstd's default, 3).
    pub compression_level: u32,
    /// Compress the chunks (zstd). Off only to measure what compression costs.
    pub compress: bool,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            chunk_size: 128 * 1024,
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

/// The name of a reward on `/reward`.
pub fn reward_name(reward: Reward) -> &'static str {
    match reward {
        Reward::Negative => "negative",
        Reward::Zero => "zero",
        Reward::Positive => "positive",
    }
}

/// One control step as the control loop hands it to the writer thread: [`StepRecord`]
/// copied (the learner's name travels apart, only when it changes).
#[derive(Debug, Clone, Copy)]
struct Step {
    end_ns: u64,
    situation: Situation,
    command: WheelCommand,
    behaviour: Behaviour,
    reward: Reward,
    pose: Option<Pose>,
    indicators: Indicators,
    phase: Phase,
    iterations: u32,
    updates: u64,
    explore: bool,
    q_value: Option<f32>,
    unit: Option<u32>,
}

/// What the control loop hands over, in order.
#[derive(Debug)]
enum Item {
    Start {
        ns: u64,
        pose: Option<Pose>,
    },
    /// The learner's name on `/learner` from the next step on.
    Name(String),
    Step(Step),
}

/// What the writer thread does after a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flush {
    /// Nothing more.
    No,
    /// Close the chunk and flush the file.
    Chunk,
    /// The same, then acknowledge ([`Recorder::flush`] waits for it).
    Ack,
}

#[derive(Debug)]
struct Batch {
    items: Vec<Item>,
    flush: Flush,
}

/// Batches waiting for the writer thread, at most (the control loop blocks beyond).
const QUEUE: usize = 4;
/// Steps per batch when `flush_every_steps` is 0.
const BATCH_STEPS: u32 = 64;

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

/// The writer thread's side: encodes steps into messages and writes them.
struct Sink {
    w: McapWriter<Box<dyn Write + Send>>,
    path: PathBuf,
    ch: Channels,
    step_ns: u64,
    sequence: u32,
    messages: u64,
    robot: RobotScene,
    /// Each ray's entity on `/robot` after its timestamp, per level 0-10 (see [`ray_entities`]).
    rays: Vec<Vec<Vec<u8>>>,
    /// The ray levels last published on `/robot`.
    lit: Option<[u8; 8]>,
    detection_threshold: f32,
    /// Decimals of the readings on `/sensors` (`None`: unquantised sensors, shortest form).
    reading_decimals: Option<usize>,
    /// `{"name":…,"phase":…,` of `/learner`, for `name` and `phase`.
    learner_prefix: Vec<u8>,
    name: String,
    phase: Option<Phase>,
}

/// The rays of `robot` as separate entities (`ray-0` … `ray-7`) after their timestamp field,
/// per level: what [`Sink`] republishes when a ray's level changes.
fn ray_entities(robot: &RobotScene) -> Result<Vec<Vec<Vec<u8>>>, Error> {
    const PREFIX: &[u8] = br#"{"timestamp":{"sec":0,"nsec":0},"#;
    (0..robot.ray_count())
        .map(|k| {
            (0..=10u8)
                .map(|level| {
                    let json = serde_json::to_vec(&robot.ray(k, level, Time::from_ns(0)))?;
                    let rest = json.strip_prefix(PREFIX).ok_or_else(|| {
                        Error::Format("a scene entity starts with its timestamp".into())
                    })?;
                    Ok(rest.to_vec())
                })
                .collect()
        })
        .collect()
}

const REWARD_MSGS: [[&[u8]; 2]; 3] = [
    [
        br#"{"value":-1,"name":"negative","counted":false}"#,
        br#"{"value":-1,"name":"negative","counted":true}"#,
    ],
    [
        br#"{"value":0,"name":"zero","counted":false}"#,
        br#"{"value":0,"name":"zero","counted":true}"#,
    ],
    [
        br#"{"value":1,"name":"positive","counted":false}"#,
        br#"{"value":1,"name":"positive","counted":true}"#,
    ],
];

impl Sink {
    fn io(&self, e: io::Error) -> Error {
        Error::Io {
            path: self.path.clone(),
            source: e,
        }
    }

    /// Opens a message; the caller appends its JSON to the buffer and calls [`Self::end`].
    fn begin(&mut self, channel: u16, log_time: u64) -> &mut Vec<u8> {
        self.sequence = self.sequence.wrapping_add(1);
        self.messages += 1;
        self.w.begin_message(channel, self.sequence, log_time)
    }

    fn end(&mut self) -> Result<(), Error> {
        self.w.end_message().map_err(|e| self.io(e))
    }

    fn serialized<T: Serialize>(
        &mut self,
        channel: u16,
        log_time: u64,
        v: &T,
    ) -> Result<(), Error> {
        serde_json::to_writer(self.begin(channel, log_time), v)?;
        self.end()
    }

    fn item(&mut self, item: &Item) -> Result<(), Error> {
        match item {
            Item::Start { ns, pose } => self.start(*ns, pose.as_ref()),
            Item::Name(name) => {
                self.name.clone_from(name);
                self.phase = None;
                Ok(())
            }
            Item::Step(step) => self.step(step),
        }
    }

    fn start(&mut self, ns: u64, pose: Option<&Pose>) -> Result<(), Error> {
        if let Some(pose) = pose {
            self.pose(ns, pose)?;
        }
        let body = self.robot.body(Time::from_ns(ns)).clone();
        self.serialized(self.ch.robot, ns, &body)?;
        self.rays(ns, [0; 8])
    }

    /// `/tf` and `/robot/pose` at `ns`: metres and the quaternion to 10^-6.
    fn pose(&mut self, ns: u64, pose: &Pose) -> Result<(), Error> {
        // As foxglove::FoxPose::of_robot, rounded once, here, as the text is written.
        let (x, y) = (foxglove::m(pose.x), foxglove::m(pose.y));
        let (qz, qw) = (f64::from(pose.heading) / 2.0).sin_cos();
        let tail = |b: &mut Vec<u8>, translation: &[u8], rotation: &[u8]| {
            b.extend_from_slice(translation);
            fixed(b, x, 6);
            b.extend_from_slice(b",\"y\":");
            fixed(b, y, 6);
            b.extend_from_slice(b",\"z\":0},");
            b.extend_from_slice(rotation);
            fixed(b, qz, 6);
            b.extend_from_slice(b",\"w\":");
            fixed(b, qw, 6);
        };
        let b = self.begin(self.ch.tf, ns);
        b.extend_from_slice(b"{\"timestamp\":");
        time(b, ns);
        b.extend_from_slice(br#","parent_frame_id":"arena","child_frame_id":"robot","#);
        tail(
            b,
            br#""translation":{"x":"#,
            br#""rotation":{"x":0,"y":0,"z":"#,
        );
        b.extend_from_slice(b"}}");
        self.end()?;
        let b = self.begin(self.ch.pose, ns);
        b.extend_from_slice(b"{\"timestamp\":");
        time(b, ns);
        b.extend_from_slice(br#","frame_id":"arena","pose":{"#);
        tail(
            b,
            br#""position":{"x":"#,
            br#""orientation":{"x":0,"y":0,"z":"#,
        );
        b.extend_from_slice(b"}}}");
        self.end()
    }

    /// `/robot` at a step's start: the rays whose level changed ([`follow`]), one entity each.
    fn step_rays(&mut self, ns: u64, readings: &Situation) -> Result<(), Error> {
        let levels = match self.lit {
            Some(lit) => follow(lit, readings),
            None => RobotScene::levels(readings),
        };
        self.rays(ns, levels)
    }

    /// `/robot`: the rays whose level differs from the last published, one entity each.
    fn rays(&mut self, ns: u64, levels: [u8; 8]) -> Result<(), Error> {
        let last = self.lit;
        self.lit = Some(levels);
        let n = self.rays.len();
        let changed: [bool; 8] =
            std::array::from_fn(|k| k < n && last.is_none_or(|l| l[k] != levels[k]));
        if !changed.contains(&true) {
            return Ok(());
        }
        let rays = std::mem::take(&mut self.rays);
        let b = self.begin(self.ch.robot, ns);
        b.extend_from_slice(br#"{"deletions":[],"entities":["#);
        let mut first = true;
        for (k, &level) in levels.iter().enumerate() {
            if !changed[k] {
                continue;
            }
            if !first {
                b.push(b',');
            }
            first = false;
            b.extend_from_slice(b"{\"timestamp\":");
            time(b, ns);
            b.push(b',');
            b.extend_from_slice(&rays[k][usize::from(level.min(10))]);
        }
        b.extend_from_slice(b"]}");
        self.rays = rays;
        self.end()
    }

    fn reading(b: &mut Vec<u8>, decimals: Option<usize>, r: f32) {
        match decimals {
            Some(d) => fixed(b, f64::from(r), d),
            None => float32(b, r),
        }
    }

    fn step(&mut self, s: &Step) -> Result<(), Error> {
        let end = s.end_ns;
        let start = end.saturating_sub(self.step_ns);
        let c = self.ch;
        let max = s.situation.iter().copied().fold(0.0f32, f32::max);
        let detected = max >= self.detection_threshold;
        let decimals = self.reading_decimals;
        let b = self.begin(c.sensors, start);
        b.extend_from_slice(br#"{"readings":["#);
        for (k, &r) in s.situation.iter().enumerate() {
            if k > 0 {
                b.push(b',');
            }
            Self::reading(b, decimals, r);
        }
        b.extend_from_slice(br#"],"max":"#);
        Self::reading(b, decimals, max);
        b.extend_from_slice(if detected {
            br#","detected":true}"#
        } else {
            br#","detected":false}"#
        });
        self.end()?;
        let avoidance = s.behaviour == Behaviour::Avoidance;
        self.begin(c.behaviour, start)
            .extend_from_slice(if avoidance {
                br#"{"behaviour":"avoidance","avoidance":1}"#
            } else {
                br#"{"behaviour":"forward","avoidance":0}"#
            });
        self.end()?;
        let b = self.begin(c.command, start);
        b.extend_from_slice(br#"{"left":"#);
        int(b, i64::from(s.command.left));
        b.extend_from_slice(br#","right":"#);
        int(b, i64::from(s.command.right));
        b.push(b'}');
        self.end()?;
        self.step_rays(start, &s.situation)?;
        if let Some(pose) = &s.pose {
            self.pose(end, pose)?;
        }
        let r = match s.reward {
            Reward::Negative => 0,
            Reward::Zero => 1,
            Reward::Positive => 2,
        };
        self.begin(c.reward, end)
            .extend_from_slice(REWARD_MSGS[r][usize::from(avoidance)]);
        self.end()?;
        let i = &s.indicators;
        let b = self.begin(c.indicators, end);
        b.extend_from_slice(br#"{"l_plus":"#);
        float32(b, i.l_plus());
        b.extend_from_slice(br#","l_minus":"#);
        float32(b, i.l_minus());
        b.extend_from_slice(br#","g":"#);
        float32(b, i.g());
        b.extend_from_slice(br#","distance_mm":"#);
        float32(b, i.distance_mm);
        for (key, v) in [
            (&br#","avoidance_moves":"#[..], i.avoidance_moves),
            (br#","steps":"#, i.steps),
            (br#","positive":"#, i.positive),
            (br#","negative":"#, i.negative),
            (br#","encounters":"#, i.encounters),
        ] {
            b.extend_from_slice(key);
            uint(b, u64::from(v));
        }
        b.push(b'}');
        self.end()?;
        if self.phase != Some(s.phase) {
            self.phase = Some(s.phase);
            let p = &mut self.learner_prefix;
            p.clear();
            p.extend_from_slice(br#"{"name":"#);
            serde_json::to_writer(&mut *p, &self.name)?;
            p.extend_from_slice(br#","phase":"#);
            serde_json::to_writer(&mut *p, &s.phase)?;
        }
        let prefix = std::mem::take(&mut self.learner_prefix);
        let b = self.begin(c.learner, end);
        b.extend_from_slice(&prefix);
        b.extend_from_slice(br#","iterations":"#);
        uint(b, u64::from(s.iterations));
        b.extend_from_slice(br#","updates":"#);
        uint(b, s.updates);
        b.extend_from_slice(if s.explore {
            br#","explore":true,"q_value":"#
        } else {
            br#","explore":false,"q_value":"#
        });
        match s.q_value {
            Some(q) => float32(b, q),
            None => b.extend_from_slice(b"null"),
        }
        b.extend_from_slice(br#","unit":"#);
        match s.unit {
            Some(u) => uint(b, u64::from(u)),
            None => b.extend_from_slice(b"null"),
        }
        b.push(b'}');
        self.learner_prefix = prefix;
        self.end()
    }

    fn flush(&mut self) -> Result<(), Error> {
        self.w.flush().map_err(|e| self.io(e))
    }
}

/// How far, in tenths, a reading must move from its ray's published level before the ray is
/// republished at the reading's level ([`follow`]).
pub const RAY_HYSTERESIS_TENTHS: f32 = 0.8;

/// The ray levels after `lit` for `readings`: a ray follows its reading in tenths
/// ([`RobotScene::levels`]) once the reading is more than [`RAY_HYSTERESIS_TENTHS`] away from
/// the ray's level, so that noise at the boundary between two tenths does not republish the
/// ray every step (without it, a Braitenberg run in `a4` republished rays in 42% of its steps;
/// with it, in about 1%). The readings themselves are on `/sensors`.
pub fn follow(lit: [u8; 8], readings: &[f32; 8]) -> [u8; 8] {
    let now = RobotScene::levels(readings);
    std::array::from_fn(|k| {
        let tenths = readings[k].clamp(0.0, 1.0) * 10.0;
        if (tenths - f32::from(lit[k])).abs() > RAY_HYSTERESIS_TENTHS {
            now[k]
        } else {
            lit[k]
        }
    })
}

/// The writer thread: every batch in order, then the summary when the control loop hangs up.
/// Returns the messages and the chunks written.
fn write_batches(
    mut sink: Sink,
    batches: Receiver<Batch>,
    acks: Sender<()>,
    failed: Arc<AtomicBool>,
) -> Result<(u64, usize), Error> {
    let run = || -> Result<(u64, usize), Error> {
        for batch in batches.iter() {
            for item in &batch.items {
                sink.item(item)?;
            }
            if batch.flush != Flush::No {
                sink.flush()?;
            }
            if batch.flush == Flush::Ack {
                // The recorder waits for this; if it is gone, nobody needs it.
                let _ = acks.send(());
            }
        }
        let messages = sink.messages;
        let path = sink.path.clone();
        let (_, finished) = sink.w.finish().map_err(|e| Error::Io { path, source: e })?;
        Ok((messages, finished.chunks))
    };
    let result = run();
    if result.is_err() {
        failed.store(true, Ordering::Release);
    }
    result
}

/// Records a run, one control step at a time, into an MCAP file (chunked, zstd-compressed,
/// JSON messages with JSON Schemas). Call [`Recorder::finish`] at the end: it writes the summary
/// and the footer; a file whose recorder was never finished (a killed run) still holds every
/// chunk completed before. Dropping a recorder without `finish` finishes the file too, but
/// reports nothing.
///
/// The control loop only copies each step into a batch of `flush_every_steps` steps
/// ([`RecordOptions`]); a writer thread encodes, compresses and writes the batches, closing the
/// chunk and flushing the file after each, and at most 4 batches wait for it (the loop blocks
/// beyond: bounded memory). So a SIGKILL loses at most the open batch, the queued ones and the
/// one being written: 6 × `flush_every_steps` steps (300 by default) when the writer lags
/// behind, 2 × `flush_every_steps` when it keeps up (a robot at 5 steps/s: the last 10 to 20 s).
/// [`Recorder::flush`] waits until everything recorded is in the file. A write error on the
/// writer thread is returned, with the file's path, by the next `record_step` or `flush`, or by
/// `finish`.
pub struct Recorder<W: Write + Seek = File> {
    batches: Option<SyncSender<Batch>>,
    thread: Option<JoinHandle<Result<(u64, usize), Error>>>,
    failed: Arc<AtomicBool>,
    acks: Receiver<()>,
    batch: Vec<Item>,
    batch_steps: u32,
    /// Steps per batch.
    per_batch: u32,
    flush: Flush,
    /// The learner name last handed over.
    name: Option<String>,
    /// The file, for errors.
    path: PathBuf,
    /// Why the writer thread stopped, once it did.
    broken: Option<String>,
    step_ns: u64,
    steps: u64,
    _writer: PhantomData<fn(W)>,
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
        Self::start(Box::new(file), path.to_path_buf(), info, options)
    }
}

impl<W: Write + Seek + Send + 'static> Recorder<W> {
    /// Starts a recording into `w`: the metadata, the schemas and channels, and the arena scene
    /// at time 0 are written (and flushed) before this returns; the steps go through the writer
    /// thread.
    pub fn new(w: W, info: &RecordingInfo<'_>, options: RecordOptions) -> Result<Self, Error> {
        Self::start(
            Box::new(w),
            PathBuf::from("(the recorder's writer)"),
            info,
            options,
        )
    }
}

impl<W: Write + Seek> Recorder<W> {
    fn start(
        w: Box<dyn Write + Send>,
        path: PathBuf,
        info: &RecordingInfo<'_>,
        options: RecordOptions,
    ) -> Result<Self, Error> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |e| Error::Io { path, source: e }
        };
        let level = match options.compression_level {
            0 => 3,
            l => i32::try_from(l).unwrap_or(i32::MAX),
        };
        let mut w = McapWriter::new(
            w,
            &format!("khepera-record {}", env!("CARGO_PKG_VERSION")),
            options.chunk_size,
            options.compress.then_some(level),
        )
        .map_err(io(&path))?;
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
        w.write_metadata(METADATA_NAME, &metadata);
        let mut ids = [0u16; topics::ALL.len()];
        for (k, (topic, schema_name)) in topics::ALL.iter().enumerate() {
            let schema = schemas::by_name(schema_name).expect("every topic's schema is embedded");
            let schema_id = w.add_schema(schema_name, "jsonschema", schema.as_bytes());
            ids[k] = w.add_channel(schema_id, topic, "json");
        }
        let ch = Channels {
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
        let robot = RobotScene::new(info.sim.body.radius_mm, &info.sim.sensor);
        let rays = ray_entities(&robot)?;
        let detection_threshold = info
            .config
            .pointer("/arbiter/detection_threshold")
            .and_then(|v| v.as_f64())
            .map_or(qlearn::Arbiter::default().detection_threshold, |t| t as f32);
        // Enough decimals to tell the quantisation levels k / levels apart (4 for 1023).
        let levels = u64::from(info.sim.sensor.levels);
        let reading_decimals = (levels > 0).then(|| {
            (1..=9)
                .find(|&d| 10u64.pow(d as u32) >= 2 * levels)
                .unwrap_or(9)
        });
        let mut sink = Sink {
            w,
            path: path.clone(),
            ch,
            step_ns,
            sequence: 0,
            messages: 0,
            robot,
            rays,
            lit: None,
            detection_threshold,
            reading_decimals,
            learner_prefix: Vec::new(),
            name: String::new(),
            phase: None,
        };
        let scene = foxglove::arena_scene(info.arena, Time::from_ns(0));
        sink.serialized(ch.arena, 0, &scene)?;
        sink.flush()?;
        let (batches, received) = mpsc::sync_channel(QUEUE);
        let (ack, acks) = mpsc::channel();
        let failed = Arc::new(AtomicBool::new(false));
        let thread_failed = Arc::clone(&failed);
        let thread = std::thread::Builder::new()
            .name("khepera-record".into())
            .spawn(move || write_batches(sink, received, ack, thread_failed))
            .map_err(io(&path))?;
        let per_batch = match options.flush_every_steps {
            0 => BATCH_STEPS,
            n => n,
        };
        Ok(Self {
            batches: Some(batches),
            thread: Some(thread),
            failed,
            acks,
            batch: Vec::with_capacity(per_batch as usize + 4),
            batch_steps: 0,
            per_batch,
            flush: if options.flush_every_steps > 0 {
                Flush::Chunk
            } else {
                Flush::No
            },
            name: None,
            path,
            broken: None,
            step_ns,
            steps: 0,
            _writer: PhantomData,
        })
    }

    /// The robot time of one control step, ns (the simulator's `control_step_s`, to the µs).
    pub fn step_ns(&self) -> u64 {
        self.step_ns
    }

    /// The error of a writer thread that stopped: its own (the first time), then a reminder.
    fn stopped(&mut self) -> Error {
        self.batches = None;
        if let Some(thread) = self.thread.take() {
            let error = match thread.join() {
                Ok(Err(e)) => e,
                Ok(Ok(_)) => Error::Format("the writer thread ended early".into()),
                Err(_) => Error::Format("the writer thread panicked".into()),
            };
            self.broken = Some(error.to_string());
            return error;
        }
        Error::Io {
            path: self.path.clone(),
            source: io::Error::other(format!(
                "the recording stopped at an earlier error: {}",
                self.broken.as_deref().unwrap_or("unknown")
            )),
        }
    }

    /// Hands the open batch to the writer thread.
    fn send(&mut self, flush: Flush) -> Result<(), Error> {
        let items = std::mem::replace(
            &mut self.batch,
            Vec::with_capacity(self.per_batch as usize + 4),
        );
        self.batch_steps = 0;
        let Some(batches) = &self.batches else {
            return Err(self.stopped());
        };
        if batches.send(Batch { items, flush }).is_err() {
            return Err(self.stopped());
        }
        Ok(())
    }

    fn check(&mut self) -> Result<(), Error> {
        if self.batches.is_none() || self.failed.load(Ordering::Acquire) {
            return Err(self.stopped());
        }
        Ok(())
    }

    /// Records the start at robot time `ns` (usually 0): the robot on `/robot` (its body,
    /// entity `robot`, and its unlit rays, entities `ray-0` to `ray-7`) and, when it is known,
    /// its pose on `/tf` and `/robot/pose`.
    pub fn record_start(&mut self, ns: u64, pose: Option<&Pose>) -> Result<(), Error> {
        self.check()?;
        self.batch.push(Item::Start {
            ns,
            pose: pose.copied(),
        });
        Ok(())
    }

    /// Records one control step: what the step acted on (`/sensors`, `/behaviour`, `/command`)
    /// is stamped at the step's start, `end_ns` minus one control step; what it led to (`/tf`,
    /// `/robot/pose`, `/reward`, `/indicators`, `/learner`) at `end_ns`. On `/robot`, a ray's
    /// entity (`ray-K`, lit by its reading in tenths) is republished at the step's start only
    /// when its level changes: entities persist in Foxglove until replaced.
    pub fn record_step(&mut self, step: &StepRecord<'_>) -> Result<(), Error> {
        self.check()?;
        let l = &step.learner;
        if self.name.as_deref() != Some(l.name) {
            self.name = Some(l.name.to_string());
            self.batch.push(Item::Name(l.name.to_string()));
        }
        self.batch.push(Item::Step(Step {
            end_ns: step.end_ns,
            situation: *step.situation,
            command: step.command,
            behaviour: step.behaviour,
            reward: step.reward,
            pose: step.pose.copied(),
            indicators: *step.indicators,
            phase: l.phase,
            iterations: l.iterations,
            updates: l.updates,
            explore: l.explore,
            q_value: l.q_value,
            unit: l.unit,
        }));
        self.steps += 1;
        self.batch_steps += 1;
        if self.batch_steps >= self.per_batch {
            self.send(self.flush)?;
        }
        Ok(())
    }

    /// Closes the current chunk and flushes the file, and waits for it: everything recorded so
    /// far survives a kill.
    pub fn flush(&mut self) -> Result<(), Error> {
        self.check()?;
        self.send(Flush::Ack)?;
        if self.acks.recv().is_err() {
            return Err(self.stopped());
        }
        Ok(())
    }

    /// Hands over the last steps, waits for the writer thread, and writes the summary and the
    /// footer. Without it the file has no summary (readers that need one fail; linear readers
    /// still read every completed chunk).
    pub fn finish(mut self) -> Result<RecordSummary, Error> {
        self.check()?;
        self.send(Flush::No)?;
        self.batches = None;
        let thread = self
            .thread
            .take()
            .expect("the writer thread runs until finish");
        let (messages, chunks) = match thread.join() {
            Ok(result) => result?,
            Err(_) => return Err(Error::Format("the writer thread panicked".into())),
        };
        Ok(RecordSummary {
            steps: self.steps,
            messages,
            chunks,
        })
    }
}

impl<W: Write + Seek> Drop for Recorder<W> {
    /// Hands over the last steps and lets the writer thread finish the file (as `finish`,
    /// reporting nothing); never panics.
    fn drop(&mut self) {
        if let Some(batches) = self.batches.take() {
            let items = std::mem::take(&mut self.batch);
            let _ = batches.send(Batch {
                items,
                flush: Flush::No,
            });
        }
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
