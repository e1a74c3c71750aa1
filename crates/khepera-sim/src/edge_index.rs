//! The edges of a closed polygon in a bounding-volume hierarchy (parry's BVH), so that
//! containment, clearance and crossing queries look only at the edges near the query instead
//! of all of them.
//!
//! Every query gives exactly the answer of the plain loops of [`crate::geometry`] (the same
//! predicate on a superset of the edges that can matter: boxes are widened by a margin above
//! the rounding error), so a valid arena stays valid and its numbers stay the same.

use rapier2d::parry::partitioning::{Bvh, BvhBuildStrategy};
use rapier2d::prelude::{Aabb, Vector};

use crate::geometry::{distance_to_segment, edges, segments_cross};

/// A polygon's edges, indexed.
pub(crate) struct EdgeIndex<'a> {
    points: &'a [[f32; 2]],
    bvh: Bvh,
    /// The right end of the whole polygon, for the containment ray.
    max_x: f32,
}

/// The box of the segment `[a, b]` widened by `margin`.
pub(crate) fn segment_box(a: [f32; 2], b: [f32; 2], margin: f32) -> Aabb {
    Aabb::new(
        Vector::new(a[0].min(b[0]) - margin, a[1].min(b[1]) - margin),
        Vector::new(a[0].max(b[0]) + margin, a[1].max(b[1]) + margin),
    )
}

/// The square of half-side `r + margin` around `p`.
pub(crate) fn square(p: [f32; 2], r: f32) -> Aabb {
    segment_box(p, p, r + margin(p, r))
}

/// Slack covering the rounding of a distance or an intersection computed in f32 near `p`.
pub(crate) fn margin(p: [f32; 2], r: f32) -> f32 {
    1e-3 + 16.0 * f32::EPSILON * (p[0].abs() + p[1].abs() + r.abs())
}

impl<'a> EdgeIndex<'a> {
    /// Indexes the edges of the closed polygon `points` (finite numbers).
    pub(crate) fn new(points: &'a [[f32; 2]]) -> Self {
        let boxes: Vec<Aabb> = edges(points).map(|(a, b)| segment_box(a, b, 0.0)).collect();
        let max_x = points
            .iter()
            .map(|p| p[0])
            .fold(f32::NEG_INFINITY, f32::max);
        Self {
            points,
            bvh: Bvh::from_leaves(BvhBuildStrategy::Binned, &boxes),
            max_x,
        }
    }

    fn edge(&self, i: u32) -> ([f32; 2], [f32; 2]) {
        let i = i as usize;
        (self.points[i], self.points[(i + 1) % self.points.len()])
    }

    /// [`crate::geometry::contains`]: the even-odd count over the edges that a ray from `p`
    /// towards +x can meet.
    pub(crate) fn contains(&self, p: [f32; 2]) -> bool {
        let m = margin(p, 0.0);
        let ray = Aabb::new(
            Vector::new(p[0] - m, p[1]),
            Vector::new(self.max_x.max(p[0]) + 1.0, p[1]),
        );
        let mut inside = false;
        for i in self.bvh.intersect_aabb(&ray) {
            let (a, b) = self.edge(i);
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if p[0] < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The distance from `p` to the boundary when it is below `r`; otherwise some value of at
    /// least `r` (infinity when no edge is near).
    pub(crate) fn distance_below(&self, p: [f32; 2], r: f32) -> f32 {
        let near = square(p, r.max(0.0));
        self.bvh
            .intersect_aabb(&near)
            .map(|i| {
                let (a, b) = self.edge(i);
                distance_to_segment(p, a, b)
            })
            .fold(f32::INFINITY, f32::min)
    }

    /// Whether the segment `[a, b]` crosses an edge at a point interior to both.
    pub(crate) fn crossed_by(&self, a: [f32; 2], b: [f32; 2]) -> bool {
        let query = segment_box(a, b, margin(a, 0.0).max(margin(b, 0.0)));
        self.bvh.intersect_aabb(&query).any(|i| {
            let (c, d) = self.edge(i);
            segments_cross(a, b, c, d)
        })
    }

    /// [`crate::geometry::is_simple`]: no two non-adjacent edges cross.
    pub(crate) fn is_simple(&self) -> bool {
        let n = self.points.len();
        (0..n).all(|i| {
            let (a, b) = self.edge(i as u32);
            let query = segment_box(a, b, margin(a, 0.0).max(margin(b, 0.0)));
            self.bvh.intersect_aabb(&query).all(|j| {
                let j = j as usize;
                let (lo, hi) = (i.min(j), i.max(j));
                let adjacent = hi == lo || hi == lo + 1 || (lo == 0 && hi == n - 1);
                let (c, d) = self.edge(j as u32);
                adjacent || !segments_cross(a, b, c, d)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry;

    /// A star-shaped polygon of `n` points with a jagged radius, and points around it.
    fn jagged(n: usize) -> Vec<[f32; 2]> {
        (0..n)
            .map(|k| {
                let t = k as f32 / n as f32 * std::f32::consts::TAU;
                let r = 100.0 + 37.0 * ((k * 7919) % 13) as f32;
                [500.0 + r * t.cos(), 400.0 + r * t.sin()]
            })
            .collect()
    }

    #[test]
    fn queries_agree_with_the_plain_loops() {
        let poly = jagged(500);
        let index = EdgeIndex::new(&poly);
        assert_eq!(index.is_simple(), geometry::is_simple_plain(&poly));
        for i in 0..40 {
            for j in 0..40 {
                let p = [i as f32 * 25.0 + 0.3, j as f32 * 20.0 + 0.7];
                assert_eq!(index.contains(p), geometry::contains(&poly, p), "{p:?}");
                let d = geometry::distance_to_boundary(&poly, p);
                for r in [1.0, 30.0, 80.0] {
                    let got = index.distance_below(p, r);
                    if d < r {
                        assert_eq!(got, d, "{p:?} {r}");
                    } else {
                        assert!(got >= r, "{p:?} {r}: {got} < {r}, exact {d}");
                    }
                }
            }
        }
    }

    #[test]
    fn a_crossing_is_found() {
        let mut poly = jagged(300);
        poly.swap(100, 200);
        let index = EdgeIndex::new(&poly);
        assert!(!index.is_simple());
        assert!(!geometry::is_simple_plain(&poly));
        assert!(index.crossed_by([500.0, 401.0], [2000.0, 401.0]));
        assert!(!index.crossed_by([500.0, 400.0], [501.0, 401.0]));
    }
}
