//! Experiments of khepera-rl, shared by the `khepera` CLI and the Python binding: a control
//! session over the simulator, runs of fixed controllers, training of learners, the model file
//! format, comparisons, model descriptions and run statistics. The pictures of these are
//! drawn by the `khepera-plot` crate.
#![warn(missing_docs)]

pub mod compare;
pub mod error;
pub mod experiment;
pub mod frozen_runs;
pub mod inspect;
pub mod learners;
pub mod model_file;
pub mod observer;
pub mod readings;
pub mod recipe;
pub mod remedy;
pub mod report;
pub mod session;
pub mod settings;
pub mod stats;
pub mod suite;

pub use error::LabError;
pub use experiment::{ControllerKind, RunConfig, RunResult, run_controller};
pub use observer::{OnLearn, Phase, StepView};
pub use qlearn::Observer;
pub use readings::Readings;
pub use remedy::Remedies;
pub use report::{RunReport, TrainReport};
pub use session::{Session, StepOutcome};
pub use stats::{MeanStd, Summary};
