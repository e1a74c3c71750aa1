//! Q-learning with weighted Hamming distance (section 3.2, figures 15-18).

use serde::{Deserialize, Serialize};

use super::neighbourhood::Neighbourhood;
use super::table::{QTableConfig, Table, table_learner_methods, table_part};
use crate::command::WheelCommand;
use crate::error::ConfigError;
use crate::exploration::Exploration;
use crate::learner::{Assessment, Experience, Learner, Memory};
use crate::situation::{SENSORS, Situation};

/// The parameters of [`Hamming`]. The defaults are the paper's H1 experiment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HammingConfig {
    /// Learning rate β of equation 1. Paper: 0.9.
    pub beta: f32,
    /// Discount γ of equation 1. Paper: 0.5.
    pub gamma: f32,
    /// Exploration on the speed ranks, as for [`super::QTable`]. Default: half-width 2.5
    /// ranks fading to 0 at 2,000 iterations, the paper's budget here (figures 16-18).
    pub exploration: Exploration,
    /// Situations at weighted Hamming distance up to `radius` from the current one are
    /// updated. Paper: 1 (figures 16, 17); figure 18 also reports 2.
    pub radius: u8,
    /// Weight of each sensor's bit in the distance (index `k` is sensor `k`, paper #k+1).
    /// Paper: "bits can be of different weights", values not given; default all 1 (plain
    /// Hamming distance).
    pub weights: [u8; SENSORS],
}

impl Default for HammingConfig {
    fn default() -> Self {
        let q = QTableConfig::paper(2_000);
        Self {
            beta: q.beta,
            gamma: q.gamma,
            exploration: q.exploration,
            radius: 1,
            weights: [1; SENSORS],
        }
    }
}

impl HammingConfig {
    /// Checks the table's part ([`QTableConfig::validate`]). Every radius and weight is
    /// within bounds: the neighbourhood never holds more than the 256 situation codes
    /// ([`super::SITUATIONS`]), so a move makes at most 256 updates of one entry each.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.table().validate()
    }

    table_part!();
}

/// Q-learning generalising over similar situations: a move updates the performed action in
/// every situation within weighted Hamming distance `radius` of the world situation.
///
/// The paper: "only one action is carried out, but many similar situations are updated using
/// the same reinforcement value". We read this as: each neighbour `j` receives its own
/// equation-1 update `Q(j,a) += β·(r + γ·max_a' Q(i',a') - Q(j,a))` with the move's reward `r`
/// and the move's next situation `i'` (the only one observed). The target
/// `r + γ·max Q(i',·)` is computed once, before any neighbour is updated, so the result does
/// not depend on the order of the neighbours even when `i'` is one of them. Radius 1 updates
/// the situation and its 8 one-bit neighbours, radius 2 also the 28 two-bit ones; each counts
/// as one learning update (figure 25 counts 12,000 for 2,000 moves at H1, fewer than 9 per
/// move, which we cannot reproduce exactly: we count what we update).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hamming {
    table: Table,
    neighbourhood: Neighbourhood,
}

impl Hamming {
    /// A fresh learner; `seed` drives its tie-breaking and exploration.
    pub fn new(config: HammingConfig, seed: u64) -> Self {
        Self {
            table: Table::new(config.table(), seed),
            neighbourhood: Neighbourhood::new(config.radius, config.weights),
        }
    }

    /// The configuration it was built with.
    pub fn config(&self) -> HammingConfig {
        let q = self.table.config();
        HammingConfig {
            beta: q.beta,
            gamma: q.gamma,
            exploration: q.exploration,
            radius: self.neighbourhood.radius(),
            weights: self.neighbourhood.weights(),
        }
    }

    /// Updates the entries the move from situation `code` by `action` to `next` reaches (of
    /// `experience`); the number of updates.
    fn update_move(&mut self, code: u8, action: usize, next: u8, experience: &Experience) -> u32 {
        let target = self.table.target(experience.reward.value(), next);
        let mut updates = 0;
        for member in self.neighbourhood.around(code) {
            self.table.move_towards(member, action, target);
            updates += 1;
        }
        updates
    }

    /// The look-up table, for inspection.
    pub fn table(&self) -> &Table {
        &self.table
    }

    /// The situations a move from a situation updates.
    pub fn neighbourhood(&self) -> &Neighbourhood {
        &self.neighbourhood
    }
}

