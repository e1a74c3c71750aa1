//! The other readings of section 6.2 (docs/REPRODUCTION.md, "Q-KOHON: readings of section
//! 6.2"), for the experiment that measures them (`crates/lab/examples/qkohon_readings.rs`):
//! [`Readings`] selects one option per ambiguous rule, and `QKohon<Readings>` learns by them.
//! Behind the `readings` feature: the learner every command and model file uses is
//! `QKohon<Paper>`, whose rules are the defaults here.

use serde::{Deserialize, Serialize};

use qlearn::Exploration;

use super::Rules;

/// Reading (a): what "the number of iterations" is in "the influence on the neighbours decreases
/// proportionally to the inverse of the number of iterations".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum NeighbourDecay {
    /// `μ/t`, `t` the learner's learning iteration (1-based). The paragraph before defines "the
    /// number of learning iterations" as "the total number of experiments", so this is the
    /// default.
    #[default]
    Iterations,
    /// `μ/k`, `k` the number of learning updates the selected neurone has won (this one
    /// included): each neurone's own iteration count, as some Kohonen maps keep one.
    WinnerUpdates,
    /// `μ/k`, `k` the number of updates the neighbour itself has received, as winner or as
    /// neighbour (this one included).
    NeighbourUpdates,
}

/// Reading (i): the Q term of action selection's distance, "the minimal distance to the input
/// situation and to a Q value of value +1". Equation 1 lets Q exceed 1 (up to `r/(1 − γ)` = 2),
/// which the literal distance penalises as much as a Q as far below 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum QProbe {
    /// `|1 − W_Qvalue|`, the printed formula (default).
    #[default]
    Absolute,
    /// `max(0, 1 − W_Qvalue)`: the distance to "a Q value of at least +1", +1 read as "the most
    /// rewarding", so that a Q above 1 is not penalised.
    OneSided,
}

impl QProbe {
    /// The Q term of action selection's distance for a neurone of Q weight `q`.
    pub fn distance(self, q: f32) -> f32 {
        match self {
            Self::Absolute => (1.0 - q).abs(),
            Self::OneSided => (1.0 - q).max(0.0),
        }
    }
}

/// Reading (b): what the selected neurone's grid neighbours do with their Q weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum NeighbourQ {
    /// Pulled with the neighbours' rate toward the selected neurone's updated Q: the example is
    /// the whole triplet (situation, action, Q) and figure 34 moves the neighbours' weights "using
    /// the same rule" (default).
    #[default]
    Winner,
    /// Pulled with the neighbours' rate toward equation 1's target `r + γ·max Q(i', a')`.
    Target,
    /// Left alone: only their situation and action weights move ("updates the Q value weight
    /// (using equation 1) and, also, the situation and action weights" read as applying the Q
    /// rule to the selected neurone only).
    Unchanged,
}

/// Reading (c): how equation 1's `max Q(i', a')` is read from the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum NextQ {
    /// The Q weight of the neurone action selection picks in `i'` (nearest to (i', Q = +1)): the
    /// paper calls that neurone "the best action to undertake" in a situation, the map's argmax
    /// over actions (default).
    #[default]
    ActionProbe,
    /// The Q weight of the neurone whose situation weights are nearest to `i'` (sensors only):
    /// the stored pair of the situation, whatever its action.
    NearestSituation,
}

/// Reading (d): how the selected neurone's Q weight changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum WinnerQ {
    /// Set by equation 1, `Q ← Q + β(r + γ·max Q(i', a') − Q)` (default: "updates the Q value
    /// weight (using equation 1)").
    #[default]
    Equation1,
    /// Equation 1 gives the example's Q, toward which λ then pulls the Q weight like the other
    /// weights: `Q ← Q + λβ(r + γ·max Q(i', a') − Q)`.
    Pulled,
}

/// Reading (e): how the exploration noise's half-width fades (section 2.2: "a uniform
/// distribution (centred at zero and decreasing proportionately with the number of iterations)").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum ExplorationDecay {
    /// Linearly, from `width` at iteration 0 to zero at the horizon ([`Exploration::width_at`];
    /// default, as every other learner of the project).
    #[default]
    Linear,
    /// As `width / (1 + t)` at iteration `t`, and zero from the horizon on.
    Inverse,
}

impl ExplorationDecay {
    /// The half-width of `exploration`'s noise at learning iteration `iteration` (0-based).
    pub fn width_at(self, exploration: &Exploration, iteration: u32) -> f32 {
        match self {
            Self::Linear => exploration.width_at(iteration),
            Self::Inverse if iteration < exploration.horizon => {
                exploration.width / (1.0 + iteration as f32)
            }
            Self::Inverse => 0.0,
        }
    }
}

/// One option per rule of [`Rules`]; the default is [`Paper`](super::Paper)'s reading of every
/// one, so `QKohon<Readings>` with `Readings::default()` learns exactly as `QKohon`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Readings {
    /// Reading (g): whether the grid wraps around ([`Rules::torus`]). Default true.
    pub torus: bool,
    /// Reading (a): the count the neighbours' rate `μ` is divided by.
    pub neighbour_decay: NeighbourDecay,
    /// Reading (b): what the neighbours do with their Q weight.
    pub neighbour_q: NeighbourQ,
    /// Reading (c): how `max Q(i', a')` is read from the map.
    pub next_q: NextQ,
    /// Reading (d): how the selected neurone's Q weight is updated.
    pub winner_q: WinnerQ,
    /// Reading (e): how the exploration noise fades.
    pub exploration_decay: ExplorationDecay,
    /// Reading (i): the Q term of action selection's distance.
    pub q_probe: QProbe,
}

impl Default for Readings {
    fn default() -> Self {
        Self {
            torus: true,
            neighbour_decay: NeighbourDecay::default(),
            neighbour_q: NeighbourQ::default(),
            next_q: NextQ::default(),
            winner_q: WinnerQ::default(),
            exploration_decay: ExplorationDecay::default(),
            q_probe: QProbe::default(),
        }
    }
}

impl Rules for Readings {
    fn torus(&self) -> bool {
        self.torus
    }

    fn neighbour_count(&self, iteration: u32, winner_wins: u16, neighbour_updates: u16) -> u32 {
        match self.neighbour_decay {
            NeighbourDecay::Iterations => iteration,
            NeighbourDecay::WinnerUpdates => u32::from(winner_wins),
            NeighbourDecay::NeighbourUpdates => u32::from(neighbour_updates),
        }
    }

    fn neighbour_q(&self, winner_q: f32, target: f32, own: f32) -> f32 {
        match self.neighbour_q {
            NeighbourQ::Winner => winner_q,
            NeighbourQ::Target => target,
            // The pull then leaves the Q weight exactly as it is.
            NeighbourQ::Unchanged => own,
        }
    }

    fn next_q_from_action_probe(&self) -> bool {
        self.next_q == NextQ::ActionProbe
    }

    fn winner_q_set_by_equation_1(&self) -> bool {
        self.winner_q == WinnerQ::Equation1
    }

    fn exploration_width(&self, exploration: &Exploration, iteration: u32) -> f32 {
        self.exploration_decay.width_at(exploration, iteration)
    }

    fn q_distance(&self, q: f32) -> f32 {
        self.q_probe.distance(q)
    }
}
