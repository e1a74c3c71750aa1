//! The Foxglove message types a recording uses (JSON encoding, fields as in Foxglove's published
//! schemas), and the scenes of the arena and the robot.
//!
//! Foxglove works in metres; the simulator in millimetres: every length is divided by 1000 here
//! and nowhere else. The arena frame is `arena` (z up, the floor at z = 0); the robot's frame is
//! `robot` (x forward, y to the left), placed by a `foxglove.FrameTransform` every control step.

use khepera_sim::{Arena, Obstacle, Pose, SensorConfig};
use serde::Serialize;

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

/// `v` rounded to 10^-6.
pub fn micro(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

/// `foxglove` `time`: seconds and nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u64,
    /// Nanoseconds, below 10^9.
    pub nsec: u32,
}

impl Time {
    /// A time from nanoseconds.
    pub fn from_ns(ns: u64) -> Self {
        Self {
            sec: ns / 1_000_000_000,
            nsec: (ns % 1_000_000_000) as u32,
        }
    }
}

/// `foxglove.Vector3` (and `foxglove.Point3`, which has the same fields).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// `foxglove.Quaternion`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Quaternion {
    /// A rotation of `yaw` radians about z.
    pub fn yaw(yaw: f64) -> Self {
        let (s, c) = (yaw / 2.0).sin_cos();
        Self {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }

    /// The yaw of a rotation about z.
    pub fn to_yaw(self) -> f64 {
        2.0 * self.z.atan2(self.w)
    }
}

/// `foxglove.Pose`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FoxPose {
    /// Position.
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

impl FoxPose {
    /// At (`x`, `y`, `z`) m, turned `yaw` rad about z.
    pub fn at(x: f64, y: f64, z: f64, yaw: f64) -> Self {
        Self {
            position: Vector3 { x, y, z },
            orientation: Quaternion::yaw(yaw),
        }
    }

    /// The robot's pose on the floor, in metres, rounded to the micrometre (and the quaternion
    /// to 10^-6): far below the simulator's precision, and short to write.
    pub fn of_robot(pose: &Pose) -> Self {
        let mut fox = Self::at(m(pose.x), m(pose.y), 0.0, f64::from(pose.heading));
        let q = &mut fox.orientation;
        for v in [&mut fox.position.x, &mut fox.position.y, &mut q.z, &mut q.w] {
            *v = micro(*v);
        }
        fox
    }
}

/// `foxglove.Color`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    /// Red, 0-1.
    pub r: f32,
    /// Green, 0-1.
    pub g: f32,
    /// Blue, 0-1.
    pub b: f32,
    /// Alpha, 0-1.
    pub a: f32,
}

impl Color {
    const fn rgba(r: f32, g: f32, b: f32, a: f32) -> Self {
        Self { r, g, b, a }
    }
}

/// `foxglove.CubePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CubePrimitive {
    /// Centre and orientation.
    pub pose: FoxPose,
    /// Size along each axis, m.
    pub size: Vector3,
    /// Colour.
    pub color: Color,
}

/// `foxglove.CylinderPrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CylinderPrimitive {
    /// Centre and orientation (flat faces perpendicular to z).
    pub pose: FoxPose,
    /// Bounding box, m.
    pub size: Vector3,
    /// Bottom face diameter / bounding box.
    pub bottom_scale: f64,
    /// Top face diameter / bounding box.
    pub top_scale: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.ArrowPrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArrowPrimitive {
    /// Tail and orientation (identity points along +x).
    pub pose: FoxPose,
    /// Shaft length, m.
    pub shaft_length: f64,
    /// Shaft diameter, m.
    pub shaft_diameter: f64,
    /// Head length, m.
    pub head_length: f64,
    /// Head diameter, m.
    pub head_diameter: f64,
    /// Colour.
    pub color: Color,
}

/// `foxglove.LinePrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinePrimitive {
    /// `foxglove.LineType`: 0 strip, 1 loop, 2 list.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Origin of the points.
    pub pose: FoxPose,
    /// Thickness (pixels when `scale_invariant`).
    pub thickness: f64,
    /// Whether `thickness` is in pixels.
    pub scale_invariant: bool,
    /// Points, m.
    pub points: Vec<Vector3>,
    /// Colour of the whole line when `colors` is empty.
    pub color: Color,
    /// Per-point colours.
    pub colors: Vec<Color>,
    /// Indices into `points` (empty: none).
    pub indices: Vec<u32>,
}

/// `foxglove.TriangleListPrimitive`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriangleListPrimitive {
    /// Origin of the points.
    pub pose: FoxPose,
    /// Vertices, three per triangle, m.
    pub points: Vec<Vector3>,
    /// Colour of the whole shape when `colors` is empty.
    pub color: Color,
    /// Per-vertex colours.
    pub colors: Vec<Color>,
    /// Indices into `points` (empty: none).
    pub indices: Vec<u32>,
}

