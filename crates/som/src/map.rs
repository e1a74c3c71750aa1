//! A Kohonen self-organising map of fixed size (section 6.1, figure 34).

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::grid::Grid;

/// A grid that does not hold the map's number of neurones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShapeError {
    /// Neurones of the map.
    pub neurons: usize,
    /// The grid offered.
    pub grid: Grid,
}

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "a {} × {} grid does not hold a map of {} neurones",
            self.grid.columns, self.grid.rows, self.neurons
        )
    }
}

impl core::error::Error for ShapeError {}

/// A self-organising map of `NEURONS` neurones over `INPUTS` inputs, with a grid neighbourhood.
///
/// Learning follows figure 34: the neurone nearest to an example by the L1 distance of
/// equation 2 (`d(i) = Σ_k |x_k − w_ik|`) wins and moves toward the example with rate λ,
/// `w ← w + λ(x − w)`; its grid neighbours move by the same rule with rate μ. Probing with part
/// of an input (the associative memory of figure 37) uses the same distance restricted to the
/// inputs a mask selects, `d(i) = Σ_k m_k·|x_k − w_ik|`. Ties go to the lowest index.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(
    deny_unknown_fields,
    try_from = "Parts<INPUTS, NEURONS>",
    into = "Parts<INPUTS, NEURONS>"
)]
pub struct Som<const INPUTS: usize, const NEURONS: usize> {
    weights: [[f32; INPUTS]; NEURONS],
    grid: Grid,
}

/// The serialised form of a [`Som`], checked on the way in.
#[derive(Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Parts<const INPUTS: usize, const NEURONS: usize> {
    #[serde(with = "qlearn::serde_matrix")]
    weights: [[f32; INPUTS]; NEURONS],
    grid: Grid,
}

impl<const INPUTS: usize, const NEURONS: usize> TryFrom<Parts<INPUTS, NEURONS>>
    for Som<INPUTS, NEURONS>
{
    type Error = ShapeError;

    fn try_from(parts: Parts<INPUTS, NEURONS>) -> Result<Self, ShapeError> {
        Self::new(parts.weights, parts.grid)
    }
}

impl<const INPUTS: usize, const NEURONS: usize> From<Som<INPUTS, NEURONS>>
    for Parts<INPUTS, NEURONS>
{
    fn from(som: Som<INPUTS, NEURONS>) -> Self {
        Self {
            weights: som.weights,
            grid: som.grid,
        }
    }
}

impl<const INPUTS: usize, const NEURONS: usize> Som<INPUTS, NEURONS> {
    /// Number of connections (weights).
    pub const CONNECTIONS: usize = INPUTS * NEURONS;

    /// A map with the given weights (`weights[neurone][input]`) on `grid`, which must hold
    /// exactly `NEURONS` neurones.
    pub fn new(weights: [[f32; INPUTS]; NEURONS], grid: Grid) -> Result<Self, ShapeError> {
        if grid.len() != NEURONS {
            return Err(ShapeError {
                neurons: NEURONS,
                grid,
            });
        }
        Ok(Self { weights, grid })
    }

    /// A map on a grid the caller has checked holds `NEURONS` neurones.
    pub(crate) const fn new_unchecked(weights: [[f32; INPUTS]; NEURONS], grid: Grid) -> Self {
        Self { weights, grid }
    }

    /// The weights, `[neurone][input]`.
    pub const fn weights(&self) -> &[[f32; INPUTS]; NEURONS] {
        &self.weights
    }

    /// The weights of `neuron`, if it exists.
    pub fn neuron(&self, neuron: usize) -> Option<&[f32; INPUTS]> {
        self.weights.get(neuron)
    }

    /// The neighbourhood.
    pub const fn grid(&self) -> Grid {
        self.grid
    }

    /// Equation 2's L1 distance between `input` and `neuron`'s weights, over the inputs `mask`
    /// weighs (`Σ_k mask_k·|input_k − w_k|`; a mask of 0s and 1s selects a subset). Infinite
    /// for a neurone that does not exist.
    pub fn distance(&self, neuron: usize, input: &[f32; INPUTS], mask: &[f32; INPUTS]) -> f32 {
        self.weights.get(neuron).map_or(f32::INFINITY, |w| {
            w.iter()
                .zip(input)
                .zip(mask)
                .map(|((w, x), m)| m * (x - w).abs())
                .sum()
        })
    }

    /// The neurone nearest to `input` over the inputs `mask` weighs: probing the map with part
    /// of an input (figure 37). Ties go to the lowest index; 0 for an empty map.
    pub fn probe(&self, input: &[f32; INPUTS], mask: &[f32; INPUTS]) -> usize {
        self.nearest_by(|w| {
            w.iter()
                .zip(input)
                .zip(mask)
                .map(|((w, x), m)| m * (x - w).abs())
                .sum()
        })
    }

