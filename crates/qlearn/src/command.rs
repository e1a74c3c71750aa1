//! Wheel commands in Khepera speed units.

use serde::{Deserialize, Serialize};

/// The largest wheel speed the Khepera I accepts, in speed units (about 1 m/s).
pub const MAX_SPEED: i16 = 127;

/// A differential-drive command: one integer speed per wheel in Khepera speed units
/// (1 unit = 1 encoder pulse per 10 ms = 8 mm/s), positive forwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct WheelCommand {
    /// Left wheel speed.
    pub left: i16,
    /// Right wheel speed.
    pub right: i16,
}

impl WheelCommand {
    /// Both wheels stopped.
    pub const STOP: Self = Self { left: 0, right: 0 };

    /// A command from two wheel speeds.
    pub const fn new(left: i16, right: i16) -> Self {
        Self { left, right }
    }

    /// The command with each wheel clamped to `[-max, max]`.
    pub fn clamped(self, max: i16) -> Self {
        Self {
            left: self.left.clamp(-max, max),
            right: self.right.clamp(-max, max),
        }
    }

    /// A command from real wheel speeds, rounded to the nearest unit and clamped to `[-max, max]`
    /// (a negative `max` counts as 0). NaN maps to 0 so that a faulty computation can never
    /// command full speed.
    pub fn from_f32(left: f32, right: f32, max: i16) -> Self {
        let max = max.max(0);
        let round = |v: f32| -> i16 {
            if v.is_nan() {
                0
            } else {
                libm::roundf(v.clamp(-f32::from(max), f32::from(max))) as i16
            }
        };
        Self {
            left: round(left),
            right: round(right),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_and_clamping() {
        assert_eq!(
            WheelCommand::from_f32(2.4, -2.6, 10),
            WheelCommand::new(2, -3)
        );
        assert_eq!(
            WheelCommand::from_f32(99.0, -99.0, 10),
            WheelCommand::new(10, -10)
        );
        assert_eq!(
            WheelCommand::from_f32(f32::NAN, 1.0, 10),
            WheelCommand::new(0, 1)
        );
        assert_eq!(
            WheelCommand::new(300, -300).clamped(127),
            WheelCommand::new(127, -127)
        );
    }
}
