//! The options that select a reading of the paper's text, and the simulator's noise: shared by
//! the experiment commands.

use clap::{Args, ValueEnum};
use khepera_lab::settings::{ReadingSettings, SimSettings};
use khepera_sim::RobotModel;
use qlearn::Rounding;
use qlearn::tabular::{DynaPlanning, ForwardCluster, MotionRule, Spread};

/// The learners' readings of the text where it admits more than one (docs/REPRODUCTION.md,
/// "Readings behind the remaining differences"). The defaults are the readings the text
/// supports best.
#[derive(Debug, Clone, Args)]
pub struct LearnerReadingArgs {
    /// Dyna-Q's hypothetical experiences: replayed seen pairs, or distinct actions tried in the
    /// real move's situation (an unseen pair gives reward 0 and stays in the situation, or
    /// leads where the real move led).
    #[arg(long, value_enum, default_value_t = DynaPlanningArg::SeenPairs)]
    pub dyna_planning: DynaPlanningArg,
    /// Clustering: a forward action's cluster holds the situations with one obstacle fewer, or
    /// with any number fewer.
    #[arg(long, value_enum, default_value_t = ClusterForwardArg::OneFewer)]
    pub cluster_forward: ClusterForwardArg,
    /// Clustering: which actions are forwards, backwards or rotations (rotations have no
    /// cluster): by the signs of the wheel speeds, or by the sign of their mean.
    #[arg(long, value_enum, default_value_t = ClusterMotionArg::WheelSigns)]
    pub cluster_motion: ClusterMotionArg,
    /// Clustering: the members move toward the move's target from their own Q, or take the
    /// world situation's new Q (one value per cluster).
    #[arg(long, value_enum, default_value_t = ClusterSpreadArg::Target)]
    pub cluster_spread: ClusterSpreadArg,
}

impl LearnerReadingArgs {
    /// The settings these options select.
    pub fn settings(&self) -> ReadingSettings {
        ReadingSettings {
            dyna_planning: match self.dyna_planning {
                DynaPlanningArg::SeenPairs => DynaPlanning::SeenPairs,
                DynaPlanningArg::ActionsStay => DynaPlanning::ActionsStay,
                DynaPlanningArg::ActionsLikeReal => DynaPlanning::ActionsLikeReal,
            },
            cluster_forward: match self.cluster_forward {
                ClusterForwardArg::OneFewer => ForwardCluster::OneFewer,
                ClusterForwardArg::AllFewer => ForwardCluster::AllFewer,
            },
            cluster_motion: match self.cluster_motion {
                ClusterMotionArg::WheelSigns => MotionRule::WheelSigns,
                ClusterMotionArg::NetTranslation => MotionRule::NetTranslation,
            },
            cluster_spread: match self.cluster_spread {
                ClusterSpreadArg::Target => Spread::Target,
                ClusterSpreadArg::Share => Spread::Share,
            },
        }
    }
}

/// `--dyna-planning`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DynaPlanningArg {
    /// Seen pairs drawn with replacement, with their recorded reward and next situation.
    SeenPairs,
    /// Distinct actions in the real move's situation; an unseen pair stays in it.
    ActionsStay,
    /// Distinct actions in the real move's situation; an unseen pair leads where the real
    /// move led.
    ActionsLikeReal,
}

/// `--cluster-forward`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ClusterForwardArg {
    /// The situation and those with one of its obstacles cleared.
    OneFewer,
    /// The situation and every one whose obstacles are a strict subset of its.
    AllFewer,
}

/// `--cluster-motion`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ClusterMotionArg {
    /// Forwards when no wheel turns backwards; wheels in opposite directions rotate.
    WheelSigns,
    /// By the mean wheel speed: only the spins on the spot rotate.
    NetTranslation,
}

/// `--cluster-spread`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ClusterSpreadArg {
    /// Each member moves toward the move's equation-1 target by beta.
    Target,
    /// Each member takes the world situation's updated Q.
    Share,
}

/// `--braitenberg-rounding`: how figure 3's real-valued speeds become whole units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RoundingArg {
    /// To the nearest unit (speeds within 0.5 of 0 stop the wheel).
    Nearest,
    /// Toward zero, as C's float-to-int conversion (within 1 of 0 stops the wheel).
    TowardZero,
}

impl From<RoundingArg> for Rounding {
    fn from(arg: RoundingArg) -> Self {
        match arg {
            RoundingArg::Nearest => Self::Nearest,
            RoundingArg::TowardZero => Self::TowardZero,
        }
    }
}

/// The simulated robot and the simulator's noise (khepera.md lists what other simulators
/// use). Unset: the Khepera I with the default noise.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// The robot simulated: khepera1 (the paper's Khepera I) or epuck (GCtronic's e-puck; its
    /// numbers and their sources are in docs/EPUCK.md).
    #[arg(long, default_value = "khepera1", value_name = "MODEL", value_parser = parse_robot_model)]
    pub robot_model: RobotModel,
    /// Each wheel's speed is multiplied by U(1 - F, 1 + F) every control step. Default 0.05
    /// (Enki's).
    #[arg(long, value_name = "F")]
    pub wheel_noise: Option<f32>,
    /// Each sensor reading is multiplied by U(1 - F, 1 + F) every step. Default 0.05 (Michel's
    /// simulator uses 0.1).
    #[arg(long, value_name = "F")]
    pub sensor_gain_noise: Option<f32>,
    /// Then U(-F, F) is added to each reading. Default 0.002 (Enki's Gaussian sd 20 of 1023
    /// is a uniform of half-width 0.034).
    #[arg(long, value_name = "F")]
    pub sensor_offset_noise: Option<f32>,
}

/// `--robot-model`: a known model, or an error listing them.
pub fn parse_robot_model(name: &str) -> Result<RobotModel, String> {
    name.parse::<RobotModel>().map_err(|e| e.to_string())
}

impl SimArgs {
    /// The settings these options select.
    pub fn settings(&self) -> SimSettings {
        SimSettings {
            robot_model: self.robot_model,
            wheel_noise: self.wheel_noise,
            sensor_gain_noise: self.sensor_gain_noise,
            sensor_offset_noise: self.sensor_offset_noise,
        }
    }
}
