//! The recorder: one MCAP file per recorded run.
//!
//! The control loop only copies each step (a few hundred bytes, no allocation) into a batch;
//! a writer thread (crates/record/src/writer.rs) logs the batches on the recording's Foxglove
//! channels, whose MCAP sink encodes and writes them ([`Recorder`] says what a kill can lose).
//! A live view ([`crate::live`]) gets the steps on the control loop's thread, as they come.

use std::fs::File;
use std::io::{self, Seek, Write};
use std::marker::PhantomData;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender};
use std::thread::JoinHandle;

use khepera_sim::{Arena, Pose, SimConfig};

use crate::Error;
pub use crate::channels::{RAY_HYSTERESIS_TENTHS, follow};
use crate::live::{Live, LiveOptions};
use crate::metadata::RunDescription;
pub use crate::step::Phase;
use crate::step::{Item, Step};
use crate::writer::{self, Batch, Flush, Sink};

/// What a recording says about itself (the `khepera` metadata record).
#[derive(Debug, Clone, Copy)]
pub struct RecordingInfo<'a> {
    /// The arena (written in full to the metadata, and drawn on `/arena`).
    pub arena: &'a Arena,
    /// The simulator's parameters: the control step and the sensors drawn on `/robot`.
    pub sim: &'a SimConfig,
    /// The full configuration of the run: the command, its settings, the seed.
    pub config: &'a RunDescription,
    /// The program's version.
    pub version: &'a str,
    /// What the recording holds, in one sentence.
    pub note: &'a str,
}

/// How a recording's chunks are compressed. Every reader of MCAP reads all three (the Foxglove
/// app, the `mcap` crate with its `lz4` and `zstd` features, the `mcap` Python package).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    /// Uncompressed chunks: about 240 bytes a step.
    None,
    /// lz4 (the default): about 105 bytes a step, at about half zstd's cost on the writer
    /// thread (docs/PERFORMANCE.md).
    Lz4,
    /// zstd: about 90 bytes a step.
    Zstd,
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
    /// The compressor's level: lz4's 0 (its fast mode) by default (3 and above: its slower
    /// high-compression mode); zstd's 1, its fastest, is the level to give with zstd.
    pub compression_level: u32,
    /// How the chunks are compressed: lz4 by default ([`Compression`] says why).
    pub compression: Compression,
    /// Place the robot on `/tf` and `/robot/pose` every this many control steps (5 by
    /// default: once a robot second; 1: every step), and at the start and the last step.
    /// `/step` holds every step's pose whatever this is. Foxglove's 3D panel interpolates
    /// the transform between two placements.
    pub pose_every_steps: u32,
}

impl Default for RecordOptions {
    fn default() -> Self {
        Self {
            chunk_size: 128 * 1024,
            flush_every_steps: 50,
            compression_level: 0,
            compression: Compression::Lz4,
            pose_every_steps: 5,
        }
    }
}

/// What [`Recorder::finish`] reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RecordSummary {
    /// Control steps recorded.
    pub steps: u64,
    /// Messages written to the file, on every channel.
    pub messages: u64,
}

/// Batches waiting for the writer thread, at most (the control loop blocks beyond).
const QUEUE: usize = 4;
/// Steps per batch when `flush_every_steps` is 0.
const BATCH_STEPS: u32 = 64;

