//! The reflex a run's learners start from (`--reflexes none|braitenberg`, one of the section-8
//! biases of [`crate::remedy`]).

use qlearn::{Reflexes, Steady};
use serde::Serialize;

use crate::learners::AnyLearner;
use crate::readings::Readings;

/// The reflex a learner starts from, if any. (With the `clap` feature, the `value(help)` texts
/// are the command line's `--reflexes` values.)
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Reflex {
    /// Tabula rasa (the paper's experiments).
    #[default]
    #[cfg_attr(feature = "clap", value(help = "Tabula rasa"))]
    None,
    /// The Braitenberg vehicle of figure 3 acts wherever the learner's memory holds nothing
    /// for the situation, and is learned in one step (figure 48; [`qlearn::Reflexes`]). What
    /// "nothing" is depends on the learner's family: for the look-up tables (qtable, hamming1,
    /// hamming2, cluster, dyna), the situation's row of Q values is all 0 (never visited, by a
    /// real, generalised or hypothetical update); for the maps (som, som-qvec), no neurone
    /// taking part lies within [`som::MATCH_DISTANCE`] (L1 over the sensors) of it; the
    /// perceptrons (qcon, mlp) have no unit that stands for one situation and always answer,
    /// so the reflex never acts for them.
    #[cfg_attr(feature = "clap", value(help = "The Braitenberg vehicle of figure 3"))]
    Braitenberg,
}

impl Reflex {
    /// The setting's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Braitenberg => "braitenberg",
        }
    }

    /// `learner`, relieved by this reflex (the Braitenberg vehicle rounded as `readings` say).
    pub fn wrap(self, learner: AnyLearner, readings: &Readings) -> AnyLearner {
        self.wrap_steady(learner, readings, Steady::NONE, 0)
    }

    /// [`Reflex::wrap`] with the drift fixes `steady` (their draws seeded from `seed`); without
    /// a reflex there is nothing for them to act on, and the learner is returned as it is.
    pub fn wrap_steady(
        self,
        learner: AnyLearner,
        readings: &Readings,
        steady: Steady,
        seed: u64,
    ) -> AnyLearner {
        match self {
            Self::None => learner,
            Self::Braitenberg => {
                let mut wrapped = Reflexes::new(learner, readings.braitenberg());
                if !steady.is_none() {
                    wrapped = wrapped.steady(steady, seed);
                }
                AnyLearner::Reflexive(Box::new(wrapped))
            }
        }
    }
}
