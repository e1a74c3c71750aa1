//! A setting out of its range.

/// A setting out of its range or of the wrong kind, named as its keyword is.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("invalid setting `{field}`: {reason}")]
pub struct SettingsError {
    /// The setting's name (its field, and its keyword in Python).
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

impl SettingsError {
    /// The error of `field`.
    pub fn new(field: &'static str, reason: impl Into<String>) -> Self {
        Self {
            field,
            reason: reason.into(),
        }
    }

    /// An error unless `value` lies within `[min, max]`.
    pub(crate) fn within<T: PartialOrd + std::fmt::Display>(
        field: &'static str,
        value: T,
        min: T,
        max: T,
    ) -> Result<(), Self> {
        if value < min || value > max {
            return Err(Self::new(
                field,
                format!("must be from {min} to {max}, not {value}"),
            ));
        }
        Ok(())
    }

    /// An error unless `value` is at least 1.
    pub(crate) fn positive(field: &'static str, value: u32) -> Result<(), Self> {
        if value == 0 {
            return Err(Self::new(field, "must be at least 1"));
        }
        Ok(())
    }
}

impl From<SettingsError> for crate::error::LabError {
    fn from(e: SettingsError) -> Self {
        Self::Config {
            field: e.field,
            reason: e.reason,
        }
    }
}
