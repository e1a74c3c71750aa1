//! The look-up table shared by the four tabular learners: memory, equation 1 and the
//! evaluation-plus-exploration function of figures 7 and 8.

use serde::{Deserialize, Serialize};
use serde_big_array::BigArray;

use super::coding::{ENTRIES, SITUATIONS, situation_code};
use crate::actions::{self, ACTIONS};
use crate::command::WheelCommand;
use crate::error::ConfigError;
use crate::exploration::Exploration;
use crate::learner::{Experience, Memory};
use crate::rng::{SplitRng, streams};
use crate::situation::Situation;

/// The learning parameters of a look-up table. The defaults are the paper's, with the
/// exploration budget of plain Q-learning.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QTableConfig {
    /// Learning rate β of equation 1, in (0, 1]. Paper: "in all our experiments, β = 0.9".
    pub beta: f32,
    /// Discount γ of equation 1, in [0, 1). Paper: γ = 0.5.
    pub gamma: f32,
    /// Uniform noise added to each wheel's speed rank (0..=4) of the greedy action, then
    /// rounded and clamped to the ranks. Default: half-width 2.5 ranks fading linearly to 0 at
    /// iteration 4,000, plain Q-learning's budget (figures 10-13). See [`Table::explore`].
    pub exploration: Exploration,
}

/// The exploration half-width, in speed ranks, every tabular learner starts from: from the
/// middle rank each of the five ranks is then drawn with probability 1/5 (the noise spans
/// [-2.5, 2.5), one rank per unit after rounding).
pub const EXPLORATION_WIDTH: f32 = 2.5;

impl QTableConfig {
    /// The paper's β and γ with exploration fading to zero at `horizon` learning iterations
    /// (the learner's real-move budget).
    pub const fn paper(horizon: u32) -> Self {
        Self {
            beta: 0.9,
            gamma: 0.5,
            exploration: Exploration::new(EXPLORATION_WIDTH, horizon),
        }
    }
}

impl QTableConfig {
    /// Checks that β, γ and the exploration width are finite numbers. The work of a table's
    /// step does not depend on them: a selection scans one row of 25 values, an update reads
    /// one row's maximum and writes one entry.
    pub fn validate(&self) -> Result<(), ConfigError> {
        ConfigError::finite("beta", self.beta)?;
        ConfigError::finite("gamma", self.gamma)?;
        self.exploration.validate()
    }
}

impl Default for QTableConfig {
    fn default() -> Self {
        Self::paper(4_000)
    }
}

/// The Q value a reflex's action gets when a table associates it with an unknown situation:
/// +1, the reinforcement of an avoiding move, the reflex being presumed to avoid. The move's
/// own update then moves it by β toward its target, so a reflex that collided ends negative
/// (and the row's other actions, at 0, take over) while one that avoided stays greedy.
pub const REFLEX_Q: f32 = 1.0;

/// The [`crate::Learner`] methods every table learner answers from its `table` field alone
/// (acting, the memory indicator, the move count, assessments), and its `learn`: the move's
/// situation, action and next situation coded, the entries it reaches updated by the
/// learner's own `update_move(code, action, next, experience) -> updates`, where they differ,
/// and the move counted.
macro_rules! table_learner_methods {
    () => {
        fn learn(&mut self, experience: &Experience) -> u32 {
            let (code, action, next) = self.table.encode(experience);
            let updates = self.update_move(code, action, next, experience);
            self.table.count_move();
            updates
        }

        fn act(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
            self.table.select(situation, explore)
        }

        fn memory(&self) -> Memory {
            self.table.memory()
        }

        fn iterations(&self) -> u32 {
            self.table.iterations()
        }

        fn assess(&self, situation: &Situation, command: WheelCommand) -> Option<Assessment> {
            Some(self.table.assess(situation, command))
        }

        fn knows(&self, situation: &Situation) -> bool {
            self.table.knows(situation)
        }

        fn associate(&mut self, situation: &Situation, command: WheelCommand) {
            self.table.associate(situation, command)
        }
    };
}
pub(super) use table_learner_methods;

/// The `table` method of a table learner's configuration that keeps the table's `beta`,
/// `gamma` and `exploration` among its own fields.
macro_rules! table_part {
    () => {
        /// The look-up table's part of the configuration.
        pub fn table(&self) -> QTableConfig {
            QTableConfig {
                beta: self.beta,
                gamma: self.gamma,
                exploration: self.exploration,
            }
        }
    };
}
pub(super) use table_part;

