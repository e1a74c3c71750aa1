//! `compare --out DIR --mcap`: one MCAP recording per (learner or reference, seed) cell, written
//! while the comparison runs (the cells are not run twice).

use std::fs::File;
use std::path::{Path, PathBuf};

use khepera_lab::compare::{CellObserver, CompareConfig, Subject};
use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::AnyLearner;
use khepera_lab::{LabError, Observer, StepView};
use khepera_record::replay::RecordingObserver;
use khepera_record::{Recorder, RecordingInfo};
use khepera_sim::Pose;
use serde_json::json;

/// The directory under `--out` that holds the recordings.
pub const SUBDIRECTORY: &str = "mcap";

/// The recording of cell (`subject`, `seed`) under `dir`.
pub fn path_of(dir: &Path, subject: Subject, seed: u64) -> PathBuf {
    dir.join(format!("{}-seed{seed}.mcap", subject.name()))
}

/// Records one cell: the learning session of a learner, the test from the first start pose of a
/// reference. The file is complete (summary and footer) when the cell ends without error.
pub struct CellRecording {
    recorder: Option<Recorder<File>>,
    name: &'static str,
    path: PathBuf,
}

impl CellRecording {
    /// Creates the recording of cell (`subject`, `seed`) of a comparison under `dir`.
    pub fn create(
        dir: &Path,
        base: &RunConfig,
        config: &CompareConfig,
        subject: Subject,
        seed: u64,
    ) -> Result<Self, LabError> {
        let path = path_of(dir, subject, seed);
        let what = match subject {
            Subject::Learner(_) => "its learning session (the tests run in sessions of their own)",
            Subject::Reference(_) => "its test from the arena's first start pose",
        };
        let note = format!(
            "khepera compare: {} with seed {seed}, {what}",
            subject.name()
        );
        let full = json!({
            "command": "compare",
            "subject": subject.name(),
            "arena": base.arena.name,
            "seed": seed,
            "compare": config,
            "sim": base.sim,
            "arbiter": base.arbiter,
            "reward": base.reward,
        });
        let info = RecordingInfo {
            arena: &base.arena,
            sim: &base.sim,
            config: &full,
            seed,
            version: super::trace::VERSION,
            command: "compare",
            note: &note,
        };
        let recorder = Recorder::create(&path, &info).map_err(|e| failed(&path, e))?;
        Ok(Self {
            recorder: Some(recorder),
            name: subject.name(),
            path,
        })
    }

    /// As the observer [`khepera_lab::compare::compare_watched`] takes.
    pub fn boxed(self) -> Box<CellObserver<'static>> {
        Box::new(self)
    }

    /// The recorder as an observer, and the file's path for errors.
    fn parts(&mut self) -> Result<(RecordingObserver<'_, File>, &Path), LabError> {
        let Self {
            recorder,
            name,
            path,
        } = self;
        match recorder.as_mut() {
            Some(recorder) => Ok((RecordingObserver::new(recorder, name), path)),
            None => Err(failed(
                path,
                khepera_record::Error::Format("the recording was already finished".into()),
            )),
        }
    }
}

/// A recording error as the experiment layer reports it: an I/O error of the file.
fn failed(path: &Path, e: khepera_record::Error) -> LabError {
    match e {
        khepera_record::Error::Io { path, source } => LabError::Io { path, source },
        khepera_record::Error::Lab(e) => e,
        other => LabError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::other(other),
        },
    }
}

impl Observer<AnyLearner> for CellRecording {
    type Error = LabError;

    fn start(&mut self, pose: &Pose) -> Result<(), LabError> {
        let (mut recording, path) = self.parts()?;
        Observer::<AnyLearner>::start(&mut recording, pose).map_err(|e| failed(path, e))
    }

    fn step(&mut self, view: &StepView<'_>, learner: Option<&AnyLearner>) -> Result<(), LabError> {
        let (mut recording, path) = self.parts()?;
        recording.step(view, learner).map_err(|e| failed(path, e))
    }

    fn end(&mut self) -> Result<(), LabError> {
        match self.recorder.take() {
            Some(recorder) => recorder
                .finish()
                .map(|_| ())
                .map_err(|e| failed(&self.path, e)),
            None => Ok(()),
        }
    }
}
