//! The random avoidance baseline (figure 14's "random exploration behaviour").

use crate::actions;
use crate::command::WheelCommand;
use crate::learner::Controller;
use crate::rng::SplitRng;
use crate::situation::Situation;

/// Picks one of the 25 tabular actions uniformly at random at every avoidance move: what an
/// untrained look-up table does under full exploration.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RandomAvoider {
    rng: SplitRng,
}

impl RandomAvoider {
    /// A random controller drawing from `rng`.
    pub fn new(rng: SplitRng) -> Self {
        Self { rng }
    }
}

impl Controller for RandomAvoider {
    fn decide(&mut self, _situation: &Situation) -> WheelCommand {
        actions::command(self.rng.below(actions::ACTIONS as u32) as usize)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uses_every_action_and_nothing_else() {
        let mut c = RandomAvoider::new(SplitRng::from_seed(5));
        let mut seen = [0u32; actions::ACTIONS];
        for _ in 0..5_000 {
            let cmd = c.decide(&[0.5; 8]);
            seen[actions::index(cmd).expect("a tabular action")] += 1;
        }
        assert!(seen.iter().all(|&n| n > 100), "{seen:?}");
    }
}
