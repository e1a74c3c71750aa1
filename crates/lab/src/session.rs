//! A control session: the simulated robot under the step kernel ([`qlearn::Episode`]: the
//! two-behaviour arbitration, the reinforcement function, the indicators), stepped one 200 ms
//! control step at a time.

use khepera_sim::{Arena, Pose, SimConfig, Simulator};
use qlearn::{
    Arbiter, Episode, Indicators, Learner, Move, RewardConfig, Situation, StepOutcome, WheelCommand,
};

/// The simulated robot under the paper's arbitration, with running indicators.
pub struct Session {
    sim: Simulator,
    episode: Episode,
}

impl Session {
    /// A session in `arena` with the robot at `start`.
    pub fn new(
        arena: &Arena,
        sim: SimConfig,
        arbiter: Arbiter,
        reward: RewardConfig,
        start: Pose,
        seed: u64,
    ) -> Result<Self, khepera_sim::ArenaError> {
        let mut sim = Simulator::new(arena, sim, seed);
        sim.place(start)?;
        Ok(Self {
            sim,
            episode: Episode::new(arbiter, reward),
        })
    }

    /// Starts a new phase of the same run ([`Episode::new_phase`]), e.g. the test after
    /// learning once [`Session::relocate`] has moved the robot: the indicators restart and no
    /// recent move is remembered, as in a new session, but the learning updates go on counting.
    pub fn new_phase(&mut self) {
        self.episode.new_phase();
    }

    /// Moves the robot to `start` in another `arena` (a new simulator, seeded `seed`), keeping
    /// the kernel's state: the indicators and the reinforcement function's go on counting, as
    /// one learning phase through several arenas.
    pub fn relocate(
        &mut self,
        arena: &Arena,
        sim: SimConfig,
        start: Pose,
        seed: u64,
    ) -> Result<(), khepera_sim::ArenaError> {
        let mut sim = Simulator::new(arena, sim, seed);
        sim.place(start)?;
        self.sim = sim;
        Ok(())
    }

    /// Runs one control step: the forward behaviour when nothing is detected, otherwise the
    /// avoidance module `avoid`.
    pub fn step(&mut self, avoid: &mut dyn FnMut(&Situation) -> WheelCommand) -> StepOutcome {
        let (chosen, next, forward_mm) = self.act(avoid);
        self.episode.outcome(&chosen, &next, forward_mm)
    }

    /// Runs one control step of a learning phase: [`Session::step`] with `learner`'s
    /// `act(situation, true)` as the avoidance module (through `avoid`, which may count what
    /// the learner does), and the avoidance move taught to `learner`.
    pub fn learn<L: Learner + ?Sized>(
        &mut self,
        learner: &mut L,
        avoid: &mut dyn FnMut(&mut L, &Situation) -> WheelCommand,
    ) -> StepOutcome {
        let (chosen, next, forward_mm) = self.act(&mut |s| avoid(learner, s));
        self.episode.learn(&chosen, &next, forward_mm, learner)
    }

    /// Decides, moves and senses again: the move, the readings after it and its net travel.
    fn act(&mut self, avoid: &mut dyn FnMut(&Situation) -> WheelCommand) -> (Move, Situation, f32) {
        let chosen = self.episode.decide(&self.sim.sensors(), avoid);
        let report = self.sim.step(chosen.command);
        (chosen, self.sim.sensors(), report.forward_mm)
    }

    /// Learning updates made so far.
    pub fn updates(&self) -> u64 {
        self.episode.updates()
    }

    /// The running indicators.
    pub fn indicators(&self) -> &Indicators {
        self.episode.indicators()
    }

    /// Restarts the indicators (e.g. between learning and testing), keeping the robot where it is.
    pub fn reset_indicators(&mut self) {
        self.episode.reset_indicators();
    }

    /// The robot's pose.
    pub fn pose(&self) -> Pose {
        self.sim.pose()
    }

    /// The simulator.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }
}
