//! One static collider as the sensor rays meet it: its concrete parry shape and pose, so that a
//! ray is cast without the collider set's lookup or the shape's dynamic dispatch.

use rapier2d::parry::math::DEFAULT_EPSILON;
use rapier2d::parry::query::closest_points::closest_points_line_line_parameters_eps;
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
/// in 2-D), with the segment's normal read from the cache instead of normalised on every ray
/// and no pose transform (the identity's is exact). The rare parallel case goes to parry.
fn cast_wall(segment: &Segment, normal: Option<Vector>, ray: &Ray, max: f32) -> Option<f32> {
    let (s, t, parallel) = closest_points_line_line_parameters_eps(
        ray.origin,
        ray.dir,
        segment.a,
        segment.scaled_direction(),
        DEFAULT_EPSILON,
    );
    if parallel {
        return segment.cast_local_ray(ray, max, true);
    }
    if !((0.0..=max).contains(&s) && (0.0..=1.0).contains(&t)) {
        return None;
    }
    // parry answers no hit when the ray runs along the normal's perpendicular (a zero-length
    // segment, whose normal is zero).
    let dot = normal.unwrap_or(Vector::ZERO).dot(ray.dir);
    (dot != 0.0).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cached cast gives parry's distances bit for bit, hits and misses, parallel rays
    /// included, for every kind of target.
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
        ];
        let mut hits = 0;
        for (shape, pose) in &shapes {
            let target = RayTarget::new(shape, *pose);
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
    }
}
