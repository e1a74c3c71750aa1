//! The TOML schema of arena files, and its translation into an [`Arena`].
//!
//! ```toml
//! name = "a4"                      # optional: defaults to the file's stem
//! [walls]
//! size = [297.0, 210.0]            # a rectangle from (0, 0) to (w, h) ...
//! # points = [[0, 0], [300, 0], [300, 100], [0, 100]]   # ... or any simple polygon
//! [[cylinder]]
//! center = [80.0, 140.0]
//! radius = 17.5
//! [[box]]
//! center = [200.0, 80.0]
//! size = [95.0, 100.0]
//! angle_deg = 0.0                  # optional
//! [[polygon]]                      # convex
//! points = [[0, 0], [20, 0], [10, 15]]
//! [[start]]
//! x = 150.0
//! y = 105.0
//! heading_deg = 90.0               # optional
//! ```
//!
//! Every table rejects unknown keys. All lengths are millimetres in the arena frame (x right,
//! y up, headings counter-clockwise from +x), each within ±[`MAX_COORDINATE_MM`]; the sizes
//! of [`crate::limits`] bound the rest.

use std::ops::Range;

use serde::Deserialize;
use toml::Spanned;

use crate::arena::{Arena, Entry};
use crate::config::BodyConfig;
use crate::error::ArenaError;
use crate::limits::MAX_COORDINATE_MM;
use crate::obstacle::Obstacle;
use crate::pose::Pose;

/// A length or coordinate in mm: read as f64 so that a number too large for the arena is
/// refused as written (`1e300`), where it stands in the file, instead of as an infinity.
/// Not-a-number passes, for the arena's own checks to name.
#[derive(Clone, Copy)]
struct Mm(f32);

impl<'de> Deserialize<'de> for Mm {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = f64::deserialize(d)?;
        if v.abs() > MAX_COORDINATE_MM {
            let shown = if v.abs() < 1e9 {
                v.to_string()
            } else {
                format!("{v:e}")
            };
            return Err(serde::de::Error::custom(format!(
                "{shown} mm is out of range: lengths and coordinates are limited to \
                 ±{MAX_COORDINATE_MM} mm"
            )));
        }
        Ok(Self(v as f32))
    }
}

fn mm2(p: [Mm; 2]) -> [f32; 2] {
    p.map(|v| v.0)
}

fn mm_points(points: Vec<[Mm; 2]>) -> Vec<[f32; 2]> {
    points.into_iter().map(mm2).collect()
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArenaFile {
    name: Option<String>,
    walls: Spanned<WallsFile>,
    #[serde(default)]
    cylinder: Vec<Spanned<CylinderFile>>,
    #[serde(default, rename = "box")]
    boxes: Vec<Spanned<BoxFile>>,
    #[serde(default)]
    polygon: Vec<Spanned<PolygonFile>>,
    #[serde(default)]
    start: Vec<Spanned<StartFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WallsFile {
    size: Option<[Mm; 2]>,
    points: Option<Vec<[Mm; 2]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CylinderFile {
    center: [Mm; 2],
    radius: Mm,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BoxFile {
    center: [Mm; 2],
    size: [Mm; 2],
    #[serde(default)]
    angle_deg: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PolygonFile {
    points: Vec<[Mm; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StartFile {
    x: Mm,
    y: Mm,
    #[serde(default)]
    heading_deg: f32,
}

/// 1-based line of byte `offset` of `text`.
fn line_of(text: &str, offset: usize) -> usize {
    text.as_bytes()[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Parses and validates an arena file (for the default robot body).
pub(crate) fn parse(text: &str, file: &str, default_name: &str) -> Result<Arena, ArenaError> {
    let parsed: ArenaFile = toml::from_str(text).map_err(|e| ArenaError::Parse {
        file: file.to_owned(),
        line: e.span().map(|s| line_of(text, s.start)),
        message: e.message().trim().to_owned(),
    })?;
    let invalid = |span: Range<usize>, field: &str, reason: &str| ArenaError::Invalid {
        file: file.to_owned(),
        line: Some(line_of(text, span.start)),
        field: field.to_owned(),
        reason: reason.to_owned(),
    };

    let walls_span = parsed.walls.span();
    let walls = match parsed.walls.into_inner() {
        WallsFile {
            size: Some([Mm(w), Mm(h)]),
            points: None,
        } => {
            if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
                return Err(invalid(
                    walls_span,
                    "walls.size",
                    &format!("must be positive numbers, not [{w}, {h}]"),
                ));
            }
            vec![[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
        }
        WallsFile {
            size: None,
            points: Some(points),
        } => mm_points(points),
        _ => {
            return Err(invalid(
                walls_span,
                "walls",
                "give exactly one of `size = [w, h]` and `points = [[x, y], ...]`",
            ));
        }
    };

    let mut spans = Vec::new();
    let mut obstacles = Vec::new();
    for c in parsed.cylinder {
        spans.push(c.span());
        let c = c.into_inner();
        obstacles.push(Obstacle::Cylinder {
            center: mm2(c.center),
            radius: c.radius.0,
        });
    }
    for b in parsed.boxes {
        spans.push(b.span());
        let b = b.into_inner();
        obstacles.push(Obstacle::Box {
            center: mm2(b.center),
            size: mm2(b.size),
            angle_deg: b.angle_deg,
        });
    }
    for p in parsed.polygon {
        spans.push(p.span());
        obstacles.push(Obstacle::Polygon {
            points: mm_points(p.into_inner().points),
        });
    }
    let start_spans: Vec<_> = parsed.start.iter().map(|s| s.span()).collect();
    let starts = parsed
        .start
        .into_iter()
        .map(|s| {
            let s = s.into_inner();
            Pose::from_degrees(s.x.0, s.y.0, s.heading_deg)
        })
        .collect();

    let arena = Arena {
        name: parsed.name.unwrap_or_else(|| default_name.to_owned()),
        walls,
        obstacles,
        starts,
    };
    match arena.problem(BodyConfig::default().radius_mm) {
        None => Ok(arena),
        Some(problem) => {
            let line = match problem.entry {
                Entry::Whole => None,
                Entry::Walls => Some(line_of(text, walls_span.start)),
                Entry::Obstacle(i) => Some(line_of(text, spans[i].start)),
                Entry::Start(i) => Some(line_of(text, start_spans[i].start)),
            };
            Err(ArenaError::Invalid {
                file: file.to_owned(),
                line,
                field: problem.field,
                reason: problem.reason,
            })
        }
    }
}
