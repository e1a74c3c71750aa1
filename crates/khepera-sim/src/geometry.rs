//! Small planar geometry helpers for arena validation, independent of the physics engine so
//! that an arena is checked the same way whatever the simulator does with it (parry's BVH in
//! [`crate::edge_index`] only chooses which edges these predicates look at).

/// `a - b`.
fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn cross(a: [f32; 2], b: [f32; 2]) -> f32 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: [f32; 2], b: [f32; 2]) -> f32 {
    a[0] * b[0] + a[1] * b[1]
}

/// Edges of the closed polygon `points`, as `(start, end)` pairs.
pub(crate) fn edges(points: &[[f32; 2]]) -> impl Iterator<Item = ([f32; 2], [f32; 2])> + '_ {
    (0..points.len()).map(move |i| (points[i], points[(i + 1) % points.len()]))
}

/// Twice the signed area of a closed polygon (positive when counter-clockwise).
pub(crate) fn double_area(points: &[[f32; 2]]) -> f32 {
    edges(points).map(|(a, b)| cross(a, b)).sum()
}

/// Whether `p` lies inside the closed polygon (even-odd rule; points on the boundary may go
/// either way, callers check clearance separately).
pub(crate) fn contains(points: &[[f32; 2]], p: [f32; 2]) -> bool {
    let mut inside = false;
    for (a, b) in edges(points) {
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to the segment `[a, b]`.
pub(crate) fn distance_to_segment(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let ab = sub(b, a);
    let ap = sub(p, a);
    let len2 = dot(ab, ab);
    let t = if len2 > 0.0 {
        (dot(ap, ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let d = [ap[0] - t * ab[0], ap[1] - t * ab[1]];
    d[0].hypot(d[1])
}

/// Distance from `p` to the boundary of the closed polygon.
pub(crate) fn distance_to_boundary(points: &[[f32; 2]], p: [f32; 2]) -> f32 {
    edges(points)
        .map(|(a, b)| distance_to_segment(p, a, b))
        .fold(f32::INFINITY, f32::min)
}

/// Whether the segments `[a, b]` and `[c, d]` cross at a point interior to both.
pub(crate) fn segments_cross(a: [f32; 2], b: [f32; 2], c: [f32; 2], d: [f32; 2]) -> bool {
    let d1 = cross(sub(b, a), sub(c, a));
    let d2 = cross(sub(b, a), sub(d, a));
    let d3 = cross(sub(d, c), sub(a, c));
    let d4 = cross(sub(d, c), sub(b, c));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

/// Whether the closed polygon has no two non-adjacent edges crossing each other: near-linear,
/// each edge tested against the edges whose boxes it meets.
pub(crate) fn is_simple(points: &[[f32; 2]]) -> bool {
    crate::edge_index::EdgeIndex::new(points).is_simple()
}

/// [`is_simple`] by testing every pair: the reference the index is tested against.
#[cfg(test)]
pub(crate) fn is_simple_plain(points: &[[f32; 2]]) -> bool {
    let n = points.len();
    let all: Vec<_> = edges(points).collect();
    for i in 0..n {
        for j in i + 1..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if !adjacent && segments_cross(all[i].0, all[i].1, all[j].0, all[j].1) {
                return false;
            }
        }
    }
    true
}

/// Whether the closed polygon is strictly convex (every turn the same way, none straight).
pub(crate) fn is_convex(points: &[[f32; 2]]) -> bool {
    let n = points.len();
    let mut sign = 0.0f32;
    for i in 0..n {
        let turn = cross(
            sub(points[(i + 1) % n], points[i]),
            sub(points[(i + 2) % n], points[(i + 1) % n]),
        );
        if turn == 0.0 || (sign != 0.0 && turn.signum() != sign) {
            return false;
        }
        sign = turn.signum();
    }
    is_simple(points)
}

/// The corners of a `size` box centred on `center`, rotated by `angle_deg`, counter-clockwise.
pub(crate) fn box_corners(center: [f32; 2], size: [f32; 2], angle_deg: f32) -> [[f32; 2]; 4] {
    let (s, c) = libm::sincosf(angle_deg.to_radians());
    let (hx, hy) = (size[0] / 2.0, size[1] / 2.0);
    [[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]]
        .map(|[x, y]| [center[0] + c * x - s * y, center[1] + s * x + c * y])
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f32; 2]; 4] = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];

    #[test]
    fn containment_and_distances() {
        assert!(contains(&SQUARE, [5.0, 5.0]));
        assert!(!contains(&SQUARE, [15.0, 5.0]));
        assert_eq!(distance_to_boundary(&SQUARE, [5.0, 3.0]), 3.0);
        assert_eq!(double_area(&SQUARE), 200.0);
    }

    #[test]
    fn convexity_and_simplicity() {
        assert!(is_convex(&SQUARE));
        let bow_tie = [[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]];
        assert!(!is_simple(&bow_tie));
        assert!(!is_convex(&bow_tie));
        let dart = [[0.0, 0.0], [10.0, 5.0], [0.0, 10.0], [3.0, 5.0]];
        assert!(is_simple(&dart));
        assert!(!is_convex(&dart));
    }

    #[test]
    fn box_corners_rotate() {
        let c = box_corners([0.0, 0.0], [2.0, 4.0], 90.0);
        assert!((c[0][0] - 2.0).abs() < 1e-5 && (c[0][1] + 1.0).abs() < 1e-5);
    }
}
