//! The infra-red proximity sensor model (see [`SensorConfig`] for the physics).

use core::f32::consts::{FRAC_PI_2, PI};

use qlearn::{SENSORS, Situation, SplitRng};
use rapier2d::prelude::{Aabb, Ray, Vector};

use crate::config::{SensorConfig, SensorResponse, SimConfig};
use crate::world::{Outline, World};

/// Up to this many bins per sensor live on the stack.
const MAX_RAYS: usize = 64;

/// How far outside the cone (rad) a collider's box must lie to be skipped without computing
/// its silhouette: far above the silhouette's rounding (a few 1e-7 rad), so a skipped collider
/// is one whose silhouette would cover no bin.
const CONE_MARGIN: f32 = 1e-3;

/// One sensor, precomputed in the robot frame.
#[derive(Debug, Clone)]
struct Sensor {
    /// Position, robot frame, mm.
    position: Vector,
    /// Unit heading, robot frame.
    axis: Vector,
    /// Bin centre directions, robot frame.
    directions: Vec<Vector>,
    /// The cone's two edges turned outward by [`CONE_MARGIN`] (counter-clockwise edge first),
    /// robot frame; `None` when the widened cone is not under a half turn.
    edges: Option<(Vector, Vector)>,
    gain: f32,
}

/// The eight sensors of a robot, with everything that does not depend on the pose
/// precomputed: bin angles, weights and robot-frame ray directions.
#[derive(Debug, Clone)]
pub(crate) struct ProximitySensors {
    sensors: Vec<Sensor>,
    /// Bin centre angles relative to the sensor's heading, rad.
    angles: Vec<f32>,
    /// Bin weights (sum 1).
    weights: Vec<f32>,
    /// Angular width of one bin, rad.
    bin_width: f32,
    /// Each bin's cover by a silhouette that spans it whole, as the general formula gives it.
    full_cover: Vec<f32>,
    saturation: f32,
    range: f32,
    gain_noise: f32,
    offset_noise: f32,
    levels: f32,
    /// `k as f32 / levels` for every level `k` (empty above [`MAX_TABLED_LEVELS`]): the
    /// quantised reading without a division.
    quantised: Vec<f32>,
    /// The response table (distance mm, response), when the sensor has one instead of the
    /// quadratic response.
    table: Option<Vec<[f32; 2]>>,
    /// Farthest a sensor sees from the robot's centre, mm: the candidate search radius.
    reach: f32,
}

/// The integral of the angular profile `cos²(π·φ / (2h))` from 0 to `phi`.
fn profile_integral(phi: f32, half: f32) -> f32 {
    let k = FRAC_PI_2 / half;
    0.5 * phi + libm::sinf(2.0 * k * phi) / (4.0 * k)
}

/// The table's response at `d`: the first point's closer in, the last point's farther out,
/// linear in between.
fn interpolate(table: &[[f32; 2]], d: f32) -> f32 {
    let i = table.partition_point(|p| p[0] <= d);
    if i == 0 {
        return table[0][1];
    }
    let Some(&[d1, v1]) = table.get(i) else {
        return table[table.len() - 1][1];
    };
    let [d0, v0] = table[i - 1];
    v0 + (v1 - v0) * (d - d0) / (d1 - d0)
}

/// `x.round()` for `x` in `[0, 2³¹)`, as an integer, without the library call that
/// `f32::round` compiles to on x86-64's baseline: the whole part by truncation, plus one when
/// the fraction (exact in floating point) is at least a half.
fn round_half_up(x: f32) -> u32 {
    let whole = x as u32;
    whole + u32::from(x - whole as f32 >= 0.5)
}

/// Up to this many levels, [`ProximitySensors`] reads `k / levels` from a table.
const MAX_TABLED_LEVELS: u16 = 4096;

/// `(x, y)` rotated by the unit vector `(c, s)`.
fn rotate(v: Vector, c: f32, s: f32) -> Vector {
    Vector::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// The angle of `v` relative to the unit vector `axis`, in (-π, π].
fn angle_from(axis: Vector, v: Vector) -> f32 {
    libm::atan2f(axis.perp_dot(v), axis.dot(v))
}

/// One sensor placed in the arena for one reading.
struct View<'a> {
    /// Position, mm.
    origin: Vector,
    /// Unit heading.
    axis: Vector,
    /// The cone's widened edges (see `Sensor::edges`), counter-clockwise first.
    edges: Option<(Vector, Vector)>,
    /// The robot's heading as `(cos, sin)`.
    rotation: (f32, f32),
    sensor: &'a Sensor,
}

