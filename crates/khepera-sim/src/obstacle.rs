//! The obstacles an arena holds.

use serde::{Deserialize, Serialize};

use crate::geometry;

/// One static obstacle, in the arena frame (mm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Obstacle {
    /// A disc: a film can, a pen, a lipstick.
    Cylinder {
        /// Centre, mm.
        center: [f32; 2],
        /// Radius, mm.
        radius: f32,
    },
    /// A rectangle: a diskette box, an eraser.
    Box {
        /// Centre, mm.
        center: [f32; 2],
        /// Width and height before rotation, mm.
        size: [f32; 2],
        /// Rotation, degrees counter-clockwise.
        angle_deg: f32,
    },
    /// A convex polygon (split a concave obstacle into several).
    Polygon {
        /// Vertices in order (either orientation), mm.
        points: Vec<[f32; 2]>,
    },
}

impl Obstacle {
    /// The TOML table name of this kind of obstacle: `cylinder`, `box` or `polygon`.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Cylinder { .. } => "cylinder",
            Self::Box { .. } => "box",
            Self::Polygon { .. } => "polygon",
        }
    }

    /// The polygon outline of a box or polygon (counter-clockwise for a box), `None` for a
    /// cylinder.
    pub fn vertices(&self) -> Option<Vec<[f32; 2]>> {
        match self {
            Self::Cylinder { .. } => None,
            Self::Box {
                center,
                size,
                angle_deg,
            } => Some(geometry::box_corners(*center, *size, *angle_deg).to_vec()),
            Self::Polygon { points } => Some(points.clone()),
        }
    }

    /// The distance from `p` to the obstacle's boundary, negative inside it.
    pub fn signed_distance(&self, p: [f32; 2]) -> f32 {
        match self {
            Self::Cylinder { center, radius } => {
                (p[0] - center[0]).hypot(p[1] - center[1]) - radius
            }
            _ => {
                let vertices = self.vertices().unwrap_or_default();
                let d = geometry::distance_to_boundary(&vertices, p);
                if geometry::contains(&vertices, p) {
                    -d
                } else {
                    d
                }
            }
        }
    }

    /// Checks that every number is finite and every size positive; `Err((field, reason))`.
    pub(crate) fn check_shape(&self) -> Result<(), (&'static str, String)> {
        let finite = |field: &'static str, values: &[f32]| {
            if values.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err((field, format!("must be finite numbers, not {values:?}")))
            }
        };
        match self {
            Self::Cylinder { center, radius } => {
                finite("center", center)?;
                finite("radius", &[*radius])?;
                if *radius <= 0.0 {
                    return Err(("radius", format!("must be positive, not {radius}")));
                }
            }
            Self::Box {
                center,
                size,
                angle_deg,
            } => {
                finite("center", center)?;
                finite("size", size)?;
                finite("angle_deg", &[*angle_deg])?;
                if size.iter().any(|s| *s <= 0.0) {
                    return Err(("size", format!("must be positive, not {size:?}")));
                }
            }
            Self::Polygon { points } => {
                finite("points", points.as_flattened())?;
                if points.len() < 3 {
                    return Err(("points", "a polygon needs at least 3 points".to_owned()));
                }
                if !geometry::is_convex(points) {
                    return Err((
                        "points",
                        "must form a convex polygon without repeated or aligned points \
                         (split a concave obstacle into several polygons)"
                            .to_owned(),
                    ));
                }
            }
        }
        Ok(())
    }
}
