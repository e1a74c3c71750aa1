//! What the lab's integration tests share: the section 8 shuttle as a fixed controller.

use qlearn::{Controller, Situation, WheelCommand};

/// The avoidance module of the section 8 shuttle: never turns; straight away from whichever
/// end senses more (the six front readings or the two back ones) at half tabular speed, until
/// the forward behaviour takes over and drives to the obstacle again.
pub struct Shuttle;

impl Controller for Shuttle {
    fn decide(&mut self, s: &Situation) -> WheelCommand {
        let front: f32 = s[..6].iter().sum::<f32>() / 6.0;
        let back: f32 = s[6..].iter().sum::<f32>() / 2.0;
        let speed = if back > front { 5 } else { -5 };
        WheelCommand::new(speed, speed)
    }
}
