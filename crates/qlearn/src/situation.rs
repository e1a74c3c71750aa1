//! The robot's perception: eight proximity readings in [0, 1].

use crate::error::InputError;

/// Number of infra-red proximity sensors on a Khepera I.
pub const SENSORS: usize = 8;

/// One reading of the eight proximity sensors, each a real in [0, 1] (0: nothing in range,
/// 1: obstacle very close), indexed by paper number minus one: 0-5 are the front six from left
/// to right, 6 the back right and 7 the back left sensor.
pub type Situation = [f32; SENSORS];

/// Checks that every reading is a finite number in [0, 1].
///
/// Learners assume valid input on their hot path; callers that take readings from outside
/// (a serial robot, Python) check them here first.
pub fn check_situation(situation: &Situation) -> Result<(), InputError> {
    for (index, &value) in situation.iter().enumerate() {
        if value.is_nan() {
            return Err(InputError::NotANumber { index });
        }
        if !(0.0..=1.0).contains(&value) {
            return Err(InputError::OutOfRange { index, value });
        }
    }
    Ok(())
}

/// Sum of the eight readings (the quantity the reinforcement function compares move to move).
pub fn total(situation: &Situation) -> f32 {
    situation.iter().sum()
}

/// The largest reading: the nearest approach to an obstacle.
pub fn nearest(situation: &Situation) -> f32 {
    situation.iter().copied().fold(0.0, f32::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn valid_readings_pass() {
        assert_eq!(
            check_situation(&[0.0, 0.5, 1.0, 0.2, 0.0, 0.0, 0.0, 0.0]),
            Ok(())
        );
    }

    #[test]
    fn nan_and_out_of_range_are_named() {
        let mut s = [0.0; SENSORS];
        s[3] = f32::NAN;
        assert_eq!(
            check_situation(&s),
            Err(InputError::NotANumber { index: 3 })
        );
        s[3] = 1.5;
        assert_eq!(
            check_situation(&s),
            Err(InputError::OutOfRange {
                index: 3,
                value: 1.5
            })
        );
        s[3] = -0.1;
        assert_eq!(
            check_situation(&s),
            Err(InputError::OutOfRange {
                index: 3,
                value: -0.1
            })
        );
    }

    #[test]
    fn total_and_nearest() {
        let s = [0.1, 0.2, 0.3, 0.0, 0.0, 0.0, 0.0, 0.9];
        assert!((total(&s) - 1.5).abs() < 1e-6);
        assert_eq!(nearest(&s), 0.9);
    }
}
