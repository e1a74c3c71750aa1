//! The biases of the paper's section 8 a run may give its learner (the paper's function and a
//! tabula-rasa learner by default): forbidden sequences of actions, a local reward rule, and a
//! reflex to start from.
//!
//! - **Forbidden sequences** (`--forbid none|shuttle|FILE`): a move of the avoidance module
//!   that completes one is reinforced -1 (see [`qlearn::forbidden`] for the rule and why).
//!   `shuttle` forbids a forward move directly followed by a backward one and the reverse,
//!   with or without a stop between them. A file lists sequences of manoeuvres (`forward`,
//!   `backward`, `turn-left`, `turn-right`, `stop`; see [`qlearn::Manoeuvre`] for how a command
//!   is classed), at most 8 of at most 4 moves:
//!
//!   ```toml
//!   [[sequence]]
//!   moves = ["forward", "backward"]
//!   [[sequence]]
//!   moves = ["turn-left", "turn-right"]
//!   ```
//! - **Reward rule** (`--reward paper|forward|forward-escape`): see [`qlearn::RewardRule`].
//! - **Reflexes** (`--reflexes none|braitenberg`): see [`Reflex`].
//!
//! The indicators (L+, L-, G, the distance) always count section 1.2's reinforcement, so that
//! a run with remedies is judged by the same measure as one without.

use std::ops::Range;
use std::path::{Path, PathBuf};

use khepera_files::{Limit, read_limited};
use qlearn::{ForbiddenSequences, Manoeuvre, RewardConfig, RewardRule};
use serde::{Deserialize, Serialize};
use toml::Spanned;

use crate::error::{ForbidFileError, LabError};
use crate::experiment::RunConfig;
use crate::reflex::Reflex;

/// Forbidden-sequence files: 64 KiB, far more than 8 sequences of 4 moves with comments.
pub const FORBID_FILE: Limit = Limit {
    what: "a forbidden-sequence file",
    bytes: 64 << 10,
};

/// Which forbidden sequences a run's reinforcement function holds.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Forbid {
    /// Nothing forbidden (the paper).
    #[default]
    None,
    /// The section-8 shuttle ([`ForbiddenSequences::shuttle`]).
    Shuttle,
    /// The sequences of a TOML file.
    File(PathBuf),
}

impl Forbid {
    /// `none`, `shuttle`, or the path of a file.
    pub fn parse(spec: &str) -> Self {
        match spec {
            "none" => Self::None,
            "shuttle" => Self::Shuttle,
            path => Self::File(PathBuf::from(path)),
        }
    }

    /// The name this setting is given by on the command line.
    pub fn name(&self) -> String {
        match self {
            Self::None => "none".into(),
            Self::Shuttle => "shuttle".into(),
            Self::File(path) => path.display().to_string(),
        }
    }

