//! The text of a column's value, for the serializers that are human-readable (CSV).
//!
//! The `csv` crate writes floats by `ryu` (`0.0`, `1e16`); the project's files print them as
//! Rust's `Display` does (`0`, `10000000000000000`), which reads back to the same value. A
//! serializer that is not human-readable (a typed column store) gets the plain value.

use serde::Serializer;

/// An `f32`: its `Display` text, or the value.
pub(crate) fn real<S: Serializer>(v: &f32, s: S) -> Result<S::Ok, S::Error> {
    match s.is_human_readable() {
        true => s.collect_str(v),
        false => s.serialize_f32(*v),
    }
}

/// An optional `f32`: its `Display` text or an empty field, or the option.
pub(crate) fn real_or_empty<S: Serializer>(v: &Option<f32>, s: S) -> Result<S::Ok, S::Error> {
    match (s.is_human_readable(), v) {
        (true, Some(x)) => s.collect_str(x),
        (true, None) => s.serialize_str(""),
        (false, Some(x)) => s.serialize_some(x),
        (false, None) => s.serialize_none(),
    }
}

/// An optional count of moves: the count or `never`, or the option.
pub(crate) fn count_or_never<S: Serializer>(v: &Option<u32>, s: S) -> Result<S::Ok, S::Error> {
    match (s.is_human_readable(), v) {
        (true, Some(n)) => s.serialize_u32(*n),
        (true, None) => s.serialize_str("never"),
        (false, Some(n)) => s.serialize_some(n),
        (false, None) => s.serialize_none(),
    }
}
