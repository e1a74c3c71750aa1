//! The settings of a comparison.

use serde::{Deserialize, Serialize};

use super::criterion::CriterionConfig;

/// Where a learner's exploration fades to zero. (With the `clap` feature, the `value(help)`
/// texts are the command line's `--horizon` values.)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Horizon {
    /// At the learner's paper budget ([`crate::learners::LearnerKind::paper_budget`]), the
    /// schedule the paper ran it with (and `khepera train`'s default).
    #[cfg_attr(
        feature = "clap",
        value(
            help = "At the learner's paper budget (qtable 4000, hamming/cluster 2000, dyna 1000, \
                    mlp 500, som and som-qvec 100, qcon 4000), as `khepera train`"
        )
    )]
    Paper,
    /// At the comparison's budget, the same for every learner.
    #[cfg_attr(feature = "clap", value(help = "At --budget, for every learner"))]
    Budget,
}

/// Everything about a comparison but the arena and the seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CompareConfig {
    /// The learning criterion.
    pub criterion: CriterionConfig,
    /// Maximum real learning moves per cell.
    pub budget: u32,
    /// The exploration schedule.
    pub horizon: Horizon,
    /// A phase gives up after this many control steps per requested avoidance move.
    pub max_steps_per_move: u32,
    /// Robot seconds per real move, for the learning time (the paper: 4000 moves in 1680 s,
    /// 100 in 40 s, so 0.4 s).
    pub seconds_per_move: f64,
    /// Keep each cell's learning curve and final learner (for the figures).
    pub keep_details: bool,
}

impl Default for CompareConfig {
    fn default() -> Self {
        Self {
            criterion: CriterionConfig::default(),
            budget: 5_000,
            horizon: Horizon::Paper,
            max_steps_per_move: 50,
            seconds_per_move: 0.4,
            keep_details: false,
        }
    }
}
