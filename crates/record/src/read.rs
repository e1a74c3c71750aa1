//! Reading a recording back: its metadata, the arena, the robot's path and the indicators.
//!
//! The reader is linear (record after record from the start) and needs neither the summary
//! nor the footer: a file whose writer was killed reads up to its last completed chunk, and
//! [`Recording::complete`] tells whether the summary was there.

use std::collections::BTreeMap;
use std::path::Path;

use khepera_sim::{Arena, Pose};
use mcap::read::{LinearReader, Options};
use mcap::records::Record;
use mcap::sans_io::LinearReaderOptions;
use serde::Deserialize;

use crate::{Error, METADATA_NAME, topics};

/// The last `/indicators` message of a recording.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct RecordedIndicators {
    /// L+.
    pub l_plus: f32,
    /// L-.
    pub l_minus: f32,
    /// G.
    pub g: f32,
    /// Distance covered, mm.
    pub distance_mm: f32,
    /// Avoidance moves.
    pub avoidance_moves: u32,
    /// Control steps.
    pub steps: u32,
    /// Moves reinforced +1.
    pub positive: u32,
    /// Moves reinforced -1.
    pub negative: u32,
    /// Obstacle encounters.
    pub encounters: u32,
}

/// A recording, read.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The `khepera` metadata record (`config`, `arena`, `sim`, `seed`, `version`, `command`,
    /// `note`).
    pub metadata: BTreeMap<String, String>,
    /// The arena, from the metadata.
    pub arena: Arena,
    /// The robot's poses on `/robot/pose`, in order (mm, rad): the start, then one per step.
    pub poses: Vec<Pose>,
    /// The last indicators recorded.
    pub indicators: Option<RecordedIndicators>,
    /// Messages read per topic.
    pub counts: BTreeMap<String, u64>,
    /// Schema name per topic.
    pub schemas: BTreeMap<String, String>,
    /// Whether the file ends with its summary and footer (a finished recording).
    pub complete: bool,
    /// Why reading stopped before the end of the file, for a torn file (a killed writer).
    pub torn: Option<String>,
}

#[derive(Deserialize)]
struct Xyz {
    x: f64,
    y: f64,
}

#[derive(Deserialize)]
struct Quat {
    z: f64,
    w: f64,
}

#[derive(Deserialize)]
struct FoxPose {
    position: Xyz,
    orientation: Quat,
}

#[derive(Deserialize)]
struct PoseMsg {
    pose: FoxPose,
}

/// The metadata records of `bytes`, read linearly up to the first unreadable record.
fn metadata_records(bytes: &[u8]) -> Result<Vec<mcap::records::Metadata>, Error> {
    let mut found = Vec::new();
    for record in LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into())? {
        match record {
            Ok(Record::Metadata(m)) => found.push(m),
            Ok(_) => {}
            Err(_) => break,
        }
    }
    Ok(found)
}

/// Calls `f` with each message of `bytes` (channel, log time, data), linearly, up to the first
/// unreadable record; returns the error that stopped it, if any.
pub fn for_each_message(
    bytes: &[u8],
    mut f: impl FnMut(&mcap::Channel<'_>, u64, &[u8]) -> Result<(), Error>,
) -> Result<Option<String>, Error> {
    let reader = mcap::io::MessageReader::new_with_options(
        bytes,
        LinearReaderOptions::default().with_skip_end_magic(true),
    );
    for message in reader {
        match message {
            Ok(m) => f(&m.channel, m.log_time, &m.data)?,
            Err(e) => return Ok(Some(e.to_string())),
        }
    }
    Ok(None)
}

/// Every message on `topic` of the file at `path`: log time (ns) and decoded JSON.
pub fn messages(path: &Path, topic: &str) -> Result<Vec<(u64, serde_json::Value)>, Error> {
    let bytes = std::fs::read(path).map_err(|e| Error::Io {
        path: path.to_path_buf(),
        source: e,
    })?;
    let mut out = Vec::new();
    for_each_message(&bytes, |channel, time, data| {
        if channel.topic == topic {
            out.push((time, serde_json::from_slice(data)?));
        }
        Ok(())
    })?;
    Ok(out)
}

impl Recording {
    /// Reads the recording at `path`.
    pub fn open(path: &Path) -> Result<Self, Error> {
        let bytes = std::fs::read(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        Self::from_bytes(&bytes)
    }

    /// Reads a recording from its bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, Error> {
        let metadata = metadata_records(bytes)?
            .into_iter()
            .find(|m| m.name == METADATA_NAME)
            .ok_or_else(|| Error::Format(format!("no `{METADATA_NAME}` metadata record")))?
            .metadata;
        let arena_json = metadata
            .get("arena")
            .ok_or_else(|| Error::Format("the metadata has no `arena`".into()))?;
        let arena: Arena = serde_json::from_str(arena_json)?;
        let mut poses = Vec::new();
        let mut indicators = None;
        let mut counts = BTreeMap::new();
        let mut schemas = BTreeMap::new();
        let torn = for_each_message(bytes, |channel, _, data| {
            *counts.entry(channel.topic.clone()).or_insert(0u64) += 1;
            if !schemas.contains_key(&channel.topic) {
                let name = channel
                    .schema
                    .as_ref()
                    .map(|s| s.name.clone())
                    .unwrap_or_default();
                schemas.insert(channel.topic.clone(), name);
            }
            if channel.topic == topics::POSE {
                let msg: PoseMsg = serde_json::from_slice(data)?;
                let p = msg.pose;
                let heading = 2.0 * p.orientation.z.atan2(p.orientation.w);
                poses.push(Pose::new(
                    (p.position.x * 1000.0) as f32,
                    (p.position.y * 1000.0) as f32,
                    heading as f32,
                ));
            } else if channel.topic == topics::INDICATORS {
                indicators = Some(serde_json::from_slice(data)?);
            }
            Ok(())
        })?;
        let complete = matches!(mcap::read::Summary::read(bytes), Ok(Some(_)));
        Ok(Self {
            metadata,
            arena,
            poses,
            indicators,
            counts,
            schemas,
            complete,
            torn,
        })
    }

    /// The recorded run's seed.
    pub fn seed(&self) -> Option<u64> {
        self.metadata.get("seed").and_then(|s| s.parse().ok())
    }
}