/// A 256 × 25 table of Q values with its update rule and action selection.
///
/// This is the whole of look-up-table Q-learning but the choice of which entries a move
/// updates, which is what [`super::QTable`], [`super::Hamming`], [`super::Clustering`] and
/// [`super::DynaQ`] differ in. It keeps a running count of non-null entries so that the memory
/// indicator of figures 13, 18 and 25 costs nothing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// `q[i][a]`: the Q value of action `a` ([`actions::command`]) in situation code `i`.
    #[serde(with = "BigArray")]
    q: [[f32; ACTIONS]; SITUATIONS],
    /// Entries of `q` that are not 0 (-0.0 counts as 0).
    non_null: u32,
    config: QTableConfig,
    /// Tie-breaking and exploration draws.
    rng: SplitRng,
    /// Real moves learned from: the exploration schedule's clock.
    iterations: u32,
}

impl Table {
    /// A table of zeros (figure 8, step 1) drawing its exploration from stream
    /// [`streams::EXPLORATION`] of `seed`.
    pub fn new(config: QTableConfig, seed: u64) -> Self {
        Self {
            q: [[0.0; ACTIONS]; SITUATIONS],
            non_null: 0,
            config,
            rng: SplitRng::stream(seed, streams::EXPLORATION),
            iterations: 0,
        }
    }

    /// The learning parameters.
    pub fn config(&self) -> QTableConfig {
        self.config
    }

    /// Every Q value: `q_values()[i][a]` for situation code `i` and action index `a`.
    pub fn q_values(&self) -> &[[f32; ACTIONS]; SITUATIONS] {
        &self.q
    }

    /// The Q value of action `action` (wrapping past 24) in situation code `code`.
    pub fn q(&self, code: u8, action: usize) -> f32 {
        self.q[usize::from(code)][action % ACTIONS]
    }

    /// The entry of `command` (the nearest grid action) in `situation`: its Q value and its
    /// index `25 · code + action`.
    pub fn assess(&self, situation: &Situation, command: WheelCommand) -> crate::Assessment {
        let code = situation_code(situation);
        let action = actions::nearest_index(command);
        crate::Assessment {
            q_value: self.q(code, action),
            unit: u32::from(code) * ACTIONS as u32 + action as u32,
        }
    }

    /// The code of `situation` (see [`situation_code`]).
    pub fn situation_code(&self, situation: &Situation) -> u8 {
        situation_code(situation)
    }

    /// Whether the row of `situation` holds anything: a table entry never visited is 0, and a
    /// row of zeros is a situation the table knows nothing about (neither a real move nor a
    /// generalised or hypothetical update reached it, or they all cancelled out).
    pub fn knows(&self, situation: &Situation) -> bool {
        self.q[usize::from(situation_code(situation))]
            .iter()
            .any(|&q| q != 0.0)
    }

    /// Figure 48's one-step association: `Q(situation, command)` (the nearest grid action) is
    /// set to [`REFLEX_Q`], which makes it the row's greedy action if the row was unknown.
    pub fn associate(&mut self, situation: &Situation, command: WheelCommand) {
        let code = situation_code(situation);
        self.set(code, actions::nearest_index(command), REFLEX_Q);
    }

    /// Entries whose Q value is not 0.
    pub fn non_null(&self) -> u32 {
        self.non_null
    }

    /// The memory indicator: non-null entries out of 6,400.
    pub fn memory(&self) -> Memory {
        Memory::Table {
            non_null: self.non_null,
            entries: ENTRIES as u32,
        }
    }

    /// Real moves learned from so far.
    pub fn iterations(&self) -> u32 {
        self.iterations
    }

    /// Counts one real move (the exploration schedule advances).
    pub fn count_move(&mut self) {
        self.iterations = self.iterations.saturating_add(1);
    }

    /// `max_a' Q(code, a')`.
    pub fn max(&self, code: u8) -> f32 {
        actions::row_max(&self.q[usize::from(code)])
    }

    /// The target of equation 1 for a move that received `reward` and led to situation code
    /// `next`: `r + γ·max_a' Q(next, a')`.
    pub fn target(&self, reward: f32, next: u8) -> f32 {
        reward + self.config.gamma * self.max(next)
    }

    /// Moves `Q(code, action)` a fraction β of the way to `target`:
    /// `Q += β·(target - Q)`, keeping the non-null count.
    pub fn move_towards(&mut self, code: u8, action: usize, target: f32) {
        let q = self.q(code, action);
        self.set(code, action, q + self.config.beta * (target - q));
    }

