//! A no_std Kohonen self-organising map ([`Som`], section 6.1) and Q-KOHON ([`QKohon`],
//! section 6.2), the paper's self-organising map implementation of Q-learning, and [`QVecKohon`]
//! (`som-qvec`), a Q-KOHON whose neurones hold a Q value per action (docs/REPRODUCTION.md).
//!
//! Nothing here allocates: the map's weights are a fixed array, pinned by `size_of` tests, and
//! the crate builds for `thumbv7m-none-eabi`.
#![no_std]
#![warn(missing_docs)]

pub mod grid;
pub mod map;
pub mod qkohon;
pub mod qvec;
#[cfg(test)]
mod test_support;

pub use grid::{Grid, Neighbours};
pub use map::{ShapeError, Som};
pub use qkohon::{QKohon, QKohonConfig};
pub use qvec::{QVecConfig, QVecKohon};

/// A map knows a situation, and a reflex need not act for it (figure 48: "the evaluation
/// function does not find an input neurone matching the current situation"), when a neurone's
/// sensor weights are within this L1 distance of it: 1.0, the novelty threshold `som-qvec`
/// recruits neurones at (docs/REPRODUCTION.md, "A Q-KOHON that learns"), so that both maps and
/// both uses of figure 48 share one notion of "matching".
pub const MATCH_DISTANCE: f32 = 1.0;
