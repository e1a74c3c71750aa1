//! Rapier2D simulator of the Khepera I robot (interface stub; the simulator helper fills it in).
#![warn(missing_docs)]

use qlearn::{Situation, WheelCommand};
use serde::{Deserialize, Serialize};

/// A pose in the arena frame: millimetres, heading in radians counter-clockwise from +x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// x, mm.
    pub x: f32,
    /// y, mm.
    pub y: f32,
    /// Heading, rad.
    pub heading: f32,
}

/// Errors of arena loading and placement.
#[derive(Debug, thiserror::Error)]
pub enum ArenaError {
    /// Any problem.
    #[error("{0}")]
    Invalid(String),
}

/// One obstacle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Obstacle {
    /// A disc.
    Cylinder {
        /// Centre, mm.
        center: [f32; 2],
        /// Radius, mm.
        radius: f32,
    },
}

/// An arena.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Arena {
    /// Name.
    pub name: String,
    /// Wall polygon, mm.
    pub walls: Vec<[f32; 2]>,
    /// Obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Start poses.
    pub starts: Vec<Pose>,
}

impl Arena {
    /// Built-in arena names.
    pub const BUILTIN: &'static [&'static str] = &["a4"];
    /// A built-in arena, or a TOML file's.
    pub fn resolve(_name_or_path: &str) -> Result<Self, ArenaError> {
        unimplemented!()
    }
}

/// Simulator parameters.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SimConfig {
    /// Control step, s.
    pub control_step_s: f32,
}

/// What a control step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Net travel along the heading, mm.
    pub forward_mm: f32,
    /// Whether the body touched an obstacle.
    pub contact: bool,
}

/// The simulator.
pub struct Simulator;

impl Simulator {
    /// A simulator of `arena`, at its first start pose.
    pub fn new(_arena: &Arena, _config: SimConfig, _seed: u64) -> Self {
        unimplemented!()
    }
    /// Puts the robot at `pose`.
    pub fn place(&mut self, _pose: Pose) -> Result<(), ArenaError> {
        unimplemented!()
    }
    /// The readings at the current pose (computed once per step).
    pub fn sensors(&self) -> Situation {
        unimplemented!()
    }
    /// Runs one control step.
    pub fn step(&mut self, _command: WheelCommand) -> StepReport {
        unimplemented!()
    }
    /// The current pose.
    pub fn pose(&self) -> Pose {
        unimplemented!()
    }
    /// The arena.
    pub fn arena(&self) -> &Arena {
        unimplemented!()
    }
}
