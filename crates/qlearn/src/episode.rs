//! The step kernel: the paper's avoidance step (arbitrate, then score the move by the
//! reinforcement function, count it in the indicators and, while learning, teach an avoidance
//! move to the learner) for one episode. Every loop of the
//! project (the simulator's experiments, the Python environments, the real-time controller)
//! senses and acts in its own way and leaves the rest of the step to an [`Episode`].

use crate::arbitration::{Arbiter, Behaviour};
use crate::command::WheelCommand;
use crate::forbidden::Recent;
use crate::indicators::Indicators;
use crate::learner::{Experience, Learner};
use crate::manoeuvre::Manoeuvre;
use crate::reward::{Reward, RewardConfig};
use crate::situation::Situation;
use crate::step_outcome::StepOutcome;

/// A move chosen for one control step: the behaviour that acts, the readings it acts on and
/// the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    /// The behaviour that acts.
    pub behaviour: Behaviour,
    /// The readings it acts on.
    pub situation: Situation,
    /// The command (a loop may clamp it to its robot's range before sending it).
    pub command: WheelCommand,
}

impl Move {
    /// The move as a learning example, once it led to `next` and was reinforced `reward`.
    pub fn experience(&self, reward: Reward, next: Situation) -> Experience {
        Experience {
            situation: self.situation,
            action: self.command,
            reward,
            next,
        }
    }
}

/// One episode under the paper's two-behaviour arbitration and reinforcement function, with its
/// running indicators.
///
/// A loop asks [`Episode::decide`] what to do in the readings it sensed, executes the command,
/// senses again and hands both readings to [`Episode::score`], which returns the
/// reinforcement and counts the move; or to [`Episode::outcome`] or, in a learning phase,
/// [`Episode::learn`], which also teach the learner the avoidance moves (the forward
/// behaviour's are never learned) and return what the step did. Nothing here senses, moves or
/// allocates.
///
/// The indicators always count section 1.2's reinforcement, so that L+ and L- measure the same
/// task whatever the learner is taught; the signal [`Episode::score`] returns, the one to
/// learn from, is that reinforcement under the function's [`crate::RewardRule`] and
/// forbidden sequences.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Episode {
    arbiter: Arbiter,
    reward: RewardConfig,
    indicators: Indicators,
    /// The robot's latest moves, for the forbidden sequences.
    recent: Recent<4>,
    /// Learning updates made so far.
    updates: u64,
}

impl Default for Episode {
    /// The paper's arbitration and reinforcement function.
    fn default() -> Self {
        Self::new(Arbiter::default(), RewardConfig::default())
    }
}

impl Episode {
    /// A fresh episode (no move counted yet).
    pub fn new(arbiter: Arbiter, reward: RewardConfig) -> Self {
        Self {
            arbiter,
            reward,
            indicators: Indicators::new(),
            recent: Recent::default(),
            updates: 0,
        }
    }

    /// The forward behaviour's move in `situation`, if it acts there (nothing detected).
    pub fn forward(&self, situation: &Situation) -> Option<Move> {
        (self.arbiter.behaviour(situation) == Behaviour::Forward).then_some(Move {
            behaviour: Behaviour::Forward,
            situation: *situation,
            command: self.arbiter.forward,
        })
    }

    /// What to do in `situation`: the forward behaviour's command when nothing is detected,
    /// otherwise the avoidance module's, `avoid(situation)` (called only then).
    pub fn decide(
        &self,
        situation: &Situation,
        avoid: impl FnOnce(&Situation) -> WheelCommand,
    ) -> Move {
        self.forward(situation).unwrap_or_else(|| Move {
            behaviour: Behaviour::Avoidance,
            situation: *situation,
            command: avoid(situation),
        })
    }

    /// A move whose command was chosen elsewhere (an agent stepping an environment), under the
    /// behaviour the arbitration gives `situation`.
    pub fn commanded(&self, situation: &Situation, command: WheelCommand) -> Move {
        Move {
            behaviour: self.arbiter.behaviour(situation),
            situation: *situation,
            command,
        }
    }

