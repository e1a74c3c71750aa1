//! What the control loop records per step: the phase of a [`ScoredMove`], and the owned copy
//! ([`Step`]) that travels to the writer thread in a batch.

use khepera_sim::Pose;
use qlearn::{Assessment, Behaviour, Indicators, Reward, Situation, WheelCommand};

use crate::ScoredMove;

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

/// One control step as the control loop hands it to the writer thread: a [`ScoredMove`]
/// copied, with what the learner was after it (its name travels apart, only when it changes).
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
    /// `m` copied, with the learner's real moves so far and its assessment of the move
    /// after the move's learning update.
    pub(crate) fn of(m: &ScoredMove<'_>, iterations: u32, assessment: Option<Assessment>) -> Self {
        Self {
            end_ns: m.end_ns,
            situation: *m.situation,
            command: m.command,
            behaviour: m.behaviour,
            reflex: m.reflex,
            reward: m.reward,
            pose: m.pose.copied(),
            indicators: *m.indicators,
            phase: m.phase,
            iterations,
            updates: m.updates,
            explore: m.explore,
            q_value: assessment.map(|a| a.q_value),
            unit: assessment.map(|a| a.unit),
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
