//! Reading a recording back: its metadata, the arena, the robot's path and the indicators.
//!
//! The reader is linear (record after record from the start) and needs neither the summary
//! nor the footer: a file whose writer was killed reads up to its last completed chunk, and
//! [`Recording::complete`] tells whether the summary was there.
//!
//! Files are read through [`khepera_files::read_limited`]: regular files of at most
//! [`khepera_files::Limit::RECORDING`], and no record longer than [`RECORD_LIMIT`]. A file
//! that ends before its `khepera` metadata is [`Error::Truncated`]; one whose chunk or data
//! checksums fail, or whose records do not parse, is [`Error::Damaged`], with the place.

use std::collections::BTreeMap;
use std::collections::btree_map::Entry;
use std::path::Path;

use foxglove::Decode;
use foxglove::schemas::PoseInFrame;
use khepera_sim::{Arena, Pose};
use mcap::read::{LinearReader, Options};
use mcap::records::Record;
use mcap::sans_io::LinearReaderOptions;
use prost_reflect::{DescriptorPool, DynamicMessage, MessageDescriptor, SerializeOptions};

use crate::topics::{self, before_step};
use crate::{Error, METADATA_NAME, REFLEX_METADATA_NAME};

/// The last indicators of a recording (`/step.indicators`, `/indicators` before `/step`).
pub use crate::messages::Indicators as RecordedIndicators;

/// A recording, read.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The `khepera` metadata record (`config`, `arena`, `sim`, `seed`, `version`, `command`,
    /// `note`).
    pub metadata: BTreeMap<String, String>,
    /// The arena, from the metadata.
    pub arena: Arena,
    /// The robot's poses, in order (mm, rad): the start (on `/robot/pose`), then one per step
    /// (on `/step`; on `/robot/pose` in recordings made before `/step`).
    pub poses: Vec<Pose>,
    /// The last indicators recorded (on `/step`, or `/indicators` before it).
    pub indicators: Option<RecordedIndicators>,
    /// Messages read per topic.
    pub counts: BTreeMap<String, u64>,
    /// Schema name per topic.
    pub schemas: BTreeMap<String, String>,
    /// Whether the file ends with its summary and footer (a finished recording).
    pub complete: bool,
    /// Why reading stopped before the end of the file, for a torn file (a killed writer).
    pub torn: Option<String>,
    /// Per phase (`learning`, `test`, `run`, as on `/learner`), the moves a reflex relieving
    /// the learner chose, from the `reflex` flag of `/step.behaviour` (of `/behaviour` before
    /// `/step`); empty without a reflex.
    pub reflex: BTreeMap<String, ReflexMoves>,
    /// The reflex summary record a finished recording with a reflex ends with
    /// ([`crate::REFLEX_METADATA_NAME`]: per phase, `PHASE.reflex_moves`,
    /// `PHASE.avoidance_moves`, `PHASE.reflex_share`), found through the file's summary.
    pub reflex_summary: Option<BTreeMap<String, String>>,
}

/// The avoidance moves of a phase and those of them a reflex chose.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReflexMoves {
    /// Avoidance moves the reflex, not the learner, chose.
    pub reflex: u32,
    /// Avoidance moves.
    pub avoidance: u32,
}

impl ReflexMoves {
    /// The share of the avoidance moves the reflex chose (as a run's `reflex_share`).
    pub fn share(&self) -> f32 {
        self.reflex as f32 / self.avoidance.max(1) as f32
    }
}

/// Decodes the messages of any channel by the schema the file holds for it (a protobuf
/// FileDescriptorSet), into JSON: field names as in the schema, every field written (defaults
/// too), 64-bit integers as numbers, enums as numbers; timestamps in the RFC 3339 form of
/// `google.protobuf.Timestamp`.
#[derive(Default)]
pub struct Decoder {
    /// The message type per channel id.
    types: BTreeMap<u16, MessageDescriptor>,
}

impl Decoder {
    /// `data`, a message on `channel`, as JSON.
    pub fn json(
        &mut self,
        channel: &mcap::Channel<'_>,
        data: &[u8],
    ) -> Result<serde_json::Value, Error> {
        let descriptor = match self.types.entry(channel.id) {
            Entry::Occupied(e) => e.into_mut(),
            Entry::Vacant(e) => e.insert(message_type(channel)?),
        };
        let message = DynamicMessage::decode(descriptor.clone(), data)
            .map_err(|e| Error::Decode(e.to_string()))?;
        let options = SerializeOptions::new()
            .stringify_64_bit_integers(false)
            .use_enum_numbers(true)
            .use_proto_field_name(true)
            .skip_default_fields(false);
        Ok(message.serialize_with_options(serde_json::value::Serializer, &options)?)
    }
}

