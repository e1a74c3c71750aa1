//! How Q-KOHON reads section 6.2 where the text admits more than one rule: the paper's reading
//! ([`Paper`], the learner every command and model file uses) and the hooks another reading
//! overrides (the `readings` feature's [`Readings`](super::Readings), for the experiment that
//! measures them).

use serde::{Deserialize, Serialize};

use qlearn::Exploration;

/// The rules of section 6.2 that the text leaves open, one method each; every default is the
/// reading docs/REPRODUCTION.md argues for ("Q-KOHON: readings of section 6.2"), so [`Paper`]
/// overrides nothing.
pub trait Rules: Copy + PartialEq + core::fmt::Debug {
    /// Reading (g): whether the 4 × 4 grid wraps around (every neurone then has the paper's
    /// "four neighbours per neurone") or is bounded (corners have two, edges three).
    fn torus(&self) -> bool {
        true
    }

    /// Reading (a): what "the number of iterations" μ is divided by for a neighbour, given the
    /// learning iteration `iteration` (1-based), the updates the selected neurone has won and
    /// those the neighbour has received (both this one included). The paper: the iteration,
    /// the paragraph before defining "the number of learning iterations" as "the total number
    /// of experiments".
    fn neighbour_count(&self, iteration: u32, _winner_wins: u16, _neighbour_updates: u16) -> u32 {
        iteration
    }

    /// Reading (b): the Q weight a neighbour is pulled toward, given the selected neurone's
    /// updated Q, equation 1's target and the neighbour's own Q. The paper: the selected
    /// neurone's updated Q (the example is the whole triplet, and figure 34 moves the
    /// neighbours "using the same rule").
    fn neighbour_q(&self, winner_q: f32, _target: f32, _own: f32) -> f32 {
        winner_q
    }

    /// Reading (c): whether equation 1's `max Q(i', a')` is the Q weight of the neurone action
    /// selection picks in `i'` (true, the paper's "best action to undertake"), or of the neurone
    /// whose situation weights are nearest to `i'` (false).
    fn next_q_from_action_probe(&self) -> bool {
        true
    }

    /// Reading (d): whether equation 1 sets the selected neurone's Q weight (true, "updates the
    /// Q value weight (using equation 1)"), or λ pulls the Q weight toward equation 1's value
    /// like the other weights (false).
    fn winner_q_set_by_equation_1(&self) -> bool {
        true
    }

    /// Reading (e): the exploration noise's half-width at learning iteration `iteration`
    /// (0-based). The paper ("decreasing proportionately with the number of iterations"):
    /// linear, from `width` to zero at the horizon, as every other learner of the project.
    fn exploration_width(&self, exploration: &Exploration, iteration: u32) -> f32 {
        exploration.width_at(iteration)
    }

    /// Reading (i): the Q term of action selection's distance, "the minimal distance to the
    /// input situation and to a Q value of value +1", for a neurone of Q weight `q`. The
    /// paper: the printed `|1 − W_Qvalue|`.
    fn q_distance(&self, q: f32) -> f32 {
        (1.0 - q).abs()
    }
}

/// Section 6.2 as docs/REPRODUCTION.md reads it: every rule of [`Rules`] as its default. It
/// takes no space and no byte of a saved model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Paper;

impl Rules for Paper {}
