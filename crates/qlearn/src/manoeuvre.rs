//! What a wheel command does to the robot, in the coarse terms forbidden sequences are written
//! in.

use serde::{Deserialize, Serialize};

use crate::command::WheelCommand;

/// The manoeuvre a command performs: whichever of its translation (`left + right`) and its
/// rotation (`right - left`) is larger in size decides, so that a pivot on one wheel, which is
/// as much one as the other, counts as a translation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Manoeuvre {
    /// The centre advances more than the robot turns.
    Forward,
    /// The centre backs more than the robot turns.
    Backward,
    /// Turning counter-clockwise (right wheel faster) more than translating.
    TurnLeft,
    /// Turning clockwise (left wheel faster) more than translating.
    TurnRight,
    /// Both wheels stopped.
    Stop,
}

impl Manoeuvre {
    /// Every manoeuvre, in the order of [`Manoeuvre::name`]'s list.
    pub const ALL: [Self; 5] = [
        Self::Forward,
        Self::Backward,
        Self::TurnLeft,
        Self::TurnRight,
        Self::Stop,
    ];

    /// The manoeuvre `command` performs.
    pub fn of(command: WheelCommand) -> Self {
        let translation = i32::from(command.left) + i32::from(command.right);
        let rotation = i32::from(command.right) - i32::from(command.left);
        if rotation.abs() > translation.abs() {
            if rotation > 0 {
                Self::TurnLeft
            } else {
                Self::TurnRight
            }
        } else if translation > 0 {
            Self::Forward
        } else if translation < 0 {
            Self::Backward
        } else {
            Self::Stop
        }
    }

    /// The name used in forbidden-sequence files: `forward`, `backward`, `turn-left`,
    /// `turn-right`, `stop`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Forward => "forward",
            Self::Backward => "backward",
            Self::TurnLeft => "turn-left",
            Self::TurnRight => "turn-right",
            Self::Stop => "stop",
        }
    }

    /// The manoeuvre named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn of(left: i16, right: i16) -> Manoeuvre {
        Manoeuvre::of(WheelCommand::new(left, right))
    }

    #[test]
    fn the_larger_component_decides() {
        assert_eq!(of(10, 10), Manoeuvre::Forward);
        assert_eq!(of(10, 5), Manoeuvre::Forward);
        // A pivot on one wheel translates as much as it turns: a translation.
        assert_eq!(of(10, 0), Manoeuvre::Forward);
        assert_eq!(of(0, -5), Manoeuvre::Backward);
        assert_eq!(of(-10, -5), Manoeuvre::Backward);
        assert_eq!(of(-10, 10), Manoeuvre::TurnLeft);
        assert_eq!(of(-5, 10), Manoeuvre::TurnLeft);
        assert_eq!(of(10, -5), Manoeuvre::TurnRight);
        assert_eq!(of(5, -10), Manoeuvre::TurnRight);
        assert_eq!(of(0, 0), Manoeuvre::Stop);
    }

    #[test]
    fn names_round_trip() {
        for m in Manoeuvre::ALL {
            assert_eq!(Manoeuvre::from_name(m.name()), Some(m));
        }
        assert_eq!(Manoeuvre::from_name("left"), None);
    }
}
