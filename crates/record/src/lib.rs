//! Recordings of khepera-rl runs as MCAP files, for Foxglove and for the pictures.
//!
//! - [`Recorder`]: writes one run, control step by control step, into an MCAP file with the
//!   Foxglove SDK: chunked, lz4-compressed, protobuf messages (Foxglove's well-known schemas for
//!   the scene, the transforms and the pose; [`messages`] for the project's own), at robot time,
//!   with a `khepera` metadata record holding the full configuration ([`metadata`]), the seed
//!   and the program version ([`topics`] lists the channels);
//! - [`ScoredMove`]: the one adapter from a control loop's scored move to a recorded step,
//!   used by the experiment loops' observer and by the robot's real-time loop;
//! - [`live`]: the same channels served over the Foxglove WebSocket protocol while the run goes
//!   on;
//! - [`replay`]: records a run as [`khepera_lab::experiment`]'s loops make it, through their
//!   observer hook ([`replay::RecordingObserver`]);
//! - [`read`]: reads a recording back (arena, poses, indicators), also one whose writer was
//!   killed: every completed chunk is read, the torn end is ignored.
#![warn(missing_docs)]

mod channels;
mod encoding;
pub mod live;
pub mod messages;
pub mod metadata;
pub mod read;
pub mod recorder;
pub mod replay;
pub mod scene;
mod scored;
mod step;
pub mod topics;
mod writer;

use std::path::PathBuf;

pub use live::LiveOptions;
pub use metadata::{CommandSettings, ControlSettings, PoseSource, RunDescription};
pub use read::{Recording, ReflexMoves};
pub use recorder::{Compression, Phase, RecordOptions, RecordSummary, Recorder, RecordingInfo};
pub use scored::ScoredMove;

/// Name of the metadata record that describes a recording.
pub const METADATA_NAME: &str = "khepera";

/// Name of the metadata record a finished recording of a learner relieved by a reflex ends
/// with: per phase, the avoidance moves the reflex chose and their share.
pub const REFLEX_METADATA_NAME: &str = "khepera.reflex";

/// What can go wrong while recording or reading a recording.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be created, written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The MCAP writer or reader failed.
    #[error("MCAP: {0}")]
    Mcap(#[from] mcap::McapError),
    /// The metadata could not be encoded or decoded.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The Foxglove SDK failed (other than an I/O error, which names the file).
    #[error("Foxglove SDK: {0}")]
    Foxglove(String),
    /// A message does not decode by its channel's schema.
    #[error("protobuf: {0}")]
    Decode(String),
    /// The live view could not start.
    #[error("cannot serve the live view on {addr}: {reason}")]
    Live {
        /// The host and port asked for.
        addr: String,
        /// The cause.
        reason: String,
    },
    /// The recording lacks something or holds something unexpected.
    #[error("not a khepera recording: {0}")]
    Format(String),
    /// The file ends before the recording's description (a writer killed at once, a partial
    /// copy).
    #[error("truncated: the file ends ({len} bytes) before {before}")]
    Truncated {
        /// The file's length.
        len: usize,
        /// What is missing.
        before: &'static str,
    },
    /// The file is damaged: a checksum fails, or a record or message does not parse.
    #[error("damaged {at}: {reason}")]
    Damaged {
        /// Where: the record or message, e.g. `after message 12 (/robot/pose at log time ...)`.
        at: String,
        /// What is wrong.
        reason: String,
    },
    /// The file could not be read (missing, not a regular file, over its size limit).
    #[error(transparent)]
    File(#[from] khepera_files::FileError),
    /// The replayed run failed.
    #[error(transparent)]
    Lab(#[from] khepera_lab::error::LabError),
}
