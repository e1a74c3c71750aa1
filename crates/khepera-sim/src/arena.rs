//! Arenas: walls, obstacles and start poses, from built-in or user TOML files.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::arena_file;
use crate::config::BodyConfig;
use crate::error::ArenaError;
use crate::geometry;
use crate::obstacle::Obstacle;
use crate::pose::Pose;

/// The built-in arena files, embedded in the binary.
const BUILTIN_FILES: &[(&str, &str)] = &[
    ("a4", include_str!("../arenas/a4.toml")),
    ("empty", include_str!("../arenas/empty.toml")),
    ("cluttered", include_str!("../arenas/cluttered.toml")),
    ("corridor", include_str!("../arenas/corridor.toml")),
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
    pub const BUILTIN: &'static [&'static str] = &["a4", "empty", "cluttered", "corridor"];

    /// A built-in arena by name, or the arena of a TOML file at `name_or_path`.
    pub fn resolve(name_or_path: &str) -> Result<Self, ArenaError> {
        if let Some((name, text)) = BUILTIN_FILES.iter().find(|(n, _)| *n == name_or_path) {
            return Self::from_toml(text, &format!("{name}.toml"), name);
        }
        let path = Path::new(name_or_path);
        match std::fs::read_to_string(path) {
            Ok(text) => {
                let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("arena");
                Self::from_toml(&text, name_or_path, stem)
            }
            Err(e)
                if e.kind() == std::io::ErrorKind::NotFound && !looks_like_path(name_or_path) =>
            {
                Err(ArenaError::Unknown {
                    name: name_or_path.to_owned(),
                    builtin: Self::BUILTIN.join(", "),
                })
            }
            Err(source) => Err(ArenaError::Io {
                path: path.to_owned(),
                source,
            }),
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

    /// Checks that the arena is possible for a robot of `body`: finite numbers, positive sizes,
    /// a simple wall polygon, convex polygons, obstacles inside the walls, and at least one
    /// start pose, each inside the walls with the whole body clear of every obstacle.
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
        if !p.iter().all(|v| v.is_finite()) {
            return Some("the position is not finite".to_owned());
        }
        if !geometry::contains(&self.walls, p) {
            return Some("it lies outside the walls".to_owned());
        }
        let clearance = geometry::distance_to_boundary(&self.walls, p);
        if clearance < radius - TOLERANCE_MM {
            return Some(format!(
                "the body (radius {radius} mm) overlaps the walls ({clearance:.1} mm from the centre)"
            ));
        }
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            let d = obstacle.signed_distance(p);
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
        if self.walls.len() < 3 {
            return problem(
                Entry::Walls,
                "walls".into(),
                "need at least 3 points".into(),
            );
        }
        if !self.walls.as_flattened().iter().all(|v| v.is_finite()) {
            return problem(
                Entry::Walls,
                "walls".into(),
                "must be finite numbers".into(),
            );
        }
        if geometry::double_area(&self.walls).abs() <= 0.0 || !geometry::is_simple(&self.walls) {
            return problem(
                Entry::Walls,
                "walls".into(),
                "must form a simple polygon of positive area (no crossing edges)".into(),
            );
        }
        for (i, obstacle) in self.obstacles.iter().enumerate() {
            let label = self.obstacle_label(i);
            if let Err((field, reason)) = obstacle.check_shape() {
                return problem(Entry::Obstacle(i), format!("{label}.{field}"), reason);
            }
            if let Some(reason) = self.outside_walls(obstacle) {
                return problem(Entry::Obstacle(i), label, reason);
            }
        }
        if self.starts.is_empty() {
            return problem(
                Entry::Whole,
                "start".into(),
                "at least one start pose is needed".into(),
            );
        }
        for (i, start) in self.starts.iter().enumerate() {
            let field = format!("start[{i}]");
            if !start.is_finite() {
                return problem(Entry::Start(i), field, "must be finite numbers".into());
            }
            if let Some(reason) = self.blocked(radius, [start.x, start.y]) {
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

    fn outside_walls(&self, obstacle: &Obstacle) -> Option<String> {
        let inside = |p: [f32; 2]| {
            geometry::contains(&self.walls, p)
                || geometry::distance_to_boundary(&self.walls, p) <= TOLERANCE_MM
        };
        match obstacle {
            Obstacle::Cylinder { center, radius } => {
                if !inside(*center)
                    || geometry::distance_to_boundary(&self.walls, *center) < radius - TOLERANCE_MM
                {
                    return Some("lies (partly) outside the walls".to_owned());
                }
            }
            _ => {
                let vertices = obstacle.vertices().unwrap_or_default();
                let crosses = geometry::edges(&vertices).any(|(a, b)| {
                    geometry::edges(&self.walls).any(|(c, d)| geometry::segments_cross(a, b, c, d))
                });
                if crosses || !vertices.iter().all(|&p| inside(p)) {
                    return Some("lies (partly) outside the walls".to_owned());
                }
            }
        }
        None
    }
}

fn looks_like_path(name: &str) -> bool {
    name.contains('/') || name.contains('\\') || name.ends_with(".toml")
}
