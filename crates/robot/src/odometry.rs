//! Dead reckoning: a pose estimate from the wheels' position counters.
//!
//! The Khepera has no absolute position sensor; its two 32-bit position counters (the
//! protocol's `H`) count encoder pulses per wheel. Between two readings a differential drive
//! moves along an arc: the mean of the wheels' travels is the distance along it, their
//! difference over the wheel base the change of heading. Errors (wheel slip, a body pushed by
//! an obstacle, the encoder's 0.08 mm against K-Team's 1/12 mm) accumulate without bound: the
//! estimate is the robot's belief, not where it is.

use khepera_sim::Pose;

use crate::robot::{MM_PER_PULSE, WHEEL_BASE_MM};

/// A differential-drive pose estimate, integrated from position-counter readings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    x: f64,
    y: f64,
    heading: f64,
    counters: [i32; 2],
    wheel_base_mm: f64,
    mm_per_pulse: f64,
}

impl Odometry {
    /// Starts at `start` (mm, rad; the heading is brought into (-π, π]) with the counters
    /// reading `counters`, with the Khepera's
    /// geometry ([`WHEEL_BASE_MM`], [`MM_PER_PULSE`]).
    pub fn new(start: Pose, counters: [i32; 2]) -> Self {
        Self::with_geometry(
            start,
            counters,
            f64::from(WHEEL_BASE_MM),
            f64::from(MM_PER_PULSE),
        )
    }

    /// Starts at `start` with another wheel base (mm) and distance per pulse (mm).
    pub fn with_geometry(
        start: Pose,
        counters: [i32; 2],
        wheel_base_mm: f64,
        mm_per_pulse: f64,
    ) -> Self {
        Self {
            x: f64::from(start.x),
            y: f64::from(start.y),
            heading: wrap(f64::from(start.heading)),
            counters,
            wheel_base_mm,
            mm_per_pulse,
        }
    }

    /// Moves the estimate to the counters' new reading `counters` (left, right) and returns
    /// it. The counters wrap, as the robot's do; each wheel is assumed to turn at a constant
    /// speed between two readings, so the robot moved along one arc (a straight line when the
    /// wheels travelled alike).
    pub fn update(&mut self, counters: [i32; 2]) -> Pose {
        let left = f64::from(counters[0].wrapping_sub(self.counters[0])) * self.mm_per_pulse;
        let right = f64::from(counters[1].wrapping_sub(self.counters[1])) * self.mm_per_pulse;
        self.counters = counters;
        let distance = (left + right) / 2.0;
        let turn = (right - left) / self.wheel_base_mm;
        // The chord of the arc, at the mean heading: exact for an arc, sin(h)/h → 1 straight.
        let half = turn / 2.0;
        let chord = if half.abs() < 1e-9 {
            distance
        } else {
            distance * half.sin() / half
        };
        let direction = self.heading + half;
        self.x += chord * direction.cos();
        self.y += chord * direction.sin();
        self.heading = wrap(self.heading + turn);
        self.pose()
    }

    /// The current estimate (mm, heading in radians in (-π, π], counter-clockwise from +x).
    pub fn pose(&self) -> Pose {
        Pose::new(self.x as f32, self.y as f32, self.heading as f32)
    }
}

/// `a` in (-π, π].
fn wrap(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let a = a.rem_euclid(TAU);
    if a > PI { a - TAU } else { a }
}

#[cfg(test)]
mod tests {
    use std::f32::consts::{FRAC_PI_2, PI};

    use khepera_sim::{Arena, SimConfig};
    use qlearn::WheelCommand;

    use super::*;
    use crate::SimRobot;

