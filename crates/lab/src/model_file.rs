//! The model file format shared by the CLI and Python.
//!
//! A model file is, in order: the 8-byte magic `KHEPMODL`, the format version (u16, little
//! endian), the learner's kind as a length-prefixed UTF-8 name (u8 length), the payload length
//! (u32), the payload (the learner serialised with postcard) and a CRC-32 of everything before
//! it (u32). Every way a file can be wrong (not a model, another version, truncated, corrupted,
//! unknown learner, undecodable) is a distinct, clear error naming the file. Saving writes a
//! temporary file beside the target and renames it over, so a crash never leaves a half-written
//! model.
//!
//! In this version, Dyna-Q's payload holds its world model as the sorted list of the pairs it
//! has seen and its planning reading, and clustering's its two cluster rules. Files of another
//! version are refused with an error naming both versions.
//!
//! A model learned for another robot than the Khepera I names it after the learner's kind,
//! `KIND@ROBOT` (`qtable@epuck`); a Khepera I model's kind is the bare name, so its bytes are
//! those of every earlier build, and a file without a robot is a Khepera I's.
//!
//! Files are read through [`khepera_files::read_limited`] (regular files of at most
//! [`khepera_files::Limit::MODEL`]) and written through [`khepera_files::write_atomic`].

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use khepera_sim::RobotModel;

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"KHEPMODL";
/// The format version this build writes and reads (CHANGELOG.md says what each version
/// changed).
pub const FORMAT_VERSION: u16 = 3;

/// Why bytes are not a valid model file, or a model cannot be made into one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ModelFileError {
    /// The file does not start with [`MAGIC`].
    #[error("not a khepera-rl model file (bad magic bytes)")]
    NotAModel,
    /// The file is of another format version.
    #[error(
        "model format version {found} is not supported (this build reads version \
         {FORMAT_VERSION}){}",
        if *found < FORMAT_VERSION {
            "; it was written by an older build: train and save the learner again"
        } else {
            ""
        }
    )]
    Version {
        /// The version the file holds.
        found: u16,
    },
    /// The file ends early.
    #[error("truncated: the file ends ({len} bytes) inside the {part}")]
    Truncated {
        /// The file's length.
        len: usize,
        /// The part it ends in, e.g. `model payload`.
        part: &'static str,
    },
    /// The file is damaged: a checksum mismatch, bytes after the end, a payload that does not
    /// decode or decodes to settings no learner has.
    #[error("corrupted: {reason}")]
    Corrupted {
        /// What is wrong.
        reason: String,
    },
    /// The learner's name is none this build knows.
    #[error("unknown learner `{name}` in the model file")]
    UnknownLearner {
        /// The name the file holds.
        name: String,
    },
    /// The payload decodes, but to a configuration outside the bounds that keep one step of
    /// the learner within the control loop's budget, or with a value no learner can use
    /// (docs/LIMITS.md, "Learner configurations").
    #[error("the `{learner}` model's configuration is refused: {source}")]
    Config {
        /// The learner's kind name.
        learner: &'static str,
        /// The field, its value and its bound.
        source: qlearn::ConfigError,
    },
    /// The model could not be serialised, or is too large for the format.
    #[error("cannot encode the model: {reason}")]
    Encode {
        /// Why.
        reason: String,
    },
}

impl ModelFileError {
    /// A [`Self::Corrupted`] for `reason`.
    pub fn corrupted(reason: impl Into<String>) -> Self {
        Self::Corrupted {
            reason: reason.into(),
        }
    }
}

/// Serialises `model` of kind `kind` into the bytes of a model file.
pub fn encode<T: Serialize>(kind: &str, model: &T) -> Result<Vec<u8>, ModelFileError> {
    let payload = postcard::to_allocvec(model).map_err(|e| ModelFileError::Encode {
        reason: e.to_string(),
    })?;
    frame(kind, &payload)
}

/// The bytes of a model file of kind `kind` holding the already serialised `payload`.
pub fn frame(kind: &str, payload: &[u8]) -> Result<Vec<u8>, ModelFileError> {
    let encode = |reason: &str| ModelFileError::Encode {
        reason: reason.to_owned(),
    };
    let kind_len = u8::try_from(kind.len()).map_err(|_| encode("learner name too long"))?;
    let payload_len = u32::try_from(payload.len()).map_err(|_| encode("model too large"))?;
    let mut bytes = Vec::with_capacity(payload.len() + 32);
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.push(kind_len);
    bytes.extend_from_slice(kind.as_bytes());
    bytes.extend_from_slice(&payload_len.to_le_bytes());
    bytes.extend_from_slice(payload);
    let crc = crc32fast::hash(&bytes);
    bytes.extend_from_slice(&crc.to_le_bytes());
    Ok(bytes)
}

/// The kind field of a model learned for `robot`: the bare `kind` for the Khepera I,
/// `KIND@ROBOT` otherwise.
pub fn kind_for_robot(kind: &str, robot: RobotModel) -> String {
    if robot.is_default() {
        kind.to_owned()
    } else {
        format!("{kind}@{robot}")
    }
}

/// A kind field as the learner's kind and the robot it was learned for (no robot: the
/// Khepera I).
pub fn split_robot(field: &str) -> Result<(&str, RobotModel), ModelFileError> {
    match field.split_once('@') {
        None => Ok((field, RobotModel::Khepera1)),
        Some((kind, robot)) => robot
            .parse::<RobotModel>()
            .map(|r| (kind, r))
            .map_err(|e| ModelFileError::corrupted(format!("the model's robot: {e}"))),
    }
}

/// A model file's kind and payload, checked but not yet decoded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawModel<'a> {
    /// The learner's kind name.
    pub kind: &'a str,
    /// The postcard payload.
    pub payload: &'a [u8],
}

