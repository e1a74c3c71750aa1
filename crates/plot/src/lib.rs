//! The pictures of khepera-rl, as SVG drawn with plotters (no system fonts needed): a
//! comparison's figures, a robot's path over its arena, the sensor response of figure 2 and
//! Q-KOHON's prototypes (figure 42). The only crate of the workspace that draws.
#![warn(missing_docs)]

pub mod error;
pub mod figures;
pub mod prototypes_svg;
mod robot_frame;
pub mod sensor_svg;
mod svg;
pub mod trace_svg;

pub use error::PlotError;
