//! Errors of the no_std core.

/// A sensor vector or command that a learner cannot take.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum InputError {
    /// A sensor reading is NaN.
    #[error("sensor {index} (paper #{}) is NaN", index + 1)]
    NotANumber {
        /// Zero-based sensor index.
        index: usize,
    },
    /// A sensor reading is outside [0, 1].
    #[error("sensor {index} (paper #{}) reads {value}, outside [0, 1]", index + 1)]
    OutOfRange {
        /// Zero-based sensor index.
        index: usize,
        /// The offending value.
        value: f32,
    },
}

/// A list of forbidden sequences that does not fit [`crate::Forbidden`]'s capacity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ForbiddenError {
    /// More sequences than the capacity.
    #[error("more than {max} forbidden sequences")]
    TooMany {
        /// The capacity.
        max: usize,
    },
    /// A sequence longer than the capacity.
    #[error("forbidden sequence {} has {len} moves, more than {max}", sequence + 1)]
    TooLong {
        /// Zero-based index of the sequence.
        sequence: usize,
        /// Its length.
        len: usize,
        /// The capacity.
        max: usize,
    },
    /// An empty sequence (it would forbid every move).
    #[error("forbidden sequence {} is empty", sequence + 1)]
    Empty {
        /// Zero-based index of the sequence.
        sequence: usize,
    },
}