impl Learner for Hamming {
    table_learner_methods!();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions;
    use crate::reward::Reward;

    /// Sensors 3 and 4 (indices 2, 3) detect: code 0b0000_1100.
    const FRONT: Situation = [0.0, 0.0, 0.7, 0.8, 0.0, 0.0, 0.0, 0.0];

    fn learn(l: &mut Hamming, reward: Reward, action: usize) -> u32 {
        l.learn(&Experience {
            situation: FRONT,
            action: actions::command(action),
            reward,
            next: [0.0; 8],
        })
    }

    #[test]
    fn size_is_pinned() {
        // Table 25,640 + neighbourhood (256 masks, radius 1, 8 weights, length 2 = 267):
        // 25,907, padded to the 8-byte alignment: 25,912.
        assert_eq!(size_of::<Hamming>(), 25_912);
    }

    #[test]
    fn radius_1_updates_the_situation_and_its_8_neighbours() {
        let mut l = Hamming::new(HammingConfig::default(), 1);
        assert_eq!(learn(&mut l, Reward::Positive, 24), 9);
        assert_eq!(l.iterations(), 1);
        assert_eq!(l.table().non_null(), 9);
        let q = l.table().q_values();
        for (code, row) in q.iter().enumerate() {
            let near = (code as u8 ^ 0b0000_1100).count_ones() <= 1;
            for (a, &v) in row.iter().enumerate() {
                // Same reward, same (all-zero) next situation: the same value everywhere.
                let expected = if near && a == 24 { 0.9 } else { 0.0 };
                assert_eq!(v, expected, "Q({code:08b}, {a})");
            }
        }
    }

    #[test]
    fn radius_2_updates_37() {
        let c = HammingConfig {
            radius: 2,
            ..HammingConfig::default()
        };
        let mut l = Hamming::new(c, 1);
        assert_eq!(learn(&mut l, Reward::Negative, 0), 1 + 8 + 28);
        assert_eq!(l.memory().figure(), 100.0 * 37.0 / 6_400.0);
        assert_eq!(l.config(), c);
    }

    #[test]
    fn weighted_neighbourhood() {
        // Back bits weigh 2: at radius 1 only the 6 front bits may flip.
        let c = HammingConfig {
            weights: [1, 1, 1, 1, 1, 1, 2, 2],
            ..HammingConfig::default()
        };
        let mut l = Hamming::new(c, 1);
        assert_eq!(learn(&mut l, Reward::Positive, 3), 7);
        assert_eq!(l.table().q(0b0100_1100, 3), 0.0);
        assert_eq!(l.table().q(0b0000_1101, 3), 0.9);
    }

    #[test]
    fn the_shared_target_ignores_update_order() {
        // The next situation is a neighbour whose best action is the one performed: a
        // sequential reading would see it change mid-sweep.
        let mut l = Hamming::new(HammingConfig::default(), 1);
        let next = [0.0, 0.0, 0.0, 0.8, 0.0, 0.0, 0.0, 0.0]; // 0b1000, a neighbour
        let e = Experience {
            situation: next,
            action: actions::command(5),
            reward: Reward::Positive,
            next,
        };
        l.learn(&e); // Q(·, 5) = 0.9 around 0b1000, itself included.
        let e = Experience {
            situation: FRONT,
            ..e
        };
        l.learn(&e);
        // Target 1 + 0.5·0.9 = 1.45 for every member. 0b1000 and 0b1100 were at 0.9; the
        // members visited after 0b1000 (mask 0b0100) would see a larger max under a
        // sequential reading, e.g. 0b1_1100 (mask 0b1_0000).
        let t = l.table();
        let moved = 0.9 + 0.9 * (1.45 - 0.9);
        assert!((t.q(0b1000, 5) - moved).abs() < 1e-6);
        assert!((t.q(0b1100, 5) - moved).abs() < 1e-6);
        assert!((t.q(0b1101, 5) - 0.9 * 1.45).abs() < 1e-6);
        assert!((t.q(0b1_1100, 5) - 0.9 * 1.45).abs() < 1e-6);
    }

    #[test]
    fn learns_a_toy_task() {
        crate::tabular::table::learns_to_turn_away(
            Hamming::new(HammingConfig::default(), 21),
            2000,
        );
    }
}
