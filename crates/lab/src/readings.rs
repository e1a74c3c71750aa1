//! The reading options of the paper's text that an experiment selects: the places where the
//! text admits more than one implementation (docs/REPRODUCTION.md, "Readings behind the
//! remaining differences").

use qlearn::Rounding;
use qlearn::tabular::{DynaPlanning, ForwardCluster, MotionRule, Spread};
use serde::Serialize;

/// Which reading each learner or controller of a run follows where the text is ambiguous. The
/// default is every learner's and controller's own default, the reading the text supports
/// best.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Readings {
    /// Dyna-Q's hypothetical experiences (section 3.4).
    pub dyna_planning: DynaPlanning,
    /// The members of a forward action's statistical cluster (section 3.3).
    pub cluster_forward: ForwardCluster,
    /// Which actions have statistical clusters (section 3.3).
    pub cluster_motion: MotionRule,
    /// How a reinforcement reaches a statistical cluster's members (section 3.3).
    pub cluster_spread: Spread,
    /// How the Braitenberg vehicle's speeds become whole units (figure 3).
    pub braitenberg_rounding: Rounding,
}

impl Readings {
    /// Whether every option is its default (then `khepera compare` prints no readings line, and
    /// default results print as they always have).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}
