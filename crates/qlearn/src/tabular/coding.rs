//! The 1-bit-per-sensor situation coding of the paper's section 2.2.

use crate::actions::ACTIONS;
use crate::situation::{SENSORS, Situation};

/// A reading at or above this sets its sensor's bit. The paper: "each sensor value is coded as
/// 1 bit (the threshold is 0.2). If the measured value is below the threshold then the sensor
/// bit value is 0, otherwise it is 1". It equals [`crate::Arbiter`]'s default detection
/// threshold, so the avoidance module only ever sees situations with at least one bit set.
pub const THRESHOLD: f32 = 0.2;

/// Number of coded situations: 2^8.
pub const SITUATIONS: usize = 1 << SENSORS;

/// Number of entries of the look-up table: 256 situations × 25 actions = 6,400 (figure 9).
pub const ENTRIES: usize = SITUATIONS * ACTIONS;

/// The bits of the two back sensors (paper #7 and #8, indices 6 and 7).
pub const BACK_BITS: u8 = 0b1100_0000;

/// The code of `situation`: bit `k` is set when sensor `k` (paper #k+1) reads at least
/// [`THRESHOLD`]. A NaN reading codes as 0, like "nothing in range".
pub fn situation_code(situation: &Situation) -> u8 {
    situation.iter().enumerate().fold(0, |code, (k, &v)| {
        if v >= THRESHOLD {
            code | (1 << k)
        } else {
            code
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Arbiter;

    #[test]
    fn threshold_matches_the_arbiter() {
        assert_eq!(THRESHOLD, Arbiter::default().detection_threshold);
    }

    #[test]
    fn bits_follow_sensor_indices() {
        assert_eq!(situation_code(&[0.0; 8]), 0);
        assert_eq!(situation_code(&[0.19; 8]), 0);
        assert_eq!(situation_code(&[0.2; 8]), 0xFF);
        assert_eq!(
            situation_code(&[0.9, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 1.0]),
            0b1000_1001
        );
        assert_eq!(
            situation_code(&[f32::NAN, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            0b10
        );
        assert_eq!(ENTRIES, 6_400);
    }
}
