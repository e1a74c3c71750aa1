//! Helpers shared by the integration tests.
#![allow(dead_code, reason = "each test binary uses a subset of these helpers")]

use khepera_sim::{Arena, Obstacle, Pose};
use rapier2d::parry::query;
use rapier2d::parry::shape::{Ball, ConvexPolygon, Cuboid, Segment, Shape};
use rapier2d::prelude::{Pose as Pose2, Vector};

/// A square arena of side `side` (origin at a corner) holding `obstacles`, starting at `start`.
pub fn square(side: f32, obstacles: Vec<Obstacle>, start: Pose) -> Arena {
    Arena {
        name: "test".to_owned(),
        walls: vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]],
        obstacles,
        starts: vec![start],
    }
}

/// Every wall edge and obstacle of `arena` as a parry shape and its pose, built from the arena
/// description alone (not from the simulator's colliders).
pub fn shapes(arena: &Arena) -> Vec<(Pose2, Box<dyn Shape>)> {
    let mut out: Vec<(Pose2, Box<dyn Shape>)> = Vec::new();
    let n = arena.walls.len();
    for i in 0..n {
        let [ax, ay] = arena.walls[i];
        let [bx, by] = arena.walls[(i + 1) % n];
        out.push((
            Pose2::IDENTITY,
            Box::new(Segment::new(Vector::new(ax, ay), Vector::new(bx, by))),
        ));
    }
    for obstacle in &arena.obstacles {
        match obstacle {
            Obstacle::Cylinder { center, radius } => out.push((
                Pose2::translation(center[0], center[1]),
                Box::new(Ball::new(*radius)),
            )),
            Obstacle::Box {
                center,
                size,
                angle_deg,
            } => out.push((
                Pose2::new(Vector::new(center[0], center[1]), angle_deg.to_radians()),
                Box::new(Cuboid::new(Vector::new(size[0] / 2.0, size[1] / 2.0))),
            )),
            Obstacle::Polygon { points } => {
                let hull: Vec<Vector> = points.iter().map(|p| Vector::new(p[0], p[1])).collect();
                out.push((
                    Pose2::IDENTITY,
                    Box::new(ConvexPolygon::from_convex_hull(&hull).expect("a convex polygon")),
                ));
            }
        }
    }
    out
}

/// How deep (mm) a body of `radius` at `pose` sinks into any of `shapes` (0 when clear),
/// measured by parry's contact query.
pub fn penetration(shapes: &[(Pose2, Box<dyn Shape>)], radius: f32, pose: Pose) -> f32 {
    let body = Ball::new(radius);
    let at = Pose2::translation(pose.x, pose.y);
    shapes
        .iter()
        .filter_map(|(p, s)| {
            query::contact(&at, &body, p, s.as_ref(), 0.0)
                .ok()
                .flatten()
        })
        .map(|c| -c.dist)
        .fold(0.0, f32::max)
}

/// A 64-bit FNV-1a hash, fed with raw bytes.
pub struct Fnv(pub u64);

impl Fnv {
    pub fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    pub fn f32(&mut self, value: f32) {
        for byte in value.to_bits().to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}
