//! Arenas: walls, obstacles and start poses, from built-in or user TOML files.

use std::path::Path;

use serde::{Deserialize, Serialize};

use rapier2d::parry::partitioning::{Bvh, BvhBuildStrategy};
use rapier2d::prelude::Aabb;

use crate::arena_file;
use crate::config::BodyConfig;
use crate::edge_index::{self, EdgeIndex};
use crate::error::ArenaError;
use crate::geometry;
use crate::limits;
use crate::obstacle::Obstacle;
use crate::pose::Pose;

/// The built-in arena files, embedded in the binary.
const BUILTIN_FILES: &[(&str, &str)] = &[
    ("a4", include_str!("../arenas/a4.toml")),
    ("empty", include_str!("../arenas/empty.toml")),
    ("cluttered", include_str!("../arenas/cluttered.toml")),
    ("corridor", include_str!("../arenas/corridor.toml")),
    ("maze", include_str!("../arenas/maze.toml")),
    ("table", include_str!("../arenas/table.toml")),
];

/// A closed arena: the robot moves inside `walls` among `obstacles`, starting at one of
/// `starts`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Arena {
    /// Name: the built-in name or the file's `name` (by default its stem).
    pub name: String,
    /// The wall polygon, closed (the last point joins the first), mm.
    pub walls: Vec<[f32; 2]>,
    /// Static obstacles inside the walls.
    pub obstacles: Vec<Obstacle>,
    /// Start poses (at least one), heading in radians.
    pub starts: Vec<Pose>,
}

/// Which entry of an arena a problem concerns, so that the file loader can give its line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Entry {
    /// The whole arena.
    Whole,
    /// The `[walls]` table.
    Walls,
    /// `obstacles[i]`.
    Obstacle(usize),
    /// `starts[i]`.
    Start(usize),
}

/// One problem found by validation.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    pub entry: Entry,
    pub field: String,
    pub reason: String,
}

/// Slack for "touching" comparisons, mm: arenas written by hand put boxes flush with walls.
const TOLERANCE_MM: f32 = 1e-3;

