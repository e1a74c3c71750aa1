//! The simulator behind the [`Robot`] trait: one control step per speed command.

use khepera_sim::{Arena, Pose, SimConfig, Simulator};
use qlearn::{Situation, WheelCommand};

use crate::error::RobotError;
use crate::protocol::MAX_SPEED;
/// The wheel base the simulated position counters assume, mm (khepera.md: 53 mm).
pub use crate::robot::WHEEL_BASE_MM;
use crate::robot::{MM_PER_PULSE, Robot};

/// A simulated Khepera in the controller's process. Each [`Robot::set_speeds`] runs one
/// control step of the simulator (200 ms of robot time), so a control loop of any period
/// sees the same robot as `khepera run`.
pub struct SimRobot {
    sim: Simulator,
    /// Position counters in pulses, kept fractional so that small moves are not rounded away.
    counters: [f64; 2],
    steps: u64,
    contacts: u64,
}

impl SimRobot {
    /// A simulated robot in `arena` at `start` (the arena's first start pose if `None`).
    pub fn new(
        arena: &Arena,
        config: SimConfig,
        seed: u64,
        start: Option<Pose>,
    ) -> Result<Self, RobotError> {
        let mut sim = Simulator::try_new(arena, config, seed)?;
        if let Some(pose) = start {
            sim.place(pose)?;
        }
        Ok(Self {
            sim,
            counters: [0.0; 2],
            steps: 0,
            contacts: 0,
        })
    }

    /// Runs one control step with `command` (clamped to the robot's range) and updates the
    /// position counters: their mean follows the simulator's net forward travel, their
    /// difference its change of heading.
    pub fn step(&mut self, command: WheelCommand) {
        let before = self.sim.pose().heading;
        let report = self.sim.step(command.clamped(MAX_SPEED));
        let turn = wrap_angle(self.sim.pose().heading - before);
        let forward = f64::from(report.forward_mm / MM_PER_PULSE);
        let spin = f64::from(turn * WHEEL_BASE_MM / 2.0 / MM_PER_PULSE);
        self.counters[0] += forward - spin;
        self.counters[1] += forward + spin;
        self.steps += 1;
        self.contacts += u64::from(report.contact);
    }

    /// The readings at the current pose, in [0, 1].
    pub fn sensors(&self) -> Situation {
        self.sim.sensors()
    }

    /// The position counters, pulses.
    pub fn counters(&self) -> [i32; 2] {
        self.counters.map(|c| c.round() as i32)
    }

    /// Sets the position counters (the protocol's `G`).
    pub fn set_counters(&mut self, counters: [i32; 2]) {
        self.counters = counters.map(f64::from);
    }

    /// Control steps run so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Steps in which the body touched an obstacle.
    pub fn contacts(&self) -> u64 {
        self.contacts
    }

    /// The simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
}

/// `a` (a heading change, radians) in (-π, π]. Not `khepera_sim::wrap_angle`: that returns an
/// angle already in range exactly, where this one goes through `rem_euclid` and rounds a small
/// negative turn by an ulp, and the position counters (hence the odometry and the distance
/// of every `control --robot sim` run) are made from these bits.
fn wrap_angle(a: f32) -> f32 {
    let tau = std::f32::consts::TAU;
    let a = a.rem_euclid(tau);
    if a > std::f32::consts::PI { a - tau } else { a }
}

impl Robot for SimRobot {
    fn proximity(&mut self) -> Result<Situation, RobotError> {
        Ok(self.sensors())
    }

    fn set_speeds(&mut self, command: WheelCommand) -> Result<(), RobotError> {
        self.step(command);
        Ok(())
    }

    fn position(&mut self) -> Result<[i32; 2], RobotError> {
        Ok(self.counters())
    }

    /// Stopping runs no control step: the simulated robot simply stays where it is.
    fn stop(&mut self) -> Result<(), RobotError> {
        Ok(())
    }
}