    /// The neurone whose weights minimise `distance` (ties to the lowest index; 0 for an empty
    /// map): a probe written out for a fixed subset of inputs, without the mask's multiplies.
    pub fn nearest_by(&self, mut distance: impl FnMut(&[f32; INPUTS]) -> f32) -> usize {
        let mut best = (0, f32::INFINITY);
        for (i, w) in self.weights.iter().enumerate() {
            let d = distance(w);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    /// The neurone nearest to `input` over all inputs (equation 2's winner).
    pub fn winner(&self, input: &[f32; INPUTS]) -> usize {
        self.probe(input, &[1.0; INPUTS])
    }

    /// Figure 34's update around `winner`: the winner moves toward `target` with rate
    /// `lambda`, its grid neighbours with rate `mu`. A winner off the map changes nothing.
    pub fn adapt(&mut self, winner: usize, target: &[f32; INPUTS], lambda: f32, mu: f32) {
        if winner >= NEURONS {
            return;
        }
        for &n in &self.grid.neighbours(winner) {
            if let Some(w) = self.weights.get_mut(n) {
                Self::pull(w, target, mu);
            }
        }
        if let Some(w) = self.weights.get_mut(winner) {
            Self::pull(w, target, lambda);
        }
    }

    /// Moves `neuron` toward `target` with rate `rate`, every input (`w ← w + rate·(target − w)`):
    /// figure 34's rule for one neurone, for learners that give each neighbour its own rate or
    /// target (Q-KOHON's readings of section 6.2). A neurone off the map changes nothing.
    pub fn move_toward(&mut self, neuron: usize, target: &[f32; INPUTS], rate: f32) {
        if let Some(w) = self.weights.get_mut(neuron) {
            Self::pull(w, target, rate);
        }
    }

    /// One learning step of figure 34 on example `input`: returns the winner.
    pub fn learn(&mut self, input: &[f32; INPUTS], lambda: f32, mu: f32) -> usize {
        let winner = self.winner(input);
        self.adapt(winner, input, lambda, mu);
        winner
    }

    /// The rule `w ← w + rate·(target − w)`, every input.
    fn pull(w: &mut [f32; INPUTS], target: &[f32; INPUTS], rate: f32) {
        for (w, t) in w.iter_mut().zip(target) {
            *w += rate * (t - *w);
        }
    }

    /// The weights, mutably: for hand-built maps and for learners that update some inputs of
    /// a neurone by their own rule (Q-KOHON's Q value).
    pub fn weights_mut(&mut self) -> &mut [[f32; INPUTS]; NEURONS] {
        &mut self.weights
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 bounded map over 2 inputs, neurone i at (i, i).
    fn diagonal() -> Som<2, 4> {
        Som::new(
            [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]],
            Grid::bounded(2, 2),
        )
        .unwrap()
    }

    #[test]
    fn the_grid_must_fit() {
        assert!(Som::<2, 4>::new([[0.0; 2]; 4], Grid::torus(2, 3)).is_err());
        let e = Som::<2, 4>::new([[0.0; 2]; 4], Grid::torus(4, 4)).unwrap_err();
        assert_eq!(e.neurons, 4);
    }

    #[test]
    fn l1_distance_and_winner() {
        let m = diagonal();
        assert_eq!(m.distance(1, &[2.0, 0.5], &[1.0, 1.0]), 1.5);
        assert_eq!(m.distance(9, &[2.0, 0.5], &[1.0, 1.0]), f32::INFINITY);
        // L1, not Euclidean: (1.6, 1.6) is 1.2 from neurone 1 and 0.8 from neurone 2.
        assert_eq!(m.winner(&[1.6, 1.6]), 2);
        // Exactly between neurones 1 and 2: the lower index.
        assert_eq!(m.winner(&[1.5, 1.5]), 1);
    }

    #[test]
    fn probing_with_part_of_the_input() {
        let m = Som::<2, 4>::new(
            [[0.0, 3.0], [1.0, 2.0], [2.0, 1.0], [3.0, 0.0]],
            Grid::bounded(2, 2),
        )
        .unwrap();
        // On both inputs (3, 3) is as far from every neurone: the first wins...
        assert_eq!(m.winner(&[3.0, 3.0]), 0);
        // ...on the first input alone neurone 3 is nearest, on the second neurone 0.
        assert_eq!(m.probe(&[3.0, 3.0], &[1.0, 0.0]), 3);
        assert_eq!(m.probe(&[3.0, 3.0], &[0.0, 1.0]), 0);
        // A weighted mask: the second input counts four times.
        assert_eq!(m.probe(&[1.0, 1.0], &[1.0, 4.0]), 2);
    }

    #[test]
    fn the_winner_moves_with_lambda_its_neighbours_with_mu() {
        let mut m = diagonal();
        // Neurone 0 wins (0.2, 0.0); its neighbours on the 2 × 2 grid are 1 and 2, not 3.
        let w = m.learn(&[0.2, 0.0], 0.5, 0.25);
        assert_eq!(w, 0);
        assert_eq!(m.weights()[0], [0.1, 0.0]);
        assert_eq!(m.weights()[1], [0.8, 0.75]);
        assert_eq!(m.weights()[2], [1.55, 1.5]);
        assert_eq!(m.weights()[3], [3.0, 3.0]);
    }

    #[test]
    fn rate_one_copies_the_example_and_a_winner_off_the_map_is_ignored() {
        let mut m = diagonal();
        m.adapt(3, &[7.0, -7.0], 1.0, 0.0);
        assert_eq!(m.weights()[3], [7.0, -7.0]);
        let before = m;
        m.adapt(4, &[0.0, 0.0], 1.0, 1.0);
        assert_eq!(m, before);
    }

    #[test]
    fn repeated_examples_keep_a_chain_ordered() {
        // Classic sanity check: a 1-D bounded chain trained on points of a line keeps its
        // order (neighbouring neurones, neighbouring values).
        let mut m = Som::<1, 5>::new([[0.5]; 5], Grid::bounded(5, 1)).unwrap();
        m.weights_mut()[0] = [0.4];
        m.weights_mut()[4] = [0.6];
        for t in 0..2_000u32 {
            let x = (t.wrapping_mul(2_654_435_761) >> 8) as f32 / 16_777_216.0;
            m.learn(&[x], 0.1, 0.02);
        }
        let w: [f32; 5] = m.weights().map(|w| w[0]);
        let increasing = w.windows(2).all(|p| p[0] < p[1]);
        let decreasing = w.windows(2).all(|p| p[0] > p[1]);
        assert!(increasing || decreasing, "{w:?}");
    }
}