/// A primitive kind this project never draws (arrays of them are always empty).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Unused {}

/// `foxglove.KeyValuePair`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyValuePair {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// `foxglove.SceneEntity`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntity {
    /// Timestamp.
    pub timestamp: Time,
    /// Frame of reference.
    pub frame_id: &'static str,
    /// Identifier (replaces an earlier entity with the same id on the topic).
    pub id: String,
    /// Lifetime (zero: until replaced).
    pub lifetime: Time,
    /// Whether the entity follows `frame_id` as it moves.
    pub frame_locked: bool,
    /// User metadata.
    pub metadata: Vec<KeyValuePair>,
    /// Arrows.
    pub arrows: Vec<ArrowPrimitive>,
    /// Cubes.
    pub cubes: Vec<CubePrimitive>,
    /// Spheres.
    pub spheres: Vec<Unused>,
    /// Cylinders.
    pub cylinders: Vec<CylinderPrimitive>,
    /// Lines.
    pub lines: Vec<LinePrimitive>,
    /// Triangles.
    pub triangles: Vec<TriangleListPrimitive>,
    /// Texts.
    pub texts: Vec<Unused>,
    /// Models.
    pub models: Vec<Unused>,
}

impl SceneEntity {
    /// An empty entity `id` in `frame_id` at `timestamp`.
    pub fn new(timestamp: Time, frame_id: &'static str, id: &str) -> Self {
        Self {
            timestamp,
            frame_id,
            id: id.to_string(),
            lifetime: Time { sec: 0, nsec: 0 },
            frame_locked: false,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }
}

/// `foxglove.SceneEntityDeletion` (never sent: entities are replaced by id).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntityDeletion {
    /// Timestamp.
    pub timestamp: Time,
    /// 0 matching id, 1 all.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Id.
    pub id: String,
}

/// `foxglove.SceneUpdate`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneUpdate {
    /// Deletions.
    pub deletions: Vec<SceneEntityDeletion>,
    /// Entities added or replaced.
    pub entities: Vec<SceneEntity>,
}

/// `foxglove.FrameTransform`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransform {
    /// Timestamp.
    pub timestamp: Time,
    /// Parent frame.
    pub parent_frame_id: &'static str,
    /// Child frame.
    pub child_frame_id: &'static str,
    /// Translation, m.
    pub translation: Vector3,
    /// Rotation.
    pub rotation: Quaternion,
}

/// `foxglove.PoseInFrame`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseInFrame {
    /// Timestamp.
    pub timestamp: Time,
    /// Frame of reference.
    pub frame_id: &'static str,
    /// Pose.
    pub pose: FoxPose,
}

const WALL: Color = Color::rgba(0.15, 0.15, 0.15, 1.0);
const OBSTACLE: Color = Color::rgba(0.35, 0.35, 0.35, 1.0);
const BODY: Color = Color::rgba(0.2, 0.45, 0.85, 0.9);
const HEADING: Color = Color::rgba(1.0, 1.0, 1.0, 1.0);

