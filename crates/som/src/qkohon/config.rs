//! The parameters of Q-KOHON, and the readings of section 6.2 where its text admits more than
//! one (see docs/REPRODUCTION.md, "Q-KOHON: readings of section 6.2").

use serde::{Deserialize, Serialize};

use qlearn::Exploration;

use super::QKohon;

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

/// The parameters of [`QKohon`]; the defaults are the paper's where it gives them, and its most
/// literal reading where it is ambiguous.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct QKohonConfig {
    /// Learning coefficient λ of the selected neurone's situation and action weights.
    /// Paper: 0.9.
    pub lambda: f32,
    /// Learning coefficient μ of the four neighbours at the first iteration; at iteration `t`
    /// (1-based) it is `μ / t` ("the influence on the neighbours decreases proportionally to the
    /// inverse of the number of iterations"; see `neighbour_decay`). Paper: 0.5.
    pub mu: f32,
    /// Equation 1's β, the rate of the selected neurone's Q weight. Paper: 0.9.
    pub beta: f32,
    /// Equation 1's discount γ. Paper: 0.5.
    pub gamma: f32,
    /// Learning iterations with the rates above (paper: "100 iterations are sufficient").
    pub budget: u32,
    /// λ and μ after the budget (figure 43: "the learning does not completely stop after 100
    /// (λ = μ = 0.001)"). β is not affected: equation 1 keeps updating Q values. 0 freezes the
    /// map's prototypes after the budget.
    pub after_budget: f32,
    /// Noise on each motor command, in normalised units (a motor weight of ±1 is
    /// ±`max_speed`). Every motor weight starts at 0 (stop), so the noise is what gets the robot
    /// moving: half-width 1.0 at iteration 0 (the whole range from a stopped neurone), fading
    /// to zero at the budget of 100 (see `exploration_decay`). The paper gives no width.
    pub exploration: Exploration,
    /// Initial sensor weights are uniform in `sensor_init ± sensor_spread` ("randomly
    /// initialised around 0.5 for sensors"). Default 0.5.
    pub sensor_init: f32,
    /// See `sensor_init`. Default 0.05 (the paper gives no spread).
    pub sensor_spread: f32,
    /// The speed a motor weight of 1 commands, in Khepera units. Default 10, the full speed of
    /// the tabular learners' action set (`qlearn::actions::SPEEDS`).
    pub max_speed: i16,
    /// Reading (g): whether the 4 × 4 grid wraps around (every neurone then has exactly the
    /// paper's "four neighbours per neurone", the default) or is bounded (corners have two, edges
    /// three). Read by [`QKohon::new`] only.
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

impl Default for QKohonConfig {
    fn default() -> Self {
        Self {
            lambda: 0.9,
            mu: 0.5,
            beta: 0.9,
            gamma: 0.5,
            budget: QKohon::BUDGET,
            after_budget: 0.001,
            exploration: Exploration::new(1.0, QKohon::BUDGET),
            sensor_init: 0.5,
            sensor_spread: 0.05,
            max_speed: 10,
            torus: true,
            neighbour_decay: NeighbourDecay::Iterations,
            neighbour_q: NeighbourQ::Winner,
            next_q: NextQ::ActionProbe,
            winner_q: WinnerQ::Equation1,
            exploration_decay: ExplorationDecay::Linear,
            q_probe: QProbe::Absolute,
        }
    }
}

impl QKohonConfig {
    /// The map's rates (λ, μ) at learning iteration `t` (1-based): `(λ, μ/t)` within the
    /// budget, `(after_budget, after_budget)` past it.
    pub fn rates(&self, t: u32) -> (f32, f32) {
        self.rates_counted(t, t)
    }

    /// The map's rates at learning iteration `t` (1-based) when the neighbours' rate is divided
    /// by `count` (1-based; see [`NeighbourDecay`]): `(λ, μ/count)` within the budget,
    /// `(after_budget, after_budget)` past it.
    pub fn rates_counted(&self, t: u32, count: u32) -> (f32, f32) {
        if t <= self.budget {
            (self.lambda, self.mu / count.max(1) as f32)
        } else {
            (self.after_budget, self.after_budget)
        }
    }

    /// The half-width of the exploration noise at learning iteration `iteration` (0-based).
    pub fn exploration_width(&self, iteration: u32) -> f32 {
        self.exploration_decay
            .width_at(&self.exploration, iteration)
    }
}
