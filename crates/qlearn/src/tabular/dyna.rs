//! Dyna-Q (section 3.4, figure 22): Q-learning plus hypothetical experiences replayed from a
//! model of the world.

use serde::{Deserialize, Serialize};

use super::model::{Model, ModelError, UncheckedModel};
use super::table::{QTableConfig, Table, table_learner_methods, table_part};
use crate::actions::ACTIONS;
use crate::command::WheelCommand;
use crate::error::ConfigError;
use crate::exploration::Exploration;
use crate::learner::{Assessment, Experience, Learner, Memory};
use crate::rng::{SplitRng, streams};
use crate::situation::Situation;

/// The parameters of [`DynaQ`]. The defaults are the paper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynaQConfig {
    /// Learning rate β of equation 1, for real and hypothetical updates. Paper: 0.9.
    pub beta: f32,
    /// Discount γ of equation 1. Paper: 0.5.
    pub gamma: f32,
    /// Exploration of the real moves, as for [`super::QTable`] ("when the experience is
    /// performed in the real world, the exploration process is the same as described earlier
    /// in section 2.2"). Default: half-width 2.5 ranks fading to 0 at 1,000 real moves, the
    /// paper's budget here (figures 23, 24).
    pub exploration: Exploration,
    /// Hypothetical experiences after each real move. Paper: "there are ten hypothetical
    /// experiences for each real world action".
    pub planning_steps: u32,
    /// Which pairs the hypothetical experiences carry out (see [`DynaPlanning`]). Default:
    /// [`DynaPlanning::SeenPairs`].
    #[serde(default)]
    pub planning: DynaPlanning,
}

/// Which situation-action pairs Dyna-Q's hypothetical experiences carry out in its model of
/// the world, the one place of section 3.4 that admits several readings.
///
/// The text: "only situation-action pairs previously seen (in the real world) will lead to a
/// non-zero reinforcement reward", "for an experience in the modelled world the exploration
/// function is a random selection of actions", "ten hypothetical experiences for each real
/// world action (the maximum possible number is 25: the number of possible actions)". It does
/// not say what an unseen pair leads to; the two per-situation readings differ only there.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DynaPlanning {
    /// Seen pairs drawn uniformly with replacement from the model, replayed with their
    /// recorded reward and next situation (Sutton's Dyna-Q). Unseen pairs are never updated.
    #[default]
    SeenPairs,
    /// Distinct actions drawn uniformly without replacement (so at most 25) in the real move's
    /// situation `i`. A seen pair replays its recorded reward and next situation; an unseen
    /// one gives reward 0 and next situation `i` itself: a model that knows nothing of the
    /// action predicts no change.
    ActionsStay,
    /// As [`DynaPlanning::ActionsStay`], but an unseen pair's next situation is the real
    /// move's next situation `i'`, the only outcome the model has observed from `i` this move.
    ActionsLikeReal,
}

impl Default for DynaQConfig {
    fn default() -> Self {
        let q = QTableConfig::paper(1_000);
        Self {
            beta: q.beta,
            gamma: q.gamma,
            exploration: q.exploration,
            planning_steps: 10,
            planning: DynaPlanning::SeenPairs,
        }
    }
}

/// The most hypothetical experiences [`DynaQ`] makes after one real move: 1,000, a hundred
/// times the paper's ten. Each is one draw and one equation-1 update (a 25-value row maximum
/// and one entry written), so a learning step at the bound stays far under a millisecond
/// (`cargo bench --bench bounds`), within the control loop's budget of a
/// 200 ms period. [`DynaQConfig::validate`] refuses more, and a [`DynaQ`] built from a
/// configuration that was not validated plans at most this many.
pub const MAX_PLANNING_STEPS: u32 = 1_000;

impl DynaQConfig {
    /// Checks the table's part ([`QTableConfig::validate`]) and that `planning_steps` is at
    /// most [`MAX_PLANNING_STEPS`].
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.table().validate()?;
        if self.planning_steps > MAX_PLANNING_STEPS {
            return Err(ConfigError::TooLarge {
                field: "planning_steps",
                value: u64::from(self.planning_steps),
                max: u64::from(MAX_PLANNING_STEPS),
                why: "the hypothetical experiences after one real move",
            });
        }
        Ok(())
    }

    table_part!();
}