impl View<'_> {
    /// The direction of bin `i`'s ray.
    fn direction(&self, i: usize) -> Vector {
        let (c, s) = self.rotation;
        rotate(self.sensor.directions[i], c, s)
    }
}

/// The angular interval `[lo, hi]` (relative to the sensor heading) a convex outline covers as
/// seen from the sensor, and the distances to its two silhouette edges.
struct Silhouette {
    lo: f32,
    hi: f32,
    d_lo: f32,
    d_hi: f32,
}

impl Silhouette {
    /// The distance a bin at `angle` inside the silhouette takes when its ray misses within
    /// the range: that of the nearer silhouette edge.
    fn edge_distance(&self, angle: f32) -> f32 {
        if angle - self.lo < self.hi - angle {
            self.d_lo
        } else {
            self.d_hi
        }
    }
}

impl ProximitySensors {
    pub(crate) fn new(config: &SimConfig) -> Self {
        let sc: &SensorConfig = &config.sensor;
        let n = sc.rays as usize;
        let half = sc.cone_half_angle_deg.to_radians();
        let bin_width = 2.0 * half / n as f32;
        let angles: Vec<f32> = (0..n)
            .map(|i| -half + bin_width * (i as f32 + 0.5))
            .collect();
        let total = 2.0 * profile_integral(half, half);
        let weights = angles
            .iter()
            .map(|&a| {
                let (lo, hi) = (a - 0.5 * bin_width, a + 0.5 * bin_width);
                (profile_integral(hi, half) - profile_integral(lo, half)) / total
            })
            .collect();
        let sensors = (0..SENSORS)
            .map(|k| {
                let heading = sc.headings_deg[k].to_radians();
                let (s, c) = libm::sincosf(heading);
                let edge = |angle: f32| {
                    let (s, c) = libm::sincosf(heading + angle);
                    Vector::new(c, s)
                };
                Sensor {
                    position: Vector::new(sc.positions_mm[k][0], sc.positions_mm[k][1]),
                    axis: Vector::new(c, s),
                    edges: (half + CONE_MARGIN < FRAC_PI_2)
                        .then(|| (edge(half + CONE_MARGIN), edge(-half - CONE_MARGIN))),
                    directions: angles
                        .iter()
                        .map(|&a| {
                            let (s, c) = libm::sincosf(heading + a);
                            Vector::new(c, s)
                        })
                        .collect(),
                    gain: sc.gains[k],
                }
            })
            .collect();
        let half_bin = 0.5 * bin_width;
        let full_cover = angles
            .iter()
            .map(|&a| (((a + half_bin) - (a - half_bin)).max(0.0) / bin_width).min(1.0))
            .collect();
        Self {
            sensors,
            angles,
            weights,
            bin_width,
            full_cover,
            saturation: sc.saturation_mm,
            range: sc.range_mm,
            gain_noise: sc.gain_noise,
            offset_noise: sc.offset_noise,
            levels: f32::from(sc.levels),
            quantised: if sc.levels <= MAX_TABLED_LEVELS {
                (0..=sc.levels)
                    .map(|k| f32::from(k) / f32::from(sc.levels))
                    .collect()
            } else {
                Vec::new()
            },
            table: match &sc.response {
                SensorResponse::Quadratic => None,
                SensorResponse::Table(points) => Some(points.clone()),
            },
            reach: config.body.radius_mm + sc.range_mm,
        }
    }

    /// The raw response to a surface at distance `d`: 1 at the saturation distance, more closer
    /// in, 0 from the range on, with a zero slope there.
    fn raw(&self, d: f32) -> f32 {
        if d >= self.range {
            0.0
        } else if let Some(table) = &self.table {
            interpolate(table, d.max(0.0))
        } else {
            let x = (self.range - d.max(0.0)) / (self.range - self.saturation);
            x * x
        }
    }

    /// `value` clamped to [0, 1] and rounded to the nearest `k / levels`: the reading
    /// `(value.clamp(0.0, 1.0) * levels).round() / levels`, bit for bit.
    fn quantise(&self, value: f32) -> f32 {
        let scaled = value.clamp(0.0, 1.0) * self.levels;
        match self.quantised.get(round_half_up(scaled) as usize) {
            // Not for -0.0 (or NaN), which the formula keeps and the table's +0.0 would not.
            Some(&reading) if scaled >= 0.0 && scaled.is_sign_positive() => reading,
            _ => scaled.round() / self.levels,
        }
    }

