//! Q-KOHON: the self-organising map implementation of Q-learning (section 6.2).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use qlearn::rng::{SplitRng, streams};
use qlearn::{Assessment, Experience, Learner, Memory, SENSORS, Situation, WheelCommand};

use crate::grid::Grid;
use crate::map::Som;

mod config;
#[cfg(feature = "readings")]
mod readings;
mod rules;

pub use config::QKohonConfig;
#[cfg(feature = "readings")]
pub use readings::{
    ExplorationDecay, NeighbourDecay, NeighbourQ, NextQ, QProbe, Readings, WinnerQ,
};
pub use rules::{Paper, Rules};

/// Weights per neurone: 8 sensors, the left and right motor commands, the Q value.
pub const WEIGHTS: usize = SENSORS + 3;
/// Index of a neurone's left motor weight.
pub const LEFT: usize = SENSORS;
/// Index of a neurone's right motor weight.
pub const RIGHT: usize = SENSORS + 1;
/// Index of a neurone's Q weight.
pub const Q: usize = SENSORS + 2;
/// Neurones of the map: sixteen (section 6.2).
pub const NEURONS: usize = 16;
/// Columns (and rows) of the map's square grid.
pub const COLUMNS: u16 = 4;

// The grid Q-KOHON builds always holds its neurones.
const _: () = assert!(COLUMNS as usize * COLUMNS as usize == NEURONS);

/// The map Q-KOHON learns on: 16 neurones of 11 weights.
pub type QMap = Som<WEIGHTS, NEURONS>;

/// Equation 2's L1 distance over the sensor weights.
fn sensor_distance(w: &[f32; WEIGHTS], situation: &Situation) -> f32 {
    w[..SENSORS]
        .iter()
        .zip(situation)
        .map(|(w, x)| (x - w).abs())
        .sum()
}

/// An input vector of the map.
fn input(situation: &Situation, motors: [f32; 2], q: f32) -> [f32; WEIGHTS] {
    let mut x = [0.0; WEIGHTS];
    x[..SENSORS].copy_from_slice(situation);
    x[LEFT] = motors[0];
    x[RIGHT] = motors[1];
    x[Q] = q;
    x
}

/// Q-KOHON (section 6.2): a 4 × 4 self-organising map whose neurones store triplets (situation,
/// action, Q value) — 8 sensor weights at full resolution, the left and right motor commands
/// (normalised to [-1, 1], ±1 being ±`max_speed` units), and Q — 176 connections.
///
/// **Action** (figure 37): the neurone nearest to (situation, Q = +1), by the L1 distance over
/// the sensors and the Q weight ([`Rules::q_distance`]), gives the motor commands; exploration
/// adds uniform noise to each, clamped to [-1, 1] (its fading: [`Rules::exploration_width`]).
///
/// **Learning**, from `(i, a, r, i')`:
/// 1. `max Q(i', a')` is by default the Q weight of the neurone action selection would pick in
///    `i'` (nearest to (i', Q = +1)): the map's argmax over actions is that probe, so its Q weight
///    is the map's estimate of the best Q in `i'` ([`Rules::next_q_from_action_probe`]).
/// 2. The selected neurone `j` is the one nearest to (i, a) over the sensor and motor weights.
///    The paper prints `|1 − W_action,i|` in that distance, evidently copied from the action
///    probe's `|1 − W_Qvalue,i|`; the performed action is what is compared, `|a − W_action,i|`.
/// 3. `j`'s Q weight follows equation 1: `Q_j ← Q_j + β(r + γ·max Q(i', a') − Q_j)`
///    ([`Rules::winner_q_set_by_equation_1`]); its sensor and motor weights move toward (i, a)
///    with rate λ.
/// 4. `j`'s grid neighbours move toward the example (i, a, Q_j updated), all eleven weights by
///    ([`Rules::neighbour_q`]), with rate `μ/t`, `t` the learning iteration
///    ([`Rules::neighbour_count`]); four of them on the torus ([`Rules::torus`]).
///
/// Past the budget λ and μ both become `after_budget` (figure 43).
///
/// `R` says how the rules the text leaves open are read: [`Paper`] (the default, and the only
/// one a model file holds) is the reading argued in docs/REPRODUCTION.md ("Q-KOHON: readings of
/// section 6.2"); the `readings` feature's `Readings` selects the alternatives it measures.
///
/// Two consequences of the rule as the paper gives it, seen on synthetic tasks: with λ = 0.9 a
/// neurone adopts almost every action performed near it, so a good action is overwritten
/// (and its neurone's Q lowered) when a noisy variant of it fails; and the neurone that acts
/// need not be the one that learns (the learning distance ignores Q), so a neurone whose
/// sensor weights lie a little off a situation can keep winning action selection there while
/// its punished twins absorb the updates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QKohon<R = Paper> {
    layout: Layout,
    config: QKohonConfig,
    map: QMap,
    exploration_rng: SplitRng,
    iterations: u32,
    wins: [u16; NEURONS],
    updates: [u16; NEURONS],
    rules: R,
}