/// The capacity of [`DynaQ`]'s world model, in situation-action pairs (of 6,400).
///
/// The paper's budget, 1,000 real moves, sees at most 1,000 distinct pairs (276 to 409 in
/// `a4`, seeds 1 to 5), so within it the model is exact. Longer runs see more: 20,000 real
/// moves with exploration fading over all of them see 1,354 to 1,738 pairs (mean 1,566, `a4`,
/// seeds 1 to 30; 1,340 to 1,712 in `cluttered`, seeds 1 to 5), still within 2,048; 100,000
/// moves see 2,416 to 2,702 (seeds 1 to 3), and there the pairs past the capacity go
/// unmodelled ([`Model::unmodelled`] counts their moves: 6,052 of the 300,000). 2,048 pairs take 6,144 bytes and keep
/// Dyna-Q within its 32 KB budget (docs/EMBEDDED.md). (Measured by
/// `cargo test --test dyna_model -- --ignored --nocapture distinct_pairs`.)
pub const MODEL_PAIRS: usize = 2_048;

/// Dyna-Q: after each real move, its equation-1 update, then `planning_steps` hypothetical
/// ones.
///
/// Each real move is recorded in a [`Model`] (its latest reward and next situation). By
/// default ([`DynaPlanning::SeenPairs`]) each hypothetical experience is a modelled
/// situation-action pair drawn uniformly, with replacement, from stream [`streams::PLANNING`]
/// of the seed ("the ten hypothetical actions are randomly selected using a uniform
/// probability"), and replayed with its recorded reward and next situation ("only
/// situation-action pairs previously seen (in the real world) will lead to a non-zero
/// reinforcement reward. The returned reward r is the same as in the real world"). Unseen pairs
/// are never replayed: their reward would be 0 and their next situation is unknown.
///
/// The paper's own figures suggest its implementation also updated unseen pairs: 19.4%
/// non-null entries after 1,000 real moves is 1,242 entries, more than the at most 1,000 pairs
/// 1,000 moves can visit, and "the maximum possible number is 25: the number of possible
/// actions" hints that the hypothetical experiences were actions tried in a situation rather
/// than seen pairs. With only seen pairs replayed, the non-null share cannot exceed the share
/// of seen pairs. [`DynaPlanning::ActionsStay`] and [`DynaPlanning::ActionsLikeReal`] are
/// that reading, with the two successors an unseen pair can be given; the action draws come
/// from the same stream.
///
/// [`Learner::iterations`] counts real moves; [`Learner::learn`] returns every update, real
/// and hypothetical: 1 + 10 per move by default (figure 25: 11,000 updates for 1,000 moves).
///
/// The model holds at most [`MODEL_PAIRS`] (2,048) pairs. Within that every result is the one
/// of a model of all 6,400 pairs (the `k`-th pair in pair order is drawn either way); past it a
/// new pair's real move still updates the table but the pair is never replayed, and
/// [`Model::unmodelled`] (through [`DynaQ::model`]) counts such moves.
///
/// Size: 31,816 bytes, within the 32 KB budget of a learner on the robot: the f32 table's 25,640 bytes, the
/// model's 6,152 (3 bytes per pair) and the planning stream.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "UncheckedDynaQ")]
pub struct DynaQ {
    table: Table,
    model: Model<MODEL_PAIRS>,
    planning: SplitRng,
    planning_steps: u32,
    mode: DynaPlanning,
}

/// A [`DynaQ`] as read from its serialised form, its world model not yet checked.
/// [`DynaQ`]'s own `Deserialize` goes through it; deserialise it directly and call
/// [`UncheckedDynaQ::check`] to learn why a saved learner is rejected, which formats that
/// drop serde's error messages (postcard) cannot tell.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename = "DynaQ")]
pub struct UncheckedDynaQ {
    table: Table,
    model: UncheckedModel<MODEL_PAIRS>,
    planning: SplitRng,
    planning_steps: u32,
    mode: DynaPlanning,
}

impl UncheckedDynaQ {
    /// The learner, if its world model is valid (see [`UncheckedModel::check`]).
    pub fn check(self) -> Result<DynaQ, ModelError> {
        Ok(DynaQ {
            table: self.table,
            model: self.model.check()?,
            planning: self.planning,
            planning_steps: self.planning_steps,
            mode: self.mode,
        })
    }
}

