//! A valid arena near the size limits of `khepera_sim::limits`, as TOML: the walls a jagged
//! circle of `MAX_POLYGON_POINTS` points, `MAX_OBSTACLES` obstacles on a grid (one in five a
//! convex polygon, together `MAX_OBSTACLE_POINTS` points or just under), `MAX_STARTS` start
//! poses between them.

use std::fmt::Write as _;

use khepera_sim::limits::{MAX_OBSTACLE_POINTS, MAX_OBSTACLES, MAX_POLYGON_POINTS, MAX_STARTS};

/// Centre of the arena, mm.
const CENTRE: f64 = 50_000.0;
/// Grid spacing of the obstacles, mm.
const SPACING: f64 = 400.0;

/// The TOML text of the large arena.
pub fn large_arena_toml() -> String {
    let mut text = String::from("name = \"large\"\n[walls]\npoints = [");
    for k in 0..MAX_POLYGON_POINTS {
        let t = k as f64 / MAX_POLYGON_POINTS as f64 * std::f64::consts::TAU;
        // A jagged radius: every edge differs, none crosses another.
        let r = 40_000.0 + 50.0 * ((k * 7919) % 13) as f64;
        let _ = write!(
            text,
            "[{:.2}, {:.2}],",
            CENTRE + r * t.cos(),
            CENTRE + r * t.sin()
        );
    }
    text.push_str("]\n");
    let side = (MAX_OBSTACLES as f64).sqrt().ceil() as usize;
    let origin = CENTRE - SPACING * side as f64 / 2.0;
    let polygons = MAX_OBSTACLES / 5;
    let sides = (MAX_OBSTACLE_POINTS / polygons).min(MAX_POLYGON_POINTS);
    for k in 0..MAX_OBSTACLES {
        let (x, y) = (
            origin + SPACING * (k % side) as f64,
            origin + SPACING * (k / side) as f64,
        );
        if k % 5 == 0 {
            text.push_str("[[polygon]]\npoints = [");
            for j in 0..sides {
                let t = j as f64 / sides as f64 * std::f64::consts::TAU;
                let _ = write!(
                    text,
                    "[{:.3}, {:.3}],",
                    x + 60.0 * t.cos(),
                    y + 60.0 * t.sin()
                );
            }
            text.push_str("]\n");
        } else {
            let _ = writeln!(text, "[[cylinder]]\ncenter = [{x}, {y}]\nradius = 50.0");
        }
    }
    for k in 0..MAX_STARTS {
        // Half-way between grid points: 200 mm from every obstacle's centre diagonal.
        let (x, y) = (
            origin + SPACING * ((k % side) as f64 + 0.5),
            origin + SPACING * ((k / side) as f64 + 0.5),
        );
        let _ = writeln!(text, "[[start]]\nx = {x}\ny = {y}");
    }
    text
}