/// The protobuf message type of `channel`, from its schema.
pub fn message_type(channel: &mcap::Channel<'_>) -> Result<MessageDescriptor, Error> {
    let schema = channel
        .schema
        .as_ref()
        .ok_or_else(|| Error::Format(format!("channel {} has no schema", channel.topic)))?;
    if schema.encoding != "protobuf" || channel.message_encoding != "protobuf" {
        return Err(Error::Format(format!(
            "channel {} is not protobuf (schema encoding `{}`, message encoding `{}`)",
            channel.topic, schema.encoding, channel.message_encoding
        )));
    }
    let pool = DescriptorPool::decode(&schema.data[..]).map_err(|e| {
        Error::Format(format!(
            "the schema {} of {} does not parse: {e}",
            schema.name, channel.topic
        ))
    })?;
    pool.get_message_by_name(&schema.name).ok_or_else(|| {
        Error::Format(format!(
            "the schema of {} does not define its message {}",
            channel.topic, schema.name
        ))
    })
}

/// The robot's pose (mm, rad) of a `/robot/pose` message.
pub fn decode_pose(data: &[u8]) -> Result<Pose, Error> {
    let msg = PoseInFrame::decode(data).map_err(|e| Error::Decode(e.to_string()))?;
    let pose = msg.pose.unwrap_or_default();
    let p = pose.position.unwrap_or_default();
    let q = pose.orientation.unwrap_or_default();
    let heading = 2.0 * q.z.atan2(q.w);
    Ok(Pose::new(
        (p.x * 1000.0) as f32,
        (p.y * 1000.0) as f32,
        heading as f32,
    ))
}

/// The longest record read, bytes: far above the recorder's chunks (128 KiB by default), so
/// that a damaged length cannot make the reader allocate more.
pub const RECORD_LIMIT: usize = 64 << 20;

/// The `khepera` metadata record of `bytes`, read linearly up to the first unreadable record;
/// a file that stops before it is truncated or damaged, and says which.
fn khepera_metadata(bytes: &[u8]) -> Result<mcap::records::Metadata, Error> {
    if bytes.len() < mcap::MAGIC.len() || bytes[..mcap::MAGIC.len()] != mcap::MAGIC[..] {
        return Err(if mcap::MAGIC.starts_with(bytes) {
            Error::Truncated {
                len: bytes.len(),
                before: "the MCAP magic bytes",
            }
        } else {
            Error::Format("not an MCAP file (bad magic bytes)".into())
        });
    }
    let mut stop = None;
    for record in LinearReader::new_with_options(bytes, Options::IgnoreEndMagic.into())? {
        match record {
            Ok(Record::Metadata(m)) if m.name == METADATA_NAME => return Ok(m),
            Ok(_) => {}
            Err(e) => {
                stop = Some(e);
                break;
            }
        }
    }
    Err(match stop {
        // Reading from memory, a record longer than the bytes left is one the file cut short.
        Some(mcap::McapError::UnexpectedEof | mcap::McapError::RecordTooLarge { .. }) => {
            Error::Truncated {
                len: bytes.len(),
                before: "its `khepera` metadata record",
            }
        }
        Some(e) => Error::Damaged {
            at: "before its `khepera` metadata record".into(),
            reason: e.to_string(),
        },
        None => Error::Format(format!("no `{METADATA_NAME}` metadata record")),
    })
}

