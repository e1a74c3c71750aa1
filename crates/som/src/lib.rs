//! A no_std Kohonen self-organising map ([`Som`], section 6.1) and Q-KOHON ([`QKohon`],
//! section 6.2), the paper's self-organising map implementation of Q-learning.
//!
//! Nothing here allocates: the map's weights are a fixed array, pinned by `size_of` tests, and
//! the crate builds for `thumbv7m-none-eabi`.
#![no_std]
#![warn(missing_docs)]

pub mod grid;
pub mod map;
pub mod qkohon;

pub use grid::{Grid, Neighbours};
pub use map::{ShapeError, Som};
pub use qkohon::{QKohon, QKohonConfig};
