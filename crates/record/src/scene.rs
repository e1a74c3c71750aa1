//! The scenes of the arena and the robot, in the Foxglove SDK's well-known schemas
//! ([`foxglove::schemas`]).
//!
//! Foxglove works in metres; the simulator in millimetres: every length is divided by 1000 here
//! and nowhere else. The arena frame is `arena` (z up, the floor at z = 0); the robot's frame is
//! `robot` (x forward, y to the left), placed by a `foxglove.FrameTransform` every control step.

use foxglove::schemas::{
    ArrowPrimitive, Color, CubePrimitive, CylinderPrimitive, KeyValuePair, LinePrimitive, Point3,
    Pose, Quaternion, SceneEntity, SceneUpdate, Timestamp, TriangleListPrimitive, Vector3,
};
use khepera_sim::{Arena, Obstacle, SensorConfig};

/// The fixed frame: the arena's, with the simulator's x and y.
pub const ARENA_FRAME: &str = "arena";
/// The robot's frame (x forward, y to the left).
pub const ROBOT_FRAME: &str = "robot";

/// Height the walls and obstacles are drawn with, m (the paper's obstacles are a few cm high).
const OBSTACLE_HEIGHT_M: f64 = 0.05;
/// Wall thickness drawn, m.
const WALL_THICKNESS_M: f64 = 0.005;
/// The robot body's height, m (30 mm: khepera.md).
const BODY_HEIGHT_M: f64 = 0.03;
/// Height of the sensor rays above the floor, m.
const RAY_HEIGHT_M: f64 = 0.02;

/// Millimetres to metres.
pub fn m(mm: f32) -> f64 {
    f64::from(mm) / 1000.0
}

/// A robot time in ns as a Foxglove timestamp.
pub fn time(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

/// A rotation of `yaw` radians about z.
pub fn yaw(yaw: f64) -> Quaternion {
    let (s, c) = (yaw / 2.0).sin_cos();
    Quaternion {
        x: 0.0,
        y: 0.0,
        z: s,
        w: c,
    }
}

/// A pose at (`x`, `y`, `z`) m, turned `yaw` rad about z.
pub fn pose_at(x: f64, y: f64, z: f64, yaw_rad: f64) -> Option<Pose> {
    Some(Pose {
        position: Some(Vector3 { x, y, z }),
        orientation: Some(yaw(yaw_rad)),
    })
}

const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

/// An empty entity `id` in `frame_id` at `timestamp`.
fn entity(timestamp: Timestamp, frame_id: &str, id: &str) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp),
        frame_id: frame_id.to_string(),
        id: id.to_string(),
        ..SceneEntity::default()
    }
}

const WALL: Color = rgba(0.15, 0.15, 0.15, 1.0);
const OBSTACLE: Color = rgba(0.35, 0.35, 0.35, 1.0);
const BODY: Color = rgba(0.2, 0.45, 0.85, 0.9);
const HEADING: Color = rgba(1.0, 1.0, 1.0, 1.0);