    /// The eight readings of a robot at `position`, heading `(cos, sin) = (c, s)`.
    /// `candidates` is scratch space; `rng` gives the noise.
    pub(crate) fn read(
        &self,
        world: &World,
        position: Vector,
        (c, s): (f32, f32),
        candidates: &mut Vec<u32>,
        rng: &mut SplitRng,
    ) -> Situation {
        let reach = Vector::splat(self.reach);
        world.gather(Aabb::new(position - reach, position + reach), candidates);
        let mut situation = [0.0; SENSORS];
        // One buffer for the eight sensors: only the bins in use are cleared for each.
        let mut buffer = [0.0f32; MAX_RAYS];
        for (k, sensor) in self.sensors.iter().enumerate() {
            let view = View {
                origin: position + rotate(sensor.position, c, s),
                axis: rotate(sensor.axis, c, s),
                edges: sensor
                    .edges
                    .map(|(left, right)| (rotate(left, c, s), rotate(right, c, s))),
                rotation: (c, s),
                sensor,
            };
            let bins = &mut buffer[..self.angles.len()];
            bins.fill(0.0);
            for &index in candidates.iter() {
                self.accumulate(world, index, &view, bins);
            }
            let signal: f32 = bins.iter().zip(&self.weights).map(|(b, w)| b * w).sum();
            let mut value = sensor.gain * signal;
            if self.gain_noise > 0.0 {
                value *= 1.0 + rng.symmetric(self.gain_noise);
            }
            if self.offset_noise > 0.0 {
                value += rng.symmetric(self.offset_noise);
            }
            situation[k] = self.quantise(value);
        }
        situation
    }

    /// Adds what collider `index` shows the sensor of `view` to its bins: each bin keeps the
    /// strongest response of any collider.
    fn accumulate(&self, world: &World, index: u32, view: &View<'_>, bins: &mut [f32]) {
        let View {
            origin,
            axis,
            edges,
            ..
        } = *view;
        let aabb = world.aabb(index);
        // Cheap culls: out of range, or wholly behind the sensor (the cone is under ±90°).
        let nearest = origin.clamp(aabb.mins, aabb.maxs);
        let near_sq = (nearest - origin).length_squared();
        if near_sq >= self.range * self.range {
            return;
        }
        let corners = [
            aabb.mins - origin,
            aabb.maxs - origin,
            Vector::new(aabb.mins.x, aabb.maxs.y) - origin,
            Vector::new(aabb.maxs.x, aabb.mins.y) - origin,
        ];
        if corners.iter().all(|&p| p.dot(axis) <= 0.0) {
            return;
        }
        let outline = world.outline(index);
        // The shortcuts read a polygon's own vertices, the numbers its silhouette is made of
        // (not its box, which parry rounds apart from them), and only from far enough that it
        // cannot count as enclosing the sensor, which the general path checks first.
        if let Some((left, right)) = edges
            && let Outline::Polygon { vertices } = outline
            && near_sq >= world.enclosing_clearance_sq(index)
        {
            // Wholly beyond one edge of the cone: the silhouette would cover no bin.
            if vertices.iter().all(|&v| left.perp_dot(v - origin) > 0.0)
                || vertices.iter().all(|&v| right.perp_dot(v - origin) < 0.0)
            {
                shortcut_taken();
                return;
            }
            // Spanning the cone: every bin wholly covered.
            if spans_cone(vertices, origin, axis, left, right) {
                shortcut_taken();
                self.accumulate_spanning(world, index, view, bins);
                return;
            }
        }
        let Some(sil) = silhouette(outline, origin, axis) else {
            // The sensor is inside the collider (never for a valid pose): fully covered.
            bins.iter_mut().for_each(|b| *b = b.max(self.raw(0.0)));
            return;
        };
        let half_bin = 0.5 * self.bin_width;
        for (i, (&angle, bin)) in self.angles.iter().zip(bins.iter_mut()).enumerate() {
            let cover = (sil.hi.min(angle + half_bin) - sil.lo.max(angle - half_bin)).max(0.0)
                / self.bin_width;
            if cover <= 0.0 {
                continue;
            }
            let distance = if angle < sil.lo {
                sil.d_lo
            } else if angle > sil.hi {
                sil.d_hi
            } else {
                let ray = Ray::new(origin, view.direction(i));
                world
                    .cast_ray(index, &ray, self.range)
                    .unwrap_or_else(|| sil.edge_distance(angle))
            };
            *bin = bin.max(cover.min(1.0) * self.raw(distance));
        }
    }

