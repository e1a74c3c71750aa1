//! The comparison of every learner under one objective learning criterion (the paper's
//! figures 25, 45 and 46).
//!
//! The paper's criterion for "having learnt" is subjective (section 3.5): no more collisions,
//! judged by the experimenter, together with a minimum of positive rewards. Here it is replaced
//! by a test every [`CriterionConfig::every`] learning moves: a frozen clone of the learner
//! (exploration off, no learning) drives [`CriterionConfig::test_moves`] avoidance moves from
//! each of the arena's start poses, in fresh sessions seeded from the run's seed and the start
//! index, and the learner has learned at the first test whose pooled L- and L+ pass the
//! thresholds and its mean net forward distance per run reaches a share of the Braitenberg
//! vehicle's in the same test sessions ([`travel_reference`]). A cell (one learner, one seed) stops at that test or at the budget of real moves.
//!
//! Every cell owns its simulators and its learner, seeded from its own seed, so the results do
//! not depend on the number of threads that ran them.

mod cell;
mod comparison;
mod config;
mod criterion;
mod summary;
mod travel_class;
mod verdict;

pub use cell::{
    Cell, CellObserver, Subject, learner_cell, learner_cell_from, reference_cell, test_controller,
    test_frozen, test_seed, travel_reference, watched_start,
};
pub use comparison::{CellWatch, Comparison, REFERENCES, compare, unwatched};
pub use config::{CompareConfig, Horizon};
pub use criterion::{CriterionConfig, Pooled};
pub use summary::{After, Row, SpeedUp};
pub use travel_class::{SMALL_SHARE, TravelClass, TravelClasses};
pub use verdict::Verdict;
