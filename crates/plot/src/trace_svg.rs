//! Top-down pictures of an arena and a robot's path, like the paper's figures 5, 12 and 40.

use std::path::Path;

use khepera_sim::{Arena, Obstacle, Pose};
use plotters::prelude::*;

use crate::error::PlotError;
use crate::svg::{DrawError, Svg, write_svg};

/// Pixels per millimetre.
const SCALE: f64 = 2.0;
/// Margin around the arena, pixels.
const MARGIN: f64 = 24.0;
/// Robot body radius drawn, mm (the paper's figure 5 circles are the 55 mm body).
const BODY_RADIUS_MM: f64 = 27.5;

/// Where the arena's millimetres land on the picture.
struct Frame {
    min: [f64; 2],
    max: [f64; 2],
}

impl Frame {
    fn of(arena: &Arena) -> Self {
        let mut min = [f64::INFINITY; 2];
        let mut max = [f64::NEG_INFINITY; 2];
        for p in &arena.walls {
            for k in 0..2 {
                min[k] = min[k].min(f64::from(p[k]));
                max[k] = max[k].max(f64::from(p[k]));
            }
        }
        if !min[0].is_finite() {
            min = [0.0, 0.0];
            max = [100.0, 100.0];
        }
        Self { min, max }
    }

    fn size(&self) -> (u32, u32) {
        let w = (self.max[0] - self.min[0]) * SCALE + 2.0 * MARGIN;
        let h = (self.max[1] - self.min[1]) * SCALE + 2.0 * MARGIN + MARGIN;
        (w.ceil() as u32, h.ceil() as u32)
    }

    fn px(&self, x: f64, y: f64) -> (i32, i32) {
        let px = MARGIN + (x - self.min[0]) * SCALE;
        let py = 2.0 * MARGIN + (self.max[1] - y) * SCALE;
        (px.round() as i32, py.round() as i32)
    }

    fn px_f32(&self, p: [f32; 2]) -> (i32, i32) {
        self.px(f64::from(p[0]), f64::from(p[1]))
    }
}

/// Writes an SVG of `arena` with the path `trace`: small black dots at the robot's centres,
/// grey circles for its body, obstacles in dark grey, and `title` above.
pub fn write_trace(
    path: &Path,
    arena: &Arena,
    trace: &[Pose],
    title: &str,
) -> Result<(), PlotError> {
    let frame = Frame::of(arena);
    write_svg(path, frame.size(), |root| {
        draw_arena(root, &frame, arena)?;
        let body = RGBColor(150, 150, 150).stroke_width(1);
        for pose in trace {
            let centre = frame.px(f64::from(pose.x), f64::from(pose.y));
            root.draw(&Circle::new(centre, (BODY_RADIUS_MM * SCALE) as i32, body))?;
        }
        let points: Vec<(i32, i32)> = trace
            .iter()
            .map(|p| frame.px(f64::from(p.x), f64::from(p.y)))
            .collect();
        root.draw(&PathElement::new(points.clone(), BLACK.stroke_width(1)))?;
        for centre in points {
            root.draw(&Circle::new(centre, 2, BLACK.filled()))?;
        }
        draw_title(root, title)
    })
}

/// Writes an SVG of `arena` alone: walls, obstacles in dark grey, each start pose as the body's
/// outline with a stroke along its heading, and `title` above.
pub fn write_arena(path: &Path, arena: &Arena, title: &str) -> Result<(), PlotError> {
    let frame = Frame::of(arena);
    write_svg(path, frame.size(), |root| {
        draw_arena(root, &frame, arena)?;
        let start = RGBColor(30, 110, 200).stroke_width(2);
        for pose in &arena.starts {
            let (x, y) = (f64::from(pose.x), f64::from(pose.y));
            let (s, c) = f64::from(pose.heading).sin_cos();
            root.draw(&Circle::new(
                frame.px(x, y),
                (BODY_RADIUS_MM * SCALE) as i32,
                start,
            ))?;
            let tip = frame.px(x + BODY_RADIUS_MM * c, y + BODY_RADIUS_MM * s);
            root.draw(&PathElement::new(vec![frame.px(x, y), tip], start))?;
        }
        draw_title(root, title)
    })
}

/// `title` above the arena.
fn draw_title(root: &Svg<'_>, title: &str) -> Result<(), DrawError> {
    root.draw(&Text::new(
        title.to_string(),
        (MARGIN as i32, (MARGIN * 0.5) as i32),
        ("sans-serif", 16),
    ))
}

fn draw_arena<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    frame: &Frame,
    arena: &Arena,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut walls: Vec<(i32, i32)> = arena.walls.iter().map(|&p| frame.px_f32(p)).collect();
    if let Some(&first) = walls.first() {
        walls.push(first);
    }
    root.draw(&PathElement::new(walls, BLACK.stroke_width(3)))?;
    let fill = RGBColor(60, 60, 60).filled();
    for obstacle in &arena.obstacles {
        match obstacle {
            Obstacle::Cylinder { center, radius } => {
                let r = (f64::from(*radius) * SCALE).round() as i32;
                root.draw(&Circle::new(frame.px_f32(*center), r, fill))?;
            }
            Obstacle::Box {
                center,
                size,
                angle_deg,
            } => {
                let (s, c) = f64::from(*angle_deg).to_radians().sin_cos();
                let (hx, hy) = (f64::from(size[0]) / 2.0, f64::from(size[1]) / 2.0);
                let corners: Vec<(i32, i32)> = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]
                    .iter()
                    .map(|&(x, y)| {
                        frame.px(
                            f64::from(center[0]) + c * x - s * y,
                            f64::from(center[1]) + s * x + c * y,
                        )
                    })
                    .collect();
                root.draw(&Polygon::new(corners, fill))?;
            }
            Obstacle::Polygon { points } => {
                let corners: Vec<(i32, i32)> = points.iter().map(|&p| frame.px_f32(p)).collect();
                root.draw(&Polygon::new(corners, fill))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arena_is_drawn_with_every_obstacle_and_start_pose() {
        let arena = Arena::resolve("gen:clutter:7").unwrap();
        let svg = crate::svg::drawn(|path| write_arena(path, &arena, &arena.name));
        assert!(svg.contains("gen:clutter:7"));
        // One outline per start pose, one disc per cylinder: plotters draws both as circles.
        let cylinders = arena
            .obstacles
            .iter()
            .filter(|o| matches!(o, Obstacle::Cylinder { .. }))
            .count();
        assert_eq!(
            svg.matches("<circle").count(),
            arena.starts.len() + cylinders
        );
        let polygons = arena.obstacles.len() - cylinders;
        assert_eq!(svg.matches("<polygon").count(), polygons);
    }
}