/// Calls `f` with each message of `bytes` (channel, log time, data), linearly, checking every
/// chunk's and the data section's checksum. A file that ends in the middle of a record (a
/// killed writer) stops there: the reason is returned. Any other unreadable record is
/// [`Error::Damaged`], placed after the last message read.
pub fn for_each_message(
    bytes: &[u8],
    mut f: impl FnMut(&mcap::Channel<'_>, u64, &[u8]) -> Result<(), Error>,
) -> Result<Option<String>, Error> {
    let reader = mcap::io::MessageReader::new_with_options(
        bytes,
        LinearReaderOptions::default()
            .with_skip_end_magic(true)
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_record_length_limit(RECORD_LIMIT),
    );
    let mut read = 0u64;
    let mut last: Option<(String, u64)> = None;
    for message in reader {
        match message {
            Ok(m) => {
                f(&m.channel, m.log_time, &m.data).map_err(|e| match e {
                    Error::Json(_) | Error::Decode(_) => Error::Damaged {
                        at: format!(
                            "in message {} ({} at log time {} ns)",
                            read + 1,
                            m.channel.topic,
                            m.log_time
                        ),
                        reason: format!("it does not decode: {e}"),
                    },
                    other => other,
                })?;
                read += 1;
                last = Some((m.channel.topic.clone(), m.log_time));
            }
            Err(mcap::McapError::UnexpectedEof) => {
                return Ok(Some(mcap::McapError::UnexpectedEof.to_string()));
            }
            Err(e @ mcap::McapError::BadDataCrc { .. }) => {
                return Err(Error::Damaged {
                    at: "in its data section".into(),
                    reason: format!(
                        "{e}: some byte changed after the {read} messages read (their records \
                         parse; their content may be wrong)"
                    ),
                });
            }
            Err(e) => {
                return Err(Error::Damaged {
                    at: match last {
                        Some((topic, time)) => {
                            format!("after message {read} ({topic} at log time {time} ns)")
                        }
                        None => "before its first message".into(),
                    },
                    reason: e.to_string(),
                });
            }
        }
    }
    Ok(None)
}

/// Every message on `topic` of the file at `path`: log time (ns) and the message decoded into
/// JSON ([`Decoder`]). A topic of the recordings made before `/step`
/// ([`topics::before_step`]) reads, from a recording made since, as that field of each
/// `/step` message, at the step's end.
pub fn messages(path: &Path, topic: &str) -> Result<Vec<(u64, serde_json::Value)>, Error> {
    let bytes = khepera_files::read_limited(path, khepera_files::Limit::RECORDING)?;
    let mut out = Vec::new();
    let mut in_steps = Vec::new();
    let field = before_step::field(topic);
    let mut decoder = Decoder::default();
    for_each_message(&bytes, |channel, time, data| {
        if channel.topic == topic {
            out.push((time, decoder.json(channel, data)?));
        } else if let (Some(field), true) = (field, channel.topic == topics::STEP) {
            let mut step = decoder.json(channel, data)?;
            in_steps.push((time, step[field].take()));
        }
        Ok(())
    })?;
    Ok(if out.is_empty() { in_steps } else { out })
}

/// Why the summary section of a finished file fails its checksum, if it does: the message
/// reader stops at the data end, so the summary (which only [`Recording::complete`] uses) is
/// checked here, by the footer's CRC of every byte from the summary's start to the CRC itself.
fn summary_damage(bytes: &[u8]) -> Option<String> {
    let footer = mcap::read::footer(bytes).ok()?;
    if footer.summary_crc == 0 || footer.summary_start == 0 {
        return None;
    }
    // The footer's CRC field is the 4 bytes before the closing magic.
    let end = bytes.len() - mcap::MAGIC.len() - 4;
    let Some(summary) = bytes.get(footer.summary_start as usize..end) else {
        return Some(format!(
            "the footer places the summary at byte {}, past the end",
            footer.summary_start
        ));
    };
    let calculated = crc32fast::hash(summary);
    (calculated != footer.summary_crc).then(|| {
        format!(
            "Summary section CRC failed (expected {:08X}, got {calculated:08X})",
            footer.summary_crc
        )
    })
}

impl Recording {
    /// Reads the recording at `path`.
    pub fn open(path: &Path) -> Result<Self, Error> {
        let bytes = khepera_files::read_limited(path, khepera_files::Limit::RECORDING)?;
        Self::from_bytes(&bytes)
    }

    /// Reads a recording from its bytes.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, Error> {
        let metadata = khepera_metadata(bytes)?.metadata;
        let arena_json = metadata
            .get("arena")
            .ok_or_else(|| Error::Format("the metadata has no `arena`".into()))?;
        let arena: Arena = serde_json::from_str(arena_json).map_err(|e| Error::Damaged {
            at: "in its `khepera` metadata record (the arena)".into(),
            reason: format!("it does not parse: {e}"),
        })?;
        // The poses on `/robot/pose`, and those of `/step` (every step's, where `/robot/pose`
        // has the start and then one every few steps; recordings before `/step` have them all
        // on `/robot/pose`).
        let mut placed = Vec::new();
        let mut stepped = Vec::new();
        let mut indicators = None;
        let mut counts = BTreeMap::new();
        let mut schemas = BTreeMap::new();
        let mut decoder = Decoder::default();
        let mut reflex: BTreeMap<String, ReflexMoves> = BTreeMap::new();
        // In recordings before `/step`: the step's `/behaviour` (avoidance, the reflex's
        // flag), until its `/learner` tells the phase.
        let mut acted: Option<(bool, bool)> = None;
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
                placed.push(decode_pose(data)?);
            } else if channel.topic == topics::STEP {
                let mut msg = decoder.json(channel, data)?;
                let p = &msg["pose"];
                if let (Some(x), Some(y), Some(heading)) = (
                    p["x_mm"].as_f64(),
                    p["y_mm"].as_f64(),
                    p["heading"].as_f64(),
                ) {
                    stepped.push(Pose::new(x as f32, y as f32, heading as f32));
                }
                indicators = Some(serde_json::from_value(msg["indicators"].take())?);
                let b = &msg["behaviour"];
                if let Some(chose) = b["reflex"].as_bool() {
                    let phase = msg["learner"]["phase"].as_str().unwrap_or_default();
                    let moves = reflex.entry(phase.to_string()).or_default();
                    moves.avoidance += u32::from(b["avoidance"].as_u64() == Some(1));
                    moves.reflex += u32::from(chose);
                }
            } else if channel.topic == before_step::INDICATORS {
                indicators = Some(serde_json::from_value(decoder.json(channel, data)?)?);
            } else if channel.topic == before_step::BEHAVIOUR {
                let msg = decoder.json(channel, data)?;
                acted = msg["reflex"].as_bool().map(|chose| {
                    let avoidance = msg["avoidance"].as_u64() == Some(1);
                    (avoidance, chose)
                });
            } else if channel.topic == before_step::LEARNER
                && let Some((avoidance, chose)) = acted.take()
            {
                let msg = decoder.json(channel, data)?;
                let phase = msg["phase"].as_str().unwrap_or_default().to_string();
                let moves = reflex.entry(phase).or_default();
                moves.avoidance += u32::from(avoidance);
                moves.reflex += u32::from(chose);
            }
            Ok(())
        })?;
        let poses = match placed.first() {
            Some(start) if !stepped.is_empty() => std::iter::once(*start).chain(stepped).collect(),
            _ => placed,
        };
        if torn.is_none()
            && let Some(reason) = summary_damage(bytes)
        {
            return Err(Error::Damaged {
                at: "in its summary section (the index after the messages)".into(),
                reason: format!("{reason}; the {} poses read check out", poses.len()),
            });
        }
        let summary = mcap::read::Summary::read(bytes).ok().flatten();
        let complete = summary.is_some();
        let reflex_summary = summary
            .as_ref()
            .and_then(|s| {
                s.metadata_indexes
                    .iter()
                    .find(|i| i.name == REFLEX_METADATA_NAME)
            })
            .map(|index| mcap::read::metadata(bytes, index))
            .transpose()
            .map_err(|e| Error::Damaged {
                at: format!("in its `{REFLEX_METADATA_NAME}` metadata record"),
                reason: e.to_string(),
            })?
            .map(|m| m.metadata);
        Ok(Self {
            metadata,
            arena,
            poses,
            indicators,
            counts,
            schemas,
            complete,
            torn,
            reflex,
            reflex_summary,
        })
    }

    /// The control steps the recording holds: its poses after the start's (one per step).
    pub fn steps(&self) -> usize {
        self.poses.len().saturating_sub(1)
    }

    /// The run's full configuration, typed ([`crate::RunDescription`]; the metadata's
    /// `config`).
    pub fn description(&self) -> Result<crate::RunDescription, Error> {
        let config = self
            .metadata
            .get("config")
            .ok_or_else(|| Error::Format("the metadata has no `config`".into()))?;
        serde_json::from_str(config).map_err(|e| Error::Damaged {
            at: "in its `khepera` metadata record (the configuration)".into(),
            reason: format!("it does not parse: {e}"),
        })
    }

    /// The recorded run's seed.
    pub fn seed(&self) -> Option<u64> {
        self.metadata.get("seed").and_then(|s| s.parse().ok())
    }
}