impl TryFrom<UncheckedDynaQ> for DynaQ {
    type Error = ModelError;

    fn try_from(unchecked: UncheckedDynaQ) -> Result<Self, ModelError> {
        unchecked.check()
    }
}

impl DynaQ {
    /// A fresh learner; `seed` drives its tie-breaking and exploration (stream
    /// [`streams::EXPLORATION`]) and its choice of hypothetical experiences (stream
    /// [`streams::PLANNING`]).
    pub fn new(config: DynaQConfig, seed: u64) -> Self {
        Self {
            table: Table::new(config.table(), seed),
            model: Model::new(),
            planning: SplitRng::stream(seed, streams::PLANNING),
            planning_steps: config.planning_steps,
            mode: config.planning,
        }
    }

    /// The configuration it was built with.
    pub fn config(&self) -> DynaQConfig {
        let q = self.table.config();
        DynaQConfig {
            beta: q.beta,
            gamma: q.gamma,
            exploration: q.exploration,
            planning_steps: self.planning_steps,
            planning: self.mode,
        }
    }

    /// Updates the entries the move from situation `code` by `action` to `next` reaches (of
    /// `experience`); the number of updates.
    fn update_move(&mut self, code: u8, action: usize, next: u8, experience: &Experience) -> u32 {
        // Sutton's order: learn from the real move, update the model, then plan.
        self.table
            .update(code, action, experience.reward.value(), next);
        // A full model refuses a new pair and counts the move (`Model::unmodelled`): the real
        // update above stands, the pair is never replayed.
        let _ = self.model.record(code, action, experience.reward, next);
        1u32.saturating_add(match self.mode {
            DynaPlanning::SeenPairs => self.replay_seen_pairs(),
            DynaPlanning::ActionsStay => self.try_actions(code, code),
            DynaPlanning::ActionsLikeReal => self.try_actions(code, next),
        })
    }

    /// The look-up table, for inspection.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// The world model, for inspection (its pairs, and [`Model::unmodelled`]).
    pub fn model(&self) -> &Model<MODEL_PAIRS> {
        &self.model
    }
}

impl Learner for DynaQ {
    table_learner_methods!();
}

impl DynaQ {
    /// The hypothetical experiences after a real move: `planning_steps`, at most
    /// [`MAX_PLANNING_STEPS`] (a configuration above it is refused by
    /// [`DynaQConfig::validate`]; one built without validation is held to the bound).
    fn planned(&self) -> u32 {
        self.planning_steps.min(MAX_PLANNING_STEPS)
    }

    /// [`DynaPlanning::SeenPairs`]: `planning_steps` seen pairs, drawn with replacement.
    fn replay_seen_pairs(&mut self) -> u32 {
        let mut updates = 0u32;
        for _ in 0..self.planned() {
            if let Some(t) = self.model.sample(&mut self.planning) {
                self.table
                    .update(t.situation, t.action, t.reward.value(), t.next);
                updates = updates.saturating_add(1);
            }
        }
        updates
    }

