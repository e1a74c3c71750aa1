//! Named configurations of a learning run (`--recipe paper|forward`): one place that says
//! which section-8 remedies and which drift fixes a recipe stands for.
//!
//! - `paper` (the default): the paper's tabula-rasa learning, no remedy, no fix; every result
//!   is what it is without a recipe.
//! - `forward`: the configuration docs/REPRODUCTION.md measured best at learning forward
//!   avoidance that holds over a long learning run ("Forward avoidance that holds"): forbid
//!   the shuttle, reward forward avoidance and backing out of a collision
//!   (`--reward forward-escape`), the Braitenberg reflex; and, where a command learns through
//!   arenas (`train`), learning through [`FORWARD_ARENAS`] in episodes of
//!   [`FORWARD_EPISODE_MOVES`] moves (the candidate `mix-long` of "Learning through many
//!   arenas").
//!
//! A setting given explicitly beside a recipe (`--forbid`, `--reward`, `--reflexes`,
//! `--train-arenas`, `--episode-moves`) replaces the recipe's value of that setting and leaves
//! the others as the recipe has them.

use qlearn::{RewardRule, Steady};
use serde::{Deserialize, Serialize};

use crate::error::LabError;
use crate::experiment::RunConfig;
use crate::reflex::Reflex;
use crate::remedy::{Forbid, Remedies};

/// The forward recipe's learning arenas, a list for [`khepera_sim::arena_list::expand`].
pub const FORWARD_ARENAS: &str =
    "a4,gen:rooms:1..20,gen:pillars:1..20,gen:clutter:1..20,gen:corridors:1..20";

/// The forward recipe's avoidance moves per learning episode.
pub const FORWARD_EPISODE_MOVES: u32 = 200;

/// Learning through arenas: [`RunConfig::train_arenas`] and [`RunConfig::episode_moves`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Learning {
    /// The arenas, a list for [`khepera_sim::arena_list::expand`].
    pub arenas: &'static str,
    /// Avoidance moves per episode.
    pub episode_moves: u32,
}

/// A named configuration of the remedies and the drift fixes. (With the `clap` feature, the
/// `value(help)` texts are the command line's `--recipe` values.)
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Recipe {
    /// The paper's learning: no remedy, no fix.
    #[default]
    #[cfg_attr(
        feature = "clap",
        value(help = "The paper's learning: no remedy, no drift fix")
    )]
    Paper,
    /// Forward avoidance that holds: section 8's three remedies, with the reward rule that
    /// keeps +1 for backing out of a collision (`forward-escape`), the drift fix the
    /// measurements picked (docs/REPRODUCTION.md, "Forward avoidance that holds").
    #[cfg_attr(
        feature = "clap",
        value(
            help = "`--forbid shuttle --reward forward-escape --reflexes braitenberg`, and on \
                    `train` learning in 200-move episodes through \
                    `a4,gen:rooms:1..20,gen:pillars:1..20,gen:clutter:1..20,gen:corridors:1..20`: \
                    the configuration docs/REPRODUCTION.md measured best (\"Forward avoidance \
                    that holds\", \"Learning through many arenas\"). `compare` and `run` learn \
                    in their --arena, `control` on the robot"
        )
    )]
    Forward,
}

/// What a recipe resolves to.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct Settings {
    /// Section 8's remedies.
    pub remedies: Remedies,
    /// The drift fixes of the reflexive learners.
    pub steady: Steady,
    /// Learning through arenas, for the commands that learn through them (`train`); `None`:
    /// the learning stays in the run's arena. [`Settings::apply`] leaves it out: see
    /// [`Settings::apply_learning`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub learning: Option<Learning>,
}

impl Recipe {
    /// Every recipe.
    pub const ALL: [Self; 2] = [Self::Paper, Self::Forward];

    /// The recipe's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::Forward => "forward",
        }
    }

    /// The recipe named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }

    /// The settings the recipe stands for.
    pub fn settings(self) -> Settings {
        match self {
            Self::Paper => Settings::default(),
            Self::Forward => Settings {
                remedies: Remedies {
                    forbid: Forbid::Shuttle,
                    reward: RewardRule::ForwardEscape,
                    reflexes: Reflex::Braitenberg,
                },
                // Measured: no option of `Steady` made more learners hold than the
                // remedies with `forward-escape` alone.
                steady: Steady::NONE,
                learning: Some(Learning {
                    arenas: FORWARD_ARENAS,
                    episode_moves: FORWARD_EPISODE_MOVES,
                }),
            },
        }
    }
}

impl Settings {
    /// Whether these are the paper's settings.
    pub fn is_paper(&self) -> bool {
        *self == Self::default()
    }

