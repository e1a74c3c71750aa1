//! The Braitenberg vehicle of the paper's figure 3, the benchmark of every experiment.

use crate::command::WheelCommand;
use crate::learner::Controller;
use crate::situation::Situation;

/// The obstacle-avoidance vehicle of the Khepera commercial package (figure 3):
/// `a_r = c1·i1 + c2·i2 + c3·i3 + 10`, `a_l = c3·i4 + c2·i5 + c1·i6 + 10`.
///
/// An obstacle on the left (sensors 1-3) slows the right wheel, which turns the robot right,
/// away from it; the back sensors are not used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Braitenberg {
    /// Weights `c1`, `c2`, `c3` (paper: -17, -11, -7).
    pub weights: [f32; 3],
    /// Offset: the cruising speed with nothing in sight (paper: 10).
    pub offset: f32,
}

impl Default for Braitenberg {
    fn default() -> Self {
        Self {
            weights: [-17.0, -11.0, -7.0],
            offset: 10.0,
        }
    }
}

impl Braitenberg {
    /// The command of figure 3 for `situation`, rounded to whole speed units.
    pub fn command(&self, s: &Situation) -> WheelCommand {
        let [c1, c2, c3] = self.weights;
        let right = c1 * s[0] + c2 * s[1] + c3 * s[2] + self.offset;
        let left = c3 * s[3] + c2 * s[4] + c1 * s[5] + self.offset;
        WheelCommand::from_f32(left, right, i16::MAX)
    }
}

impl Controller for Braitenberg {
    fn decide(&mut self, situation: &Situation) -> WheelCommand {
        self.command(situation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cruises_with_nothing_in_sight() {
        assert_eq!(
            Braitenberg::default().command(&[0.0; 8]),
            WheelCommand::new(10, 10)
        );
    }

    #[test]
    fn figure_3_weights() {
        let b = Braitenberg::default();
        // Obstacle on the left: the right wheel slows (and reverses), the robot turns right.
        assert_eq!(
            b.command(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            WheelCommand::new(10, -7)
        );
        assert_eq!(
            b.command(&[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            WheelCommand::new(10, -1)
        );
        assert_eq!(
            b.command(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            WheelCommand::new(10, 3)
        );
        // Mirror image on the right.
        assert_eq!(
            b.command(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0]),
            WheelCommand::new(3, 10)
        );
        assert_eq!(
            b.command(&[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
            WheelCommand::new(-7, 10)
        );
        // Back sensors play no part.
        assert_eq!(
            b.command(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0]),
            WheelCommand::new(10, 10)
        );
        // Everything in front: both wheels reverse at -25.
        assert_eq!(b.command(&[1.0; 8]), WheelCommand::new(-25, -25));
    }
}
