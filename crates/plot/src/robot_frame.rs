//! The robot drawn in its own frame, as the sensor pictures show it: forward upwards, left to
//! the left.

use plotters::prelude::*;

use crate::svg::{DrawError, Svg};

/// Where a point of the robot's frame (mm; x forward, y to the left) falls in a picture.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RobotFrame {
    /// The pixel of the robot's centre.
    pub(crate) centre: (f64, f64),
    /// Pixels per millimetre.
    pub(crate) scale: f64,
}

impl RobotFrame {
    /// The pixel of the point `(x, y)` mm.
    pub(crate) fn px(&self, x: f64, y: f64) -> (i32, i32) {
        (
            (self.centre.0 - y * self.scale).round() as i32,
            (self.centre.1 - x * self.scale).round() as i32,
        )
    }

    /// Draws the ring `unit_mm` beyond the body (`ring`: where a sensor's segment of 1.0 ends),
    /// then the body of `radius_mm` (`outline`).
    pub(crate) fn draw_body(
        &self,
        area: &Svg<'_>,
        radius_mm: f64,
        unit_mm: f64,
        ring: ShapeStyle,
        outline: ShapeStyle,
    ) -> Result<(), DrawError> {
        let centre = self.px(0.0, 0.0);
        area.draw(&Circle::new(
            centre,
            ((radius_mm + unit_mm) * self.scale) as i32,
            ring,
        ))?;
        area.draw(&Circle::new(
            centre,
            (radius_mm * self.scale) as i32,
            outline,
        ))
    }
}
