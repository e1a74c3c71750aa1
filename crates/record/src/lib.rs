//! Recordings of khepera-rl runs as MCAP files, for Foxglove and for the pictures.
//!
//! - [`Recorder`]: writes one run, control step by control step, into an MCAP file: chunked,
//!   zstd-compressed, JSON messages with JSON Schemas ([`topics`] lists the channels, [`schemas`]
//!   embeds the schemas), at robot time, with a `khepera` metadata record holding the full
//!   configuration, the seed and the program version;
//! - [`replay`]: records a run as [`khepera_lab::experiment`]'s loops make it, through their
//!   observer hook ([`replay::RecordingObserver`]);
//! - [`read`]: reads a recording back (arena, poses, indicators), also one whose writer was
//!   killed: every completed chunk is read, the torn end is ignored.
#![warn(missing_docs)]

mod encode;
pub mod foxglove;
pub mod read;
pub mod recorder;
pub mod replay;
pub mod schemas;
mod step;
pub mod topics;
mod writer;

use std::path::PathBuf;

pub use khepera_lab::Phase;
pub use read::Recording;
pub use recorder::{
    LearnerState, RecordOptions, RecordSummary, Recorder, RecordingInfo, StepRecord,
};
/// The JSON library of [`RecordingInfo::config`], for callers without their own.
pub use serde_json;

/// Name of the metadata record that describes a recording.
pub const METADATA_NAME: &str = "khepera";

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
    /// A message could not be encoded or decoded.
    #[error("JSON: {0}")]
    Json(#[from] serde_json::Error),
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
    Lab(#[from] khepera_lab::LabError),
}
