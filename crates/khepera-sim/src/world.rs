//! The static world: one rapier collider per wall edge and obstacle, their BVH built once (they
//! never move), and each collider's outline for the sensor model.

use rapier2d::parry::bounding_volume::BoundingVolume;
use rapier2d::parry::query::DefaultQueryDispatcher;
use rapier2d::parry::query::Ray;
use rapier2d::prelude::{
    Aabb, BroadPhaseBvh, ColliderBuilder, ColliderSet, IntegrationParameters, QueryFilter,
    QueryPipeline, RigidBodySet, Vector,
};

use crate::arena::Arena;
use crate::geometry;
use crate::obstacle::Obstacle;
use crate::ray_target::RayTarget;

/// What a sensor needs to know of a collider beyond rapier's shape: its silhouette.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Outline {
    /// A disc.
    Circle {
        /// Centre, mm.
        center: Vector,
        /// Radius, mm.
        radius: f32,
    },
    /// A convex polygon, or a wall segment (two vertices).
    Polygon {
        /// Vertices, mm.
        vertices: Vec<Vector>,
    },
}

/// Up to this many colliders, [`World::gather`] and [`World::any_near`] scan the BVH's leaf
/// boxes in a flat array rather than walking the tree: a few dozen box tests in a row cost
/// less than the traversal, and they meet exactly the leaves the traversal would return.
const FLAT_SCAN_MAX: usize = 64;

/// The static colliders of an arena and what the sensors and the drive query about them.
#[derive(Clone)]
pub(crate) struct World {
    colliders: ColliderSet,
    bodies: RigidBodySet,
    broad_phase: BroadPhaseBvh,
    /// Indexed by each collider's `user_data`.
    outlines: Vec<Outline>,
    /// Each collider's bounding box (the same index), for the sensors' cheap culling.
    aabbs: Vec<Aabb>,
    /// Each collider's box as the BVH stores it (widened by rapier's change-detection
    /// margin), the same index: what a BVH query tests, so a flat scan agrees with it.
    leaf_aabbs: Vec<Aabb>,
    /// Each collider's shape and pose as a concrete type (the same index), read on every
    /// sensor ray without the collider set's lookup or the shape's dynamic dispatch.
    targets: Vec<RayTarget>,
    /// Each collider's [`World::enclosing_clearance_sq`] (the same index).
    enclosing_clearance_sq: Vec<f32>,
}

fn v(p: [f32; 2]) -> Vector {
    Vector::new(p[0], p[1])
}

impl World {
    /// Builds the colliders of `arena` (assumed valid) and their BVH.
    pub(crate) fn new(arena: &Arena) -> Self {
        let mut builders = Vec::new();
        let mut outlines = Vec::new();
        // One segment per wall edge rather than a polyline, so that each wall is a separate
        // convex part with its own silhouette for the sensors.
        for (a, b) in geometry::edges(&arena.walls) {
            builders.push(ColliderBuilder::segment(v(a), v(b)));
            outlines.push(Outline::Polygon {
                vertices: vec![v(a), v(b)],
            });
        }
        for obstacle in &arena.obstacles {
            match obstacle {
                Obstacle::Cylinder { center, radius } => {
                    builders.push(ColliderBuilder::ball(*radius).translation(v(*center)));
                    outlines.push(Outline::Circle {
                        center: v(*center),
                        radius: *radius,
                    });
                }
                Obstacle::Box {
                    center,
                    size,
                    angle_deg,
                } => {
                    builders.push(
                        ColliderBuilder::cuboid(size[0] / 2.0, size[1] / 2.0)
                            .translation(v(*center))
                            .rotation(angle_deg.to_radians()),
                    );
                    outlines.push(Outline::Polygon {
                        vertices: geometry::box_corners(*center, *size, *angle_deg)
                            .map(v)
                            .to_vec(),
                    });
                }
                Obstacle::Polygon { points } => {
                    let mut points: Vec<Vector> = points.iter().copied().map(v).collect();
                    let raw: Vec<[f32; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
                    if geometry::double_area(&raw) < 0.0 {
                        points.reverse();
                    }
                    builders.push(
                        ColliderBuilder::convex_polyline(points.clone())
                            .expect("validation lets only strictly convex polygons through"),
                    );
                    outlines.push(Outline::Polygon { vertices: points });
                }
            }
        }

        let params = IntegrationParameters::default();
        let mut colliders = ColliderSet::new();
        let mut broad_phase = BroadPhaseBvh::new();
        let mut aabbs = Vec::with_capacity(builders.len());
        let mut targets = Vec::with_capacity(builders.len());
        for (index, builder) in builders.into_iter().enumerate() {
            let collider = builder.user_data(index as u128).build();
            let aabb = collider.compute_aabb();
            aabbs.push(aabb);
            targets.push(RayTarget::new(
                collider.shared_shape(),
                *collider.position(),
            ));
            let handle = colliders.insert(collider);
            broad_phase.set_aabb(&params, handle, aabb);
        }
        let enclosing_clearance_sq = outlines
            .iter()
            .zip(&aabbs)
            .map(|(outline, aabb)| match outline {
                Outline::Polygon { vertices } if vertices.len() > 2 => {
                    // Seen from distance d, a convex shape of diameter D subtends at most
                    // π - 2·atan(2d / D) ≈ π - 4d / D: from d = D / 10⁴ on, under π - 10⁻⁴ by
                    // a factor of about 4.
                    let clearance = (aabb.maxs - aabb.mins).length() * 1e-4;
                    clearance * clearance
                }
                _ => 0.0,
            })
            .collect();
        let mut world = Self {
            colliders,
            bodies: RigidBodySet::new(),
            broad_phase,
            outlines,
            aabbs,
            leaf_aabbs: Vec::new(),
            targets,
            enclosing_clearance_sq,
        };
        // Colliders were inserted in index order into an empty set, so leaf key = index.
        world.leaf_aabbs = (0..world.aabbs.len() as u32)
            .map(|index| {
                world
                    .query()
                    .bvh
                    .leaf_node(index)
                    .expect("every collider has its BVH leaf")
                    .aabb()
            })
            .collect();
        world
    }

    /// The scene-query view of the static colliders.
    pub(crate) fn query(&self) -> QueryPipeline<'_> {
        self.broad_phase.as_query_pipeline(
            &DefaultQueryDispatcher,
            &self.bodies,
            &self.colliders,
            QueryFilter::default(),
        )
    }