/// A cursor over a model file's bytes that reports where a truncated file ends.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, part: &'static str) -> Result<&'a [u8], ModelFileError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or(ModelFileError::Truncated {
                len: self.bytes.len(),
                part,
            })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn array<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], ModelFileError> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N, what)?);
        Ok(out)
    }
}

/// Splits and checks the bytes of a model file.
pub fn decode_raw(bytes: &[u8]) -> Result<RawModel<'_>, ModelFileError> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(ModelFileError::NotAModel);
    }
    let mut r = Reader {
        bytes,
        at: MAGIC.len(),
    };
    let version = u16::from_le_bytes(r.array("format version")?);
    if version != FORMAT_VERSION {
        return Err(ModelFileError::Version { found: version });
    }
    let [kind_len] = r.array("learner name length")?;
    let kind = std::str::from_utf8(r.take(usize::from(kind_len), "learner name")?)
        .map_err(|_| ModelFileError::corrupted("the learner name is not UTF-8"))?;
    let payload_len = u32::from_le_bytes(r.array("payload length")?) as usize;
    let payload = r.take(payload_len, "model payload")?;
    let body_end = r.at;
    let crc = u32::from_le_bytes(r.array("checksum")?);
    if r.at != bytes.len() {
        return Err(ModelFileError::corrupted(format!(
            "{} unexpected bytes after the checksum",
            bytes.len() - r.at
        )));
    }
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err(ModelFileError::corrupted("checksum mismatch"));
    }
    Ok(RawModel { kind, payload })
}

/// Decodes a checked payload.
pub fn decode_payload<T: DeserializeOwned>(raw: &RawModel<'_>) -> Result<T, ModelFileError> {
    postcard::from_bytes(raw.payload).map_err(|e| {
        ModelFileError::corrupted(format!("the `{}` model does not decode: {e}", raw.kind))
    })
}

/// Writes `bytes` to `path` atomically (see [`khepera_files::write_atomic`] for the rules:
/// links followed, special files refused, the mode kept, stale temporaries removed).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), khepera_files::FileError> {
    khepera_files::write_atomic(path, bytes)
}

/// Reads a whole model file: a regular file of at most [`khepera_files::Limit::MODEL`].
pub fn read(path: &Path) -> Result<Vec<u8>, khepera_files::FileError> {
    khepera_files::read_limited(path, khepera_files::Limit::MODEL)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_rides_on_the_kind_and_khepera_models_are_unchanged() {
        assert_eq!(kind_for_robot("qtable", RobotModel::Khepera1), "qtable");
        assert_eq!(kind_for_robot("qtable", RobotModel::Epuck), "qtable@epuck");
        assert_eq!(split_robot("som").unwrap(), ("som", RobotModel::Khepera1));
        assert_eq!(
            split_robot("som@epuck").unwrap(),
            ("som", RobotModel::Epuck)
        );
        let err = split_robot("som@khepera9").unwrap_err().to_string();
        assert!(err.contains("unknown robot model `khepera9`"), "{err}");
    }

    #[test]
    fn round_trip() {
        let bytes = encode("demo", &[1.5f32, -2.0, 3.25]).unwrap();
        let raw = decode_raw(&bytes).unwrap();
        assert_eq!(raw.kind, "demo");
        let back: [f32; 3] = decode_payload(&raw).unwrap();
        assert_eq!(back, [1.5, -2.0, 3.25]);
    }

    #[test]
    fn every_truncation_is_reported_as_such() {
        let bytes = encode("demo", &[7u32; 30]).unwrap();
        for len in MAGIC.len()..bytes.len() {
            let err = decode_raw(&bytes[..len]).unwrap_err();
            assert!(
                matches!(err, ModelFileError::Truncated { .. }),
                "{len}: {err}"
            );
            assert!(err.to_string().starts_with("truncated"), "{len}: {err}");
        }
        assert!(
            decode_raw(&bytes[..3])
                .unwrap_err()
                .to_string()
                .contains("not a khepera-rl model")
        );
    }

    #[test]
    fn every_flipped_byte_is_caught() {
        let bytes = encode("demo", &[7u32; 30]).unwrap();
        for i in 0..bytes.len() {
            let mut bad = bytes.clone();
            bad[i] ^= 0x10;
            assert!(decode_raw(&bad).is_err(), "flip at byte {i} went unnoticed");
        }
    }

    #[test]
    fn wrong_version_is_named() {
        let mut bytes = encode("demo", &1u8).unwrap();
        bytes[8] = 9;
        assert!(
            decode_raw(&bytes)
                .unwrap_err()
                .to_string()
                .contains("version 9 is not supported")
        );
    }

    #[test]
    fn an_older_version_is_named_with_advice() {
        let mut bytes = encode("dyna", &1u8).unwrap();
        bytes[8..10].copy_from_slice(&1u16.to_le_bytes());
        let err = decode_raw(&bytes).unwrap_err().to_string();
        assert!(
            err.contains("version 1 is not supported (this build reads version 3)"),
            "{err}"
        );
        assert!(err.contains("older build"), "{err}");
    }

    #[test]
    fn a_model_at_dev_zero_is_refused_without_reading_it() {
        let err = read(Path::new("/dev/zero")).unwrap_err().to_string();
        assert_eq!(err, "/dev/zero: is a character device, not a regular file");
    }

    #[test]
    fn a_failed_save_is_a_file_error_naming_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no/such/dir/m.kmodel");
        let err = write_atomic(&missing, b"x").unwrap_err();
        assert!(err.to_string().contains("no/such/dir/m.kmodel"), "{err}");
    }
}