/// Records a run, one control step at a time, into an MCAP file (chunked, lz4-compressed,
/// protobuf messages with their schemas), a live view ([`Recorder::serve_live`]), or both.
///
/// A file is written into its partial file, `NAME.partial` beside `NAME`
/// ([`khepera_files::PartialFile`], [`Recorder::partial_path`]), and [`Recorder::finish`]
/// writes the summary and the footer and then renames it over `NAME`: a run that fails or is
/// killed never replaces the file that was there. A partial file whose recorder was never
/// finished (a killed run) still holds every chunk completed before, and reads as a recording
/// without its summary. Dropping a recorder without `finish` (a command that failed) writes
/// the summary into the partial file too, but does not rename it and reports nothing.
///
/// The control loop only copies each step into a batch of `flush_every_steps` steps
/// ([`RecordOptions`]); a writer thread encodes, compresses and writes the batches, closing the
/// chunk and flushing the file after each, and at most 4 batches wait for it (the loop blocks
/// beyond: bounded memory). So a SIGKILL loses at most the open batch, the queued ones and the
/// one being written: 6 × `flush_every_steps` steps (300 by default) when the writer lags
/// behind, 2 × `flush_every_steps` when it keeps up (a robot at 5 steps/s: the last 10 to 20 s).
/// [`Recorder::flush`] waits until everything recorded is in the file. A write error on the
/// writer thread is returned, with the file's path, by the next `record_move` or `flush`, or by
/// `finish`.
pub struct Recorder<W: Write + Seek = File> {
    /// Whether there is a file (a live view alone has none).
    file: bool,
    live: Option<Live>,
    batches: Option<SyncSender<Batch>>,
    thread: Option<JoinHandle<Result<u64, Error>>>,
    failed: Arc<AtomicBool>,
    acks: Receiver<()>,
    batch: Vec<Item>,
    batch_steps: u32,
    /// Steps per batch.
    per_batch: u32,
    flush: Flush,
    /// The learner name last handed over.
    name: Option<String>,
    /// The file being written, for errors.
    path: PathBuf,
    /// The partial file renamed over the output by `finish` (a file recording only).
    partial: Option<khepera_files::PartialFile>,
    /// Why the writer thread stopped, once it did.
    broken: Option<String>,
    step_ns: u64,
    steps: u64,
    _writer: PhantomData<fn(W)>,
}

impl Recorder<File> {
    /// Starts a recording to `path` with the default options, into its partial file
    /// `NAME.partial` (which must not exist) until [`Recorder::finish`].
    pub fn create(path: &Path, info: &RecordingInfo<'_>) -> Result<Self, Error> {
        Self::create_with(path, info, RecordOptions::default())
    }

    /// Starts a recording to `path` with `options`, as [`Recorder::create`].
    pub fn create_with(
        path: &Path,
        info: &RecordingInfo<'_>,
        options: RecordOptions,
    ) -> Result<Self, Error> {
        let (partial, file) = khepera_files::PartialFile::create(path)?;
        let mut recorder = Self::start(
            Box::new(khepera_files::EarlyWriteback::new(file)),
            partial.path().to_path_buf(),
            info,
            options,
        )?;
        recorder.partial = Some(partial);
        Ok(recorder)
    }

