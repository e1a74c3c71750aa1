//! Section 8's biases and the recipe that names a configuration of them.

use qlearn::RewardRule;
use serde::{Deserialize, Serialize};

use crate::recipe::{Recipe, Settings};
use crate::reflex::Reflex;
use crate::remedy::Forbid;

/// `recipe`, and `forbid`, `reward`, `reflexes`, which replace the recipe's value of their
/// remedy when given (`None`: the recipe's).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct RemedySettings {
    /// `paper` (no remedy) or `forward` ([`crate::recipe`]).
    pub recipe: Recipe,
    /// `none`, `shuttle`, or the path of a TOML file of forbidden sequences.
    pub forbid: Option<String>,
    /// Which moves are rewarded +1.
    pub reward: Option<RewardRule>,
    /// The reflex a learner starts from.
    pub reflexes: Option<Reflex>,
}

impl RemedySettings {
    /// The recipe's settings, each remedy given replacing the recipe's (a forbidden-sequence
    /// file is read when applied).
    pub fn resolve(&self) -> Settings {
        let mut settings = self.recipe.settings();
        let r = &mut settings.remedies;
        if let Some(forbid) = &self.forbid {
            r.forbid = Forbid::parse(forbid);
        }
        if let Some(reward) = self.reward {
            r.reward = reward;
        }
        if let Some(reflexes) = self.reflexes {
            r.reflexes = reflexes;
        }
        settings
    }

    /// Whether a reflex is asked for explicitly (not the recipe's).
    pub fn explicit_reflex(&self) -> bool {
        self.reflexes.is_some_and(|r| r != Reflex::None)
    }
}