/// The arena as a scene in the `arena` frame: one entity `walls` (one thin cube per wall
/// segment) and one entity per obstacle, `obstacle-K` (cylinders as cylinders, boxes as cubes,
/// polygons as prisms of triangles).
pub fn arena_scene(arena: &Arena, timestamp: Timestamp) -> SceneUpdate {
    let mut walls = entity(timestamp, ARENA_FRAME, "walls");
    let n = arena.walls.len();
    for k in 0..n {
        let (a, b) = (arena.walls[k], arena.walls[(k + 1) % n]);
        let (dx, dy) = (m(b[0]) - m(a[0]), m(b[1]) - m(a[1]));
        let length = dx.hypot(dy);
        if length == 0.0 {
            continue;
        }
        walls.cubes.push(CubePrimitive {
            pose: pose_at(
                (m(a[0]) + m(b[0])) / 2.0,
                (m(a[1]) + m(b[1])) / 2.0,
                OBSTACLE_HEIGHT_M / 2.0,
                dy.atan2(dx),
            ),
            size: Some(Vector3 {
                x: length + WALL_THICKNESS_M,
                y: WALL_THICKNESS_M,
                z: OBSTACLE_HEIGHT_M,
            }),
            color: Some(WALL),
        });
    }
    let mut entities = vec![walls];
    for (k, obstacle) in arena.obstacles.iter().enumerate() {
        let mut entity = entity(timestamp, ARENA_FRAME, &format!("obstacle-{k}"));
        entity.metadata.push(KeyValuePair {
            key: "label".into(),
            value: arena.obstacle_label(k),
        });
        match obstacle {
            Obstacle::Cylinder { center, radius } => entity.cylinders.push(CylinderPrimitive {
                pose: pose_at(m(center[0]), m(center[1]), OBSTACLE_HEIGHT_M / 2.0, 0.0),
                size: Some(Vector3 {
                    x: 2.0 * m(*radius),
                    y: 2.0 * m(*radius),
                    z: OBSTACLE_HEIGHT_M,
                }),
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: Some(OBSTACLE),
            }),
            Obstacle::Box {
                center,
                size,
                angle_deg,
            } => entity.cubes.push(CubePrimitive {
                pose: pose_at(
                    m(center[0]),
                    m(center[1]),
                    OBSTACLE_HEIGHT_M / 2.0,
                    f64::from(*angle_deg).to_radians(),
                ),
                size: Some(Vector3 {
                    x: m(size[0]),
                    y: m(size[1]),
                    z: OBSTACLE_HEIGHT_M,
                }),
                color: Some(OBSTACLE),
            }),
            Obstacle::Polygon { points } => entity.triangles.push(prism(points)),
        }
        entities.push(entity);
    }
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// A convex polygon extruded to the obstacle height, as a triangle list.
fn prism(points: &[[f32; 2]]) -> TriangleListPrimitive {
    let v = |p: [f32; 2], z: f64| Point3 {
        x: m(p[0]),
        y: m(p[1]),
        z,
    };
    let mut tris = Vec::new();
    let n = points.len();
    for k in 1..n.saturating_sub(1) {
        for z in [0.0, OBSTACLE_HEIGHT_M] {
            tris.extend([v(points[0], z), v(points[k], z), v(points[k + 1], z)]);
        }
    }
    for k in 0..n {
        let (a, b) = (points[k], points[(k + 1) % n]);
        tris.extend([v(a, 0.0), v(b, 0.0), v(b, OBSTACLE_HEIGHT_M)]);
        tris.extend([v(a, 0.0), v(b, OBSTACLE_HEIGHT_M), v(a, OBSTACLE_HEIGHT_M)]);
    }
    TriangleListPrimitive {
        pose: pose_at(0.0, 0.0, 0.0, 0.0),
        points: tris,
        color: Some(OBSTACLE),
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// The colour of a sensor ray reading `r` (0 grey, 1 red).
fn ray_color(r: f32) -> Color {
    let r = r.clamp(0.0, 1.0);
    let r = f64::from(r);
    rgba(
        0.5 + 0.5 * r,
        0.5 * (1.0 - r),
        0.5 * (1.0 - r),
        0.4 + 0.6 * r,
    )
}

/// The robot in its own frame (`robot`, frame-locked, so it follows the transforms): the entity
/// `robot`, the body as a cylinder, the heading as an arrow and the eight sensor rays as a faint
/// line list (each from the sensor along its heading to the sensor's range), published once;
/// and one entity per ray, `ray-0` to `ray-7`, the ray as a line list lit by its reading (in
/// tenths; empty when the reading rounds to 0), republished when its level changes.
pub struct RobotScene {
    body: SceneUpdate,
    /// Each ray's two ends, m.
    ends: Vec<[Point3; 2]>,
}

impl RobotScene {
    /// The scene of a robot of `radius_mm` with `sensors`.
    pub fn new(radius_mm: f32, sensors: &SensorConfig) -> Self {
        let mut robot = entity(time(0), ROBOT_FRAME, "robot");
        robot.frame_locked = true;
        let d = 2.0 * m(radius_mm);
        robot.cylinders.push(CylinderPrimitive {
            pose: pose_at(0.0, 0.0, BODY_HEIGHT_M / 2.0, 0.0),
            size: Some(Vector3 {
                x: d,
                y: d,
                z: BODY_HEIGHT_M,
            }),
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: Some(BODY),
        });
        robot.arrows.push(ArrowPrimitive {
            pose: pose_at(0.0, 0.0, BODY_HEIGHT_M + 0.002, 0.0),
            shaft_length: 0.6 * m(radius_mm),
            shaft_diameter: 0.004,
            head_length: 0.4 * m(radius_mm),
            head_diameter: 0.01,
            color: Some(HEADING),
        });
        let ends: Vec<[Point3; 2]> = sensors
            .positions_mm
            .iter()
            .zip(sensors.headings_deg)
            .map(|(p, heading)| {
                let (s, c) = f64::from(heading).to_radians().sin_cos();
                let (x, y) = (m(p[0]), m(p[1]));
                let range = m(sensors.range_mm);
                [
                    Point3 {
                        x,
                        y,
                        z: RAY_HEIGHT_M,
                    },
                    Point3 {
                        x: x + c * range,
                        y: y + s * range,
                        z: RAY_HEIGHT_M,
                    },
                ]
            })
            .collect();
        robot.lines.push(line_list(
            ends.iter().flatten().copied().collect(),
            Vec::new(),
            1.0,
        ));
        Self {
            body: SceneUpdate {
                deletions: Vec::new(),
                entities: vec![robot],
            },
            ends,
        }
    }

    /// How lit each ray is for `readings`: the reading in tenths (0-10). The recorder
    /// republishes a ray only when its level changes.
    pub fn levels(readings: &[f32; 8]) -> [u8; 8] {
        // Non-negative: + 0.5 and truncation is `round` (a libm call without SSE4.1).
        readings.map(|r| (r.clamp(0.0, 1.0) * 10.0 + 0.5) as u8)
    }

    /// The body (entity `robot`) at `timestamp`.
    pub fn body(&mut self, timestamp: Timestamp) -> &SceneUpdate {
        self.body.entities[0].timestamp = Some(timestamp);
        &self.body
    }

    /// The number of rays.
    pub fn ray_count(&self) -> usize {
        self.ends.len()
    }

    /// Ray `k` (entity `ray-K`) lit at `level` (see [`Self::levels`]) at `timestamp`: a line
    /// list of the ray in its colour, no point when the level is 0.
    pub fn ray(&self, k: usize, level: u8, timestamp: Timestamp) -> SceneEntity {
        let mut ray = entity(timestamp, ROBOT_FRAME, &format!("ray-{k}"));
        ray.frame_locked = true;
        let points = if level > 0 {
            self.ends[k].to_vec()
        } else {
            Vec::new()
        };
        let mut line = line_list(points, Vec::new(), 3.0);
        line.color = Some(ray_color(f32::from(level.min(10)) / 10.0));
        ray.lines.push(line);
        ray
    }
}

/// A line list of `points` (pairs), coloured per point by `colors` or else faint grey.
fn line_list(points: Vec<Point3>, colors: Vec<Color>, thickness: f64) -> LinePrimitive {
    LinePrimitive {
        // foxglove.LineType LINE_LIST.
        r#type: 2,
        pose: pose_at(0.0, 0.0, 0.0, 0.0),
        thickness,
        scale_invariant: true,
        points,
        color: Some(ray_color(0.0)),
        colors,
        indices: Vec::new(),
    }
}
