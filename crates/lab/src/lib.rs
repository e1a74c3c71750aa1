//! Experiments of khepera-rl, shared by the `khepera` CLI and the Python binding: a control
//! session over the simulator, runs of fixed controllers, training of learners, the model file
//! format, comparisons, model descriptions and run statistics. The pictures of these are
//! drawn by the `khepera-plot` crate.
#![warn(missing_docs)]

pub mod compare;
pub mod drive;
pub mod error;
pub mod experiment;
pub mod frozen_runs;
pub mod inspect;
pub mod learners;
pub mod model_file;
pub mod observer;
pub mod readings;
pub mod recipe;
pub mod reflex;
pub mod remedy;
pub mod report;
pub mod rows;
pub mod runs;
pub mod session;
pub mod settings;
pub mod stats;
pub mod suite;
