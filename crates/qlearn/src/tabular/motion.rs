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

/// How [`Motion::of`]'s classes are drawn, which decides which actions have statistical
/// clusters (section 3.3: "it is not legitimate to have cluster associated with rotational
/// actions").
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MotionRule {
    /// By the signs of the wheel speeds ([`Motion::of`]): 8 forward, 8 backward, 8 rotations
    /// (wheels in opposite directions, with or without drift) and the stop.
    #[default]
    WheelSigns,
    /// By the sign of the mean wheel speed: only the spins on the spot (equal and opposite
    /// speeds) are rotations; the drifting rotations join the forward or backward actions:
    /// 10 forward, 10 backward, 4 rotations and the stop.
    NetTranslation,
}

impl MotionRule {
    /// The motion of action index `action` (wrapping past 24) under this rule.
    pub fn motion(self, action: usize) -> Motion {
        match self {
            Self::WheelSigns => Motion::of(action),
            Self::NetTranslation => {
                let c = actions::command(action);
                match (c.left + c.right).signum() {
                    1 => Motion::Forward,
                    -1 => Motion::Backward,
                    _ if c.left == 0 => Motion::Stop,
                    _ => Motion::Rotation,
                }
            }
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
        assert_eq!(counts(MotionRule::WheelSigns), [8, 8, 8, 1]);
    }

    /// How many of the 25 actions are forward, backward, rotations and the stop under `rule`.
    fn counts(rule: MotionRule) -> [usize; 4] {
        [
            Motion::Forward,
            Motion::Backward,
            Motion::Rotation,
            Motion::Stop,
        ]
        .map(|m| (0..ACTIONS).filter(|&a| rule.motion(a) == m).count())
    }

    #[test]
    fn net_translation_keeps_only_spins_as_rotations() {
        let rule = MotionRule::NetTranslation;
        let of = |l, r| rule.motion(actions::index(WheelCommand::new(l, r)).expect("grid"));
        assert_eq!(of(10, -5), Motion::Forward);
        assert_eq!(of(-5, 10), Motion::Forward);
        assert_eq!(of(-10, 5), Motion::Backward);
        assert_eq!(of(10, 0), Motion::Forward);
        assert_eq!(of(10, -10), Motion::Rotation);
        assert_eq!(of(-5, 5), Motion::Rotation);
        assert_eq!(of(0, 0), Motion::Stop);
        assert_eq!(counts(rule), [10, 10, 4, 1]);
        for a in 0..ACTIONS {
            assert_eq!(MotionRule::WheelSigns.motion(a), Motion::of(a));
        }
    }
}
