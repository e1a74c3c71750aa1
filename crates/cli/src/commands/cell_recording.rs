//! `compare --out DIR --mcap`: one MCAP recording per (learner or reference, seed) cell, written
//! while the comparison runs (the cells are not run twice).

use std::fs::File;
use std::path::{Path, PathBuf};

use khepera_lab::compare::{CellObserver, CompareConfig, Subject, watched_start};
use khepera_lab::error::LabError;
use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::AnyLearner;
use khepera_lab::observer::StepView;
use khepera_record::replay::RecordingObserver;
use khepera_record::{CommandSettings, Recorder, RecordingInfo, RunDescription};
use qlearn::Observer;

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
            Subject::Reference(_) => "its test from the test arena's first start pose",
        };
        let note = format!(
            "khepera compare: {} with seed {seed}, {what}",
            subject.name()
        );
        // A reference runs in the test arena, a learner's learning session in the arena.
        let arena = match subject {
            Subject::Learner(_) => &base.arena,
            Subject::Reference(_) => base.tested_in(),
        };
        let full = RunDescription {
            arena: arena.name.clone(),
            seed,
            sim: Some(base.sim.clone()),
            arbiter: base.arbiter,
            reward: base.reward,
            command: CommandSettings::Compare {
                subject: subject.name().to_owned(),
                compare: *config,
            },
        };
        let info = RecordingInfo {
            arena,
            sim: &base.sim,
            config: &full,
            version: super::trace::VERSION,
            note: &note,
        };
        let start = watched_start(base, subject, seed)?;
        let mut recorder = Recorder::create(&path, &info).map_err(|e| failed(&path, e))?;
        RecordingObserver::new(&mut recorder, subject.name(), &start)
            .map_err(|e| failed(&path, e))?;
        Ok(Self {
            recorder: Some(recorder),
            name: subject.name(),
            path,
        })
    }

    /// As the observer [`khepera_lab::compare::compare`] takes.
    pub fn boxed(self) -> Box<CellObserver<'static>> {
        Box::new(self)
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

impl Observer<StepView, AnyLearner> for CellRecording {
    type Error = LabError;

    fn step(&mut self, view: &StepView, learner: Option<&AnyLearner>) -> Result<(), LabError> {
        let Some(recorder) = self.recorder.as_mut() else {
            return Err(failed(
                &self.path,
                khepera_record::Error::Format("the recording was already finished".into()),
            ));
        };
        RecordingObserver::watching(recorder, self.name)
            .step(view, learner)
            .map_err(|e| failed(&self.path, e))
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
