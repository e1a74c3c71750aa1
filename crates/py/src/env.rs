//! The environment core behind `KheperaAvoidEnv` and its vector version: the simulator under
//! the step kernel ([`qlearn::Episode`]: the paper's arbitration, reinforcement function and
//! indicators), stepped from Python.

use khepera_sim::{Arena, FreeStart, Pose, SimConfig, Simulator};
use qlearn::{Behaviour, Episode, Indicators, Reward, Situation, WheelCommand};

use pyo3::PyResult;

use crate::errors;
use crate::render::Canvas;

/// What one environment step is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepMode {
    /// The paper's setting: one step is one avoidance move; the forward behaviour then runs
    /// automatically (at most `max_forward_steps` control steps) until an obstacle is detected.
    Avoidance,
    /// Raw control: one step is one 200 ms control step of the given command, no arbitration.
    Raw,
}

impl StepMode {
    /// The mode named `name` (`"avoidance"` or `"raw"`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "avoidance" => Some(Self::Avoidance),
            "raw" => Some(Self::Raw),
            _ => None,
        }
    }
}

/// What one environment step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// The readings after the step (after the automatic forward moves, in avoidance mode).
    pub obs: Situation,
    /// The paper's reinforcement of the commanded move: -1, 0 or +1.
    pub reward: Reward,
    /// Control steps the forward behaviour ran after the move.
    pub forward_steps: u32,
    /// Net travel along the heading during the whole step, mm.
    pub forward_mm: f32,
    /// Whether the commanded move was an avoidance move (something detected before it).
    pub avoidance: bool,
    /// Whether the body touched an obstacle during the step.
    pub contact: bool,
}

/// One simulated robot stepped by an agent. A clone is in the same state and steps
/// identically from there on.
#[derive(Clone)]
pub struct EnvCore {
    arena: Arena,
    sim_config: SimConfig,
    sim: Simulator,
    episode: Episode,
    mode: StepMode,
    max_forward_steps: u32,
    random_start: bool,
    obs: Situation,
    canvas: Option<Canvas>,
}

impl EnvCore {
    /// An environment in `arena` simulated by `sim_config` (the robot model's), seeded with
    /// `seed` until the first reset.
    pub fn new(
        arena: Arena,
        mode: StepMode,
        max_forward_steps: u32,
        random_start: bool,
        seed: u64,
        sim_config: SimConfig,
    ) -> PyResult<Self> {
        let sim = Simulator::new(&arena, sim_config.clone(), seed);
        let mut env = Self {
            arena,
            sim_config,
            sim,
            episode: Episode::default(),
            mode,
            max_forward_steps,
            random_start,
            obs: [0.0; 8],
            canvas: None,
        };
        env.reset(seed)?;
        Ok(env)
    }

    /// What [`EnvCore::new`] builds with this environment's settings and `seed`, sharing its
    /// arena's colliders instead of building them again.
    pub fn sibling(&self, seed: u64) -> PyResult<Self> {
        // The reset restarts the shared simulator with `seed`; the rest starts as `new` does.
        let mut env = Self {
            episode: Episode::default(),
            obs: [0.0; 8],
            canvas: None,
            ..self.clone()
        };
        env.reset(seed)?;
        Ok(env)
    }

    /// Teaches with `reward` (its rule and forbidden sequences) from the next step on.
    pub fn set_reward(&mut self, reward: qlearn::RewardConfig) {
        self.episode = Episode::new(*self.episode.arbiter(), reward);
    }

    /// The arena.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// Starts a new episode: a fresh simulator seeded with `seed`, the robot at a start pose
    /// drawn from it, and, in avoidance mode, the forward behaviour run until something is
    /// detected. Returns the first observation.
    pub fn reset(&mut self, seed: u64) -> PyResult<Situation> {
        // Anywhere in the picture's bounds where the body fits, with `random_start`.
        let free = self.random_start.then(|| FreeStart {
            within: crate::render::bounds(&self.arena),
            radius_mm: self.sim_config.body.radius_mm,
        });
        let Some(pose) = self.arena.draw_start(seed, free) else {
            return Err(errors::ArenaError::new_err(format!(
                "arena `{}` has no start pose",
                self.arena.name
            )));
        };
        self.sim = self.sim.restarted(seed);
        self.sim.place(pose).map_err(errors::arena)?;
        self.episode.restart();
        self.obs = self.sim.sensors();
        if self.mode == StepMode::Avoidance {
            self.run_forward();
        }
        Ok(self.obs)
    }

    /// Runs the forward behaviour while nothing is detected; returns its steps and travel.
    fn run_forward(&mut self) -> (u32, f32, bool) {
        let (mut steps, mut travel, mut contact) = (0, 0.0, false);
        while steps < self.max_forward_steps {
            let Some(forward) = self.episode.forward(&self.obs) else {
                break;
            };
            let report = self.sim.step(forward.command);
            self.obs = self.sim.sensors();
            self.episode.score(&forward, &self.obs, report.forward_mm);
            steps += 1;
            travel += report.forward_mm;
            contact |= report.contact;
        }
        (steps, travel, contact)
    }

    /// Executes `command` for one control step and, in avoidance mode, the forward behaviour
    /// after it.
    pub fn step(&mut self, command: WheelCommand) -> Transition {
        let commanded = self.episode.commanded(&self.obs, command);
        let report = self.sim.step(commanded.command);
        self.obs = self.sim.sensors();
        let reward = self.episode.score(&commanded, &self.obs, report.forward_mm);
        let (forward_steps, travel, contact) = match self.mode {
            StepMode::Avoidance => self.run_forward(),
            StepMode::Raw => (0, 0.0, false),
        };
        Transition {
            obs: self.obs,
            reward,
            forward_steps,
            forward_mm: report.forward_mm + travel,
            avoidance: commanded.behaviour == Behaviour::Avoidance,
            contact: report.contact || contact,
        }
    }

    /// The current readings.
    pub fn obs(&self) -> Situation {
        self.obs
    }

    /// The robot's pose.
    pub fn pose(&self) -> Pose {
        self.sim.pose()
    }

    /// The episode's indicators so far.
    pub fn indicators(&self) -> &Indicators {
        self.episode.indicators()
    }

    /// A top-down RGB picture, `width` pixels wide: `(height, width, bytes)`.
    pub fn render_rgb(&mut self, width: usize) -> (usize, usize, Vec<u8>) {
        if self.canvas.as_ref().is_none_or(|c| c.width != width) {
            self.canvas = Some(Canvas::new(&self.arena, width));
        }
        let pose = self.sim.pose();
        let canvas = self.canvas.as_ref().expect("drawn above");
        (canvas.height, canvas.width, canvas.frame(pose, &self.obs))
    }

    /// A character picture and the readings.
    pub fn render_ansi(&self, columns: usize) -> String {
        crate::render::ansi(&self.arena, self.sim.pose(), &self.obs, columns)
    }
}
