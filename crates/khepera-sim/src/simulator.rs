//! The simulator: one robot in one arena, stepped one control step at a time.

use std::sync::Arc;

use qlearn::rng::streams;
use qlearn::{Situation, SplitRng, WheelCommand};
use rapier2d::prelude::Vector;

use crate::arena::Arena;
use crate::config::SimConfig;
use crate::drive;
use crate::error::ArenaError;
use crate::pose::{Pose, wrap_angle};
use crate::sensor::ProximitySensors;
use crate::world::World;

/// What a control step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Net travel along the robot's path, mm: the signed arc length the wheels drove,
    /// shortened by whatever an obstacle stopped (negative when reversing).
    pub forward_mm: f32,
    /// Whether the body touched (came within the drive's skin of) an obstacle or a wall.
    pub contact: bool,
}

/// A Khepera I in an arena.
///
/// The walls and obstacles are static rapier colliders in a BVH built once. The robot is a
/// kinematic disc: each control step moves it along its differential-drive arc by shape casts
/// (see [`crate::DriveConfig`]) rather than by stepping a dynamics pipeline, then reads the
/// eight sensors once and caches them for [`Simulator::sensors`]. Every random draw comes from
/// the simulator stream of the seed, so a given arena, configuration and seed always give the
/// same trajectory, bit for bit.
///
/// The arena, its colliders and the sensor model never change once built: clones (and
/// [`Simulator::restarted`]) share them, so many robots in one arena hold one copy.
#[derive(Clone)]
pub struct Simulator {
    arena: Arc<Arena>,
    config: SimConfig,
    world: Arc<World>,
    sensors: Arc<ProximitySensors>,
    rng: SplitRng,
    position: Vector,
    heading: f32,
    situation: Situation,
    candidates: Vec<u32>,
}

impl Simulator {
    /// A simulator of `arena` with the robot at the arena's first start pose.
    ///
    /// # Panics
    ///
    /// If the configuration or the arena is invalid (see [`Simulator::try_new`]).
    pub fn new(arena: &Arena, config: SimConfig, seed: u64) -> Self {
        match Self::try_new(arena, config, seed) {
            Ok(simulator) => simulator,
            Err(e) => panic!("{e}"),
        }
    }

    /// A simulator of `arena` with the robot at the arena's first start pose, or why not.
    pub fn try_new(arena: &Arena, config: SimConfig, seed: u64) -> Result<Self, ArenaError> {
        config.validate()?;
        arena.validate(&config.body)?;
        let start = arena.starts[0];
        let mut simulator = Self {
            world: Arc::new(World::new(arena)),
            sensors: Arc::new(ProximitySensors::new(&config)),
            arena: Arc::new(arena.clone()),
            config,
            rng: SplitRng::stream(seed, streams::SIMULATOR),
            position: Vector::new(start.x, start.y),
            heading: start.heading,
            situation: [0.0; qlearn::SENSORS],
            candidates: Vec::new(),
        };
        simulator.place(start)?;
        Ok(simulator)
    }

    /// This simulator's arena and configuration with the robot back at the arena's first start
    /// pose and the noise of `seed`: what [`Simulator::new`] gives for them, bit for bit,
    /// without building the arena's colliders again (they are shared).
    pub fn restarted(&self, seed: u64) -> Self {
        let start = self.arena.starts[0];
        let mut simulator = Self {
            rng: SplitRng::stream(seed, streams::SIMULATOR),
            ..self.clone()
        };
        simulator
            .place(start)
            .expect("the first start pose fitted when this simulator was built");
        simulator
    }

    /// Puts the robot at `pose` (and reads its sensors there), if the body fits.
    pub fn place(&mut self, pose: Pose) -> Result<(), ArenaError> {
        if !pose.is_finite() {
            return Err(ArenaError::Blocked {
                pose,
                reason: "the pose is not finite".to_owned(),
            });
        }
        if let Some(reason) = self
            .arena
            .blocked(self.config.body.radius_mm, [pose.x, pose.y])
        {
            return Err(ArenaError::Blocked { pose, reason });
        }
        self.position = Vector::new(pose.x, pose.y);
        self.heading = wrap_angle(pose.heading);
        self.sense();
        Ok(())
    }

    /// The readings at the current pose, computed once per step (and on placement).
    pub fn sensors(&self) -> Situation {
        self.situation
    }

    /// Runs one control step: clamps `command`, applies the wheel noise, moves the robot along
    /// its arc (stopping at and sliding along obstacles), then reads the sensors.
    pub fn step(&mut self, command: WheelCommand) -> StepReport {
        let drive = &self.config.drive;
        let command = command.clamped(drive.max_speed);
        let mut left = f32::from(command.left) * drive.mm_per_s_per_unit;
        let mut right = f32::from(command.right) * drive.mm_per_s_per_unit;
        if drive.speed_noise > 0.0 {
            left *= 1.0 + self.rng.symmetric(drive.speed_noise);
            right *= 1.0 + self.rng.symmetric(drive.speed_noise);
        }
        let motion = drive::advance(
            &self.world,
            &self.config,
            self.position,
            self.heading,
            left,
            right,
        );
        self.position = motion.position;
        self.heading = wrap_angle(motion.heading);
        self.sense();
        StepReport {
            forward_mm: motion.forward_mm,
            contact: motion.contact,
        }
    }

    /// The current pose.
    pub fn pose(&self) -> Pose {
        Pose::new(self.position.x, self.position.y, self.heading)
    }

    /// The arena.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// The configuration.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// Reads the sensors again at the current pose (with fresh noise), caches the readings for
    /// [`Simulator::sensors`] and returns them. [`Simulator::step`] and [`Simulator::place`]
    /// already do this; it is for callers that want a second look without moving.
    pub fn sense(&mut self) -> Situation {
        let rotation = libm::sincosf(self.heading);
        self.situation = self.sensors.read(
            &self.world,
            self.position,
            (rotation.1, rotation.0),
            &mut self.candidates,
            &mut self.rng,
        );
        self.situation
    }
}
