//! The no_std core of khepera-rl: everything that would run on the Khepera's own 68331 CPU.
//!
//! - [`RewardConfig`]: the reinforcement function of the paper's section 1.2;
//! - [`Indicators`]: the paper's L+, L-, G and distance-covered indicators;
//! - [`Arbiter`]: the two-behaviour arbitration of section 1.1;
//! - [`Forbidden`], [`RewardRule`] and [`Reflexes`]: the biases of section 8 (generic
//!   forbidden sequences of actions, a local reinforcement rule, a reflex controller);
//! - [`Episode`]: the step kernel every control loop runs (arbitrate, score the move, count it
//!   in the indicators, teach it to a learner), [`StepOutcome`], what a step did, [`Span`], how
//!   long a phase lasts, and [`Observer`], what watches a loop step by step;
//! - [`Braitenberg`] and [`RandomAvoider`]: the benchmark controllers (figures 3 and 14);
//! - [`Learner`]: the contract every learner implements, and [`Exploration`];
//! - [`tabular`]: look-up-table Q-learning and its Hamming, clustering and Dyna-Q enhancements;
//! - [`mlp`]: QCON and the competitive multilayer perceptron;
//! - [`actions`], [`command`], [`rng`]: the 25-action set, wheel commands, the seeded streams;
//!   [`serde_matrix`]: the serialised form of every network's weight matrices.
//!
//! Nothing here allocates: every learner has a fixed size, pinned by `size_of` tests, and the
//! crate builds for `thumbv7m-none-eabi`.
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

// The modules that name a namespace of their own are public; everything else is used
// through the flat re-exports below.
pub mod actions;
mod arbitration;
mod braitenberg;
pub mod command;
mod episode;
mod error;
mod exploration;
pub mod forbidden;
mod indicator_report;
mod indicators;
mod learner;
mod manoeuvre;
pub mod mlp;
mod observer;
mod random;
mod reflexes;
mod reward;
mod reward_rule;
pub mod rng;
pub mod serde_matrix;
mod situation;
mod span;
pub mod steady;
mod step_outcome;
pub mod tabular;

pub use arbitration::{Arbiter, Behaviour};
pub use braitenberg::{Braitenberg, Rounding};
pub use command::WheelCommand;
pub use episode::{Episode, Move};
pub use error::{ConfigError, ForbiddenError, InputError};
pub use exploration::Exploration;
pub use forbidden::{Forbidden, ForbiddenSequences};
pub use indicator_report::{IndicatorReport, Rates};
pub use indicators::Indicators;
pub use learner::{Assessment, Controller, Experience, Learner, Memory};
pub use manoeuvre::Manoeuvre;
pub use observer::Observer;
pub use random::RandomAvoider;
pub use reflexes::Reflexes;
pub use reward::{Reward, RewardConfig};
pub use reward_rule::RewardRule;
pub use rng::SplitRng;
pub use situation::{SENSORS, Situation, check_situation};
pub use span::Span;
pub use steady::Steady;
pub use step_outcome::StepOutcome;
