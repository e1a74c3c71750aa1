//! Q-KOHON's map drawn like the paper's figure 42: one panel per neurone with its prototype
//! situation, action and Q.

use std::path::Path;

use khepera_lab::inspect::{MapSummary, map_summary};
use khepera_sim::SimConfig;
use plotters::prelude::*;
use som::QKohon;

use crate::error::PlotError;
use crate::robot_frame::RobotFrame;
use crate::svg::write_svg;

/// Side of one neurone's panel, pixels.
const PANEL: u32 = 200;
/// Height of the title band, pixels.
const TITLE: u32 = 36;
/// Pixels per millimetre inside a panel.
const PANEL_SCALE: f64 = 1.6;
/// Length of a segment for a weight of 1.0, mm.
const UNIT_MM: f64 = 30.0;

/// Draws Q-KOHON's map like the paper's figure 42: one panel per neurone laid out as the grid
/// (N1 top left), each with the robot's body, a segment per sensor pointing outwards from the
/// sensor whose length is the neurone's weight for it (grey circle: 1.0), the neurone's action
/// in speed units and its Q (green when non-negative, red otherwise).
pub fn write_prototypes(path: &Path, learner: &QKohon, title: &str) -> Result<(), PlotError> {
    write_map(path, &map_summary(learner), title)
}

/// Draws a map learner's [`MapSummary`] (Q-KOHON's or `som-qvec`'s) as figure 42: see
/// [`write_prototypes`].
pub fn write_map(path: &Path, map: &MapSummary, title: &str) -> Result<(), PlotError> {
    let (columns, rows) = (map.columns.max(1) as u32, map.rows.max(1) as u32);
    write_svg(path, (columns * PANEL, rows * PANEL + TITLE), |root| {
        root.draw(&Text::new(title.to_string(), (10, 10), ("sans-serif", 15)))?;
        let sim = SimConfig::default();
        let radius = f64::from(sim.body.radius_mm);
        for neuron in &map.neurons {
            let origin = (
                neuron.column as u32 * PANEL,
                neuron.row as u32 * PANEL + TITLE,
            );
            let panel = root.clone().shrink(origin, (PANEL, PANEL));
            panel.draw(&Rectangle::new(
                [(0, 0), (PANEL as i32 - 1, PANEL as i32 - 1)],
                RGBColor(180, 180, 180),
            ))?;
            let centre = (f64::from(PANEL) / 2.0, f64::from(PANEL) / 2.0 + 8.0);
            let frame = RobotFrame {
                centre,
                scale: PANEL_SCALE,
            };
            let px = |x: f64, y: f64| frame.px(x, y);
            frame.draw_body(
                &panel,
                radius,
                UNIT_MM,
                RGBColor(215, 215, 215).into(),
                BLACK.stroke_width(1),
            )?;
            for (k, &weight) in neuron.sensors.iter().enumerate() {
                let [sx, sy] = sim.sensor.positions_mm[k].map(f64::from);
                let norm = sx.hypot(sy).max(1e-6);
                let length = f64::from(weight.clamp(0.0, 1.5)) * UNIT_MM;
                let end = (sx + length * sx / norm, sy + length * sy / norm);
                panel.draw(&PathElement::new(
                    vec![px(sx, sy), px(end.0, end.1)],
                    BLUE.stroke_width(3),
                ))?;
                panel.draw(&Circle::new(px(sx, sy), 2, BLACK.filled()))?;
                let label = px(sx * 0.6, sy * 0.6);
                panel.draw(&Text::new(
                    format!("{}", k + 1),
                    (label.0 - 3, label.1 - 5),
                    ("sans-serif", 10),
                ))?;
            }
            let q_colour = if neuron.q >= 0.0 {
                RGBColor(0, 130, 0)
            } else {
                RGBColor(200, 0, 0)
            };
            panel.draw(&Text::new(
                format!("N{}", neuron.index + 1),
                (6, 5),
                ("sans-serif", 13).into_font().color(&BLACK),
            ))?;
            panel.draw(&Text::new(
                format!("Q {:+.2}", neuron.q),
                (PANEL as i32 - 62, 5),
                ("sans-serif", 13).into_font().color(&q_colour),
            ))?;
            panel.draw(&Text::new(
                format!("action ({}, {})", neuron.command[0], neuron.command[1]),
                (6, PANEL as i32 - 18),
                ("sans-serif", 12),
            ))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use khepera_lab::inspect::{Details, describe};
    use khepera_lab::learners::{AnyLearner, LearnerKind};

    use super::*;

    #[test]
    fn the_prototypes_svg_has_sixteen_panels() {
        let AnyLearner::Som(learner) = LearnerKind::Som.build(3, 100) else {
            unreachable!()
        };
        let svg = crate::svg::drawn(|path| write_prototypes(path, &learner, "test"));
        assert_eq!(
            (1..=16)
                .filter(|k| svg.contains(&format!("\nN{k}\n</text>")))
                .count(),
            16
        );
        // som-qvec's map is drawn the same way, from its description.
        let Details::Map(map) = describe(&LearnerKind::SomQvec.build(3, 100)).details else {
            panic!("som-qvec has a map")
        };
        assert_eq!(map.neurons.len(), 16);
        let svg = crate::svg::drawn(|path| write_map(path, &map, "test"));
        assert!(svg.contains("\nN16\n</text>"));
    }
}