    /// [`ProximitySensors::accumulate`] for an outline whose silhouette spans the whole cone
    /// (see [`spans_cone`]) and does not enclose the sensor: every bin is wholly covered and
    /// takes its ray's distance, so the silhouette (an `atan2` a vertex and one more) is needed
    /// only for a ray that misses within the range.
    fn accumulate_spanning(&self, world: &World, index: u32, view: &View<'_>, bins: &mut [f32]) {
        let mut silhouette_once = None;
        for (i, (&angle, bin)) in self.angles.iter().zip(bins.iter_mut()).enumerate() {
            let ray = Ray::new(view.origin, view.direction(i));
            let distance = world.cast_ray(index, &ray, self.range).unwrap_or_else(|| {
                silhouette_once
                    .get_or_insert_with(|| {
                        silhouette(world.outline(index), view.origin, view.axis)
                            .expect("checked not to enclose the sensor")
                    })
                    .edge_distance(angle)
            });
            *bin = bin.max(self.full_cover[i] * self.raw(distance));
        }
    }
}

#[cfg(test)]
std::thread_local! {
    /// How many times this thread's readings took a shortcut (tests only).
    static SHORTCUTS: core::cell::Cell<u64> = const { core::cell::Cell::new(0) };
}

/// Counts a shortcut taken, for the test that compares the shortcuts with the general path.
fn shortcut_taken() {
    #[cfg(test)]
    SHORTCUTS.with(|count| count.set(count.get() + 1));
}

/// Whether the convex outline `vertices` covers the whole cone of the sensor at `origin`, with
/// [`CONE_MARGIN`] to spare on each side: one vertex beyond each widened edge, on either side of
/// the heading, the short turn from the first to the second passing in front. The outline's
/// silhouette (under a half turn) then contains that turn, so every bin, whatever the rounding
/// of the angles the general path would compute.
fn spans_cone(
    vertices: &[Vector],
    origin: Vector,
    axis: Vector,
    left: Vector,
    right: Vector,
) -> bool {
    let beyond_right = |p: Vector| axis.perp_dot(p) < 0.0 && right.perp_dot(p) < 0.0;
    let beyond_left = |p: Vector| axis.perp_dot(p) > 0.0 && left.perp_dot(p) > 0.0;
    vertices.iter().any(|&a| {
        let a = a - origin;
        beyond_right(a)
            && vertices.iter().any(|&b| {
                let b = b - origin;
                beyond_left(b) && a.perp_dot(b) > 0.0
            })
    })
}

