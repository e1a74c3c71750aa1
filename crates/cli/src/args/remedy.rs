//! The section-8 biases every learning command takes: `--recipe`, and `--forbid`, `--reward`,
//! `--reflexes`, which replace the recipe's value of their setting when given.

use clap::{Args, ValueEnum};
use khepera_lab::recipe::{Recipe, Settings};
use khepera_lab::reflex::Reflex;
use khepera_lab::remedy::Remedies;
use khepera_lab::settings::RemedySettings;
use qlearn::RewardRule;

/// Biases a learner may be given (the paper's section 8). The defaults are the paper's
/// tabula-rasa learning; L+, L-, G and the distance always count section 1.2's reinforcement.
#[derive(Debug, Args)]
pub struct RemedyArgs {
    /// A named configuration of the settings below: `paper`, the paper's tabula-rasa
    /// learning; `forward`, forward avoidance that holds (docs/REPRODUCTION.md, "Forward
    /// avoidance that holds"). `--forbid`, `--reward` and `--reflexes`, when given, replace the
    /// recipe's value of their own setting.
    #[arg(long, value_enum, default_value_t = Recipe::Paper)]
    pub recipe: Recipe,
    /// Forbidden sequences of avoidance moves: the move that completes one is reinforced -1
    /// (and still executed). `shuttle`: a forward move directly followed by a backward one or
    /// the reverse, with or without a stop between them. FILE: a TOML list of `[[sequence]]`
    /// tables, each `moves = ["forward", "backward"]` (moves: forward, backward, turn-left,
    /// turn-right, stop; at most 8 sequences of 4 moves). Default: the recipe's (`none` under
    /// `paper`).
    #[arg(long, value_name = "none|shuttle|FILE")]
    pub forbid: Option<String>,
    /// Which moves are rewarded +1. Default: the recipe's (`paper` under `paper`).
    #[arg(long, value_enum)]
    pub reward: Option<RewardArg>,
    /// A reflex controller that acts wherever the learner's memory holds nothing for the
    /// situation, and is learned in one step (figure 48): for the tables, a row never
    /// visited; for the maps, no neurone within L1 distance 1.0; never for qcon and mlp.
    /// Default: the recipe's (`none` under `paper`).
    #[arg(long, value_enum)]
    pub reflexes: Option<Reflex>,
}

/// `--reward`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RewardArg {
    /// Section 1.2: +1 when the reading sum drops by more than 0.10, -1 on a collision.
    Paper,
    /// Section 1.2, but an avoiding move that backs the robot (left + right < 0) gets 0: only
    /// forward avoidance (turning away, on the spot or advancing) is rewarded.
    Forward,
    /// `forward`, but backing out of a collision keeps its +1.
    ForwardEscape,
}

impl RemedyArgs {
    /// The settings these arguments select: the recipe, and each remedy given.
    pub fn to_settings(&self) -> RemedySettings {
        RemedySettings {
            recipe: self.recipe,
            forbid: self.forbid.clone(),
            reward: self.reward.map(|reward| match reward {
                RewardArg::Paper => RewardRule::Paper,
                RewardArg::Forward => RewardRule::Forward,
                RewardArg::ForwardEscape => RewardRule::ForwardEscape,
            }),
            reflexes: self.reflexes,
        }
    }

    /// The recipe's settings, each explicit flag replacing its own (a forbidden-sequence file
    /// is read when applied).
    pub fn settings(&self) -> Settings {
        self.to_settings().resolve()
    }

    /// The remedies of [`RemedyArgs::settings`].
    pub fn remedies(&self) -> Remedies {
        self.settings().remedies
    }

    /// Whether `--reflexes` was given with a reflex (not the recipe's).
    pub fn explicit_reflex(&self) -> bool {
        self.to_settings().explicit_reflex()
    }
}
