//! `som-qvec`: a Q-KOHON whose neurones quantise situations and hold a Q value per action
//! (docs/REPRODUCTION.md, "A Q-KOHON that learns: `som-qvec`").

use serde::{Deserialize, Serialize};

use qlearn::actions::{self, ACTIONS, row_max};
use qlearn::rng::{SplitRng, streams};
use qlearn::{Assessment, Experience, Learner, Memory, SENSORS, Situation, WheelCommand};

use crate::grid::Grid;
use crate::map::Som;
use crate::qkohon::{COLUMNS, NEURONS};

mod config;

pub use config::{QVecConfig, Recruitment};

/// The map of situations: 16 neurones of 8 sensor weights.
pub type SituationMap = Som<SENSORS, NEURONS>;

/// Q values of one neurone, one per action of [`qlearn::actions`].
pub type ActionValues = [f32; ACTIONS];

/// Equation 2's L1 distance over the sensors.
fn distance(w: &[f32; SENSORS], situation: &Situation) -> f32 {
    w.iter().zip(situation).map(|(w, x)| (x - w).abs()).sum()
}

/// A 4 × 4 torus self-organising map of situations whose every neurone holds 25 Q values, one
/// per action of the tabular learners' set: section 6.2's Q-KOHON with two rules replaced
/// (docs/REPRODUCTION.md names and argues each; every other rule is section 6.2's).
///
/// **R1, the action of a situation.** A neurone's motor and Q weights are replaced by a vector
/// of Q values. The neurone nearest to the situation (equation 2 over the sensors) acts, with the
/// action of highest Q in its vector (ties at random); exploration adds the tabular learners'
/// noise to each wheel's speed rank. The same neurone learns: equation 1 updates the Q of the
/// performed action, with `max Q(i', a')` the highest Q of the neurone that would act in `i'`.
/// Its sensor weights move toward the situation with λ; its four grid neighbours' sensor
/// weights, and their Q of the performed action (toward the winner's new Q), with `μ/t`.
///
/// **R2, recruitment** ([`Recruitment::Novelty`], figure 48). A neurone is recruited when it
/// first wins. While one is left, a situation no recruited neurone matches (none within the
/// threshold) is learned by a new neurone whose prototype becomes the situation in one step; only
/// recruited neurones act.
///
/// 16 × 8 sensor weights and 16 × 25 Q values: 528 connections.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QVecKohon {
    config: QVecConfig,
    map: SituationMap,
    q: [ActionValues; NEURONS],
    rng: SplitRng,
    iterations: u32,
    wins: [u16; NEURONS],
}

impl QVecKohon {
    /// The paper's learning budget for Q-KOHON: 100 moves.
    pub const BUDGET: u32 = 100;

    /// Connections: 16 × (8 sensor weights + 25 Q values).
    pub const CONNECTIONS: usize = NEURONS * (SENSORS + ACTIONS);

    /// A fresh learner: sensor weights uniform around `sensor_init` from `seed`'s INIT stream
    /// (the same prototypes as Q-KOHON's for the same seed), every Q 0; exploration and
    /// tie-breaking from its EXPLORATION stream.
    pub fn new(config: QVecConfig, seed: u64) -> Self {
        let mut init = SplitRng::stream(seed, streams::INIT);
        let weights = core::array::from_fn(|_| {
            core::array::from_fn(|_| config.sensor_init + init.symmetric(config.sensor_spread))
        });
        Self {
            config,
            map: Som::new_unchecked(weights, Grid::torus(COLUMNS, COLUMNS)),
            q: [[0.0; ACTIONS]; NEURONS],
            rng: SplitRng::stream(seed, streams::EXPLORATION),
            iterations: 0,
            wins: [0; NEURONS],
        }
    }

    /// The configuration.
    pub fn config(&self) -> &QVecConfig {
        &self.config
    }

    /// The map of situations: each neurone's weights are its prototype situation (figure 42).
    pub fn map(&self) -> &SituationMap {
        &self.map
    }

    /// Every neurone's prototype situation (figure 42).
    pub fn prototypes(&self) -> &[[f32; SENSORS]; NEURONS] {
        self.map.weights()
    }

    /// The map's grid (4 × 4 torus; neurone `n` at column `n % 4`, row `n / 4`).
    pub fn grid(&self) -> Grid {
        self.map.grid()
    }

    /// Every neurone's Q values, indexed by [`qlearn::actions`] index.
    pub fn action_values(&self) -> &[ActionValues; NEURONS] {
        &self.q
    }

    /// How many learning updates each neurone has won (saturating); a neurone that has won is
    /// recruited.
    pub fn wins(&self) -> &[u16; NEURONS] {
        &self.wins
    }

    /// Each neurone's Q of its greedy action, the highest of its vector: the Q of the
    /// situation-action pair it stands for (figure 43; their mean is figure 44).
    pub fn q_values(&self) -> [f32; NEURONS] {
        self.q.map(|row| row_max(&row))
    }

    /// The action of highest Q of `neuron` (the lowest index among ties), its greedy command
    /// without the random tie-break: for inspection.
    pub fn command(&self, neuron: usize) -> Option<WheelCommand> {
        let row = self.q.get(neuron)?;
        let best = row_max(row);
        row.iter().position(|&q| q == best).map(actions::command)
    }