/// The silhouette of a convex outline seen from `origin` facing `axis`, or `None` when the
/// origin is inside it.
fn silhouette(outline: &Outline, origin: Vector, axis: Vector) -> Option<Silhouette> {
    match outline {
        Outline::Circle { center, radius } => {
            let to = *center - origin;
            let distance = to.length();
            if distance <= *radius {
                return None;
            }
            let middle = angle_from(axis, to);
            let half = libm::asinf(radius / distance);
            let tangent = (distance * distance - radius * radius).sqrt();
            Some(Silhouette {
                lo: middle - half,
                hi: middle + half,
                d_lo: tangent,
                d_hi: tangent,
            })
        }
        Outline::Polygon { vertices } => {
            let reference = vertices[0] - origin;
            let (mut lo, mut hi) = (0.0f32, 0.0f32);
            let length = reference.length();
            let (mut d_lo, mut d_hi) = (length, length);
            for &vertex in &vertices[1..] {
                let to = vertex - origin;
                let angle = angle_from(reference, to);
                if angle < lo {
                    lo = angle;
                    d_lo = to.length();
                } else if angle > hi {
                    hi = angle;
                    d_hi = to.length();
                }
            }
            if hi - lo >= PI - 1e-4 && vertices.len() > 2 {
                return None;
            }
            // Express the interval relative to the heading, choosing the copy (modulo 2π)
            // whose middle is nearest the heading: being under π wide, only that copy can meet
            // the cone.
            let offset = angle_from(axis, reference);
            let mut middle = offset + 0.5 * (lo + hi);
            let mut shift = 0.0;
            if middle > PI {
                shift = -2.0 * PI;
            } else if middle <= -PI {
                shift = 2.0 * PI;
            }
            middle += shift;
            let half = 0.5 * (hi - lo);
            Some(Silhouette {
                lo: middle - half,
                hi: middle + half,
                d_lo,
                d_hi,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: f32) {
        assert_eq!(round_half_up(x) as f32, x.round(), "{x}");
    }

    /// Agrees with `f32::round` over [0, 2048), the range a reading is scaled to: every float
    /// within 256 ulps of each whole number and each half, and every 1009th float between.
    #[test]
    fn rounding_agrees_with_the_library() {
        for k in 0..2048u32 {
            for centre in [k as f32, k as f32 + 0.5] {
                let bits = centre.to_bits();
                for bits in bits.saturating_sub(256)..=bits + 256 {
                    check(f32::from_bits(bits));
                }
            }
        }
        for bits in (0..2048.0f32.to_bits()).step_by(1009) {
            check(f32::from_bits(bits));
        }
    }

    /// The tabled quantisation gives the formula's readings bit for bit, with and without the
    /// table, NaN included.
    #[test]
    fn quantisation_agrees_with_the_formula() {
        for levels in [
            1u16,
            7,
            1023,
            MAX_TABLED_LEVELS,
            MAX_TABLED_LEVELS + 1,
            u16::MAX,
        ] {
            let mut config = SimConfig::default();
            config.sensor.levels = levels;
            let sensors = ProximitySensors::new(&config);
            let levels = f32::from(levels);
            for i in -100..=20_100 {
                for value in [i as f32 / 20_000.0, (i as f32 + 0.5) / levels] {
                    let expected = (value.clamp(0.0, 1.0) * levels).round() / levels;
                    assert_eq!(
                        sensors.quantise(value).to_bits(),
                        expected.to_bits(),
                        "{value}"
                    );
                }
            }
            assert!(sensors.quantise(f32::NAN).is_nan());
            assert_eq!(
                sensors.quantise(-0.0).to_bits(),
                (-0.0f32 / levels).to_bits()
            );
        }
    }

    /// The shortcuts (colliders beyond the cone skipped, outlines spanning it read without
    /// their silhouette) give the general path's readings bit for bit: the same sensors with
    /// the cone's edges removed take the general path for every collider. Both robot models,
    /// poses all over the built-in and generated arenas, every heading, noise on (the same
    /// draws in the same order).
    #[test]
    fn shortcuts_agree_with_the_general_path() {
        for model in crate::robot_model::RobotModel::ALL {
            let config = model.sim_config();
            let sensors = ProximitySensors::new(&config);
            assert!(sensors.sensors.iter().all(|sensor| sensor.edges.is_some()));
            let mut general = sensors.clone();
            general
                .sensors
                .iter_mut()
                .for_each(|sensor| sensor.edges = None);
            for name in [
                "a4",
                "cluttered",
                "maze",
                "gen:clutter:3",
                "gen:rooms:5:900x700",
            ] {
                let arena = crate::Arena::resolve(name).expect("arena");
                let world = World::new(&arena);
                let (lo, hi) = arena.bounds();
                let (mut scratch, mut rng) = (Vec::new(), SplitRng::stream(7, 0));
                let mut read = 0;
                let shortcuts_before = SHORTCUTS.with(core::cell::Cell::get);
                for i in 0..=50 {
                    for j in 0..=50 {
                        let p = [
                            lo[0] + (hi[0] - lo[0]) * i as f32 / 50.0,
                            lo[1] + (hi[1] - lo[1]) * j as f32 / 50.0,
                        ];
                        if arena.blocked(config.body.radius_mm, p).is_some() {
                            continue;
                        }
                        let position = Vector::new(p[0], p[1]);
                        for k in 0..16 {
                            let (s, c) = libm::sincosf(k as f32 * 0.41 + 0.1);
                            let mut twin = rng.clone();
                            let fast =
                                sensors.read(&world, position, (c, s), &mut scratch, &mut rng);
                            let slow =
                                general.read(&world, position, (c, s), &mut scratch, &mut twin);
                            assert_eq!(
                                fast.map(f32::to_bits),
                                slow.map(f32::to_bits),
                                "{model} in {name} at {p:?}, heading {k}"
                            );
                            read += usize::from(fast.iter().any(|&r| r > 0.0));
                        }
                    }
                }
                let shortcuts = SHORTCUTS.with(core::cell::Cell::get) - shortcuts_before;
                assert!(
                    shortcuts > 1_000,
                    "{model} in {name}: {shortcuts} shortcuts taken"
                );
                assert!(
                    read > 500,
                    "{model} in {name}: only {read} poses see anything"
                );
            }
        }
    }
}
