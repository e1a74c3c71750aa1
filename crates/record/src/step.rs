//! What the control loop records per step: [`StepRecord`] as the caller gives it, and the
//! owned copy ([`Step`]) that travels to the writer thread in a batch.

use khepera_sim::Pose;
use qlearn::{Behaviour, Indicators, Reward, Situation, WheelCommand};

/// The phase a step belongs to, as `/step.learner` names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// A fixed controller, a frozen model, or a robot's loop that does not learn.
    Run,
    /// Learning (exploration on, learning from avoidance moves).
    Learning,
    /// The test after learning (exploration off, learning frozen).
    Test,
}

/// What the avoidance module was after a step (the `/step.learner` channel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LearnerState<'a> {
    /// Learner or controller name (`qtable`, `som`, `braitenberg`, ...).
    pub name: &'a str,
    /// The phase.
    pub phase: Phase,
    /// Real moves learned from so far.
    pub iterations: u32,
    /// Learning updates so far.
    pub updates: u64,
    /// Whether exploration was on.
    pub explore: bool,
    /// The Q value the learner holds for the performed command in the step's situation, after
    /// the step's learning update ([`qlearn::Learner::assess`]); none for fixed controllers
    /// and the competitive MLP.
    pub q_value: Option<f32>,
    /// Where that Q value is held: Q-KOHON's winning neurone (0-15), QCON's network per
    /// action (0-24), a table's entry (`25 · situation code + action`).
    pub unit: Option<u32>,
}

/// One control step to record, wherever it came from (the simulator or a robot).
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a> {
    /// Robot time at the end of the step, ns.
    pub end_ns: u64,
    /// The readings the step acted on.
    pub situation: &'a Situation,
    /// The command executed.
    pub command: WheelCommand,
    /// The behaviour that acted.
    pub behaviour: Behaviour,
    /// With a reflex relieving the learner: whether the reflex chose the move
    /// (as the experiment loops tell it); none without a reflex.
    pub reflex: Option<bool>,
    /// The reinforcement of the move.
    pub reward: Reward,
    /// The robot's pose after the step, when it is known (the simulator's; a robot without
    /// a pose estimate records none, and `/tf` and `/robot/pose` stay silent).
    pub pose: Option<&'a Pose>,
    /// The running indicators after the step.
    pub indicators: &'a Indicators,
    /// The avoidance module's state after the step.
    pub learner: LearnerState<'a>,
}

/// One control step as the control loop hands it to the writer thread: [`StepRecord`]
/// copied (the learner's name travels apart, only when it changes).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step {
    pub(crate) end_ns: u64,
    pub(crate) situation: Situation,
    pub(crate) command: WheelCommand,
    pub(crate) behaviour: Behaviour,
    pub(crate) reflex: Option<bool>,
    pub(crate) reward: Reward,
    pub(crate) pose: Option<Pose>,
    pub(crate) indicators: Indicators,
    pub(crate) phase: Phase,
    pub(crate) iterations: u32,
    pub(crate) updates: u64,
    pub(crate) explore: bool,
    pub(crate) q_value: Option<f32>,
    pub(crate) unit: Option<u32>,
}

impl Step {
    /// `step` copied (its learner's name apart).
    pub(crate) fn of(step: &StepRecord<'_>) -> Self {
        let l = &step.learner;
        Self {
            end_ns: step.end_ns,
            situation: *step.situation,
            command: step.command,
            behaviour: step.behaviour,
            reflex: step.reflex,
            reward: step.reward,
            pose: step.pose.copied(),
            indicators: *step.indicators,
            phase: l.phase,
            iterations: l.iterations,
            updates: l.updates,
            explore: l.explore,
            q_value: l.q_value,
            unit: l.unit,
        }
    }
}

/// What the control loop hands over, in order.
#[derive(Debug)]
pub(crate) enum Item {
    Start {
        ns: u64,
        pose: Option<Pose>,
    },
    /// The learner's name on `/step.learner` from the next step on.
    Name(String),
    Step(Step),
}