    /// Sets `out` to the index of every collider whose bounding box meets `aabb`.
    pub(crate) fn gather(&self, aabb: Aabb, out: &mut Vec<u32>) {
        if self.leaf_aabbs.len() <= FLAT_SCAN_MAX {
            self.gather_flat(aabb, out);
        } else {
            self.gather_tree(aabb, out);
        }
    }

    /// [`World::gather`] by a scan of the leaf boxes, in index order (the order the sorted
    /// traversal gives).
    fn gather_flat(&self, aabb: Aabb, out: &mut Vec<u32>) {
        out.clear();
        out.extend(
            (0u32..)
                .zip(&self.leaf_aabbs)
                .filter(|(_, leaf)| leaf.intersects(&aabb))
                .map(|(index, _)| index),
        );
    }

    /// [`World::gather`] through the BVH traversal.
    fn gather_tree(&self, aabb: Aabb, out: &mut Vec<u32>) {
        out.clear();
        out.extend(
            self.query()
                .intersect_aabb_conservative(aabb)
                .map(|(_, collider)| collider.user_data as u32),
        );
        // The BVH's traversal order is deterministic, but sorting makes the order (and so the
        // floating-point sums of the sensors) independent of how the tree was balanced.
        out.sort_unstable();
    }

    /// Whether any collider's BVH box meets `aabb`: the answer of
    /// `query().intersect_aabb_conservative(aabb).next().is_some()`.
    pub(crate) fn any_near(&self, aabb: Aabb) -> bool {
        if self.leaf_aabbs.len() <= FLAT_SCAN_MAX {
            self.leaf_aabbs.iter().any(|leaf| leaf.intersects(&aabb))
        } else {
            self.query()
                .intersect_aabb_conservative(aabb)
                .next()
                .is_some()
        }
    }

    /// The distance along `ray` to collider `index` within `max`, as rapier's
    /// `collider.shape().cast_ray(collider.position(), ..)` gives it (solid shapes).
    pub(crate) fn cast_ray(&self, index: u32, ray: &Ray, max: f32) -> Option<f32> {
        self.targets[index as usize].cast_ray(ray, max)
    }

    /// The squared distance (mm²) beyond which collider `index` cannot look to a sensor as if
    /// it enclosed it: a polygon's silhouette counts as enclosing from an angular width of
    /// π - 10⁻⁴ rad on (see the sensor model), which needs the sensor much nearer than this.
    /// Zero for discs and wall edges, which count as enclosing only from inside.
    pub(crate) fn enclosing_clearance_sq(&self, index: u32) -> f32 {
        self.enclosing_clearance_sq[index as usize]
    }

    /// The outline of collider `index`.
    pub(crate) fn outline(&self, index: u32) -> &Outline {
        &self.outlines[index as usize]
    }

    /// The bounding box of collider `index`.
    pub(crate) fn aabb(&self, index: u32) -> &Aabb {
        &self.aabbs[index as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The flat scan meets exactly the colliders the BVH traversal returns, for boxes of many
    /// sizes all over built-in and generated arenas.
    #[test]
    fn flat_scan_agrees_with_the_bvh() {
        for name in [
            "a4",
            "cluttered",
            "maze",
            "gen:clutter:3:2000x2000",
            "gen:rooms:5",
        ] {
            let arena = Arena::resolve(name).expect("arena");
            let world = World::new(&arena);
            let (lo, hi) = arena.bounds();
            let (mut flat, mut tree) = (Vec::new(), Vec::new());
            for i in 0..=60 {
                for j in 0..=60 {
                    let x = lo[0] + (hi[0] - lo[0]) * i as f32 / 60.0;
                    let y = lo[1] + (hi[1] - lo[1]) * j as f32 / 60.0;
                    for half in [0.0, 10.0, 47.5, 80.0] {
                        let aabb = Aabb::new(
                            Vector::new(x - half, y - half),
                            Vector::new(x + half, y + half),
                        );
                        world.gather_flat(aabb, &mut flat);
                        world.gather_tree(aabb, &mut tree);
                        assert_eq!(flat, tree, "{name} at {x}, {y} ± {half}");
                        assert_eq!(world.any_near(aabb), !tree.is_empty());
                    }
                }
            }
        }
    }
}