    /// Whether only recruited neurones take part (R2 on and at least one recruited).
    fn recruited_only(&self) -> bool {
        matches!(self.config.recruitment, Recruitment::Novelty { .. })
            && self.wins.iter().any(|&w| w > 0)
    }

    /// The neurone that acts in `situation`: the nearest (over the sensors) of those taking
    /// part, ties to the lowest index.
    pub fn select(&self, situation: &Situation) -> usize {
        let only_recruited = self.recruited_only();
        let mut best = (0, f32::INFINITY);
        for (n, w) in self.map.weights().iter().enumerate() {
            if only_recruited && self.wins[n] == 0 {
                continue;
            }
            let d = distance(w, situation);
            if d < best.1 {
                best = (n, d);
            }
        }
        best.0
    }

    /// The neurone that learns from a move in `situation`, and whether it is recruited by it:
    /// the acting neurone, unless figure 48's rule gives the situation a new one.
    fn learning_winner(&self, situation: &Situation) -> (usize, bool) {
        let acting = self.select(situation);
        let Recruitment::Novelty { threshold } = self.config.recruitment else {
            return (acting, false);
        };
        let matched = self.recruited_only()
            && self
                .map
                .neuron(acting)
                .is_some_and(|w| distance(w, situation) <= threshold);
        if matched {
            return (acting, false);
        }
        let mut fresh = None::<(usize, f32)>;
        for (n, w) in self.map.weights().iter().enumerate() {
            let d = distance(w, situation);
            if self.wins[n] == 0 && fresh.is_none_or(|(_, best)| d < best) {
                fresh = Some((n, d));
            }
        }
        fresh.map_or((acting, false), |(n, _)| (n, true))
    }

    /// Equation 1's `max Q(i', a')`: the highest Q of the neurone that would act in `next`.
    pub fn next_q(&self, next: &Situation) -> f32 {
        row_max(&self.q[self.select(next)])
    }
}

impl Learner for QVecKohon {
    fn act(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        // The tabular learners' evaluation function on the acting neurone's row: its greedy
        // action (ties at random), plus section 2.2's noise on each wheel's speed rank.
        let neuron = self.select(situation);
        let greedy = actions::greedy(&self.q[neuron], &mut self.rng);
        let action = if explore {
            let width = self.config.exploration.width_at(self.iterations);
            actions::explore(greedy, width, &mut self.rng)
        } else {
            greedy
        };
        actions::command(action)
    }

    fn learn(&mut self, experience: &Experience) -> u32 {
        self.iterations = self.iterations.saturating_add(1);
        let (lambda, mu) = self.config.rates(self.iterations);
        let target = experience.reward.value() + self.config.gamma * self.next_q(&experience.next);
        let action = actions::nearest_index(experience.action);
        let (winner, recruited) = self.learning_winner(&experience.situation);
        let old = self.q[winner][action];
        let new_q = old + self.config.beta * (target - old);
        for &n in &self.map.grid().neighbours(winner) {
            self.map.move_toward(n, &experience.situation, mu);
            let q = &mut self.q[n][action];
            *q += mu * (new_q - *q);
        }
        if recruited {
            // Figure 48's "in one step": the prototype is the situation.
            self.map.weights_mut()[winner] = experience.situation;
        } else {
            self.map.move_toward(winner, &experience.situation, lambda);
        }
        self.q[winner][action] = new_q;
        self.wins[winner] = self.wins[winner].saturating_add(1);
        1
    }

    fn memory(&self) -> Memory {
        Memory::Connections(Self::CONNECTIONS as u32)
    }

    /// A neurone that takes part in action selection lies within [`crate::MATCH_DISTANCE`] of
    /// `situation` (before any recruitment, no neurone takes part under R2).
    fn knows(&self, situation: &Situation) -> bool {
        let recruiting = matches!(self.config.recruitment, Recruitment::Novelty { .. });
        if recruiting && !self.recruited_only() {
            return false;
        }
        self.map
            .neuron(self.select(situation))
            .is_some_and(|w| distance(w, situation) <= crate::MATCH_DISTANCE)
    }

    /// Figure 48's new unit: the neurone the move would recruit (or, when none is left, the
    /// acting one) takes the situation as its prototype and +1 as the Q of `command`'s nearest
    /// action; a recruited neurone counts as having won, so the move's own learning update
    /// lands on it.
    fn associate(&mut self, situation: &Situation, command: WheelCommand) {
        let (neuron, recruited) = self.learning_winner(situation);
        let action = actions::nearest_index(command);
        if recruited || self.wins[neuron] == 0 {
            self.map.weights_mut()[neuron] = *situation;
            self.wins[neuron] = self.wins[neuron].saturating_add(1);
        }
        self.q[neuron][action] = 1.0;
    }

    fn iterations(&self) -> u32 {
        self.iterations
    }

    /// The neurone that acts in `situation` and its Q of `command`'s nearest action; the unit
    /// is `25 · neurone + action`.
    fn assess(&self, situation: &Situation, command: WheelCommand) -> Option<Assessment> {
        let neuron = self.select(situation);
        let action = actions::nearest_index(command);
        Some(Assessment {
            q_value: self.q[neuron][action],
            unit: (neuron * ACTIONS + action) as u32,
        })
    }
}

#[cfg(test)]
mod tests;
