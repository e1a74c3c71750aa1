//! The learners' readings of the text where it admits more than one (docs/REPRODUCTION.md,
//! "Readings behind the remaining differences").

use khepera_sim::RobotModel;
use qlearn::Rounding;
use qlearn::tabular::{DynaPlanning, ForwardCluster, MotionRule, Spread};
use serde::{Deserialize, Serialize};

use crate::readings::Readings;

/// `dyna_planning`, `cluster_forward`, `cluster_motion`, `cluster_spread`: named as their
/// types' serde forms name them (`seen-pairs`, `one-fewer`, ...). The defaults are the readings
/// the text supports best.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct ReadingSettings {
    /// Dyna-Q's hypothetical experiences (section 3.4).
    pub dyna_planning: DynaPlanning,
    /// The members of a forward action's statistical cluster (section 3.3).
    pub cluster_forward: ForwardCluster,
    /// Which actions have statistical clusters (section 3.3).
    pub cluster_motion: MotionRule,
    /// How a reinforcement reaches a statistical cluster's members (section 3.3).
    pub cluster_spread: Spread,
}

impl ReadingSettings {
    /// The readings of a run of `robot`, its Braitenberg vehicle rounding as `rounding`.
    pub fn resolve(&self, rounding: Rounding, robot: RobotModel) -> Readings {
        Readings {
            dyna_planning: self.dyna_planning,
            cluster_forward: self.cluster_forward,
            cluster_motion: self.cluster_motion,
            cluster_spread: self.cluster_spread,
            braitenberg_rounding: rounding,
            robot,
        }
    }
}
