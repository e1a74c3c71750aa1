//! The no_std core of khepera-rl: everything that would run on the Khepera's own 68331 CPU.
//!
//! - [`reward`]: the reinforcement function of the paper's section 1.2;
//! - [`indicators`]: the paper's L+, L-, G and distance-covered indicators;
//! - [`arbitration`]: the two-behaviour arbitration of section 1.1;
//! - [`braitenberg`] and [`random`]: the benchmark controllers (figures 3 and 14);
//! - [`learner`]: the [`Learner`] contract every learner implements, and [`exploration`];
//! - [`tabular`]: look-up-table Q-learning and its Hamming, clustering and Dyna-Q enhancements;
//! - [`mlp`]: QCON and the competitive multilayer perceptron.
//!
//! Nothing here allocates: every learner has a fixed size, pinned by `size_of` tests, and the
//! crate builds for `thumbv7m-none-eabi`.
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

pub mod actions;
pub mod arbitration;
pub mod braitenberg;
pub mod command;
pub mod error;
pub mod exploration;
pub mod indicators;
pub mod learner;
pub mod mlp;
pub mod random;
pub mod reward;
pub mod rng;
pub mod situation;
pub mod tabular;

pub use arbitration::{Arbiter, Behaviour};
pub use braitenberg::{Braitenberg, Rounding};
pub use command::WheelCommand;
pub use error::InputError;
pub use exploration::Exploration;
pub use indicators::Indicators;
pub use learner::{Assessment, Controller, Experience, Learner, Memory};
pub use random::RandomAvoider;
pub use reward::{Reward, RewardConfig};
pub use rng::SplitRng;
pub use situation::{SENSORS, Situation, check_situation};
