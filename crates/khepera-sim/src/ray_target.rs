//! One static collider as the sensor rays meet it: its concrete parry shape and pose, so that a
//! ray is cast without the collider set's lookup or the shape's dynamic dispatch.

use rapier2d::parry::math::DEFAULT_EPSILON;
use rapier2d::parry::query::{Ray, RayCast};
use rapier2d::parry::shape::{Ball, ConvexPolygon, Cuboid, Segment};
use rapier2d::prelude::{Pose, SharedShape, Vector};

/// A collider's shape, by kind, with its pose.
#[derive(Debug, Clone)]
pub(crate) enum RayTarget {
    /// A wall edge at the identity pose, with its unit normal (`None` when too short to have
    /// one), cached from [`Segment::normal`].
    Wall {
        segment: Segment,
        normal: Option<Vector>,
    },
    Ball(Ball, Pose),
    Cuboid(Cuboid, Pose),
    Polygon(ConvexPolygon, Pose),
    /// Any other shape, cast through parry's dispatch.
    Other(SharedShape, Pose),
}

impl RayTarget {
    /// The target for `shape` placed at `pose`.
    pub(crate) fn new(shape: &SharedShape, pose: Pose) -> Self {
        if let Some(segment) = shape.as_segment()
            && pose == Pose::IDENTITY
        {
            return Self::Wall {
                segment: *segment,
                normal: segment.normal(),
            };
        }
        if let Some(ball) = shape.as_ball() {
            return Self::Ball(*ball, pose);
        }
        if let Some(cuboid) = shape.as_cuboid() {
            return Self::Cuboid(*cuboid, pose);
        }
        if let Some(polygon) = shape.as_convex_polygon() {
            return Self::Polygon(polygon.clone(), pose);
        }
        Self::Other(shape.clone(), pose)
    }

    /// The distance along `ray` to this shape within `max` (solid), as
    /// `shape.cast_ray(pose, ray, max, true)` gives it, bit for bit.
    pub(crate) fn cast_ray(&self, ray: &Ray, max: f32) -> Option<f32> {
        match self {
            Self::Wall { segment, normal } => cast_wall(segment, *normal, ray, max),
            Self::Ball(shape, pose) => shape.cast_ray(pose, ray, max, true),
            Self::Cuboid(shape, pose) => shape.cast_ray(pose, ray, max, true),
            Self::Polygon(shape, pose) => shape.cast_ray(pose, ray, max, true),
            Self::Other(shape, pose) => shape.cast_ray(pose, ray, max, true),
        }
    }
}

