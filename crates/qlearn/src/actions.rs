//! The discrete action set of the look-up-table learners (section 2.2: 5 speeds per motor).

use crate::command::WheelCommand;
use crate::rng::SplitRng;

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

/// Highest speed rank of a wheel (ranks index [`SPEEDS`]).
const TOP_RANK: f32 = (SPEEDS.len() - 1) as f32;

/// The largest of the 25 values of a row of Q values, one per action.
///
/// Five interleaved maxima rather than one fold: `max` is associative and commutative, so the
/// result is the same, but the five chains run in parallel (this is the inner loop of every
/// tabular update, eleven times per Dyna-Q move).
pub fn row_max(row: &[f32; ACTIONS]) -> f32 {
    let mut lanes = [f32::NEG_INFINITY; SPEEDS.len()];
    for chunk in row.chunks_exact(SPEEDS.len()) {
        for (lane, &q) in lanes.iter_mut().zip(chunk) {
            *lane = lane.max(q);
        }
    }
    lanes.into_iter().fold(f32::NEG_INFINITY, f32::max)
}

/// The greedy action of a row of Q values: an argmax, ties broken uniformly at random from
/// `rng` (a draw is made only when there is more than one maximum), so that a fresh row's
/// greedy action is uniformly random. The stop action if no value is the maximum (a NaN).
pub fn greedy(row: &[f32; ACTIONS], rng: &mut SplitRng) -> usize {
    let best = row_max(row);
    let ties = row.iter().filter(|&&q| q == best).count() as u32;
    let mut pick = if ties > 1 { rng.below(ties) } else { 0 };
    for (action, &q) in row.iter().enumerate() {
        if q == best {
            if pick == 0 {
                return action;
            }
            pick -= 1;
        }
    }
    index(WheelCommand::STOP).unwrap_or(0)
}

/// Section 2.2's exploration applied to `action`: uniform noise of half-width `width` (in speed
/// ranks) from `rng` is added to each wheel's speed rank independently (left first); each sum is
/// rounded to the nearest rank and clamped to 0..=4. Both draws happen whatever the width.
///
/// The paper adds the noise to "the action" (`a* = a + Δa`); per-wheel ranks are the action's
/// natural order (neighbouring ranks are neighbouring speeds), the 0..24 index is not.
pub fn explore(action: usize, width: f32, rng: &mut SplitRng) -> usize {
    let per_wheel = SPEEDS.len();
    let mut rank = |r: usize| -> usize {
        let noisy = r as f32 + rng.symmetric(width);
        // A NaN (from a NaN width) survives the clamp and casts to rank 0.
        libm::roundf(noisy).clamp(0.0, TOP_RANK) as usize
    };
    let left = rank(action % ACTIONS / per_wheel);
    let right = rank(action % per_wheel);
    left * per_wheel + right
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