    /// Gives `config` these settings' remedies (see [`Remedies::apply`]) and drift fixes; not
    /// the learning arenas, which only some commands learn through
    /// ([`Settings::apply_learning`]).
    pub fn apply(&self, config: &mut RunConfig) -> Result<(), LabError> {
        self.remedies.apply(config)?;
        config.steady = self.steady;
        Ok(())
    }

    /// Gives `config` these settings' learning arenas and episode length, if they have any
    /// (each arena resolved with [`khepera_sim::Arena::resolve`]).
    pub fn apply_learning(&self, config: &mut RunConfig) -> Result<(), LabError> {
        let Some(learning) = self.learning else {
            return Ok(());
        };
        config.train_arenas = learning.resolve()?;
        config.episode_moves = learning.episode_moves;
        Ok(())
    }

    /// A one-line summary, e.g. `forbid shuttle, reward forward, reflexes braitenberg`, with
    /// the drift fixes when there are any.
    pub fn summary(&self) -> String {
        let fixes = fixes(&self.steady);
        match fixes.is_empty() {
            true => self.remedies.summary(),
            false => format!(
                "{}, drift fixes {}",
                self.remedies.summary(),
                fixes.join("+")
            ),
        }
    }
}

impl Learning {
    /// The arenas' names, in order.
    pub fn names(&self) -> Result<Vec<String>, LabError> {
        Ok(khepera_sim::arena_list::expand(self.arenas)?)
    }

    /// The arenas.
    pub fn resolve(&self) -> Result<Vec<khepera_sim::Arena>, LabError> {
        self.names()?
            .iter()
            .map(|name| Ok(khepera_sim::Arena::resolve(name)?))
            .collect()
    }
}

/// The names of the fixes `steady` selects.
pub fn fixes(steady: &Steady) -> Vec<&'static str> {
    let mut names = Vec::new();
    if steady.replay {
        names.push("replay");
    }
    if steady.floor {
        names.push("floor");
    }
    if steady.anneal > 0 {
        names.push("anneal");
    }
    if steady.veto {
        names.push("veto");
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_recipe_is_the_default_of_every_setting() {
        assert_eq!(Recipe::default(), Recipe::Paper);
        assert!(Recipe::Paper.settings().is_paper());
        assert_eq!(Recipe::Paper.settings().remedies, Remedies::default());
        leaves_a_plain_run_as_it_is(|plain| Recipe::Paper.settings().apply(plain));
    }

    /// Checks that `change` leaves a plain run in a4 as it was.
    fn leaves_a_plain_run_as_it_is(change: impl FnOnce(&mut RunConfig) -> Result<(), LabError>) {
        let mut plain = RunConfig::new(khepera_sim::Arena::resolve("a4").unwrap(), 3);
        let before = format!("{plain:?}");
        change(&mut plain).unwrap();
        assert_eq!(format!("{plain:?}"), before);
    }

    #[test]
    fn the_forward_recipe_holds_the_three_remedies() {
        let s = Recipe::Forward.settings();
        assert!(!s.is_paper());
        assert_eq!(s.remedies.forbid, Forbid::Shuttle);
        assert_eq!(s.remedies.reflexes, Reflex::Braitenberg);
        assert_eq!(s.remedies.reward, RewardRule::ForwardEscape);
        assert!(s.steady.is_none());
        let learning = s
            .learning
            .expect("the forward recipe learns through arenas");
        assert_eq!(learning.episode_moves, 200);
        let names = learning.names().unwrap();
        assert_eq!(names.len(), 81);
        assert_eq!(names[0], "a4");
        assert_eq!(names[80], "gen:corridors:20");
    }

    #[test]
    fn only_apply_learning_gives_the_forward_arenas() {
        let s = Recipe::Forward.settings();
        let mut config = RunConfig::new(khepera_sim::Arena::resolve("a4").unwrap(), 3);
        s.apply(&mut config).unwrap();
        assert!(config.train_arenas.is_empty());
        s.apply_learning(&mut config).unwrap();
        assert_eq!(config.train_arenas.len(), 81);
        assert_eq!(config.train_arenas[1].name, "gen:rooms:1");
        assert_eq!(config.episode_moves, 200);
        leaves_a_plain_run_as_it_is(|plain| Recipe::Paper.settings().apply_learning(plain));
    }

    #[test]
    fn names_round_trip() {
        for r in Recipe::ALL {
            assert_eq!(Recipe::from_name(r.name()), Some(r));
            let json = serde_json::to_string(&r).unwrap();
            assert_eq!(json, format!("\"{}\"", r.name()));
        }
        assert_eq!(Recipe::from_name("fast"), None);
    }
}
