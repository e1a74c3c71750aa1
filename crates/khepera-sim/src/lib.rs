//! Rapier2D simulator of the Khepera I robot for khepera-rl: a 55 mm differential-drive disc
//! with eight infra-red proximity sensors, in arenas of walls, cylinders, boxes and polygons.
//!
//! - [`Simulator`]: places, steps and senses the robot, deterministically from a seed;
//! - [`Arena`] and [`Obstacle`]: arenas from built-in or user TOML files ([`arena_file`]
//!   documents the schema), or generated from a seed ([`generated`]: `gen:clutter:7`); lists
//!   and ranges of them ([`arena_list`]: `a4,gen:rooms:1..20`);
//! - [`SimConfig`]: every parameter (body, drive, sensors) in one serialisable struct;
//! - [`RobotModel`]: the robots modelled (the Khepera I, the default, and the e-puck), as data;
//! - [`sensor_response`]: the data of the paper's figure 2 (sensor heterogeneity).
//!
//! Physics is not stepped: walls and obstacles are static colliders in a BVH built once, and
//! the robot's moves are shape casts against them (see [`Simulator`]), which keeps a control
//! step in the microseconds.
#![warn(missing_docs)]

mod arena;
pub mod arena_file;
pub mod arena_list;
mod config;
mod drive;
mod edge_index;
mod error;
pub mod generated;
mod geometry;
pub mod limits;
mod obstacle;
mod pose;
mod ray_target;
pub mod robot_model;
mod sensor;
pub mod sensor_response;
mod simulator;
mod start;
mod world;

pub use arena::Arena;
pub use config::{BodyConfig, DriveConfig, SensorConfig, SensorResponse, SimConfig};
pub use error::{ArenaError, ConfigError};
pub use obstacle::Obstacle;
pub use pose::{Pose, wrap_angle};
pub use qlearn::{Situation, WheelCommand};
pub use robot_model::{RobotModel, UnknownRobotModel};
pub use simulator::{Simulator, StepReport};
pub use start::FreeStart;