/// parry's ray against a segment at the identity pose (`Segment::cast_local_ray_and_get_normal`
/// in 2-D, on `closest_points_line_line_parameters_eps`), bit for bit, cheaper: the segment's
/// normal is read from the cache instead of normalised on every ray, there is no pose transform
/// (the identity's is exact), and the position along the segment is compared with its ends
/// without a division unless it lies within rounding of one. Rays that parry's test could call
/// parallel, and degenerate segments, go to parry itself.
fn cast_wall(segment: &Segment, normal: Option<Vector>, ray: &Ray, max: f32) -> Option<f32> {
    let seg_dir = segment.scaled_direction();
    let r = ray.origin - segment.a;
    let a = ray.dir.length_squared();
    let e = seg_dir.length_squared();
    let f = seg_dir.dot(r);
    let c = ray.dir.dot(r);
    let b = ray.dir.dot(seg_dir);
    let ae = a * e;
    let denom = ae - b * b;
    // parry calls the lines parallel when `denom <= ε` or `ae` and `b²` are within 4 ulps
    // (or ε) of each other; beyond 16 ulps of `ae` they are not.
    if a <= DEFAULT_EPSILON
        || e <= DEFAULT_EPSILON
        || denom <= DEFAULT_EPSILON
        || denom <= 16.0 * f32::EPSILON * ae
    {
        return segment.cast_local_ray(ray, max, true);
    }
    let s = (b * f - c * e) / denom;
    if !(0.0..=max).contains(&s) {
        return None;
    }
    // t = along / e must lie in [0, 1]; e > 0, so its sign is along's, and it is at most 1
    // exactly when along <= e, but for a quotient that rounds down to 1.
    let along = b * s + f;
    if along < 0.0 {
        return None;
    }
    if along > e && (along > e * (1.0 + 4.0 * f32::EPSILON) || along / e > 1.0) {
        return None;
    }
    // parry answers a hit only for a positive or negative dot of the ray with the normal: not
    // for zero (a zero-length segment, whose normal is zero) nor NaN.
    let dot = normal.unwrap_or(Vector::ZERO).dot(ray.dir);
    (dot.abs() > 0.0).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cached cast gives parry's distances bit for bit, hits and misses, parallel rays
    /// included, for every kind of target the world builds.
    #[test]
    fn casts_agree_with_parry_bit_for_bit() {
        let shapes: Vec<(SharedShape, Pose)> = vec![
            (
                SharedShape::new(Segment::new(
                    Vector::new(0.0, 0.0),
                    Vector::new(100.0, 30.0),
                )),
                Pose::IDENTITY,
            ),
            (
                SharedShape::new(Segment::new(
                    Vector::new(-20.0, 50.0),
                    Vector::new(-20.0, -50.0),
                )),
                Pose::IDENTITY,
            ),
            (
                SharedShape::new(Segment::new(
                    Vector::new(10.0, 10.0),
                    Vector::new(60.0, 10.0),
                )),
                Pose::IDENTITY,
            ),
            (
                SharedShape::new(Ball::new(15.0)),
                Pose::from_translation(Vector::new(30.0, -20.0)),
            ),
            (
                SharedShape::new(Cuboid::new(Vector::new(45.0, 45.0))),
                Pose::new(Vector::new(70.0, 70.0), 0.3),
            ),
            (
                SharedShape::convex_polyline(vec![
                    Vector::new(-40.0, 20.0),
                    Vector::new(-10.0, 25.0),
                    Vector::new(0.0, 60.0),
                    Vector::new(-45.0, 55.0),
                ])
                .expect("a convex polygon"),
                Pose::IDENTITY,
            ),
        ];
        let mut hits = 0;
        let mut kinds = Vec::new();
        for (shape, pose) in &shapes {
            let target = RayTarget::new(shape, *pose);
            kinds.push(match target {
                RayTarget::Wall { .. } => "wall",
                RayTarget::Ball(..) => "ball",
                RayTarget::Cuboid(..) => "cuboid",
                RayTarget::Polygon(..) => "polygon",
                RayTarget::Other(..) => "other",
            });
            for i in 0..40 {
                for j in 0..40 {
                    let origin = Vector::new(-60.0 + 4.1 * i as f32, -60.0 + 4.3 * j as f32);
                    for k in 0..24 {
                        let angle = k as f32 * core::f32::consts::TAU / 24.0;
                        let ray = Ray::new(origin, Vector::new(angle.cos(), angle.sin()));
                        let expected = shape.cast_ray(pose, &ray, 50.0, true);
                        let got = target.cast_ray(&ray, 50.0);
                        assert_eq!(
                            got.map(f32::to_bits),
                            expected.map(f32::to_bits),
                            "{origin:?} {angle}"
                        );
                        hits += usize::from(got.is_some());
                    }
                    // At each end of a wall and at floats around it: the comparisons with the
                    // segment's ends.
                    if let Some(segment) = shape.as_segment() {
                        for end in [segment.a, segment.b] {
                            let to = end - origin;
                            for nudge in -3i32..=3 {
                                let angle = libm::atan2f(to.y, to.x);
                                let angle =
                                    f32::from_bits(angle.to_bits().wrapping_add_signed(nudge));
                                let ray = Ray::new(origin, Vector::new(angle.cos(), angle.sin()));
                                assert_eq!(
                                    target.cast_ray(&ray, 500.0).map(f32::to_bits),
                                    shape.cast_ray(pose, &ray, 500.0, true).map(f32::to_bits),
                                    "{origin:?} towards {end:?}"
                                );
                                let ray =
                                    Ray::new(origin, to.normalize() * (1.0 + nudge as f32 * 1e-7));
                                assert_eq!(
                                    target.cast_ray(&ray, 500.0).map(f32::to_bits),
                                    shape.cast_ray(pose, &ray, 500.0, true).map(f32::to_bits),
                                    "{origin:?} towards {end:?}"
                                );
                            }
                        }
                    }
                    // Along the horizontal segment: the parallel branch.
                    let ray = Ray::new(origin, Vector::new(1.0, 0.0));
                    assert_eq!(
                        target.cast_ray(&ray, 50.0).map(f32::to_bits),
                        shape.cast_ray(pose, &ray, 50.0, true).map(f32::to_bits)
                    );
                }
            }
        }
        assert!(
            hits > 10_000,
            "the rays must hit often enough to test: {hits}"
        );
        // Each shape took its own path, not parry's dispatch.
        assert_eq!(kinds, ["wall", "wall", "wall", "ball", "cuboid", "polygon"]);
    }
}
