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