    /// A live view alone, no file: the steps are served over the Foxglove WebSocket protocol.
    pub fn live_only(info: &RecordingInfo<'_>, live: &LiveOptions) -> Result<Self, Error> {
        let (ack, acks) = mpsc::channel();
        drop(ack);
        Ok(Self {
            file: false,
            live: Some(Live::start(info, live)?),
            batches: None,
            thread: None,
            failed: Arc::new(AtomicBool::new(false)),
            acks,
            batch: Vec::new(),
            batch_steps: 0,
            per_batch: BATCH_STEPS,
            flush: Flush::No,
            name: None,
            path: PathBuf::from("(live view)"),
            partial: None,
            broken: None,
            step_ns: crate::channels::step_ns(info.sim),
            steps: 0,
            _writer: PhantomData,
        })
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
        let sink = Sink::open(w, path.clone(), info, options)?;
        let step_ns = sink.step_ns();
        let (batches, received) = mpsc::sync_channel(QUEUE);
        let (ack, acks) = mpsc::channel();
        let failed = Arc::new(AtomicBool::new(false));
        let thread =
            writer::spawn(sink, received, ack, Arc::clone(&failed)).map_err(|e| Error::Io {
                path: path.clone(),
                source: e,
            })?;
        let per_batch = match options.flush_every_steps {
            0 => BATCH_STEPS,
            n => n,
        };
        Ok(Self {
            file: true,
            live: None,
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
            partial: None,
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

    /// Also serves the steps live over the Foxglove WebSocket protocol; returns the port.
    /// Call it before [`Self::record_start`].
    pub fn serve_live(
        &mut self,
        info: &RecordingInfo<'_>,
        live: &LiveOptions,
    ) -> Result<u16, Error> {
        let live = Live::start(info, live)?;
        let port = live.port();
        self.live = Some(live);
        Ok(port)
    }

    /// Serves the steps over a live view already started ([`Live::start`]: a caller that binds
    /// the port before it creates the file, so that a busy port leaves no file behind);
    /// returns the port. Call it before [`Self::record_start`].
    pub fn attach_live(&mut self, live: Live) -> u16 {
        let port = live.port();
        self.live = Some(live);
        port
    }

    /// The partial file being written, renamed over the output by [`Self::finish`] (none for a
    /// live view alone or a recorder of a writer).
    pub fn partial_path(&self) -> Option<&Path> {
        self.partial.as_ref().map(khepera_files::PartialFile::path)
    }

    /// The live view's port, when there is one.
    pub fn live_port(&self) -> Option<u16> {
        self.live.as_ref().map(Live::port)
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
        if !self.file {
            return Ok(());
        }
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
        if !self.file {
            return Ok(());
        }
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
        if let Some(live) = &mut self.live {
            live.start_at(ns, pose);
        }
        if !self.file {
            return Ok(());
        }
        self.batch.push(Item::Start {
            ns,
            pose: pose.copied(),
        });
        Ok(())
    }

    /// Records one control step, made by the learner or controller `name`: the step itself
    /// (`/step`: sensors, command, reward, behaviour, learner, indicators, pose) and, every
    /// [`RecordOptions::pose_every_steps`] steps and at the last, its pose on `/tf` and
    /// `/robot/pose`, at its end. On `/robot`, stamped at the step's start (its end minus one
    /// control step), a ray's entity (`ray-K`, lit by its reading in tenths) is republished at
    /// the step's start only when its level changes: entities persist in Foxglove until
    /// replaced.
    pub(crate) fn record_step(&mut self, name: &str, step: Step) -> Result<(), Error> {
        self.check()?;
        if self.name.as_deref() != Some(name) {
            self.name = Some(name.to_string());
            if let Some(live) = &mut self.live {
                live.name(name);
            }
            if self.file {
                self.batch.push(Item::Name(name.to_string()));
            }
        }
        if let Some(live) = &mut self.live {
            live.step(&step);
        }
        self.steps += 1;
        if !self.file {
            return Ok(());
        }
        self.batch.push(Item::Step(step));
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
        if !self.file {
            return Ok(());
        }
        self.send(Flush::Ack)?;
        if self.acks.recv().is_err() {
            return Err(self.stopped());
        }
        Ok(())
    }

    /// Hands over the last steps, waits for the writer thread, writes the summary and the
    /// footer, and renames the partial file over the output. Without it the file stays partial
    /// and has no summary (readers that need one fail; linear readers still read every
    /// completed chunk).
    pub fn finish(self) -> Result<RecordSummary, Error> {
        let (summary, partial) = self.finish_partial()?;
        if let Some(partial) = partial {
            partial.commit()?;
        }
        Ok(summary)
    }

    /// [`Self::finish`] but the rename: the file is complete in its partial file, which the
    /// caller commits ([`khepera_files::PartialFile::commit`]) once the rest of its work has
    /// succeeded too (none for a live view alone or a recorder of a writer).
    pub fn finish_partial(
        mut self,
    ) -> Result<(RecordSummary, Option<khepera_files::PartialFile>), Error> {
        self.check()?;
        // The live view stops first: its server is aborted, never waited for.
        drop(self.live.take());
        if !self.file {
            let summary = RecordSummary {
                steps: self.steps,
                messages: 0,
            };
            return Ok((summary, None));
        }
        self.send(Flush::No)?;
        self.batches = None;
        let thread = self
            .thread
            .take()
            .expect("the writer thread runs until finish");
        let messages = match thread.join() {
            Ok(result) => result?,
            Err(_) => return Err(Error::Format("the writer thread panicked".into())),
        };
        let summary = RecordSummary {
            steps: self.steps,
            messages,
        };
        Ok((summary, self.partial.take()))
    }
}

impl<W: Write + Seek> Drop for Recorder<W> {
    /// Hands over the last steps and lets the writer thread finish the file (as `finish`,
    /// reporting nothing, and leaving the partial file unrenamed); never panics.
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
