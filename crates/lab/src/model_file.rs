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
//! Version 2 stores Dyna-Q's world model as the sorted list of the pairs it holds (version 1
//! stored an entry for each of the 6,400 pairs); version 3 adds Dyna-Q's planning reading and
//! clustering's two cluster rules to their payloads. Files of another version are refused
//! with an error naming both versions.

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::LabError;

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"KHEPMODL";
/// The format version this build writes and reads: 3 since Dyna-Q's and clustering's payloads
/// carry their reading options (2: Dyna-Q's world model became a sorted list of the pairs
/// seen).
pub const FORMAT_VERSION: u16 = 3;

/// Serialises `model` of kind `kind` into the bytes of a model file.
pub fn encode<T: Serialize>(kind: &str, model: &T) -> Result<Vec<u8>, String> {
    let payload =
        postcard::to_allocvec(model).map_err(|e| format!("cannot encode the model: {e}"))?;
    frame(kind, &payload)
}

/// The bytes of a model file of kind `kind` holding the already serialised `payload`.
pub fn frame(kind: &str, payload: &[u8]) -> Result<Vec<u8>, String> {
    let kind_len = u8::try_from(kind.len()).map_err(|_| "learner name too long".to_string())?;
    let payload_len = u32::try_from(payload.len()).map_err(|_| "model too large".to_string())?;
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
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "truncated: the file ends ({} bytes) inside the {what}",
                    self.bytes.len()
                )
            })?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N, what)?);
        Ok(out)
    }
}

/// Splits and checks the bytes of a model file.
pub fn decode_raw(bytes: &[u8]) -> Result<RawModel<'_>, String> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err("not a khepera-rl model file (bad magic bytes)".into());
    }
    let mut r = Reader {
        bytes,
        at: MAGIC.len(),
    };
    let version = u16::from_le_bytes(r.array("format version")?);
    if version != FORMAT_VERSION {
        let advice = if version < FORMAT_VERSION {
            "; it was written by an older build: train and save the learner again"
        } else {
            ""
        };
        return Err(format!(
            "model format version {version} is not supported (this build reads version \
             {FORMAT_VERSION}){advice}"
        ));
    }
    let [kind_len] = r.array("learner name length")?;
    let kind = std::str::from_utf8(r.take(usize::from(kind_len), "learner name")?)
        .map_err(|_| "corrupted: the learner name is not UTF-8".to_string())?;
    let payload_len = u32::from_le_bytes(r.array("payload length")?) as usize;
    let payload = r.take(payload_len, "model payload")?;
    let body_end = r.at;
    let crc = u32::from_le_bytes(r.array("checksum")?);
    if r.at != bytes.len() {
        return Err(format!(
            "corrupted: {} unexpected bytes after the checksum",
            bytes.len() - r.at
        ));
    }
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err("corrupted: checksum mismatch".into());
    }
    Ok(RawModel { kind, payload })
}

/// Decodes a checked payload.
pub fn decode_payload<T: DeserializeOwned>(raw: &RawModel<'_>) -> Result<T, String> {
    postcard::from_bytes(raw.payload)
        .map_err(|e| format!("corrupted: the `{}` model does not decode: {e}", raw.kind))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory, flushed and
/// synced, then renamed over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), LabError> {
    let io = |source| LabError::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        // Nothing half-written stays behind; the original file, if any, is untouched.
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Reads a whole file.
pub fn read(path: &Path) -> Result<Vec<u8>, LabError> {
    std::fs::read(path).map_err(|source| LabError::Io {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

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
            assert!(err.starts_with("truncated"), "{len}: {err}");
        }
        assert!(
            decode_raw(&bytes[..3])
                .unwrap_err()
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
                .contains("version 9 is not supported")
        );
    }

    #[test]
    fn an_older_version_is_named_with_advice() {
        let mut bytes = encode("dyna", &1u8).unwrap();
        bytes[8..10].copy_from_slice(&1u16.to_le_bytes());
        let err = decode_raw(&bytes).unwrap_err();
        assert!(
            err.contains("version 1 is not supported (this build reads version 3)"),
            "{err}"
        );
        assert!(err.contains("older build"), "{err}");
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.kmodel");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let missing = dir.path().join("no/such/dir/m.kmodel");
        assert!(matches!(
            write_atomic(&missing, b"x"),
            Err(LabError::Io { .. })
        ));
    }
}
