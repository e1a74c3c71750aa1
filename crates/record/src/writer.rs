//! The writer thread: it encodes the batches of steps the control loop hands over into JSON
//! messages and writes them with the `mcap` crate's [`mcap::Writer`] (chunked, zstd-compressed,
//! with CRCs, message indexes and a summary).
//!
//! How the writer is set up to cost little: chunks are built in memory (`disable_seeking`: the
//! chunk is compressed into a buffer and its header patched there, then written in one piece,
//! so the file is never sought), zstd runs on this thread (`compression_threads(0)`: no zstd
//! worker threads for chunks of a few kB), the messages go to known channels
//! (`write_to_known_channel`: no hashing of schema and channel contents per message), and a
//! [`BufWriter`] gathers the small records between chunks (message indexes) into one write per
//! flush. What remains is the crate's: about seven small zstd stream writes per message
//! (opcode, length, four header fields, data), docs/PERFORMANCE.md says what that costs.

use std::collections::BTreeMap;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::thread::JoinHandle;

use khepera_lab::Phase;
use khepera_sim::Pose;
use mcap::records::{MessageHeader, Metadata};
use mcap::write::NoSeek;
use mcap::{Compression, McapError, WriteOptions, Writer};
use qlearn::{Behaviour, Reward, Situation};
use serde::Serialize;

use crate::encode::{fixed, float32, int, time, uint};
use crate::foxglove::{self, RobotScene, Time};
use crate::recorder::{RecordOptions, RecordingInfo};
use crate::step::{Item, Step};
use crate::{Error, METADATA_NAME, schemas, topics};

/// What the mcap writer writes into: the recorder's writer, buffered, its position counted
/// (the mcap writer never seeks it).
type Out = NoSeek<BufWriter<Box<dyn Write + Send>>>;

/// Bytes gathered before a write to the recorder's writer (a chunk of 50 steps is about 14 kB
/// compressed: one write per flush).
const OUT_BUFFER: usize = 64 * 1024;

/// What the writer thread does after a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Flush {
    /// Nothing more.
    No,
    /// Close the chunk and flush the file.
    Chunk,
    /// The same, then acknowledge ([`crate::Recorder::flush`] waits for it).
    Ack,
}

#[derive(Debug)]
pub(crate) struct Batch {
    pub(crate) items: Vec<Item>,
    pub(crate) flush: Flush,
}

/// The channel ids, in [`topics::ALL`] order.
#[derive(Debug, Clone, Copy, Default)]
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
pub(crate) struct Sink {
    w: Writer<Out>,
    path: PathBuf,
    ch: Channels,
    step_ns: u64,
    /// The open message's JSON ([`Self::begin`] to [`Self::end`]).
    data: Vec<u8>,
    /// The open message's header.
    header: MessageHeader,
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
    /// Starts a recording into `w` (named `path` in errors): the header, the `khepera` metadata
    /// record, the schemas and channels, and the arena scene at time 0, written and flushed.
    pub(crate) fn open(
        w: Box<dyn Write + Send>,
        path: PathBuf,
        info: &RecordingInfo<'_>,
        options: RecordOptions,
    ) -> Result<Self, Error> {
        let out = NoSeek::new(BufWriter::with_capacity(OUT_BUFFER, w));
        let w = WriteOptions::new()
            .library(format!("khepera-record {}", env!("CARGO_PKG_VERSION")))
            .compression(options.compress.then_some(Compression::Zstd))
            .compression_level(options.compression_level)
            .compression_threads(0)
            .chunk_size(Some(options.chunk_size))
            .disable_seeking(true)
            .create(out)
            .map_err(|e| mcap_error(&path, e))?;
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
            path,
            ch: Channels::default(),
            step_ns,
            data: Vec::with_capacity(4096),
            header: MessageHeader {
                channel_id: 0,
                sequence: 0,
                log_time: 0,
                publish_time: 0,
            },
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
        sink.describe(info)?;
        let scene = foxglove::arena_scene(info.arena, Time::from_ns(0));
        sink.serialized(sink.ch.arena, 0, &scene)?;
        sink.flush()?;
        Ok(sink)
    }

    /// The robot time of one control step, ns.
    pub(crate) fn step_ns(&self) -> u64 {
        self.step_ns
    }

    /// The `khepera` metadata record, then the schemas and the channels.
    fn describe(&mut self, info: &RecordingInfo<'_>) -> Result<(), Error> {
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
        let metadata = Metadata {
            name: METADATA_NAME.to_string(),
            metadata,
        };
        self.w.write_metadata(&metadata).map_err(|e| self.mcap(e))?;
        let mut ids = [0u16; topics::ALL.len()];
        for (k, (topic, schema_name)) in topics::ALL.iter().enumerate() {
            let schema = schemas::by_name(schema_name).expect("every topic's schema is embedded");
            let schema_id = self
                .w
                .add_schema(schema_name, "jsonschema", schema.as_bytes())
                .map_err(|e| self.mcap(e))?;
            ids[k] = self
                .w
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .map_err(|e| self.mcap(e))?;
        }
        self.ch = Channels {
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
        Ok(())
    }

    fn mcap(&self, e: McapError) -> Error {
        mcap_error(&self.path, e)
    }

    /// Opens a message; the caller appends its JSON to the buffer and calls [`Self::end`].
    fn begin(&mut self, channel: u16, log_time: u64) -> &mut Vec<u8> {
        self.sequence = self.sequence.wrapping_add(1);
        self.messages += 1;
        self.header = MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time,
            publish_time: log_time,
        };
        self.data.clear();
        &mut self.data
    }

    /// Writes the message [`Self::begin`] opened.
    fn end(&mut self) -> Result<(), Error> {
        self.w
            .write_to_known_channel(&self.header, &self.data)
            .map_err(|e| mcap_error(&self.path, e))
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

    /// Closes the open chunk and flushes the file.
    fn flush(&mut self) -> Result<(), Error> {
        self.w.flush().map_err(|e| self.mcap(e))
    }
}

/// An error of the mcap writer; an I/O error names the file.
fn mcap_error(path: &Path, e: McapError) -> Error {
    match e {
        McapError::Io(source) => Error::Io {
            path: path.to_path_buf(),
            source,
        },
        e => Error::Mcap(e),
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

/// Starts the writer thread: it writes every batch `batches` brings into `sink`, acknowledging
/// on `acks` the batches that ask for it, and the summary and footer when the control loop
/// hangs up; `failed` is set when it stops at an error. The thread returns the messages and the
/// chunks written.
pub(crate) fn spawn(
    sink: Sink,
    batches: Receiver<Batch>,
    acks: Sender<()>,
    failed: Arc<AtomicBool>,
) -> io::Result<JoinHandle<Result<(u64, usize), Error>>> {
    std::thread::Builder::new()
        .name("khepera-record".into())
        .spawn(move || write_batches(sink, batches, acks, failed))
}

/// The writer thread: every batch in order, then the summary when the control loop hangs up.
/// Returns the messages and the chunks written.
fn write_batches(
    mut sink: Sink,
    batches: Receiver<Batch>,
    acks: Sender<()>,
    failed: Arc<AtomicBool>,
) -> Result<(u64, usize), Error> {
    let mut run = || -> Result<(u64, usize), Error> {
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
        let summary = sink.w.finish().map_err(|e| sink.mcap(e))?;
        Ok((sink.messages, summary.chunk_indexes.len()))
    };
    let result = run();
    if result.is_err() {
        failed.store(true, Ordering::Release);
    }
    result
}