    /// Scores `done`, which led to the readings `next` and travelled `forward_mm` along the
    /// heading: its section-1.2 reinforcement is counted in the indicators (forward moves count
    /// in the steps and the distance only), and the signal to learn from is returned: the
    /// reinforcement under the reward rule, then -1 if the move is an avoidance move that
    /// completes a forbidden sequence of the robot's latest moves (the forward behaviour's
    /// count, as forward moves, but are never punished: they are not learned).
    pub fn score(&mut self, done: &Move, next: &Situation, forward_mm: f32) -> Reward {
        let paper = self.reward.reinforce(&done.situation, next);
        self.indicators
            .record(done.behaviour, &done.situation, paper, forward_mm);
        let from_collision = self.reward.is_collision(&done.situation);
        let reward = self
            .reward
            .rule
            .apply_from(paper, done.command, from_collision);
        self.recent.push(Manoeuvre::of(done.command));
        if done.behaviour == Behaviour::Avoidance
            && self.reward.forbidden.completed_by(&self.recent)
        {
            Reward::Negative
        } else {
            reward
        }
    }

    /// Scores `done` as [`Episode::score`] does, without learning from it: what the step did.
    pub fn outcome(&mut self, done: &Move, next: &Situation, forward_mm: f32) -> StepOutcome {
        self.complete::<dyn Learner>(done, next, forward_mm, None)
    }

    /// Scores `done` as [`Episode::score`] does and, if it is an avoidance move, teaches it to
    /// `learner` (counting the updates it makes): what the step of a learning phase did.
    pub fn learn<L: Learner + ?Sized>(
        &mut self,
        done: &Move,
        next: &Situation,
        forward_mm: f32,
        learner: &mut L,
    ) -> StepOutcome {
        self.complete(done, next, forward_mm, Some(learner))
    }

    fn complete<L: Learner + ?Sized>(
        &mut self,
        done: &Move,
        next: &Situation,
        forward_mm: f32,
        learner: Option<&mut L>,
    ) -> StepOutcome {
        let reward = self.score(done, next, forward_mm);
        let learner = learner.filter(|_| done.behaviour == Behaviour::Avoidance);
        let learned = learner.is_some();
        if let Some(learner) = learner {
            let updates = learner.learn(&done.experience(reward, *next));
            self.updates = self.updates.saturating_add(u64::from(updates));
        }
        StepOutcome {
            done: *done,
            reward,
            next: *next,
            forward_mm,
            indicators: self.indicators,
            learned,
            updates: self.updates,
        }
    }

    /// Learning updates made so far ([`Episode::learn`]'s).
    pub fn updates(&self) -> u64 {
        self.updates
    }

    /// The indicators so far.
    pub fn indicators(&self) -> &Indicators {
        &self.indicators
    }

    /// Restarts the indicators (between learning and testing, say).
    pub fn reset_indicators(&mut self) {
        self.indicators = Indicators::new();
    }

    /// A new phase of the same run somewhere else (the test after learning, in a test arena):
    /// the indicators restart and no recent move is remembered, as in a fresh episode, but the
    /// learning updates go on counting.
    pub fn new_phase(&mut self) {
        *self = Self {
            updates: self.updates,
            ..Self::new(self.arbiter, self.reward)
        };
    }

    /// The arbitration.
    pub fn arbiter(&self) -> &Arbiter {
        &self.arbiter
    }

    /// The reinforcement function.
    pub fn reward(&self) -> &RewardConfig {
        &self.reward
    }

