//! Experiments of khepera-rl, shared by the `khepera` CLI and the Python binding: a control
//! session over the simulator, runs of fixed controllers, training of learners, the model file
//! format, run statistics and the pictures.
#![warn(missing_docs)]

pub mod compare;
pub mod error;
pub mod experiment;
pub mod figures;
pub mod inspect;
pub mod learners;
pub mod model_file;
pub mod observer;
pub mod readings;
pub mod sensor_svg;
pub mod session;
pub mod stats;
pub mod trace_svg;

pub use error::LabError;
pub use experiment::{ControllerKind, RunConfig, RunResult, run_controller};
pub use observer::{Observer, Phase, StepView};
pub use readings::Readings;
pub use session::{Session, StepOutcome};
pub use stats::{MeanStd, Summary};