    /// The sequences (a file is read and checked here).
    pub fn sequences(&self) -> Result<ForbiddenSequences, LabError> {
        match self {
            Self::None => Ok(ForbiddenSequences::none()),
            Self::Shuttle => Ok(ForbiddenSequences::shuttle()),
            Self::File(path) => load(path),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ForbidFile {
    #[serde(default)]
    sequence: Vec<Spanned<SequenceFile>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SequenceFile {
    moves: Spanned<Vec<Spanned<String>>>,
}

/// Reads the forbidden sequences of `path`.
pub fn load(path: &Path) -> Result<ForbiddenSequences, LabError> {
    let bytes = read_limited(path, FORBID_FILE)?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| ForbidFileError {
        file: name.clone(),
        line: line_of_bytes(e.as_bytes(), e.utf8_error().valid_up_to()),
        field: "file".into(),
        reason: "not UTF-8 text".into(),
    })?;
    Ok(parse(&text, &name)?)
}

/// Parses the text of a forbidden-sequence file named `file` (for errors).
pub fn parse(text: &str, file: &str) -> Result<ForbiddenSequences, ForbidFileError> {
    let error = |span: Range<usize>, field: String, reason: String| ForbidFileError {
        file: file.to_owned(),
        line: line_of_bytes(text.as_bytes(), span.start),
        field,
        reason,
    };
    let parsed: ForbidFile = toml::from_str(text).map_err(|e| {
        let message = e.message().trim().to_owned();
        // The parser's message names an unknown or missing key; the field is the table the
        // span lies in, which the line already locates.
        error(e.span().unwrap_or(0..0), "file".into(), message)
    })?;
    if parsed.sequence.is_empty() {
        return Err(error(
            0..0,
            "sequence".into(),
            "no [[sequence]]: write `--forbid none` to forbid nothing".into(),
        ));
    }
    let mut forbidden = ForbiddenSequences::none();
    for (i, sequence) in parsed.sequence.iter().enumerate() {
        let moves_span = sequence.get_ref().moves.span();
        let mut moves = Vec::new();
        for (k, m) in sequence.get_ref().moves.get_ref().iter().enumerate() {
            let manoeuvre = Manoeuvre::from_name(m.get_ref()).ok_or_else(|| {
                let names: Vec<_> = Manoeuvre::ALL.iter().map(|m| m.name()).collect();
                error(
                    m.span(),
                    format!("sequence[{i}].moves[{k}]"),
                    format!(
                        "unknown move `{}`: one of {}",
                        m.get_ref(),
                        names.join(", ")
                    ),
                )
            })?;
            moves.push(manoeuvre);
        }
        forbidden.push(i, &moves).map_err(|e| {
            let span = match e {
                qlearn::ForbiddenError::TooMany { .. } => sequence.span(),
                _ => moves_span.clone(),
            };
            let field = match e {
                qlearn::ForbiddenError::TooMany { .. } => format!("sequence[{i}]"),
                _ => format!("sequence[{i}].moves"),
            };
            error(span, field, e.to_string())
        })?;
    }
    Ok(forbidden)
}

/// 1-based line of byte `offset` of `bytes`.
fn line_of_bytes(bytes: &[u8], offset: usize) -> usize {
    bytes[..offset.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// The section-8 biases of a run.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct Remedies {
    /// Forbidden sequences of avoidance moves.
    pub forbid: Forbid,
    /// Which moves are rewarded.
    pub reward: RewardRule,
    /// The reflex learners start from.
    pub reflexes: Reflex,
}

impl Remedies {
    /// Whether this is the paper's setting (no bias at all).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// A one-line summary, e.g. `forbid shuttle, reward forward, reflexes none`.
    pub fn summary(&self) -> String {
        format!(
            "forbid {}, reward {}, reflexes {}",
            self.forbid.name(),
            self.reward.name(),
            self.reflexes.name()
        )
    }

    /// Gives `config` these biases: the reward rule and forbidden sequences go into its
    /// reinforcement function, the reflex to the learners it builds.
    pub fn apply(&self, config: &mut RunConfig) -> Result<(), LabError> {
        config.reward = self.reward(config.reward)?;
        config.reflexes = self.reflexes;
        Ok(())
    }

    /// `base` with this reward rule and these forbidden sequences (for a loop that builds its
    /// learner itself, such as the real-time controller).
    pub fn reward(&self, base: RewardConfig) -> Result<RewardConfig, LabError> {
        Ok(RewardConfig {
            rule: self.reward,
            forbidden: self.forbid.sequences()?,
            ..base
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Manoeuvre::{Backward as B, Forward as F, TurnLeft as L, TurnRight as R};

    #[test]
    fn a_file_lists_sequences() {
        let f = parse(
            "# the shuttle and dithering\n[[sequence]]\nmoves = [\"forward\", \"backward\"]\n\
             [[sequence]]\nmoves = [\"turn-left\", \"turn-right\"]\n",
            "f.toml",
        )
        .unwrap();
        assert_eq!(f, ForbiddenSequences::new(&[&[F, B], &[L, R]]).unwrap());
    }

    fn err(text: &str) -> String {
        parse(text, "f.toml").unwrap_err().to_string()
    }

    #[test]
    fn the_example_file_forbids_the_shuttle_and_opposite_turns() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/forbid.toml");
        let f = load(&path).unwrap();
        assert_eq!(
            f,
            ForbiddenSequences::new(&[&[F, B], &[B, F], &[L, R], &[R, L]]).unwrap()
        );
    }

    #[test]
    fn errors_name_the_file_line_and_field() {
        assert_eq!(
            err(
                "[[sequence]]\nmoves = [\"forward\"]\n[[sequence]]\nmoves = [\"forward\",\n  \"back\"]\n"
            ),
            "f.toml:5: sequence[1].moves[1]: unknown move `back`: one of forward, backward, \
             turn-left, turn-right, stop"
        );
        assert_eq!(
            err("[[sequence]]\nmoves = []\n"),
            "f.toml:2: sequence[0].moves: forbidden sequence 1 is empty"
        );
        assert_eq!(
            err("[[sequence]]\nmoves = [\"stop\", \"stop\", \"stop\", \"stop\", \"stop\"]\n"),
            "f.toml:2: sequence[0].moves: forbidden sequence 1 has 5 moves, more than 4"
        );
        let nine = "[[sequence]]\nmoves = [\"stop\"]\n".repeat(9);
        assert_eq!(
            err(&nine),
            "f.toml:17: sequence[8]: more than 8 forbidden sequences"
        );
        let unknown = err("[[sequence]]\nmoves = [\"stop\"]\nmove = 3\n");
        assert!(
            unknown.starts_with("f.toml:3: file: unknown field `move`"),
            "{unknown}"
        );
        let missing = err("[[sequence]]\n\n[[sequence]]\nmoves = [\"stop\"]\n");
        assert!(missing.contains("missing field `moves`"), "{missing}");
        assert!(missing.starts_with("f.toml:1:"), "{missing}");
        assert!(err("").contains("no [[sequence]]"));
        assert!(err("[[sequence]]\nmoves = \"forward\"\n").starts_with("f.toml:2: file:"));
    }

    #[test]
    fn files_are_read_with_a_size_limit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.toml");
        std::fs::write(&path, "[[sequence]]\nmoves = [\"backward\", \"forward\"]\n").unwrap();
        assert_eq!(
            Forbid::parse(path.to_str().unwrap()).sequences().unwrap(),
            ForbiddenSequences::new(&[&[B, F]]).unwrap()
        );
        std::fs::write(&path, vec![b'#'; 70_000]).unwrap();
        let e = load(&path).unwrap_err().to_string();
        assert!(e.contains("forbidden-sequence file"), "{e}");
        std::fs::write(&path, b"[[sequence]]\nmoves = [\"\xff\"]\n").unwrap();
        let e = load(&path).unwrap_err().to_string();
        assert!(e.ends_with(":2: file: not UTF-8 text"), "{e}");
        assert_eq!(
            Forbid::parse("none").sequences().unwrap(),
            ForbiddenSequences::none()
        );
        assert_eq!(
            Forbid::parse("shuttle").sequences().unwrap(),
            ForbiddenSequences::shuttle()
        );
    }
}
