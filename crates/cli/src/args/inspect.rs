//! `khepera inspect`'s arguments.

use std::path::PathBuf;

use clap::Args;

/// `khepera inspect`.
#[derive(Debug, Args)]
pub struct InspectArgs {
    /// The model file (written by `khepera train --save`).
    #[arg(value_name = "FILE")]
    pub model: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Map learners only (som, som-qvec): draw the map's prototypes as an SVG like the paper's
    /// figure 42 (one panel per neurone, laid out as the 4 x 4 grid: its eight sensor weights,
    /// action and Q).
    #[arg(long, value_name = "OUT.svg")]
    pub svg: Option<PathBuf>,
}