impl Arena {
    /// The built-in arena names.
    pub const BUILTIN: &'static [&'static str] =
        &["a4", "empty", "cluttered", "corridor", "maze", "table"];

    /// A built-in arena by name, a generated arena by its spec (`gen:clutter:7`,
    /// [`crate::generated`]), or the arena of a TOML file at `name_or_path`.
    pub fn resolve(name_or_path: &str) -> Result<Self, ArenaError> {
        if name_or_path.starts_with(crate::generated::PREFIX) {
            return crate::generated::generate(name_or_path);
        }
        if let Some((name, text)) = BUILTIN_FILES.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_toml(text, &format!("{name}.toml"), name);
        }
        let path = Path::new(name_or_path);
        match khepera_files::read_limited(path, khepera_files::Limit::ARENA) {
            Ok(bytes) => {
                let text = String::from_utf8(bytes).map_err(|e| ArenaError::Parse {
                    file: name_or_path.to_owned(),
                    line: None,
                    message: format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
                })?;
                let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("arena");
                Self::from_toml(&text, name_or_path, stem)
            }
            Err(khepera_files::FileError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::NotFound
                    && !looks_like_path(name_or_path) =>
            {
                Err(ArenaError::Unknown {
                    name: name_or_path.to_owned(),
                    builtin: Self::BUILTIN.join(", "),
                })
            }
            Err(e) => Err(ArenaError::File(e)),
        }
    }

    /// The arena described by TOML `text`; `file` names it in errors and `default_name` is its
    /// name when the text has no `name` key.
    pub fn from_toml(text: &str, file: &str, default_name: &str) -> Result<Self, ArenaError> {
        arena_file::parse(text, file, default_name)
    }

    /// The TOML text of a built-in arena.
    pub fn builtin_toml(name: &str) -> Option<&'static str> {
        BUILTIN_FILES
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
    }

    /// The walls' bounding box: its lowest and highest corner, mm.
    pub fn bounds(&self) -> ([f32; 2], [f32; 2]) {
        self.walls
            .iter()
            .fold(([f32::MAX; 2], [f32::MIN; 2]), |(lo, hi), p| {
                (
                    [lo[0].min(p[0]), lo[1].min(p[1])],
                    [hi[0].max(p[0]), hi[1].max(p[1])],
                )
            })
    }

    /// Checks that the arena is possible for a robot of `body`: finite numbers, positive sizes,
    /// a simple wall polygon, convex polygons, obstacles inside the walls, and at least one
    /// start pose, each inside the walls with the whole body clear of every obstacle; and
    /// that it is within the size [`crate::limits`]. Near-linear in the arena's size.
    pub fn validate(&self, body: &BodyConfig) -> Result<(), ArenaError> {
        self.problem(body.radius_mm).map_or(Ok(()), |p| {
            Err(ArenaError::Invalid {
                file: self.name.clone(),
                line: None,
                field: p.field,
                reason: p.reason,
            })
        })
    }

    /// A label for `obstacles[index]` as the TOML file numbers it: `box[1]` is the second box.
    pub fn obstacle_label(&self, index: usize) -> String {
        let kind = self.obstacles[index].kind();
        let rank = self.obstacles[..index]
            .iter()
            .filter(|o| o.kind() == kind)
            .count();
        format!("{kind}[{rank}]")
    }

    /// Why the robot (of radius `radius`) cannot stand at `(x, y)`, if it cannot.
    pub fn blocked(&self, radius: f32, p: [f32; 2]) -> Option<String> {
        self.blocked_near(radius, p, None)
    }

    /// [`Self::blocked`], with the walls and obstacles `index`ed when validating many starts.
    fn blocked_near(&self, radius: f32, p: [f32; 2], index: Option<&Index<'_>>) -> Option<String> {
        if !p.iter().all(|v| v.is_finite()) {
            return Some("the position is not finite".to_owned());
        }
        let inside = match index {
            Some(index) => index.walls.contains(p),
            None => geometry::contains(&self.walls, p),
        };
        if !inside {
            return Some("it lies outside the walls".to_owned());
        }
        let clearance = match index {
            Some(index) => index.walls.distance_below(p, radius),
            None => geometry::distance_to_boundary(&self.walls, p),
        };
        if clearance < radius - TOLERANCE_MM {
            return Some(format!(
                "the body (radius {radius} mm) overlaps the walls ({clearance:.1} mm from the centre)"
            ));
        }
        // Only obstacles whose box meets the body's square can be closer than its radius;
        // taken in file order, so the first one named is the same as without the index.
        let nearby: Vec<usize> = match index {
            Some(index) => {
                let mut near: Vec<usize> = index
                    .obstacles
                    .intersect_aabb(&edge_index::square(p, radius))
                    .map(|i| i as usize)
                    .collect();
                near.sort_unstable();
                near
            }
            None => (0..self.obstacles.len()).collect(),
        };
        for i in nearby {
            let d = self.obstacles[i].signed_distance(p);
            if d < 0.0 {
                return Some(format!("it lies inside {}", self.obstacle_label(i)));
            }
            if d < radius - TOLERANCE_MM {
                return Some(format!(
                    "the body (radius {radius} mm) overlaps {} ({d:.1} mm from the centre)",
                    self.obstacle_label(i)
                ));
            }
        }
        None
    }

    pub(crate) fn problem(&self, radius: f32) -> Option<Problem> {
        let problem = |entry, field: String, reason: String| {
            Some(Problem {
                entry,
                field,
                reason,
            })
        };
        let too_many = |what: &str, n: usize, limit: usize| {
            format!("{n} {what}, more than the limit of {limit}")
        };
        let walls = |reason: String| problem(Entry::Walls, "walls".into(), reason);
        if self.walls.len() < 3 {
            return walls("need at least 3 points".into());
        }
        if self.walls.len() > limits::MAX_POLYGON_POINTS {
            return walls(too_many(
                "points",
                self.walls.len(),
                limits::MAX_POLYGON_POINTS,
            ));
        }
        if !self.walls.as_flattened().iter().all(|v| v.is_finite()) {
            return walls("must be finite numbers".into());
        }
        if geometry::double_area(&self.walls).abs() <= 0.0 || !geometry::is_simple(&self.walls) {
            return walls("must form a simple polygon of positive area (no crossing edges)".into());
        }
        if self.obstacles.len() > limits::MAX_OBSTACLES {
            let reason = too_many("obstacles", self.obstacles.len(), limits::MAX_OBSTACLES);
            return problem(Entry::Whole, "obstacles".into(), reason);
        }
        let mut points = 0;
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            if let Obstacle::Polygon { points: p } = obstacle {
                points += p.len();
                if p.len() > limits::MAX_POLYGON_POINTS {
                    let reason = too_many("points", p.len(), limits::MAX_POLYGON_POINTS);
                    let field = format!("{}.points", self.obstacle_label(i));
                    return problem(Entry::Obstacle(i), field, reason);
                }
            }
        }
        if points > limits::MAX_OBSTACLE_POINTS {
            let reason = too_many("polygon points", points, limits::MAX_OBSTACLE_POINTS);
            return problem(Entry::Whole, "polygon".into(), reason);
        }
        if self.starts.len() > limits::MAX_STARTS {
            let reason = too_many("start poses", self.starts.len(), limits::MAX_STARTS);
            return problem(Entry::Whole, "start".into(), reason);
        }
        let walls = EdgeIndex::new(&self.walls);
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            if let Err((field, reason)) = obstacle.check_shape() {
                let field = format!("{}.{field}", self.obstacle_label(i));
                return problem(Entry::Obstacle(i), field, reason);
            }
            if let Some(reason) = self.outside_walls(obstacle, &walls) {
                return problem(Entry::Obstacle(i), self.obstacle_label(i), reason);
            }
        }
        if self.starts.is_empty() {
            return problem(
                Entry::Whole,
                "start".into(),
                "at least one start pose is needed".into(),
            );
        }
        let index = Index::new(self, walls);
        for (i, start) in self.starts.iter().enumerate() {
            let field = format!("start[{i}]");
            if !start.is_finite() {
                return problem(Entry::Start(i), field, "must be finite numbers".into());
            }
            if let Some(reason) = self.blocked_near(radius, [start.x, start.y], Some(&index)) {
                return problem(
                    Entry::Start(i),
                    field,
                    format!(
                        "the robot cannot start at ({}, {}): {reason}",
                        start.x, start.y
                    ),
                );
            }
        }
        None
    }

    fn outside_walls(&self, obstacle: &Obstacle, walls: &EdgeIndex<'_>) -> Option<String> {
        let inside = |p: [f32; 2]| {
            walls.contains(p) || walls.distance_below(p, TOLERANCE_MM) <= TOLERANCE_MM
        };
        match obstacle {
            Obstacle::Cylinder { center, radius } => {
                if !inside(*center)
                    || walls.distance_below(*center, *radius) < radius - TOLERANCE_MM
                {
                    return Some("lies (partly) outside the walls".to_owned());
                }
            }
            _ => {
                let vertices = obstacle.vertices().unwrap_or_default();
                let crosses = geometry::edges(&vertices).any(|(a, b)| walls.crossed_by(a, b));
                if crosses || !vertices.iter().all(|&p| inside(p)) {
                    return Some("lies (partly) outside the walls".to_owned());
                }
            }
        }
        None
    }
}

/// An arena's walls and obstacles indexed for validation: the walls' edges, and each
/// obstacle's bounding box (leaf `i` is `obstacles[i]`).
struct Index<'a> {
    walls: EdgeIndex<'a>,
    obstacles: Bvh,
}

impl<'a> Index<'a> {
    fn new(arena: &Arena, walls: EdgeIndex<'a>) -> Self {
        let boxes: Vec<Aabb> = arena
            .obstacles
            .iter()
            .map(|o| match o {
                Obstacle::Cylinder { center, radius } => {
                    edge_index::segment_box(*center, *center, *radius)
                }
                _ => {
                    let v = o.vertices().unwrap_or_default();
                    let min = |k: usize| v.iter().map(|p| p[k]).fold(f32::INFINITY, f32::min);
                    let max = |k: usize| v.iter().map(|p| p[k]).fold(f32::NEG_INFINITY, f32::max);
                    edge_index::segment_box([min(0), min(1)], [max(0), max(1)], 0.0)
                }
            })
            .collect();
        Self {
            walls,
            obstacles: Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes),
        }
    }
}

fn looks_like_path(name: &str) -> bool {
    name.contains('/') || name.contains('\\') || name.ends_with(".toml")
}