/// The serialised layout of [`QKohon`], a leading byte of its serde form. Layout 3 holds the
/// paper's parameters alone ([`Paper`] takes no byte); layout 2 also held the section 6.2
/// reading options in the configuration, and layout 1 (no tag) began with λ's four bytes, 0x66
/// for the default 0.9, so an older model fails to decode instead of being misread.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Layout;

impl Layout {
    const VERSION: u8 = 3;
}

impl Serialize for Layout {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_u8(Self::VERSION)
    }
}

impl<'de> Deserialize<'de> for Layout {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let version = u8::deserialize(deserializer)?;
        if version == Self::VERSION {
            Ok(Self)
        } else {
            Err(serde::de::Error::custom(format_args!(
                "Q-KOHON model layout {version} is not this build's {}: a model saved by an older \
                 build must be trained again",
                Self::VERSION
            )))
        }
    }
}

impl QKohon {
    /// The paper's learning budget: "100 iterations are sufficient to learn a correct
    /// behaviour".
    pub const BUDGET: u32 = 100;

    /// Number of connections: 11 × 16 = 176 (figure 45).
    pub const CONNECTIONS: usize = QMap::CONNECTIONS;

    /// A fresh learner: sensor weights uniform around `sensor_init` from `seed`'s INIT stream
    /// (neurone by neurone, sensor by sensor), motor and Q weights 0; exploration from its
    /// EXPLORATION stream.
    pub fn new(config: QKohonConfig, seed: u64) -> Self {
        Self::with_rules(config, Paper, seed)
    }

    /// A learner starting from `map` (hand-built maps, resumed experiments).
    pub fn from_map(config: QKohonConfig, map: QMap, seed: u64) -> Self {
        Self::from_map_with_rules(config, Paper, map, seed)
    }
}

impl<R: Rules> QKohon<R> {
    /// [`QKohon::new`], with the rules `rules`.
    pub fn with_rules(config: QKohonConfig, rules: R, seed: u64) -> Self {
        let mut init = SplitRng::stream(seed, streams::INIT);
        let weights = core::array::from_fn(|_| {
            let mut w = [0.0; WEIGHTS];
            for s in &mut w[..SENSORS] {
                *s = config.sensor_init + init.symmetric(config.sensor_spread);
            }
            w
        });
        let grid = if rules.torus() {
            Grid::torus(COLUMNS, COLUMNS)
        } else {
            Grid::bounded(COLUMNS, COLUMNS)
        };
        Self::from_map_with_rules(config, rules, Som::new_unchecked(weights, grid), seed)
    }

