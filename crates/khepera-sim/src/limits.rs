//! The largest arena accepted: every check of an arena is near-linear in its size, and these
//! bound its worst case (and the memory of a hostile file) at a fraction of a second.
//!
//! The paper's arenas hold a handful of obstacles in a rectangle; these leave three orders of
//! magnitude of room for drawn or generated arenas. docs/LIMITS.md lists them for users.

/// The most points of one polygon: the walls, or one polygon obstacle.
pub const MAX_POLYGON_POINTS: usize = 10_000;
/// The most obstacles (cylinders, boxes and polygons together).
pub const MAX_OBSTACLES: usize = 10_000;
/// The most points of all polygon obstacles together.
pub const MAX_OBSTACLE_POINTS: usize = 100_000;
/// The most start poses.
pub const MAX_STARTS: usize = 1_000;
/// The largest magnitude of a coordinate or a length, mm (100 m, for a 55 mm robot). In a
/// file a larger number is refused where it is written, with its line.
pub const MAX_COORDINATE_MM: f64 = 100_000.0;