/// The arena as a scene in the `arena` frame: one entity `walls` (one thin cube per wall
/// segment) and one entity per obstacle, `obstacle-K` (cylinders as cylinders, boxes as cubes,
/// polygons as prisms of triangles).
pub fn arena_scene(arena: &Arena, timestamp: Time) -> SceneUpdate {
    let mut walls = SceneEntity::new(timestamp, ARENA_FRAME, "walls");
    let n = arena.walls.len();
    for k in 0..n {
        let (a, b) = (arena.walls[k], arena.walls[(k + 1) % n]);
        let (dx, dy) = (m(b[0]) - m(a[0]), m(b[1]) - m(a[1]));
        let length = dx.hypot(dy);
        if length == 0.0 {
            continue;
        }
        walls.cubes.push(CubePrimitive {
            pose: FoxPose::at(
                (m(a[0]) + m(b[0])) / 2.0,
                (m(a[1]) + m(b[1])) / 2.0,
                OBSTACLE_HEIGHT_M / 2.0,
                dy.atan2(dx),
            ),
            size: Vector3 {
                x: length + WALL_THICKNESS_M,
                y: WALL_THICKNESS_M,
                z: OBSTACLE_HEIGHT_M,
            },
            color: WALL,
        });
    }
    let mut entities = vec![walls];
    for (k, obstacle) in arena.obstacles.iter().enumerate() {
        let mut entity = SceneEntity::new(timestamp, ARENA_FRAME, &format!("obstacle-{k}"));
        entity.metadata.push(KeyValuePair {
            key: "label".into(),
            value: arena.obstacle_label(k),
        });
        match obstacle {
            Obstacle::Cylinder { center, radius } => entity.cylinders.push(CylinderPrimitive {
                pose: FoxPose::at(m(center[0]), m(center[1]), OBSTACLE_HEIGHT_M / 2.0, 0.0),
                size: Vector3 {
                    x: 2.0 * m(*radius),
                    y: 2.0 * m(*radius),
                    z: OBSTACLE_HEIGHT_M,
                },
                bottom_scale: 1.0,
                top_scale: 1.0,
                color: OBSTACLE,
            }),
            Obstacle::Box {
                center,
                size,
                angle_deg,
            } => entity.cubes.push(CubePrimitive {
                pose: FoxPose::at(
                    m(center[0]),
                    m(center[1]),
                    OBSTACLE_HEIGHT_M / 2.0,
                    f64::from(*angle_deg).to_radians(),
                ),
                size: Vector3 {
                    x: m(size[0]),
                    y: m(size[1]),
                    z: OBSTACLE_HEIGHT_M,
                },
                color: OBSTACLE,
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
    let v = |p: [f32; 2], z: f64| Vector3 {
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
        pose: FoxPose::at(0.0, 0.0, 0.0, 0.0),
        points: tris,
        color: OBSTACLE,
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// The colour of a sensor ray reading `r` (0 grey, 1 red).
fn ray_color(r: f32) -> Color {
    let r = r.clamp(0.0, 1.0);
    Color::rgba(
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
    ends: Vec<[Vector3; 2]>,
}

impl RobotScene {
    /// The scene of a robot of `radius_mm` with `sensors`.
    pub fn new(radius_mm: f32, sensors: &SensorConfig) -> Self {
        let zero = Time { sec: 0, nsec: 0 };
        let mut robot = SceneEntity::new(zero, ROBOT_FRAME, "robot");
        robot.frame_locked = true;
        let d = 2.0 * m(radius_mm);
        robot.cylinders.push(CylinderPrimitive {
            pose: FoxPose::at(0.0, 0.0, BODY_HEIGHT_M / 2.0, 0.0),
            size: Vector3 {
                x: d,
                y: d,
                z: BODY_HEIGHT_M,
            },
            bottom_scale: 1.0,
            top_scale: 1.0,
            color: BODY,
        });
        robot.arrows.push(ArrowPrimitive {
            pose: FoxPose::at(0.0, 0.0, BODY_HEIGHT_M + 0.002, 0.0),
            shaft_length: 0.6 * m(radius_mm),
            shaft_diameter: 0.004,
            head_length: 0.4 * m(radius_mm),
            head_diameter: 0.01,
            color: HEADING,
        });
        let ends: Vec<[Vector3; 2]> = sensors
            .positions_mm
            .iter()
            .zip(sensors.headings_deg)
            .map(|(p, heading)| {
                let (s, c) = f64::from(heading).to_radians().sin_cos();
                let (x, y) = (m(p[0]), m(p[1]));
                let range = m(sensors.range_mm);
                [
                    Vector3 {
                        x,
                        y,
                        z: RAY_HEIGHT_M,
                    },
                    Vector3 {
                        x: micro(x + c * range),
                        y: micro(y + s * range),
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
    pub fn body(&mut self, timestamp: Time) -> &SceneUpdate {
        self.body.entities[0].timestamp = timestamp;
        &self.body
    }

    /// The number of rays.
    pub fn ray_count(&self) -> usize {
        self.ends.len()
    }

    /// Ray `k` (entity `ray-K`) lit at `level` (see [`Self::levels`]) at `timestamp`: a line
    /// list of the ray in its colour, no point when the level is 0.
    pub fn ray(&self, k: usize, level: u8, timestamp: Time) -> SceneEntity {
        let mut ray = SceneEntity::new(timestamp, ROBOT_FRAME, &format!("ray-{k}"));
        ray.frame_locked = true;
        let points = if level > 0 {
            self.ends[k].to_vec()
        } else {
            Vec::new()
        };
        let mut line = line_list(points, Vec::new(), 3.0);
        line.color = ray_color(f32::from(level.min(10)) / 10.0);
        ray.lines.push(line);
        ray
    }
}

/// A line list of `points` (pairs), coloured per point by `colors` or else faint grey.
fn line_list(points: Vec<Vector3>, colors: Vec<Color>, thickness: f64) -> LinePrimitive {
    LinePrimitive {
        kind: 2,
        pose: FoxPose::at(0.0, 0.0, 0.0, 0.0),
        thickness,
        scale_invariant: true,
        points,
        color: ray_color(0.0),
        colors,
        indices: Vec::new(),
    }
}
