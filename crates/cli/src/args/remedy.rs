//! The section-8 biases every learning command takes: `--forbid`, `--reward`, `--reflexes`.

use clap::{Args, ValueEnum};
use khepera_lab::remedy::{Forbid, Reflex, Remedies};
use qlearn::RewardRule;

/// Biases a learner may be given (the paper's section 8). The defaults are the paper's
/// tabula-rasa learning; L+, L-, G and the distance always count section 1.2's reinforcement.
#[derive(Debug, Args)]
pub struct RemedyArgs {
    /// Forbidden sequences of avoidance moves: the move that completes one is reinforced -1
    /// (and still executed). `shuttle`: a forward move directly followed by a backward one or
    /// the reverse, with or without a stop between them. FILE: a TOML list of `[[sequence]]`
    /// tables, each `moves = ["forward", "backward"]` (moves: forward, backward, turn-left,
    /// turn-right, stop; at most 8 sequences of 4 moves).
    #[arg(long, default_value = "none", value_name = "none|shuttle|FILE")]
    pub forbid: String,
    /// Which moves are rewarded +1.
    #[arg(long, value_enum, default_value_t = RewardArg::Paper)]
    pub reward: RewardArg,
    /// A reflex controller that acts wherever the learner's memory holds nothing for the
    /// situation, and is learned in one step (figure 48): for the tables, a row never
    /// visited; for the maps, no neurone within L1 distance 1.0; never for qcon and mlp.
    #[arg(long, value_enum, default_value_t = ReflexArg::None)]
    pub reflexes: ReflexArg,
}

/// `--reward`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RewardArg {
    /// Section 1.2: +1 when the reading sum drops by more than 0.10, -1 on a collision.
    Paper,
    /// Section 1.2, but an avoiding move that backs the robot (left + right < 0) gets 0: only
    /// forward avoidance (turning away, on the spot or advancing) is rewarded.
    Forward,
}

/// `--reflexes`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ReflexArg {
    /// Tabula rasa.
    None,
    /// The Braitenberg vehicle of figure 3.
    Braitenberg,
}

impl RemedyArgs {
    /// The settings these arguments select (a forbidden-sequence file is read when applied).
    pub fn remedies(&self) -> Remedies {
        Remedies {
            forbid: Forbid::parse(&self.forbid),
            reward: match self.reward {
                RewardArg::Paper => RewardRule::Paper,
                RewardArg::Forward => RewardRule::Forward,
            },
            reflexes: match self.reflexes {
                ReflexArg::None => Reflex::None,
                ReflexArg::Braitenberg => Reflex::Braitenberg,
            },
        }
    }
}
