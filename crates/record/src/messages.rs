//! The project's own messages, typed: the Foxglove SDK's derive gives each its protobuf schema
//! (a message `Name` in package `name`, fields numbered in the order written here) and its
//! encoding. Readings are fractions of the sensor's full scale, lengths in mm.
//!
//! A recording carries one [`Step`] per control step on `/step`, its parts as fields; the
//! parts were channels of their own (`/sensors`, `/command`, ...) in recordings made before
//! `/step`, which the readers still read.

use foxglove::Encode;

/// `/step`: one control step, what it acted on and what it led to, in one message (one
/// message a step, not six: the SDK's cost is per message).
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct Step {
    /// The readings the step acted on.
    pub sensors: Sensors,
    /// The wheel command executed.
    pub command: WheelCommand,
    /// The reinforcement of the move.
    pub reward: Reward,
    /// Which behaviour acted.
    pub behaviour: Behaviour,
    /// The avoidance module's state after the step.
    pub learner: LearnerState,
    /// The running indicators after the step.
    pub indicators: Indicators,
    /// The robot's pose after the step, in the arena (absent when it is not known): every
    /// step's, where `/tf` and `/robot/pose` place the robot at a lower rate.
    pub pose: Option<Pose>,
}

/// `/step.pose`: the robot's pose in the arena, in the project's units.
#[derive(Debug, Clone, Copy, PartialEq, Encode)]
pub struct Pose {
    /// x, mm.
    pub x_mm: f32,
    /// y, mm.
    pub y_mm: f32,
    /// Heading, radians counter-clockwise from +x.
    pub heading: f32,
}

/// `/step.sensors` (`/sensors` before `/step`): the readings a step acted on.
#[derive(Debug, Clone, Copy, PartialEq, Encode)]
pub struct Sensors {
    /// The eight readings, 0-1, sensor 0 (left) to 7 (rear left).
    pub readings: [f32; 8],
    /// The largest reading.
    pub max: f32,
    /// Whether the largest reading reaches the arbiter's detection threshold.
    pub detected: bool,
}

/// `/step.command` (`/command`): the wheel command executed, in speed units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
pub struct WheelCommand {
    /// Left wheel.
    pub left: i32,
    /// Right wheel.
    pub right: i32,
}

/// `/step.reward` (`/reward`): the reinforcement of the move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
pub struct Reward {
    /// -1, 0 or +1.
    pub value: i32,
    /// Whether the move counts for the avoidance learner (an avoidance move).
    pub counted: bool,
}

/// `/step.behaviour` (`/behaviour`): which behaviour acted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Encode)]
pub struct Behaviour {
    /// 1 for avoidance, 0 for forward (a number, to plot).
    pub avoidance: u32,
    /// With a reflex relieving the learner: whether the reflex, not the learner, chose the
    /// move (false for a forward move). Absent without a reflex.
    pub reflex: Option<bool>,
}

/// `/step.learner` (`/learner`): the avoidance module's state after the step.
#[derive(Debug, Clone, PartialEq, Encode)]
pub struct LearnerState {
    /// Learner or controller name (`qtable`, `som`, `braitenberg`, ...).
    pub name: String,
    /// `learning`, `test` or `run`.
    pub phase: String,
    /// Real moves learned from so far.
    pub iterations: u32,
    /// Learning updates so far.
    pub updates: u64,
    /// Whether exploration was on.
    pub explore: bool,
    /// The Q value held for the performed command in the step's situation, after the update.
    pub q_value: Option<f32>,
    /// Where that Q value is held (a neurone, a network, a table entry).
    pub unit: Option<u32>,
}

/// `/step.indicators` (`/indicators`): the running indicators after the step (read back from JSON by the reader).
#[derive(Debug, Clone, Copy, PartialEq, Encode, serde::Deserialize)]
pub struct Indicators {
    /// L+: avoiding moves / t.
    pub l_plus: f32,
    /// L-: collision moves / t.
    pub l_minus: f32,
    /// G: nearest approach / t.
    pub g: f32,
    /// Distance covered, mm.
    pub distance_mm: f32,
    /// Avoidance moves.
    pub avoidance_moves: u32,
    /// Control steps.
    pub steps: u32,
    /// Moves reinforced +1.
    pub positive: u32,
    /// Moves reinforced -1.
    pub negative: u32,
    /// Obstacle encounters.
    pub encounters: u32,
}
