//! The two-behaviour arbitration of the paper's section 1.1.

use serde::{Deserialize, Serialize};

use crate::command::WheelCommand;
use crate::situation::Situation;

/// Which behaviour acts in a control step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Behaviour {
    /// The higher-priority behaviour: nothing detected, move forward.
    Forward,
    /// Something detected: the avoidance module (learned or benchmark) acts. Only these moves
    /// count as iterations.
    Avoidance,
}

/// Chooses between moving forward and avoiding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Arbiter {
    /// A sensor "detects" an obstacle at or above this reading. 0.2, the threshold the paper
    /// uses to code a sensor as 1 bit (section 2.2).
    pub detection_threshold: f32,
    /// The forward behaviour's command. Default 10 units per wheel (80 mm/s), the offset of the
    /// Braitenberg vehicle of figure 3, so both behaviours cruise at the same speed.
    pub forward: WheelCommand,
}

impl Default for Arbiter {
    fn default() -> Self {
        Self {
            detection_threshold: 0.2,
            forward: WheelCommand::new(10, 10),
        }
    }
}

impl Arbiter {
    /// The behaviour that acts in `situation`.
    pub fn behaviour(&self, situation: &Situation) -> Behaviour {
        if situation.iter().any(|&v| v >= self.detection_threshold) {
            Behaviour::Avoidance
        } else {
            Behaviour::Forward
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_only_when_nothing_detected() {
        let a = Arbiter::default();
        assert_eq!(a.behaviour(&[0.0; 8]), Behaviour::Forward);
        assert_eq!(a.behaviour(&[0.19; 8]), Behaviour::Forward);
        let mut s = [0.0; 8];
        s[7] = 0.2;
        assert_eq!(a.behaviour(&s), Behaviour::Avoidance);
        s[7] = 0.0;
        s[0] = 0.9;
        assert_eq!(a.behaviour(&s), Behaviour::Avoidance);
    }
}
