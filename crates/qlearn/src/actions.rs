//! The discrete action set of the look-up-table learners (section 2.2: 5 speeds per motor).

use crate::command::WheelCommand;

/// The five speeds per motor, in Khepera units: full and half speed backwards, stop, half and
/// full speed forwards. Full speed is 10 units (80 mm/s), the cruising speed of the Braitenberg
/// vehicle, so a learned move covers at most the ground a benchmark move does (16 mm in 200 ms).
pub const SPEEDS: [i16; 5] = [-10, -5, 0, 5, 10];

/// Number of discrete actions: 5 × 5.
pub const ACTIONS: usize = SPEEDS.len() * SPEEDS.len();

/// The command of action `index` (`index = 5·left + right`, each the rank of its speed in
/// [`SPEEDS`]). Indices at or past [`ACTIONS`] wrap.
pub const fn command(index: usize) -> WheelCommand {
    let index = index % ACTIONS;
    WheelCommand::new(SPEEDS[index / SPEEDS.len()], SPEEDS[index % SPEEDS.len()])
}

/// The rank of `speed` in [`SPEEDS`], if it is one of them.
pub fn speed_rank(speed: i16) -> Option<usize> {
    SPEEDS.iter().position(|&s| s == speed)
}

/// The action index of `command`, if both wheels use speeds of the set.
pub fn index(command: WheelCommand) -> Option<usize> {
    Some(speed_rank(command.left)? * SPEEDS.len() + speed_rank(command.right)?)
}

/// The action index nearest to `command`, wheel by wheel (ties go to the slower speed).
pub fn nearest_index(command: WheelCommand) -> usize {
    let rank = |v: i16| -> usize {
        let mut best = 0;
        for (i, &s) in SPEEDS.iter().enumerate() {
            if (s - v).unsigned_abs() < (SPEEDS[best] - v).unsigned_abs() {
                best = i;
            }
        }
        best
    };
    rank(command.left) * SPEEDS.len() + rank(command.right)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_and_command_are_inverse() {
        for i in 0..ACTIONS {
            assert_eq!(index(command(i)), Some(i));
            assert_eq!(nearest_index(command(i)), i);
        }
        assert_eq!(command(0), WheelCommand::new(-10, -10));
        assert_eq!(command(24), WheelCommand::new(10, 10));
        assert_eq!(command(12), WheelCommand::STOP);
    }

    #[test]
    fn off_grid_commands() {
        assert_eq!(index(WheelCommand::new(3, 10)), None);
        assert_eq!(
            nearest_index(WheelCommand::new(4, 9)),
            index(WheelCommand::new(5, 10)).unwrap()
        );
        assert_eq!(
            nearest_index(WheelCommand::new(-40, 40)),
            index(WheelCommand::new(-10, 10)).unwrap()
        );
    }
}