    /// The per-situation readings: `planning_steps` distinct actions (at most 25) in situation
    /// `code`, drawn by a partial Fisher-Yates shuffle; an unseen pair gets reward 0 and next
    /// situation `unseen_next`. (A pair the full model could not record counts as unseen.)
    fn try_actions(&mut self, code: u8, unseen_next: u8) -> u32 {
        let mut order: [u8; ACTIONS] = core::array::from_fn(|a| a as u8);
        let tries = (self.planned() as usize).min(ACTIONS);
        for k in 0..tries {
            let pick = k + self.planning.below((ACTIONS - k) as u32) as usize;
            order.swap(k, pick);
            let action = usize::from(order[k]);
            let (reward, next) = match self.model.get(code, action) {
                Some(t) => (t.reward.value(), t.next),
                None => (0.0, unseen_next),
            };
            self.table.update(code, action, reward, next);
        }
        tries as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::{self, ACTIONS};
    use crate::reward::Reward;

    fn situation(code: u8) -> Situation {
        core::array::from_fn(|k| if code & (1 << k) != 0 { 0.8 } else { 0.0 })
    }

    #[test]
    fn size_is_pinned() {
        // Table 25,640 + model 6,152 + planning PCG 16 + planning steps 4 = 31,812, padded to
        // the 8-byte alignment: 31,816, within the 32,768-byte budget.
        assert_eq!(size_of::<DynaQ>(), 31_816);
        const { assert!(size_of::<DynaQ>() <= 32_768) };
    }

    #[test]
    fn assess_reads_the_real_table() {
        let mut l = DynaQ::new(DynaQConfig::default(), 3);
        let turn = actions::command(7);
        l.learn(&Experience {
            situation: situation(3),
            action: turn,
            reward: Reward::Negative,
            next: situation(1),
        });
        let a = l.assess(&situation(3), turn).expect("tables hold Q values");
        assert_eq!(a.unit, 3 * ACTIONS as u32 + 7);
        assert_eq!(a.q_value, l.table().q(3, 7));
        assert!(a.q_value < 0.0);
    }

    #[test]
    fn eleven_updates_per_real_move() {
        let mut l = DynaQ::new(DynaQConfig::default(), 3);
        for k in 0..50u32 {
            let n = l.learn(&Experience {
                situation: situation((k % 7 + 1) as u8),
                action: actions::command((k * 7) as usize % ACTIONS),
                reward: Reward::Positive,
                next: situation((k % 5) as u8),
            });
            assert_eq!(n, 11);
        }
        assert_eq!(l.iterations(), 50);
        assert!(l.model().seen() <= 50);
        let off = DynaQConfig {
            planning_steps: 0,
            ..DynaQConfig::default()
        };
        let mut q = DynaQ::new(off, 3);
        assert_eq!(
            q.learn(&Experience {
                situation: situation(1),
                action: WheelCommand::STOP,
                reward: Reward::Zero,
                next: situation(1),
            }),
            1
        );
        assert_eq!(q.config(), off);
    }

    #[test]
    fn hypothetical_updates_only_touch_seen_pairs() {
        let mut l = DynaQ::new(DynaQConfig::default(), 9);
        let seen = [(3u8, 4usize, 0u8), (3, 20, 3), (9, 0, 12), (12, 12, 9)];
        for round in 0..40 {
            for &(s, a, n) in &seen {
                let reward = if round % 2 == 0 {
                    Reward::Positive
                } else {
                    Reward::Negative
                };
                l.learn(&Experience {
                    situation: situation(s),
                    action: actions::command(a),
                    reward,
                    next: situation(n),
                });
            }
        }
        assert_eq!(l.model().seen(), 4);
        for (code, row) in l.table().q_values().iter().enumerate() {
            for (a, &q) in row.iter().enumerate() {
                let is_seen = seen
                    .iter()
                    .any(|&(s, sa, _)| (usize::from(s), sa) == (code, a));
                assert!(is_seen || q == 0.0, "Q({code}, {a}) = {q}");
            }
        }
        assert!(l.table().non_null() <= 4);
    }

    #[test]
    fn planning_propagates_a_delayed_reward() {
        // 1 -> 2 rewarded 0, then 2 -> 0 rewarded +1. Without planning Q(1, a) only learns of
        // the +1 when 1 -> 2 happens again; with planning, replaying it suffices.
        let e1 = Experience {
            situation: situation(1),
            action: WheelCommand::new(10, 10),
            reward: Reward::Zero,
            next: situation(2),
        };
        let e2 = Experience {
            situation: situation(2),
            action: WheelCommand::new(10, 10),
            reward: Reward::Positive,
            next: situation(0),
        };
        let mut l = DynaQ::new(DynaQConfig::default(), 1);
        l.learn(&e1);
        l.learn(&e2);
        let a = actions::index(WheelCommand::new(10, 10)).expect("a grid action");
        assert!(l.table().q(1, a) > 0.0);
        let mut plain = DynaQ::new(
            DynaQConfig {
                planning_steps: 0,
                ..DynaQConfig::default()
            },
            1,
        );
        plain.learn(&e1);
        plain.learn(&e2);
        assert_eq!(plain.table().q(1, a), 0.0);
    }

    #[test]
    fn same_seed_same_run() {
        let run = |seed| {
            let mut l = DynaQ::new(DynaQConfig::default(), seed);
            let mut actions_taken = [WheelCommand::STOP; 100];
            for (k, out) in actions_taken.iter_mut().enumerate() {
                let s = situation((k % 11 + 1) as u8);
                *out = l.act(&s, true);
                l.learn(&Experience {
                    situation: s,
                    action: *out,
                    reward: if out.left > 0 {
                        Reward::Positive
                    } else {
                        Reward::Zero
                    },
                    next: situation((k % 13) as u8),
                });
            }
            (actions_taken, l)
        };
        let (a, la) = run(5);
        let (b, lb) = run(5);
        assert_eq!(a, b);
        assert_eq!(la, lb);
        assert_ne!(a, run(6).0);
    }

    #[test]
    fn a_full_model_still_learns_from_every_real_move() {
        let mut l = DynaQ::new(DynaQConfig::default(), 4);
        let mut moves = 0u32;
        // Every pair of 128 situations: 3,200 distinct pairs, 1,152 more than the model holds.
        for code in 0..128u8 {
            for a in 0..ACTIONS {
                let n = l.learn(&Experience {
                    situation: situation(code),
                    action: actions::command(a),
                    reward: Reward::Positive,
                    next: situation(code),
                });
                assert_eq!(n, 11);
                moves += 1;
            }
        }
        let model = l.model();
        assert_eq!(model.seen() as usize, MODEL_PAIRS);
        assert!(model.is_full());
        assert_eq!(model.unmodelled(), moves - MODEL_PAIRS as u32);
        // The unmodelled pairs were still learned from, by their real update.
        assert!(model.get(127, 24).is_none());
        assert!(l.table().q(127, 24) > 0.0);
        assert_eq!(l.iterations(), moves);
    }

    fn per_situation(planning: DynaPlanning, planning_steps: u32) -> DynaQ {
        DynaQ::new(
            DynaQConfig {
                planning,
                planning_steps,
                ..DynaQConfig::default()
            },
            8,
        )
    }

    fn rewarded_move(l: &mut DynaQ) -> u32 {
        l.learn(&Experience {
            situation: situation(3),
            action: actions::command(24),
            reward: Reward::Positive,
            next: situation(0),
        })
    }

    #[test]
    fn actions_stay_fills_the_situation_row() {
        // One rewarded move in situation 3: Q(3, 24) > 0, so each unseen action tried in 3 gets
        // the target γ·max Q(3, ·) > 0 (its next situation is 3 itself).
        let mut l = per_situation(DynaPlanning::ActionsStay, 10);
        assert_eq!(rewarded_move(&mut l), 11);
        let row = l.table().q_values()[3];
        let tried = row.iter().filter(|&&q| q != 0.0).count();
        assert!((10..=11).contains(&tried), "{tried} non-null in row 3");
        assert!(row.iter().all(|&q| q >= 0.0));
        assert_eq!(l.table().non_null() as usize, tried);
        assert_eq!(l.config().planning, DynaPlanning::ActionsStay);
    }

    #[test]
    fn actions_like_real_bootstraps_from_the_real_next_situation() {
        // The real move led to situation 0, whose row is all zero: the unseen actions tried in
        // 3 get the target 0 and stay null; only the real pair is non-null.
        let mut l = per_situation(DynaPlanning::ActionsLikeReal, 10);
        assert_eq!(rewarded_move(&mut l), 11);
        assert_eq!(l.table().non_null(), 1);
        assert!(l.table().q(3, 24) > 0.9);
    }

    #[test]
    fn at_most_every_action_once_per_real_move() {
        let mut l = per_situation(DynaPlanning::ActionsStay, 40);
        assert_eq!(rewarded_move(&mut l), 1 + ACTIONS as u32);
        // Each of the 25 actions was tried exactly once: all of row 3 is non-null.
        assert!(l.table().q_values()[3].iter().all(|&q| q > 0.0));
        assert_eq!(l.table().non_null(), ACTIONS as u32);
    }

    #[test]
    fn learns_a_toy_task() {
        crate::tabular::table::learns_to_turn_away(DynaQ::new(DynaQConfig::default(), 21), 1000);
        for planning in [DynaPlanning::ActionsStay, DynaPlanning::ActionsLikeReal] {
            crate::tabular::table::learns_to_turn_away(per_situation(planning, 10), 1000);
        }
    }
}
