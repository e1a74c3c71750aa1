//! Look-up-table Q-learning (section 2.2, figure 8).

use serde::{Deserialize, Serialize};

use super::table::{QTableConfig, Table, table_learner_methods};
use crate::command::WheelCommand;
use crate::learner::{Assessment, Experience, Learner, Memory};
use crate::situation::Situation;

/// Plain look-up-table Q-learning: one equation-1 update of the performed situation-action
/// pair per move.
///
/// Situations are coded 1 bit per sensor ([`super::situation_code`]), actions are the 25 of
/// [`crate::actions`], and the table starts at 0. The paper's budget is 4,000 learning
/// iterations (figures 10-13), the default exploration horizon. Each move is one learning
/// update.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QTable {
    table: Table,
}

impl QTable {
    /// A fresh learner; `seed` drives its tie-breaking and exploration.
    pub fn new(config: QTableConfig, seed: u64) -> Self {
        Self {
            table: Table::new(config, seed),
        }
    }

    /// The configuration it was built with.
    pub fn config(&self) -> QTableConfig {
        self.table.config()
    }

    /// Updates the entries the move from situation `code` by `action` to `next` reaches (of
    /// `experience`); the number of updates.
    fn update_move(&mut self, code: u8, action: usize, next: u8, experience: &Experience) -> u32 {
        self.table
            .update(code, action, experience.reward.value(), next);
        1
    }

    /// The look-up table, for inspection.
    pub fn table(&self) -> &Table {
        &self.table
    }
}

impl Learner for QTable {
    table_learner_methods!();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions;
    use crate::reward::Reward;

    /// An obstacle on the left (sensor 1): code 0b1.
    const LEFT: Situation = [0.6, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    /// Nothing detected: code 0.
    const CLEAR: Situation = [0.0; 8];

    #[test]
    fn size_is_pinned() {
        // 256 × 25 f32 = 25,600, non-null count 4, config 16 (β, γ, width, horizon),
        // PCG state 16, iterations 4: 25,640 (a multiple of the 8-byte alignment).
        assert_eq!(size_of::<QTable>(), 25_640);
    }

    #[test]
    fn one_move_one_update() {
        let mut l = QTable::new(QTableConfig::default(), 1);
        let right = actions::command(24);
        let n = l.learn(&Experience {
            situation: LEFT,
            action: right,
            reward: Reward::Positive,
            next: CLEAR,
        });
        assert_eq!(n, 1);
        assert_eq!(l.iterations(), 1);
        assert_eq!(l.config(), QTableConfig::default());
        assert_eq!(l.table().q(1, 24), 0.9);
        assert_eq!(
            l.memory(),
            Memory::Table {
                non_null: 1,
                entries: 6_400
            }
        );
        // Greedy in that situation now.
        assert_eq!(l.act(&LEFT, false), right);
    }

    #[test]
    fn same_seed_same_actions() {
        let run = |seed: u64| {
            let mut l = QTable::new(QTableConfig::default(), seed);
            let mut out = [WheelCommand::STOP; 200];
            let mut s = LEFT;
            for (k, o) in out.iter_mut().enumerate() {
                *o = l.act(&s, true);
                let next = if k % 3 == 0 { CLEAR } else { LEFT };
                let reward = if o.left > o.right {
                    Reward::Positive
                } else {
                    Reward::Negative
                };
                l.learn(&Experience {
                    situation: s,
                    action: *o,
                    reward,
                    next,
                });
                s = if k % 2 == 0 {
                    LEFT
                } else {
                    [0.0, 0.0, 0.0, 0.0, 0.9, 0.3, 0.0, 0.0]
                };
            }
            (out, l)
        };
        let (a, la) = run(11);
        let (b, lb) = run(11);
        let (c, _) = run(12);
        assert_eq!(a, b);
        assert_eq!(la, lb);
        assert_ne!(a, c);
    }

    #[test]
    fn assess_reads_the_entry_a_move_updates() {
        let mut q = QTable::new(QTableConfig::default(), 2);
        let turn = actions::command(3);
        let fresh = q.assess(&LEFT, turn).expect("tables hold Q values");
        assert_eq!((fresh.q_value, fresh.unit), (0.0, 25 + 3));
        q.learn(&Experience {
            situation: LEFT,
            action: turn,
            reward: Reward::Positive,
            next: CLEAR,
        });
        let learned = q.assess(&LEFT, turn).expect("tables hold Q values");
        assert_eq!(learned.unit, fresh.unit);
        assert_eq!(learned.q_value, q.table().q(1, 3));
        assert!((learned.q_value - 0.9).abs() < 1e-6, "β · (+1) from 0");
    }

    #[test]
    fn learns_a_toy_task() {
        crate::tabular::table::learns_to_turn_away(QTable::new(QTableConfig::default(), 21), 4000);
    }
}
