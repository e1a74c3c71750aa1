//! Result rows: every column of the result tables declared once, as flat `Serialize` structs.
//!
//! One struct per table, one field per column, named as the column is everywhere: in
//! `khepera compare --csv` and in the Python tables alike. Each row is built from the results
//! it reads ([`Comparison`](crate::compare::Comparison), [`RunResult`](crate::experiment::RunResult),
//! [`TrainResult`](crate::experiment::TrainResult), [`Verdict`](crate::compare::Verdict)).
//!
//! Text formats (CSV) and typed column stores read the same rows: a serializer that is
//! human-readable gets the project's text of a value (`never` for a missing move
//! count, a float as Rust prints it), any other gets the plain value (`None`, an `f32`).

mod cell;
mod learning_curve;
mod run;
mod subject;
mod text;
mod verdict;

pub use cell::{Cell, CellDetail};
pub use learning_curve::LearningCurve;
pub use run::{Curve, Run, RunTables, Trace};
pub use subject::Subject;
pub use verdict::Verdict;
