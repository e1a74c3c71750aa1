//! The kind of motion each of the 25 actions makes, which decides its statistical cluster.

use serde::{Deserialize, Serialize};

use crate::actions;

/// The direction of a two-wheel command, judged by the signs of its wheel speeds.
///
/// Of the 25 actions: 8 forward (no wheel backwards, at least one forwards: straight, arcs and
/// pivots about a stopped wheel), 8 backward (the mirror image), 8 rotations (wheels in
/// opposite directions, with or without drift) and the stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Motion {
    /// Both wheel speeds >= 0, at least one > 0: every point of the robot moves forwards.
    Forward,
    /// Both wheel speeds <= 0, at least one < 0.
    Backward,
    /// One wheel forwards, the other backwards.
    Rotation,
    /// Both wheels stopped.
    Stop,
}

impl Motion {
    /// The motion of action index `action` (wrapping past 24).
    pub fn of(action: usize) -> Self {
        let c = actions::command(action);
        match (c.left.signum(), c.right.signum()) {
            (0, 0) => Self::Stop,
            (l, r) if l >= 0 && r >= 0 => Self::Forward,
            (l, r) if l <= 0 && r <= 0 => Self::Backward,
            _ => Self::Rotation,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::actions::ACTIONS;
    use crate::command::WheelCommand;

    fn of(left: i16, right: i16) -> Motion {
        Motion::of(actions::index(WheelCommand::new(left, right)).expect("a grid action"))
    }

    #[test]
    fn classification() {
        assert_eq!(of(10, 10), Motion::Forward);
        assert_eq!(of(10, 0), Motion::Forward);
        assert_eq!(of(0, 5), Motion::Forward);
        assert_eq!(of(-5, -10), Motion::Backward);
        assert_eq!(of(0, -10), Motion::Backward);
        assert_eq!(of(10, -10), Motion::Rotation);
        assert_eq!(of(10, -5), Motion::Rotation);
        assert_eq!(of(-5, 5), Motion::Rotation);
        assert_eq!(of(0, 0), Motion::Stop);
        let count = |m| (0..ACTIONS).filter(|&a| Motion::of(a) == m).count();
        assert_eq!(
            [
                count(Motion::Forward),
                count(Motion::Backward),
                count(Motion::Rotation),
                count(Motion::Stop)
            ],
            [8, 8, 8, 1]
        );
    }
}