    /// Within `tol_mm` of (x, y), and within 0.002 rad of `heading` (a pulse each side is
    /// 0.08 / 26.5 = 0.003 rad: the tests round their turns to whole pulses).
    fn close(p: Pose, x: f32, y: f32, heading: f32, tol_mm: f32) {
        assert!(
            (p.x - x).abs() < tol_mm && (p.y - y).abs() < tol_mm,
            "at ({}, {}), expected ({x}, {y})",
            p.x,
            p.y
        );
        let dh = wrap(f64::from(p.heading - heading)).abs();
        assert!(dh < 2e-3, "heading {}, expected {heading}", p.heading);
    }

    #[test]
    fn straight_motion_follows_the_heading() {
        let mut odo = Odometry::new(Pose::from_degrees(100.0, 50.0, 90.0), [7, -3]);
        // 1000 pulses on each wheel: 80 mm forward, along +y.
        close(odo.update([1007, 997]), 100.0, 130.0, FRAC_PI_2, 1e-3);
        // Backwards 500 pulses: 40 mm back.
        close(odo.update([507, 497]), 100.0, 90.0, FRAC_PI_2, 1e-3);
    }

    #[test]
    fn turning_in_place_and_along_an_arc() {
        // Spinning on the spot: the wheels travel ±(π/2 · 53/2) mm for a quarter turn left.
        let quarter = (FRAC_PI_2 * WHEEL_BASE_MM / 2.0 / MM_PER_PULSE).round() as i32;
        let mut odo = Odometry::new(Pose::new(0.0, 0.0, 0.0), [0, 0]);
        let p = odo.update([-quarter, quarter]);
        close(p, 0.0, 0.0, FRAC_PI_2, 1e-3);
        // A half circle of radius 100 mm to the left, in one reading: the wheels run on
        // radii 100 ∓ 26.5 mm; from heading +y the centre is at (-100, 0) and the robot ends
        // at (-200, 0), heading -y.
        let radius = 100.0f32;
        let pulses = |r: f32| (PI * r / MM_PER_PULSE).round() as i32;
        let (l, r) = (
            pulses(radius - WHEEL_BASE_MM / 2.0),
            pulses(radius + WHEEL_BASE_MM / 2.0),
        );
        let mut odo = Odometry::new(Pose::new(0.0, 0.0, FRAC_PI_2), [0, 0]);
        close(odo.update([l, r]), -200.0, 0.0, -FRAC_PI_2, 0.3);
        // The same half circle in 50 small readings ends at the same place.
        let mut odo = Odometry::new(Pose::new(0.0, 0.0, FRAC_PI_2), [0, 0]);
        for k in 1..=50 {
            odo.update([l * k / 50, r * k / 50]);
        }
        close(odo.pose(), -200.0, 0.0, -FRAC_PI_2, 0.3);
    }

    #[test]
    fn counters_wrap_like_the_robots() {
        let mut odo = Odometry::new(Pose::new(0.0, 0.0, 0.0), [i32::MAX - 5, i32::MAX - 5]);
        // 100 pulses forward across the wrap: 8 mm.
        close(
            odo.update([i32::MIN + 94, i32::MIN + 94]),
            8.0,
            0.0,
            0.0,
            1e-3,
        );
    }

    #[test]
    fn tracks_the_simulated_robot_in_open_space() {
        // The simulator's counters follow its heading exactly and its travel along it: away
        // from obstacles the estimate stays on the simulated pose.
        let arena = Arena::resolve("empty").unwrap();
        let start = Pose::from_degrees(150.0, 150.0, 0.0);
        let mut robot = SimRobot::new(&arena, SimConfig::default(), 3, Some(start)).unwrap();
        let mut odo = Odometry::new(start, robot.counters());
        for command in [WheelCommand::new(3, 3), WheelCommand::new(-2, 4)]
            .into_iter()
            .cycle()
            .take(12)
        {
            robot.step(command);
            let estimate = odo.update(robot.counters());
            let truth = robot.simulator().pose();
            assert!(
                (estimate.x - truth.x).hypot(estimate.y - truth.y) < 1.0,
                "estimate {estimate:?}, simulator {truth:?}"
            );
        }
    }
}
