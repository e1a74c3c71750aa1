//! Top-down pictures of an arena and the robot, drawn in Rust: an RGB raster for
//! `render_mode="rgb_array"` and a character map for `render_mode="ansi"`.

use khepera_sim::{Arena, BodyConfig, Obstacle, Pose};
use qlearn::Situation;

/// The body drawn: the Khepera's, as the environments simulate it.
const ROBOT_RADIUS_MM: f32 = BodyConfig::KHEPERA_RADIUS_MM;

/// Where each sensor sits on the body, degrees counter-clockwise from the heading, by paper
/// number minus one (0-5 the front six from left to right, 6 back right, 7 back left).
const SENSOR_ANGLES_DEG: [f32; 8] = [90.0, 45.0, 10.0, -10.0, -45.0, -90.0, -170.0, 170.0];

const FREE: [u8; 3] = [250, 250, 245];
const OUTSIDE: [u8; 3] = [170, 170, 170];
const OBSTACLE: [u8; 3] = [90, 80, 70];
const WALL: [u8; 3] = [20, 20, 20];
const BODY: [u8; 3] = [40, 110, 200];
const HEADING: [u8; 3] = [255, 255, 255];

/// The even-odd point-in-polygon test.
pub fn contains(points: &[[f32; 2]], p: [f32; 2]) -> bool {
    let mut inside = false;
    let n = points.len();
    for i in 0..n {
        let a = points[i];
        let b = points[(i + n - 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn segment_distance(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

fn wall_distance(walls: &[[f32; 2]], p: [f32; 2]) -> f32 {
    let n = walls.len();
    (0..n)
        .map(|i| segment_distance(p, walls[i], walls[(i + 1) % n]))
        .fold(f32::INFINITY, f32::min)
}

fn inside_obstacle(obstacle: &Obstacle, p: [f32; 2]) -> bool {
    match obstacle {
        Obstacle::Cylinder { center, radius } => {
            (p[0] - center[0]).hypot(p[1] - center[1]) <= *radius
        }
        Obstacle::Box {
            center,
            size,
            angle_deg,
        } => {
            let (s, c) = (-angle_deg.to_radians()).sin_cos();
            let (dx, dy) = (p[0] - center[0], p[1] - center[1]);
            let (u, v) = (c * dx - s * dy, s * dx + c * dy);
            u.abs() <= size[0] / 2.0 && v.abs() <= size[1] / 2.0
        }
        Obstacle::Polygon { points } => contains(points, p),
    }
}

/// What lies at `p`: free floor, outside the walls, an obstacle.
pub fn cell(arena: &Arena, p: [f32; 2]) -> [u8; 3] {
    if !contains(&arena.walls, p) {
        OUTSIDE
    } else if arena.obstacles.iter().any(|o| inside_obstacle(o, p)) {
        OBSTACLE
    } else {
        FREE
    }
}

/// The arena's bounding box, `[min_x, min_y, max_x, max_y]`, mm, with a small margin.
pub fn bounds(arena: &Arena) -> [f32; 4] {
    let mut b = [
        f32::INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NEG_INFINITY,
    ];
    for p in &arena.walls {
        b = [
            b[0].min(p[0]),
            b[1].min(p[1]),
            b[2].max(p[0]),
            b[3].max(p[1]),
        ];
    }
    if !b.iter().all(|v| v.is_finite()) || b[2] <= b[0] || b[3] <= b[1] {
        return [0.0, 0.0, 1.0, 1.0];
    }
    let margin = 0.03 * (b[2] - b[0]).max(b[3] - b[1]);
    [b[0] - margin, b[1] - margin, b[2] + margin, b[3] + margin]
}

/// A static picture of an arena, `width` pixels wide, redrawn with the robot on each frame.
#[derive(Debug, Clone)]
pub struct Canvas {
    /// Pixels across.
    pub width: usize,
    /// Pixels down.
    pub height: usize,
    bounds: [f32; 4],
    scale: f32,
    background: Vec<u8>,
}

impl Canvas {
    /// The arena drawn `width` pixels wide (the height follows its aspect ratio).
    pub fn new(arena: &Arena, width: usize) -> Self {
        let bounds = bounds(arena);
        let scale = width as f32 / (bounds[2] - bounds[0]);
        let height = (((bounds[3] - bounds[1]) * scale).round() as usize).max(1);
        let mut canvas = Self {
            width,
            height,
            bounds,
            scale,
            background: vec![0; width * height * 3],
        };
        let wall_px = 1.5 / scale;
        for row in 0..height {
            for col in 0..width {
                let p = canvas.world(col, row);
                let colour = if wall_distance(&arena.walls, p) <= wall_px {
                    WALL
                } else {
                    cell(arena, p)
                };
                let i = (row * width + col) * 3;
                canvas.background[i..i + 3].copy_from_slice(&colour);
            }
        }
        canvas
    }

    /// The arena point at the centre of pixel (`col`, `row`); row 0 is the top (largest y).
    fn world(&self, col: usize, row: usize) -> [f32; 2] {
        [
            self.bounds[0] + (col as f32 + 0.5) / self.scale,
            self.bounds[3] - (row as f32 + 0.5) / self.scale,
        ]
    }

    fn pixel(&self, p: [f32; 2]) -> (f32, f32) {
        (
            (p[0] - self.bounds[0]) * self.scale,
            (self.bounds[3] - p[1]) * self.scale,
        )
    }

    /// The picture with the robot at `pose`, its sensors shaded by `sensors` (red: close);
    /// `height × width × 3` bytes.
    pub fn frame(&self, pose: Pose, sensors: &Situation) -> Vec<u8> {
        let mut image = self.background.clone();
        let (cx, cy) = self.pixel([pose.x, pose.y]);
        let r = (ROBOT_RADIUS_MM * self.scale).max(2.0);
        let (hx, hy) = (pose.heading.cos(), -pose.heading.sin());
        let sensor_r = (r * 0.28).max(1.0);
        let sensor_pos: Vec<(f32, f32, f32)> = SENSOR_ANGLES_DEG
            .iter()
            .zip(sensors)
            .map(|(deg, &v)| {
                let a = pose.heading + deg.to_radians();
                (cx + 0.78 * r * a.cos(), cy - 0.78 * r * a.sin(), v)
            })
            .collect();
        let (x0, x1) = (
            (cx - r).floor().max(0.0) as usize,
            (cx + r).ceil().max(0.0) as usize,
        );
        let (y0, y1) = (
            (cy - r).floor().max(0.0) as usize,
            (cy + r).ceil().max(0.0) as usize,
        );
        for row in y0..y1.min(self.height) {
            for col in x0..x1.min(self.width) {
                let (px, py) = (col as f32 + 0.5, row as f32 + 0.5);
                let (dx, dy) = (px - cx, py - cy);
                if dx * dx + dy * dy > r * r {
                    continue;
                }
                let mut colour = BODY;
                // The heading: a white bar from the centre to the front edge.
                let along = dx * hx + dy * hy;
                let across = (dx * -hy + dy * hx).abs();
                if along > 0.0 && across <= (r * 0.12).max(0.6) {
                    colour = HEADING;
                }
                for &(sx, sy, v) in &sensor_pos {
                    if (px - sx).powi(2) + (py - sy).powi(2) <= sensor_r * sensor_r {
                        let v = v.clamp(0.0, 1.0);
                        colour = [255, (220.0 * (1.0 - v)) as u8, (60.0 * (1.0 - v)) as u8];
                    }
                }
                let i = (row * self.width + col) * 3;
                image[i..i + 3].copy_from_slice(&colour);
            }
        }
        image
    }
}

/// A character map of the arena with the robot, `columns` wide, and its readings below.
pub fn ansi(arena: &Arena, pose: Pose, sensors: &Situation, columns: usize) -> String {
    let b = bounds(arena);
    // A character cell is about twice as tall as it is wide.
    let scale = columns as f32 / (b[2] - b[0]);
    let rows = (((b[3] - b[1]) * scale / 2.0).round() as usize).max(1);
    let heading_mark = {
        let octant = ((pose.heading.rem_euclid(std::f32::consts::TAU))
            / (std::f32::consts::TAU / 8.0)
            + 0.5) as usize
            % 8;
        ['>', '/', '^', '\\', '<', '/', 'v', '\\'][octant]
    };
    let mut out = String::with_capacity((columns + 1) * (rows + 4));
    for row in 0..rows {
        for col in 0..columns {
            let p = [
                b[0] + (col as f32 + 0.5) / scale,
                b[3] - (row as f32 + 0.5) * 2.0 / scale,
            ];
            let d = (p[0] - pose.x).hypot(p[1] - pose.y);
            let c = if d <= 0.5 / scale {
                heading_mark
            } else if d <= ROBOT_RADIUS_MM {
                'o'
            } else {
                match cell(arena, p) {
                    FREE => ' ',
                    OBSTACLE => '#',
                    _ => '.',
                }
            };
            out.push(c);
        }
        out.push('\n');
    }
    out.push_str(&format!(
        "pose x={:.1} mm y={:.1} mm heading={:.1} deg\nsensors",
        pose.x,
        pose.y,
        pose.heading.to_degrees()
    ));
    for (i, v) in sensors.iter().enumerate() {
        out.push_str(&format!(" #{}={:.2}", i + 1, v));
    }
    out.push('\n');
    out
}