    /// A fresh episode under the same arbitration and reinforcement function: no move counted,
    /// no recent move remembered.
    pub fn restart(&mut self) {
        *self = Self::new(self.arbiter, self.reward);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn near(v: f32) -> Situation {
        [0.0, 0.0, v, v, 0.0, 0.0, 0.0, 0.0]
    }

    #[test]
    fn the_avoidance_module_is_asked_only_when_something_is_detected() {
        let episode = Episode::default();
        let mut asked = 0;
        let clear = episode.decide(&[0.0; 8], |_| {
            asked += 1;
            WheelCommand::STOP
        });
        assert_eq!(asked, 0);
        assert_eq!(clear.behaviour, Behaviour::Forward);
        assert_eq!(clear.command, Arbiter::default().forward);
        let avoid = episode.decide(&near(0.5), |s| {
            asked += 1;
            assert_eq!(*s, near(0.5));
            WheelCommand::new(-5, 5)
        });
        assert_eq!(asked, 1);
        assert_eq!(avoid.behaviour, Behaviour::Avoidance);
        assert_eq!(avoid.command, WheelCommand::new(-5, 5));
        assert_eq!(episode.forward(&near(0.5)), None);
    }

    #[test]
    fn scoring_reinforces_and_counts_the_move() {
        let mut episode = Episode::default();
        let mv = episode.commanded(&near(0.5), WheelCommand::new(-5, 5));
        assert_eq!(mv.behaviour, Behaviour::Avoidance);
        // The reading sum drops by 0.6: avoiding.
        assert_eq!(episode.score(&mv, &near(0.2), -3.0), Reward::Positive);
        let forward = episode.forward(&[0.0; 8]).unwrap();
        assert_eq!(episode.score(&forward, &[0.0; 8], 16.0), Reward::Zero);
        let i = *episode.indicators();
        assert_eq!((i.steps, i.avoidance_moves, i.positive), (2, 1, 1));
        assert_eq!(i.distance_mm, 13.0);
        let reference = {
            let mut r = Indicators::new();
            r.record(Behaviour::Avoidance, &near(0.5), Reward::Positive, -3.0);
            r.record(Behaviour::Forward, &[0.0; 8], Reward::Zero, 16.0);
            r
        };
        assert_eq!(i, reference);
        episode.reset_indicators();
        assert_eq!(*episode.indicators(), Indicators::new());
    }

    #[test]
    fn a_forbidden_sequence_is_punished_but_counted_as_it_was() {
        use crate::ForbiddenSequences;
        let mut episode = Episode::new(
            Arbiter::default(),
            RewardConfig {
                forbidden: ForbiddenSequences::shuttle(),
                ..RewardConfig::default()
            },
        );
        let ahead = episode.commanded(&near(0.5), WheelCommand::new(5, 5));
        // Closer: 0 for the paper, and the robot's last move is forward.
        assert_eq!(episode.score(&ahead, &near(0.6), 4.0), Reward::Zero);
        let back = episode.commanded(&near(0.6), WheelCommand::new(-5, -5));
        // Backing away is avoiding (+1 for the paper), but it completes forward-backward.
        assert_eq!(episode.score(&back, &near(0.3), -4.0), Reward::Negative);
        let i = *episode.indicators();
        assert_eq!(
            (i.positive, i.negative),
            (1, 0),
            "the indicators count section 1.2"
        );
        // The forward behaviour's moves count as forward moves: backing away as soon as it
        // has driven the robot to an obstacle is the shuttle too.
        let clear = episode.forward(&[0.0; 8]).unwrap();
        assert_eq!(episode.score(&clear, &near(0.5), 16.0), Reward::Zero);
        let back = episode.commanded(&near(0.6), WheelCommand::new(-5, -5));
        assert_eq!(episode.score(&back, &near(0.3), -4.0), Reward::Negative);
        // Turning away after backing is allowed; backing then advancing is not.
        let turn = episode.commanded(&near(0.3), WheelCommand::new(-5, 5));
        assert_eq!(episode.score(&turn, &near(0.2), 0.0), Reward::Positive);
        let on = episode.commanded(&near(0.2), WheelCommand::new(5, 5));
        assert_eq!(episode.score(&on, &near(0.0), 4.0), Reward::Positive);
        let off = episode.commanded(&near(0.5), WheelCommand::new(-5, -5));
        assert_eq!(episode.score(&off, &near(0.2), -4.0), Reward::Negative);
    }

    #[test]
    fn the_forward_rule_does_not_reward_backing_away() {
        let mut episode = Episode::new(
            Arbiter::default(),
            RewardConfig {
                rule: crate::RewardRule::Forward,
                ..RewardConfig::default()
            },
        );
        let back = episode.commanded(&near(0.6), WheelCommand::new(-5, -5));
        assert_eq!(episode.score(&back, &near(0.3), -4.0), Reward::Zero);
        let turn = episode.commanded(&near(0.6), WheelCommand::new(5, -5));
        assert_eq!(episode.score(&turn, &near(0.3), 0.0), Reward::Positive);
        assert_eq!(episode.indicators().positive, 2);
    }

    /// Counts what it is taught.
    struct Counting(u32);

    impl Learner for Counting {
        fn act(&mut self, _: &Situation, _: bool) -> WheelCommand {
            WheelCommand::STOP
        }
        fn learn(&mut self, e: &Experience) -> u32 {
            assert_eq!(e.next, near(0.2));
            self.0 += 1;
            3
        }
        fn memory(&self) -> crate::Memory {
            crate::Memory::Connections(0)
        }
        fn iterations(&self) -> u32 {
            self.0
        }
    }

    #[test]
    fn only_avoidance_moves_are_learned_and_the_updates_are_counted() {
        let mut episode = Episode::default();
        let mut learner = Counting(0);
        let avoid = episode.commanded(&near(0.5), WheelCommand::new(-5, 5));
        let first = episode.learn(&avoid, &near(0.2), -3.0, &mut learner);
        assert!(first.learned);
        assert_eq!((first.updates, first.reward), (3, Reward::Positive));
        assert_eq!(
            first.experience(),
            avoid.experience(Reward::Positive, near(0.2))
        );
        assert_eq!(first.indicators, *episode.indicators());
        let forward = episode.forward(&[0.0; 8]).unwrap();
        let second = episode.learn(&forward, &near(0.2), 16.0, &mut learner);
        assert!(
            !second.learned,
            "the forward behaviour's moves are not learned"
        );
        assert_eq!((learner.0, second.updates), (1, 3));
        let frozen = episode.outcome(&avoid, &near(0.2), -3.0);
        assert!(!frozen.learned);
        assert_eq!((learner.0, frozen.updates, episode.updates()), (1, 3, 3));
        assert_eq!(frozen.indicators.steps, 3);
        episode.new_phase();
        assert_eq!(*episode.indicators(), Indicators::new());
        assert_eq!(episode.updates(), 3, "the updates go on counting");
    }

    #[test]
    fn a_move_becomes_a_learning_example() {
        let mv = Episode::default().commanded(&near(0.5), WheelCommand::new(-5, 5));
        let e = mv.experience(Reward::Negative, near(0.9));
        assert_eq!(
            (e.situation, e.action, e.reward, e.next),
            (near(0.5), mv.command, Reward::Negative, near(0.9))
        );
    }

    #[test]
    fn backing_out_of_a_collision_keeps_its_reward_under_forward_escape() {
        use crate::RewardRule;
        // Front sum 2 x 1.6 = 3.2 > 2.90: a collision; after backing, 2 x 0.5 and no collision.
        let pressed = near(1.6);
        let back = Move {
            behaviour: Behaviour::Avoidance,
            situation: pressed,
            command: WheelCommand::new(-10, -10),
        };
        let scored = |rule: RewardRule, from: Situation| {
            let mut episode = Episode::new(
                Arbiter::default(),
                RewardConfig {
                    rule,
                    ..RewardConfig::default()
                },
            );
            let done = Move {
                situation: from,
                ..back
            };
            episode.score(&done, &near(0.5), -8.0)
        };
        assert_eq!(scored(RewardRule::ForwardEscape, pressed), Reward::Positive);
        assert_eq!(scored(RewardRule::Forward, pressed), Reward::Zero);
        // Backing away from an obstacle it is not pressed against earns nothing under both.
        assert_eq!(scored(RewardRule::ForwardEscape, near(0.9)), Reward::Zero);
        assert_eq!(scored(RewardRule::Paper, pressed), Reward::Positive);
    }
}
