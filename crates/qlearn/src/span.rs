//! How long a phase of a run lasts.

/// How long a phase of a run lasts: until `moves` avoidance moves are made, or `max_steps`
/// control steps have passed (a controller that stops far from every obstacle makes no
/// avoidance move at all and would otherwise never finish).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Span {
    /// Avoidance moves the phase asks for.
    pub moves: u32,
    /// Control steps it may take at most.
    pub max_steps: u64,
}

impl Span {
    /// `moves` avoidance moves, giving up after `max_steps_per_move` control steps per move
    /// plus 1,000: the limit of every phase that asks for avoidance moves (learning, the test
    /// after it, the learned criterion's tests).
    pub const fn moves(moves: u32, max_steps_per_move: u32) -> Self {
        Self {
            moves,
            max_steps: moves as u64 * max_steps_per_move as u64 + 1_000,
        }
    }

    /// Exactly `steps` control steps, however many avoidance moves they make.
    pub const fn steps(steps: u64) -> Self {
        Self {
            moves: u32::MAX,
            max_steps: steps,
        }
    }

    /// Whether a phase that made `moves` avoidance moves in `steps` control steps is over.
    pub const fn over(&self, moves: u32, steps: u64) -> bool {
        moves >= self.moves || steps >= self.max_steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_phase_ends_at_its_moves_or_at_its_step_limit() {
        let span = Span::moves(300, 50);
        assert_eq!(span.max_steps, 16_000);
        assert!(!span.over(299, 15_999));
        assert!(span.over(300, 10));
        assert!(span.over(0, 16_000));
        let steps = Span::steps(3);
        assert!(!steps.over(2, 2));
        assert!(steps.over(3, 3));
        assert_eq!(
            Span::moves(u32::MAX, u32::MAX).max_steps,
            u64::from(u32::MAX) * u64::from(u32::MAX) + 1_000,
            "no overflow"
        );
    }
}
