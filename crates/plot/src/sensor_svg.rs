//! The picture of the paper's figure 2: each sensor's maximum response to a pen rotating around
//! the robot, as a segment from the sensor towards the pen.

use std::path::Path;

use khepera_sim::SimConfig;
use khepera_sim::sensor_response::PenResponse;
use plotters::prelude::*;

use crate::error::PlotError;
use crate::robot_frame::RobotFrame;
use crate::svg::write_svg;

/// Picture size, pixels.
const SIZE: u32 = 520;
/// Pixels per millimetre.
const SCALE: f64 = 4.0;
/// Length of a segment for a reading of 1.0, mm (the grey circle's radius above the sensor).
const UNIT_MM: f64 = 25.0;

/// Writes figure 2 for `pen` as an SVG: the robot body, the eight sensors, a segment per sensor
/// towards the bearing of its maximum whose length is the reading, and a grey circle marking a
/// reading of 1.0.
pub fn write_figure_2(path: &Path, config: &SimConfig, pen: &PenResponse) -> Result<(), PlotError> {
    write_svg(path, (SIZE, SIZE + 40), |root| {
        let centre = (f64::from(SIZE) / 2.0, f64::from(SIZE) / 2.0 + 40.0);
        let frame = RobotFrame {
            centre,
            scale: SCALE,
        };
        let px = |x: f64, y: f64| frame.px(x, y);
        let radius = f64::from(config.body.radius_mm);
        frame.draw_body(
            root,
            radius,
            UNIT_MM,
            RGBColor(200, 200, 200).stroke_width(2),
            BLACK.stroke_width(2),
        )?;
        for k in 0..qlearn::SENSORS {
            let [sx, sy] = config.sensor.positions_mm[k].map(f64::from);
            let bearing = f64::from(pen.bearings_deg[k]).to_radians();
            let length = f64::from(pen.maxima[k]) * UNIT_MM;
            let end = (sx + length * bearing.cos(), sy + length * bearing.sin());
            root.draw(&PathElement::new(
                vec![px(sx, sy), px(end.0, end.1)],
                BLUE.stroke_width(4),
            ))?;
            root.draw(&Circle::new(px(sx, sy), 4, BLACK.filled()))?;
            let label = (sx * 0.55, sy * 0.55);
            root.draw(&Text::new(
                format!("{}", k + 1),
                px(label.0, label.1),
                ("sans-serif", 16),
            ))?;
        }
        let title = format!(
            "Figure 2: maximum reading per sensor, {} mm pen rotating {} mm from the body (grey: 1.0)",
            pen.pen_diameter_mm, pen.gap_mm
        );
        root.draw(&Text::new(title, (10, 10), ("sans-serif", 13)))?;
        Ok(())
    })
}