    /// Sets `Q(code, action)` to `value`, keeping the non-null count.
    pub fn set(&mut self, code: u8, action: usize, value: f32) {
        let entry = &mut self.q[usize::from(code)][action % ACTIONS];
        let before = *entry != 0.0;
        *entry = value;
        let after = *entry != 0.0;
        match (before, after) {
            (false, true) => self.non_null = self.non_null.saturating_add(1),
            (true, false) => self.non_null = self.non_null.saturating_sub(1),
            _ => {}
        }
    }

    /// Equation 1: `Q(i,a) += β·(r + γ·max_a' Q(i',a') - Q(i,a))`.
    pub fn update(&mut self, code: u8, action: usize, reward: f32, next: u8) {
        let target = self.target(reward, next);
        self.move_towards(code, action, target);
    }

    /// The codes and the action index of `experience`. Commands off the 25-action grid (which
    /// a tabular learner never proposes) count as the nearest action.
    pub fn encode(&self, experience: &Experience) -> (u8, usize, u8) {
        (
            situation_code(&experience.situation),
            actions::nearest_index(experience.action),
            situation_code(&experience.next),
        )
    }

    /// The greedy action in situation code `code`: an argmax of its Q values, ties broken
    /// uniformly at random. A fresh table is all ties, so its greedy action is uniformly
    /// random; a draw is made only when there is more than one maximum.
    pub fn greedy(&mut self, code: u8) -> usize {
        actions::greedy(&self.q[usize::from(code)], &mut self.rng)
    }

    /// The exploration function of section 2.2 applied to action `action`: uniform noise
    /// centred on zero, of the configured half-width at the current iteration, is added to
    /// each wheel's speed rank independently (left first); each sum is rounded to the nearest
    /// rank and clamped to 0..=4.
    ///
    /// The paper adds the noise to "the action" (`a* = a + Δa`); per-wheel ranks are the
    /// action's natural order (neighbouring ranks are neighbouring speeds), the 0..24 index
    /// is not. With the default half-width of 2.5 ranks every rank is equally likely from the
    /// middle rank at iteration 0 and ranks up to two steps away are reachable from an edge;
    /// since a fresh table's greedy action is itself uniformly random, every one of the 25
    /// actions is reachable at the start. A half-width above 3.5 would reach every rank from
    /// every rank, at the price of nearly random moves.
    pub fn explore(&mut self, action: usize) -> usize {
        let width = self.config.exploration.width_at(self.iterations);
        actions::explore(action, width, &mut self.rng)
    }

    /// The evaluation function (figure 8, step 2b): the greedy action in `situation`, modified
    /// by [`Table::explore`] when `explore` is true.
    pub fn select(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        let greedy = self.greedy(situation_code(situation));
        let action = if explore {
            self.explore(greedy)
        } else {
            greedy
        };
        actions::command(action)
    }
}

