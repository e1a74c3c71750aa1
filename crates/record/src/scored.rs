//! The one adapter between a control loop and a recording: a scored move as any loop shows
//! it to its observer (the experiment loops of `khepera_lab`, the robot's real-time loop),
//! with the learner after the move's update, becomes the recorded step.
//!
//! It takes only the step kernel's outcome (`qlearn`) and the pose, never a loop's own view,
//! so that every loop records alike and this crate needs no loop to record one.

use std::io::{Seek, Write};

use khepera_sim::Pose;
use qlearn::{Behaviour, Indicators, Learner, Reward, Situation, WheelCommand};

use crate::step::Step;
use crate::{Error, Phase, Recorder};

/// One scored move, as a control loop made it.
#[derive(Debug, Clone, Copy)]
pub struct ScoredMove<'a> {
    /// Robot time at the end of the move, ns.
    pub end_ns: u64,
    /// The readings the move acted on.
    pub situation: &'a Situation,
    /// The command executed.
    pub command: WheelCommand,
    /// The behaviour that acted.
    pub behaviour: Behaviour,
    /// With a reflex relieving the learner: whether the reflex chose the move; none without.
    pub reflex: Option<bool>,
    /// The reinforcement of the move.
    pub reward: Reward,
    /// The robot's pose after the move, when it is known.
    pub pose: Option<&'a Pose>,
    /// The running indicators after the move.
    pub indicators: &'a Indicators,
    /// The phase.
    pub phase: Phase,
    /// Learning updates so far.
    pub updates: u64,
    /// Whether exploration was on.
    pub explore: bool,
}

impl<W: Write + Seek> Recorder<W> {
    /// Records `m`, made by the learner or controller `name` (`learner`, after the move's
    /// learning update, when there is one) on `/step.learner`: its iterations, and its Q value
    /// for the performed command in the move's situation with the unit holding it
    /// ([`Learner::assess`]: Q-KOHON's winning neurone, QCON's network per action, a table's
    /// entry; none for fixed controllers and the competitive MLP).
    pub fn record_move<L: Learner + ?Sized>(
        &mut self,
        m: &ScoredMove<'_>,
        name: &str,
        learner: Option<&L>,
    ) -> Result<(), Error> {
        let assessment = learner.and_then(|l| l.assess(m.situation, m.command));
        let iterations = learner.map_or(0, |l| l.iterations());
        self.record_step(name, Step::of(m, iterations, assessment))
    }
}
