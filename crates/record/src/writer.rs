//! The writer thread: it turns the batches of steps the control loop hands over into messages
//! on the recording's channels ([`Channels`]), which the Foxglove SDK's MCAP writer encodes
//! (protobuf), compresses (lz4 by default, in chunks) and writes, with CRCs, message indexes and a summary.
//!
//! How the writer is set up to cost little: chunks are built in memory (`disable_seeking`: the
//! chunk is compressed into a buffer and its header patched there, then written in one piece,
//! so the file is never sought), the compressor runs on this thread (zstd's
//! `compression_threads(0)`; lz4 has no threads), and a
//! [`BufWriter`] gathers the small records between chunks (message indexes) into one write per
//! flush.

use std::collections::BTreeMap;
use std::io::{self, BufWriter, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, Sender};
use std::thread::JoinHandle;

use foxglove::{Context, FoxgloveError, McapCompression, McapWriteOptions, McapWriterHandle};
use mcap::write::NoSeek;

use crate::channels::{Channels, phase_name};
use crate::recorder::{Compression, RecordOptions, RecordingInfo};
use crate::step::{Item, Phase};
use crate::{Error, METADATA_NAME, REFLEX_METADATA_NAME};

/// What the MCAP writer writes into: the recorder's writer, buffered, its position counted
/// (the writer never seeks it).
type Out = NoSeek<BufWriter<Box<dyn Write + Send>>>;

/// Bytes gathered before a write to the recorder's writer (one write per flush).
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

/// The writer thread's side: the recording's own context, its MCAP sink and its channels.
pub(crate) struct Sink {
    /// Keeps the context (and so the channels' sink) alive.
    _context: Arc<Context>,
    mcap: McapWriterHandle<Out>,
    channels: Channels,
    path: PathBuf,
}

/// The reflex summary record: per phase, `PHASE.reflex_moves` (the avoidance moves the reflex
/// chose), `PHASE.avoidance_moves` and `PHASE.reflex_share` (their ratio, as a run's report
/// gives it).
fn reflex_metadata(reflex: &[Option<(u32, u32)>; 3]) -> BTreeMap<String, String> {
    let mut metadata = BTreeMap::new();
    for (phase, counts) in [Phase::Run, Phase::Learning, Phase::Test]
        .into_iter()
        .zip(reflex)
    {
        let Some((chose, avoidance)) = *counts else {
            continue;
        };
        let phase = phase_name(phase);
        let share = chose as f32 / avoidance.max(1) as f32;
        metadata.insert(format!("{phase}.reflex_moves"), chose.to_string());
        metadata.insert(format!("{phase}.avoidance_moves"), avoidance.to_string());
        metadata.insert(format!("{phase}.reflex_share"), share.to_string());
    }
    metadata
}

impl Sink {
    /// Starts a recording into `w` (named `path` in errors): the header, the `khepera` metadata
    /// record, and the arena scene at time 0, written and flushed. Each channel's schema and
    /// channel records come before its first message.
    pub(crate) fn open(
        w: Box<dyn Write + Send>,
        path: PathBuf,
        info: &RecordingInfo<'_>,
        options: RecordOptions,
    ) -> Result<Self, Error> {
        let out = NoSeek::new(BufWriter::with_capacity(OUT_BUFFER, w));
        let write_options = McapWriteOptions::new()
            .compression(match options.compression {
                Compression::None => None,
                Compression::Lz4 => Some(McapCompression::Lz4),
                Compression::Zstd => Some(McapCompression::Zstd),
            })
            .compression_level(options.compression_level)
            .compression_threads(0)
            .chunk_size(Some(options.chunk_size))
            .disable_seeking(true);
        let context = Context::new();
        let mcap = context
            .mcap_writer_with_options(write_options)
            .create(out)
            .map_err(|e| foxglove_error(&path, e))?;
        mcap.write_metadata(METADATA_NAME, crate::metadata::record(info)?)
            .map_err(|e| foxglove_error(&path, e))?;
        let mut channels = Channels::new(&context, info, options.pose_every_steps);
        channels.arena(0);
        let mut sink = Sink {
            _context: context,
            mcap,
            channels,
            path,
        };
        sink.flush()?;
        Ok(sink)
    }

    /// The robot time of one control step, ns.
    pub(crate) fn step_ns(&self) -> u64 {
        self.channels.step_ns()
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Start { ns, pose } => self.channels.start(*ns, pose.as_ref()),
            Item::Name(name) => self.channels.name(name),
            Item::Step(step) => self.channels.step(step),
        }
    }

    /// Closes the open chunk and flushes the file. The SDK's sink reports no error when a
    /// message is logged; a failed write surfaces here (or at the close).
    fn flush(&mut self) -> Result<(), Error> {
        self.mcap.flush().map_err(|e| foxglove_error(&self.path, e))
    }

    /// Writes the reflex summary (with a reflex), the summary and the footer; returns the
    /// messages written.
    fn finish(mut self) -> Result<u64, Error> {
        self.channels.place_last();
        let messages = self.channels.messages;
        if self.channels.reflex.iter().any(Option::is_some) {
            self.mcap
                .write_metadata(REFLEX_METADATA_NAME, reflex_metadata(&self.channels.reflex))
                .map_err(|e| foxglove_error(&self.path, e))?;
        }
        self.mcap
            .close()
            .map_err(|e| foxglove_error(&self.path, e))?;
        Ok(messages)
    }
}

/// An error of the Foxglove SDK's MCAP writer; an I/O error names the file.
pub(crate) fn foxglove_error(path: &std::path::Path, e: FoxgloveError) -> Error {
    match e {
        FoxgloveError::IoError(source) => Error::Io {
            path: path.to_path_buf(),
            source,
        },
        FoxgloveError::McapError(mcap::McapError::Io(source)) => Error::Io {
            path: path.to_path_buf(),
            source,
        },
        e => Error::Foxglove(e.to_string()),
    }
}

/// Starts the writer thread: it writes every batch `batches` brings into `sink`, acknowledging
/// on `acks` the batches that ask for it, and the summary and footer when the control loop
/// hangs up; `failed` is set when it stops at an error. The thread returns the messages written.
pub(crate) fn spawn(
    sink: Sink,
    batches: Receiver<Batch>,
    acks: Sender<()>,
    failed: Arc<AtomicBool>,
) -> io::Result<JoinHandle<Result<u64, Error>>> {
    std::thread::Builder::new()
        .name("khepera-record".into())
        .spawn(move || write_batches(sink, batches, acks, failed))
}

/// The writer thread: every batch in order, then the summary when the control loop hangs up.
/// Returns the messages written.
fn write_batches(
    mut sink: Sink,
    batches: Receiver<Batch>,
    acks: Sender<()>,
    failed: Arc<AtomicBool>,
) -> Result<u64, Error> {
    let mut run = || -> Result<(), Error> {
        for batch in batches.iter() {
            for item in &batch.items {
                sink.item(item);
            }
            if batch.flush != Flush::No {
                sink.flush()?;
            }
            if batch.flush == Flush::Ack {
                // The recorder waits for this; if it is gone, nobody needs it.
                let _ = acks.send(());
            }
        }
        Ok(())
    };
    let result = run().and_then(|()| sink.finish());
    if result.is_err() {
        failed.store(true, Ordering::Release);
    }
    result
}
