//! The multilayer-perceptron learners: QCON (section 4.2) and the competitive multilayer
//! perceptron (section 5), built from one fixed-size layer type, [`Dense`].
//!
//! Thresholds are weights of an input held at 1, so every stored weight is a connection of the
//! paper's count (figure 45): 84 for the competitive perceptron, 25 × 41 for QCON.

mod competitive;
mod dense;
mod qcon;

pub use competitive::{CompetitiveConfig, CompetitiveMlp, HIDDEN as COMPETITIVE_HIDDEN};
pub use dense::{Dense, tanh_slope};
pub use qcon::{QCON_HIDDEN, QNet, Qcon, QconConfig};
