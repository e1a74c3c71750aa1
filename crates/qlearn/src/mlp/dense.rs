//! The one building block of the project's perceptrons: a fully connected layer of fixed size.

use serde::{Deserialize, Serialize};

use crate::rng::SplitRng;

/// A fully connected layer from `IN` inputs to `OUT` neurones, without its own thresholds.
///
/// A threshold is the weight of an input held at 1 (the paper's "threshold connection"), so a
/// layer with thresholds is a `Dense<{n + 1}, _>` fed `[x…, 1]`; this keeps every stored weight
/// a real connection of the paper's count (figure 45) and lets a layer take shortcut inputs
/// (figure 31's input-to-output connections) the same way. Both perceptrons of [`super`] are
/// built from it.
///
/// Forward: `net_o = Σ_i w_oi·x_i`. Backward: given `δ_o = ∂E/∂net_o`, the gradient of the weights
/// is `δ_o·x_i` and the error sent back to the inputs `Σ_o δ_o·w_oi`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dense<const IN: usize, const OUT: usize> {
    /// `weights[o][i]`: from input `i` to neurone `o`.
    #[serde(with = "crate::serde_matrix")]
    weights: [[f32; IN]; OUT],
}

impl<const IN: usize, const OUT: usize> Dense<IN, OUT> {
    /// Number of connections (stored weights).
    pub const CONNECTIONS: usize = IN * OUT;

    /// A layer with the given weights (`weights[o][i]`: from input `i` to neurone `o`).
    pub const fn from_weights(weights: [[f32; IN]; OUT]) -> Self {
        Self { weights }
    }

    /// A layer with weights uniform in `[-range, range)`, drawn row by row from `rng`.
    pub fn random(rng: &mut SplitRng, range: f32) -> Self {
        Self {
            weights: core::array::from_fn(|_| core::array::from_fn(|_| rng.symmetric(range))),
        }
    }

    /// The weights, `[o][i]`.
    pub const fn weights(&self) -> &[[f32; IN]; OUT] {
        &self.weights
    }

    /// The weights, mutably (for hand-built networks and gradient checks).
    pub fn weights_mut(&mut self) -> &mut [[f32; IN]; OUT] {
        &mut self.weights
    }

    /// The weighted sums `net_o` of every neurone for input `x`.
    pub fn net(&self, x: &[f32; IN]) -> [f32; OUT] {
        self.weights
            .map(|row| row.iter().zip(x).map(|(w, v)| w * v).sum())
    }

    /// The outputs `tanh(net_o)`.
    pub fn tanh(&self, x: &[f32; IN]) -> [f32; OUT] {
        self.net(x).map(libm::tanhf)
    }

    /// The error sent back to the inputs, `Σ_o δ_o·w_oi`, for `delta[o] = ∂E/∂net_o`.
    pub fn back(&self, delta: &[f32; OUT]) -> [f32; IN] {
        let mut back = [0.0; IN];
        for (row, d) in self.weights.iter().zip(delta) {
            for (b, w) in back.iter_mut().zip(row) {
                *b += d * w;
            }
        }
        back
    }

    /// The weight gradient `∂E/∂w_oi = δ_o·x_i`.
    pub fn gradient(x: &[f32; IN], delta: &[f32; OUT]) -> [[f32; IN]; OUT] {
        delta.map(|d| x.map(|v| d * v))
    }

    /// One gradient-descent step `w_oi ← w_oi − rate·δ_o·x_i`. Rows whose `δ_o` is 0 are left
    /// exactly as they were (the competitive perceptron relies on it).
    pub fn descend(&mut self, x: &[f32; IN], delta: &[f32; OUT], rate: f32) {
        for (row, &d) in self.weights.iter_mut().zip(delta) {
            if d == 0.0 {
                continue;
            }
            for (w, v) in row.iter_mut().zip(x) {
                *w -= rate * d * v;
            }
        }
    }
}

/// `tanh'` expressed through the neurone's output `y = tanh(net)`: `1 − y²`.
pub fn tanh_slope(y: f32) -> f32 {
    1.0 - y * y
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAYER: Dense<3, 2> = Dense::from_weights([[1.0, -2.0, 0.5], [0.0, 0.25, -1.0]]);

    #[test]
    fn forward_by_hand() {
        let x = [1.0, 0.5, 2.0];
        assert_eq!(LAYER.net(&x), [1.0, -1.875]);
        let y = LAYER.tanh(&x);
        assert!((y[0] - 1.0f32.tanh()).abs() < 1e-6);
        assert!((y[1] - (-1.875f32).tanh()).abs() < 1e-6);
    }

    #[test]
    fn backward_is_the_transpose() {
        assert_eq!(LAYER.back(&[1.0, 2.0]), [1.0, -1.5, -1.5]);
        assert_eq!(
            Dense::<3, 2>::gradient(&[1.0, 2.0, 3.0], &[0.5, -1.0]),
            [[0.5, 1.0, 1.5], [-1.0, -2.0, -3.0]]
        );
    }

    #[test]
    fn descent_leaves_rows_without_error_alone() {
        let mut l = LAYER;
        l.descend(&[1.0, 1.0, 1.0], &[0.0, 1.0], 0.5);
        assert_eq!(l.weights()[0], LAYER.weights()[0]);
        assert_eq!(l.weights()[1], [-0.5, -0.25, -1.5]);
    }

    #[test]
    fn slope_matches_finite_difference() {
        for net in [-2.0f32, -0.3, 0.0, 0.7, 1.9] {
            let h = 1e-3;
            let fd = (libm::tanhf(net + h) - libm::tanhf(net - h)) / (2.0 * h);
            assert!((fd - tanh_slope(libm::tanhf(net))).abs() < 1e-3);
        }
    }

    #[test]
    fn random_weights_are_in_range_and_seeded() {
        let a = Dense::<9, 4>::random(&mut SplitRng::from_seed(1), 0.5);
        let b = Dense::<9, 4>::random(&mut SplitRng::from_seed(1), 0.5);
        assert_eq!(a, b);
        assert!(a.weights().iter().flatten().all(|w| w.abs() <= 0.5));
        assert_eq!(Dense::<9, 4>::CONNECTIONS, 36);
    }
}