/// A check shared by the learners' tests: on a two-situation toy task (turn away from the
/// side the obstacle is on: +1, anything else: -1), `moves` exploring moves leave a greedy
/// policy that turns the right way in both situations.
#[cfg(test)]
pub(super) fn learns_to_turn_away<L: crate::Learner>(mut learner: L, moves: u32) {
    use crate::reward::Reward;
    const LEFT: Situation = [0.8, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    const RIGHT: Situation = [0.0, 0.0, 0.0, 0.0, 0.3, 0.8, 0.0, 0.0];
    let good = |s: &Situation, c: WheelCommand| {
        if s == &LEFT {
            c.left > c.right
        } else {
            c.right > c.left
        }
    };
    let mut world = SplitRng::from_seed(77);
    let mut s = LEFT;
    for _ in 0..moves {
        let action = learner.act(&s, true);
        let next = if world.below(2) == 0 { LEFT } else { RIGHT };
        let reward = if good(&s, action) {
            Reward::Positive
        } else {
            Reward::Negative
        };
        learner.learn(&Experience {
            situation: s,
            action,
            reward,
            next,
        });
        s = next;
    }
    for s in [LEFT, RIGHT] {
        for _ in 0..20 {
            let c = learner.act(&s, false);
            assert!(good(&s, c), "{c:?} in {s:?}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_papers() {
        let c = QTableConfig::default();
        assert_eq!((c.beta, c.gamma), (0.9, 0.5));
        assert_eq!(c.exploration, Exploration::new(2.5, 4_000));
    }

    #[test]
    fn equation_1_with_exact_numbers() {
        let mut t = Table::new(QTableConfig::default(), 1);
        // Q(3, 7) = 0, r = +1, max Q(5, ·) = 0: Q = 0.9 · 1 = 0.9.
        t.update(3, 7, 1.0, 5);
        assert_eq!(t.q(3, 7), 0.9);
        assert_eq!(t.non_null(), 1);
        // Q(5, 2) = 0 + 0.9·(-1 + 0.5·0 - 0) = -0.9.
        t.update(5, 2, -1.0, 9);
        assert_eq!(t.q(5, 2), -0.9);
        // max Q(3, ·) = 0.9 now: Q(5, 2) = -0.9 + 0.9·(0 + 0.5·0.9 + 0.9) = 0.315.
        t.update(5, 2, 0.0, 3);
        assert!((t.q(5, 2) - 0.315).abs() < 1e-6, "{}", t.q(5, 2));
        // Q(3, 7) = 0.9 + 0.9·(1 + 0.5·0.9 - 0.9) = 1.395 (its own situation is next).
        t.update(3, 7, 1.0, 3);
        assert!((t.q(3, 7) - 1.395).abs() < 1e-6, "{}", t.q(3, 7));
        assert_eq!(t.non_null(), 2);
    }

    #[test]
    fn non_null_count_follows_zero_crossings() {
        let mut t = Table::new(QTableConfig::default(), 1);
        t.move_towards(0, 0, 1.0);
        t.move_towards(255, 24, -1.0);
        assert_eq!(t.non_null(), 2);
        // β = 1 lands exactly on the target, here 0.
        let c = QTableConfig {
            beta: 1.0,
            ..QTableConfig::default()
        };
        let mut u = Table::new(c, 1);
        u.move_towards(4, 4, 0.5);
        assert_eq!(u.non_null(), 1);
        u.move_towards(4, 4, 0.0);
        assert_eq!((u.q(4, 4), u.non_null()), (0.0, 0));
        let counted = t.q_values().iter().flatten().filter(|&&q| q != 0.0).count();
        assert_eq!(counted as u32, t.non_null());
        assert_eq!(
            t.memory(),
            Memory::Table {
                non_null: 2,
                entries: 6_400
            }
        );
    }

    #[test]
    fn greedy_takes_the_unique_maximum_and_spreads_ties() {
        let mut t = Table::new(QTableConfig::default(), 3);
        t.move_towards(7, 13, 0.4);
        for _ in 0..50 {
            assert_eq!(t.greedy(7), 13);
        }
        // A fresh row: all 25 actions tie and each comes up.
        let mut seen = [0u32; ACTIONS];
        for _ in 0..5_000 {
            seen[t.greedy(8)] += 1;
        }
        assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
        // Two ties: only those two.
        t.move_towards(9, 2, 0.5);
        t.move_towards(9, 20, 0.5);
        let mut two = [0u32; ACTIONS];
        for _ in 0..1_000 {
            two[t.greedy(9)] += 1;
        }
        assert_eq!(two[2] + two[20], 1_000);
        assert!(two[2] > 400 && two[20] > 400, "{two:?}");
    }

    #[test]
    fn exploration_reaches_every_rank_from_the_middle_then_fades() {
        let mut t = Table::new(QTableConfig::default(), 5);
        let middle = actions::index(WheelCommand::STOP).expect("a grid action");
        let mut seen = [0u32; ACTIONS];
        for _ in 0..10_000 {
            seen[t.explore(middle)] += 1;
        }
        // Uniform over the 25 actions: 400 each on average.
        assert!(seen.iter().all(|&n| n > 300 && n < 500), "{seen:?}");
        // From an edge, two ranks away at most.
        for _ in 0..1_000 {
            let a = t.explore(0);
            assert!(a / 5 <= 2 && a % 5 <= 2, "{a}");
        }
        // Past the horizon the noise is zero: the action is kept.
        for _ in 0..4_000 {
            t.count_move();
        }
        for a in 0..ACTIONS {
            assert_eq!(t.explore(a), a);
        }
    }

    #[test]
    fn select_without_exploration_is_greedy() {
        let mut t = Table::new(QTableConfig::default(), 5);
        let s = [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        t.move_towards(1, 3, 1.0);
        for _ in 0..100 {
            assert_eq!(t.select(&s, false), actions::command(3));
        }
    }
}