    /// [`QKohon::from_map`], with the rules `rules` (the map's grid is `map`'s, whatever
    /// [`Rules::torus`] says).
    pub fn from_map_with_rules(config: QKohonConfig, rules: R, map: QMap, seed: u64) -> Self {
        Self {
            layout: Layout,
            config,
            map,
            exploration_rng: SplitRng::stream(seed, streams::EXPLORATION),
            iterations: 0,
            wins: [0; NEURONS],
            updates: [0; NEURONS],
            rules,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &QKohonConfig {
        &self.config
    }

    /// The rules of section 6.2 it follows.
    pub fn rules(&self) -> &R {
        &self.rules
    }

    /// The map.
    pub fn map(&self) -> &QMap {
        &self.map
    }

    /// Every neurone's weights: `[0..8]` sensors (the prototype situation of figure 42),
    /// [`LEFT`] and [`RIGHT`] the normalised motor commands, [`Q`] the Q value (figure 43).
    pub fn neurons(&self) -> &[[f32; WEIGHTS]; NEURONS] {
        self.map.weights()
    }

    /// The map's grid (4 × 4; neurone `n` at column `n % 4`, row `n / 4`).
    pub fn grid(&self) -> Grid {
        self.map.grid()
    }

    /// How many learning updates each neurone has won (saturating at `u16::MAX`).
    pub fn wins(&self) -> &[u16; NEURONS] {
        &self.wins
    }

    /// How many learning updates have moved each neurone, as winner or as neighbour
    /// (saturating at `u16::MAX`).
    pub fn updates(&self) -> &[u16; NEURONS] {
        &self.updates
    }

    /// Every neurone's Q weight (figure 43; their mean is figure 44).
    pub fn q_values(&self) -> [f32; NEURONS] {
        self.map.weights().map(|w| w[Q])
    }

    /// The command `neuron` stores, in Khepera units (None off the map).
    pub fn command(&self, neuron: usize) -> Option<WheelCommand> {
        self.map
            .neuron(neuron)
            .map(|w| self.to_command(w[LEFT], w[RIGHT]))
    }

    /// The neurone action selection picks in `situation`: the nearest to (situation, Q = +1).
    pub fn select(&self, situation: &Situation) -> usize {
        // Figure 37 a: the distance to (situation, Q = +1), over the sensors and Q only (the Q
        // term as the rules read it).
        let rules = self.rules;
        self.map
            .nearest_by(|w| sensor_distance(w, situation) + rules.q_distance(w[Q]))
    }

    /// The neurone whose situation weights are nearest to `situation` (sensors only).
    pub fn nearest_situation(&self, situation: &Situation) -> usize {
        self.map.nearest_by(|w| sensor_distance(w, situation))
    }

    /// Equation 1's `max Q(i', a')` in situation `next`, read as
    /// [`Rules::next_q_from_action_probe`] says.
    pub fn next_q(&self, next: &Situation) -> f32 {
        let neuron = match self.rules.next_q_from_action_probe() {
            true => self.select(next),
            false => self.nearest_situation(next),
        };
        self.map.neuron(neuron).map_or(0.0, |w| w[Q])
    }

    /// The neurone that learns from performing `motors` (normalised) in `situation`: the
    /// nearest to (situation, action), "nothing concerning the Q value".
    fn learning_winner(&self, situation: &Situation, motors: [f32; 2]) -> usize {
        self.map.nearest_by(|w| {
            sensor_distance(w, situation)
                + (motors[0] - w[LEFT]).abs()
                + (motors[1] - w[RIGHT]).abs()
        })
    }

    fn to_command(&self, left: f32, right: f32) -> WheelCommand {
        let max = self.config.max_speed;
        let scale = f32::from(max);
        WheelCommand::from_f32(
            left.clamp(-1.0, 1.0) * scale,
            right.clamp(-1.0, 1.0) * scale,
            max,
        )
    }

    /// A command in normalised motor units.
    fn normalised(&self, command: WheelCommand) -> [f32; 2] {
        let scale = f32::from(self.config.max_speed.max(1));
        [command.left, command.right].map(|v| (f32::from(v) / scale).clamp(-1.0, 1.0))
    }
}

impl<R: Rules> Learner for QKohon<R> {
    fn act(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        let neuron = self.select(situation);
        let [mut left, mut right] = self
            .map
            .neuron(neuron)
            .map_or([0.0; 2], |w| [w[LEFT], w[RIGHT]]);
        if explore {
            // Both draws happen whatever the width, so the stream does not depend on the
            // schedule (as `Exploration::sample`).
            let width = self
                .rules
                .exploration_width(&self.config.exploration, self.iterations);
            left += self.exploration_rng.symmetric(width);
            right += self.exploration_rng.symmetric(width);
        }
        self.to_command(left, right)
    }

    fn learn(&mut self, experience: &Experience) -> u32 {
        self.iterations = self.iterations.saturating_add(1);
        let t = self.iterations;
        let c = self.config;
        let target_q = experience.reward.value() + c.gamma * self.next_q(&experience.next);
        let motors = self.normalised(experience.action);
        let winner = self.learning_winner(&experience.situation, motors);
        let Some(&old) = self.map.neuron(winner) else {
            return 0;
        };
        let new_q = old[Q] + c.beta * (target_q - old[Q]);
        let example = input(&experience.situation, motors, new_q);
        let neighbours = self.map.grid().neighbours(winner);
        self.wins[winner] = self.wins[winner].saturating_add(1);
        self.updates[winner] = self.updates[winner].saturating_add(1);
        for &n in &neighbours {
            self.updates[n] = self.updates[n].saturating_add(1);
            let count = self
                .rules
                .neighbour_count(t, self.wins[winner], self.updates[n]);
            let (_, mu) = c.rates_counted(t, count);
            let mut towards = example;
            let own = self.map.neuron(n).map_or(0.0, |w| w[Q]);
            towards[Q] = self.rules.neighbour_q(new_q, target_q, own);
            self.map.move_toward(n, &towards, mu);
        }
        let (lambda, _) = c.rates(t);
        self.map.move_toward(winner, &example, lambda);
        // Equation 1 sets the winner's Q weight itself, rather than λ pulling it toward the
        // updated value a second time (unless the rules say so).
        if let (true, Some(w)) = (
            self.rules.winner_q_set_by_equation_1(),
            self.map.weights_mut().get_mut(winner),
        ) {
            w[Q] = new_q;
        }
        1
    }

    fn memory(&self) -> Memory {
        Memory::Connections(QMap::CONNECTIONS as u32)
    }

    /// Some neurone's sensor weights lie within [`crate::MATCH_DISTANCE`] of `situation`.
    fn knows(&self, situation: &Situation) -> bool {
        self.map
            .neuron(self.nearest_situation(situation))
            .is_some_and(|w| sensor_distance(w, situation) <= crate::MATCH_DISTANCE)
    }

    /// Figure 48's new unit: the nearest neurone learning has never updated (or, when every
    /// one has been, the nearest) becomes (situation, command, Q = +1), which the move's own
    /// learning update then tunes (its learning winner is that neurone, at distance 0).
    fn associate(&mut self, situation: &Situation, command: WheelCommand) {
        let distance = |w: &[f32; WEIGHTS]| sensor_distance(w, situation);
        let unit = self
            .map
            .weights()
            .iter()
            .enumerate()
            .filter(|&(n, _)| self.updates[n] == 0)
            .min_by(|(_, a), (_, b)| distance(a).total_cmp(&distance(b)))
            .map_or_else(|| self.nearest_situation(situation), |(n, _)| n);
        let example = input(situation, self.normalised(command), 1.0);
        if let Some(w) = self.map.weights_mut().get_mut(unit) {
            *w = example;
        }
    }

    fn iterations(&self) -> u32 {
        self.iterations
    }

    /// The learning winner of (situation, command) and its Q weight: the neurone a move with
    /// `command` in `situation` would update.
    fn assess(&self, situation: &Situation, command: WheelCommand) -> Option<Assessment> {
        let winner = self.learning_winner(situation, self.normalised(command));
        let q_value = self.map.neuron(winner)?[Q];
        Some(Assessment {
            q_value,
            unit: winner as u32,
        })
    }
}

/// A learner with `rules` whose neurone n stores situation "sensor n % 8 at 1", command
/// (n, -n)/16 and Q weight q(n), on the 4 × 4 torus, with the default configuration.
#[cfg(test)]
fn hand_built_with<R: Rules>(rules: R, q: impl Fn(usize) -> f32) -> QKohon<R> {
    let weights = core::array::from_fn(|n| {
        let mut w = [0.0; WEIGHTS];
        w[n % SENSORS] = 1.0;
        w[LEFT] = n as f32 / 16.0;
        w[RIGHT] = -(n as f32) / 16.0;
        w[Q] = q(n);
        w
    });
    let map = Som::new(weights, Grid::torus(4, 4)).unwrap();
    QKohon::from_map_with_rules(QKohonConfig::default(), rules, map, 0)
}

#[cfg(all(test, feature = "readings"))]
mod readings_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::{experience, reward_only};
    use qlearn::Reward;

    const S: Situation = [0.0, 0.1, 0.9, 0.8, 0.1, 0.0, 0.0, 0.0];

    // The probe of action selection (figure 37 a): the sensors and the Q value.
    const ACT_MASK: [f32; WEIGHTS] = mask(true, false, true);
    // The probe of learning: the sensors and the motor commands, "nothing concerning the Q value".
    const LEARN_MASK: [f32; WEIGHTS] = mask(true, true, false);

    const fn mask(sensors: bool, motors: bool, q: bool) -> [f32; WEIGHTS] {
        const fn one(on: bool) -> f32 {
            if on { 1.0 } else { 0.0 }
        }
        let mut m = [one(sensors); WEIGHTS];
        m[LEFT] = one(motors);
        m[RIGHT] = one(motors);
        m[Q] = one(q);
        m
    }

    #[test]
    fn the_written_out_probes_are_the_masked_probes() {
        // Random maps and situations: selection is the probe on sensors + Q of one, learning
        // the probe on sensors + motors.
        let mut rng = SplitRng::from_seed(17);
        for _ in 0..200 {
            let weights = core::array::from_fn(|_| core::array::from_fn(|_| rng.symmetric(1.0)));
            let k = QKohon::from_map(
                QKohonConfig::default(),
                Som::new(weights, Grid::torus(4, 4)).unwrap(),
                0,
            );
            let s: Situation = core::array::from_fn(|_| rng.unit());
            let x = input(&s, [0.0, 0.0], 1.0);
            assert_eq!(k.select(&s), k.map().probe(&x, &ACT_MASK));
            let motors = [rng.symmetric(1.0), rng.symmetric(1.0)];
            let x = input(&s, motors, 0.0);
            let winner = k.map().nearest_by(|w| {
                sensor_distance(w, &s) + (motors[0] - w[LEFT]).abs() + (motors[1] - w[RIGHT]).abs()
            });
            assert_eq!(winner, k.map().probe(&x, &LEARN_MASK));
        }
    }

    fn fresh(seed: u64) -> QKohon {
        QKohon::new(QKohonConfig::default(), seed)
    }

    #[test]
    fn assess_names_the_neurone_a_move_updates_and_its_q() {
        let mut k = fresh(5);
        let action = WheelCommand::new(-6, 8);
        let before = k.assess(&S, action).expect("Q-KOHON has Q values");
        assert_eq!(before.q_value, 0.0);
        k.learn(&experience(S, action, Reward::Negative));
        let after = k.assess(&S, action).expect("Q-KOHON has Q values");
        assert_eq!(
            after.unit, before.unit,
            "the winner moved toward the example"
        );
        assert_eq!(after.q_value, k.q_values()[after.unit as usize]);
        assert!(
            after.q_value < 0.0,
            "a punished move lowers its neurone's Q"
        );
    }

    #[test]
    fn sizes() {
        assert_eq!(QKohon::CONNECTIONS, 176);
        assert_eq!(fresh(0).memory(), Memory::Connections(176));
        // 176 weights and the 4 × 4 grid (6 bytes, padded to 8); the config (7 reals, the
        // budget, the exploration and the speed: 42 bytes, padded to 44); the exploration stream
        // (16), the iteration counter (4) and the two per-neurone counters (2 × 16 × 2); the
        // layout tag and the paper's rules take no space.
        assert_eq!(core::mem::size_of::<QMap>(), 176 * 4 + 8);
        assert_eq!(core::mem::size_of::<QKohonConfig>(), 44);
        assert_eq!(core::mem::size_of::<Paper>(), 0);
        assert_eq!(
            core::mem::size_of::<QKohon>(),
            176 * 4 + 8 + 44 + 16 + 4 + 64
        );
    }

    #[test]
    fn initial_weights() {
        let k = fresh(3);
        for w in k.neurons() {
            assert!(
                w[..SENSORS].iter().all(|s| (0.45..=0.55).contains(s)),
                "{w:?}"
            );
            assert_eq!(&w[SENSORS..], &[0.0, 0.0, 0.0]);
        }
        assert_eq!(k.grid(), Grid::torus(4, 4));
        assert_eq!(k, fresh(3));
        assert_ne!(k.neurons(), fresh(4).neurons());
        // The first greedy command is "stop": only exploration gets the robot moving.
        assert_eq!(fresh(3).act(&S, false), WheelCommand::STOP);
    }

    #[test]
    fn rate_schedule() {
        let c = QKohonConfig::default();
        assert_eq!(c.rates(1), (0.9, 0.5));
        assert_eq!(c.rates(2), (0.9, 0.25));
        assert_eq!(c.rates(100), (0.9, 0.005));
        assert_eq!(c.rates(101), (0.001, 0.001));
        assert_eq!(c.rates(0), (0.9, 0.5));
    }

    /// [`hand_built_with`] the paper's rules.
    fn hand_built(q: impl Fn(usize) -> f32) -> QKohon {
        hand_built_with(Paper, q)
    }

    #[test]
    fn action_selection_probes_with_the_situation_and_q_of_one() {
        // Neurones 2 and 10 both store "sensor 2 at 1"; 10 has the higher Q and wins.
        let mut k = hand_built(|n| if n == 10 { 0.8 } else { 0.0 });
        let mut s = [0.0; SENSORS];
        s[2] = 1.0;
        assert_eq!(k.select(&s), 10);
        assert_eq!(k.act(&s, false), WheelCommand::new(6, -6)); // ±10/16 of 10 units
        assert_eq!(k.command(10), Some(WheelCommand::new(6, -6)));
        // A close but less rewarding match loses to a rewarding one: with neurone 10 at Q -1,
        // the probe prefers a neurone of another situation and Q 0 only if it is nearer.
        let k2 = hand_built(|n| if n == 10 { -1.0 } else { 0.0 });
        assert_eq!(k2.select(&s), 2);
    }

    #[test]
    fn learning_selects_by_situation_and_action_and_applies_equation_1() {
        // Neurones 2 and 10 store "sensor 2 at 1" with commands (2, -2) and (10, -10) /16.
        // Neurone 10 has Q 0.8, so it is also the greedy choice for the next situation.
        let mut k = hand_built(|n| if n == 10 { 0.8 } else { 0.0 });
        let before = *k.neurons();
        let mut s = [0.0; SENSORS];
        s[2] = 1.0;
        // The performed command is neurone 2's: it is selected although 10 has the better Q.
        let e = experience(s, WheelCommand::new(1, -1), Reward::Positive);
        assert_eq!(k.learn(&e), 1);
        let after = k.neurons();
        // Equation 1: Q ← 0 + 0.9·(1 + 0.5·0.8 − 0) = 1.26.
        assert!((after[2][Q] - 1.26).abs() < 1e-6);
        // λ = 0.9 toward (s, a): left motor 2/16 → 2/16 + 0.9·(1/10 − 2/16).
        let left = 2.0 / 16.0 + 0.9 * (0.1 - 2.0 / 16.0);
        assert!((after[2][LEFT] - left).abs() < 1e-6);
        assert_eq!(after[2][2], 1.0);
        // The four torus neighbours of 2 (1, 3, 14, 6) move with μ/1 = 0.5, Q included.
        for n in [1, 3, 14, 6] {
            assert!((after[n][Q] - 0.5 * 1.26).abs() < 1e-6, "neurone {n}");
            assert!((after[n][2] - 0.5).abs() < 1e-6);
        }
        // Everyone else is untouched.
        for n in (0..NEURONS).filter(|n| ![1, 2, 3, 6, 14].contains(n)) {
            assert_eq!(after[n], before[n], "neurone {n}");
        }
        // At the second iteration the neighbours' rate is halved.
        let mut k = hand_built(|_| 0.0);
        k.learn(&experience(s, WheelCommand::new(1, -1), Reward::Zero));
        let q3 = k.neurons()[3][Q];
        let mut k2 = k.clone();
        k2.learn(&experience(s, WheelCommand::new(1, -1), Reward::Negative));
        let w = k2.neurons()[2][Q];
        assert!((k2.neurons()[3][Q] - (q3 + 0.25 * (w - q3))).abs() < 1e-6);
    }

    #[test]
    fn past_the_budget_the_map_barely_moves_but_q_still_learns() {
        let mut k = fresh(1);
        let e = experience(S, WheelCommand::new(10, -10), Reward::Positive);
        for _ in 0..QKohon::BUDGET {
            k.learn(&e);
        }
        let before = *k.neurons();
        let j = k.map().probe(&input(&S, [1.0, -1.0], 0.0), &LEARN_MASK);
        k.learn(&experience(S, WheelCommand::new(-10, 10), Reward::Negative));
        let after = k.neurons();
        let moved: f32 = (0..Q).map(|i| (after[j][i] - before[j][i]).abs()).sum();
        assert!(moved < 0.01, "{moved}");
        assert!(after[j][Q] < before[j][Q] - 0.5);
    }

    #[test]
    fn deterministic_per_seed_and_greedy_is_a_function() {
        let (mut a, mut b) = (fresh(9), fresh(9));
        for i in 0..50 {
            let ca = a.act(&S, true);
            assert_eq!(ca, b.act(&S, true));
            let r = if i % 3 == 0 {
                Reward::Negative
            } else {
                Reward::Positive
            };
            a.learn(&experience(S, ca, r));
            b.learn(&experience(S, ca, r));
        }
        assert_eq!(a, b);
        let greedy = a.act(&S, false);
        for _ in 0..10 {
            assert_eq!(a.act(&S, false), greedy);
        }
        assert_eq!(a.iterations(), 50);
    }

    #[test]
    fn learns_a_rewarded_action_in_a_hundred_iterations() {
        // Obstacle in front (sensors 3 and 4): turning right (left wheel faster than right) is
        // rewarded, anything else punished. After the paper's budget the greedy action turns
        // right and its neurone holds a positive Q, for nearly every seed. (With λ = 0.9 a
        // neurone adopts each performed action, so a good action found early is overwritten
        // when a noisy variant of it fails: a seed whose last good find comes too early for
        // the fading noise can end on a punished action.)
        let good = |c: WheelCommand| c.left > c.right;
        let mut learned = 0;
        for seed in 0..10 {
            let mut k = fresh(seed);
            reward_only(&mut k, S, QKohon::BUDGET, good);
            let greedy = k.act(&S, false);
            let q = k.neurons()[k.select(&S)][Q];
            learned += usize::from(good(greedy) && q > 0.0);
        }
        assert!(learned >= 9, "{learned} of 10 seeds");
    }
}
