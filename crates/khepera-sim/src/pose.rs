//! The robot's pose.

use serde::{Deserialize, Serialize};

/// A pose in the arena frame: millimetres, heading in radians counter-clockwise from +x.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// x, mm.
    pub x: f32,
    /// y, mm.
    pub y: f32,
    /// Heading, rad, counter-clockwise from +x.
    pub heading: f32,
}

impl Pose {
    /// A pose from a position in mm and a heading in radians.
    pub const fn new(x: f32, y: f32, heading: f32) -> Self {
        Self { x, y, heading }
    }

    /// A pose from a position in mm and a heading in degrees.
    pub fn from_degrees(x: f32, y: f32, heading_deg: f32) -> Self {
        Self::new(x, y, heading_deg.to_radians())
    }

    /// The same pose with its heading in (-π, π], as the simulator holds it once placed.
    pub fn wrapped(self) -> Self {
        Self {
            heading: wrap_angle(self.heading),
            ..self
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.heading.is_finite()
    }
}

/// `angle` (radians) in (-π, π]: headings never grow without bound over long runs. An angle
/// already in range is returned exactly.
pub fn wrap_angle(angle: f32) -> f32 {
    use core::f32::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        angle
    } else {
        let h = (angle + PI).rem_euclid(TAU) - PI;
        if h <= -PI { h + TAU } else { h }
    }
}
