//! The paper's indicators as incremental accumulators.

use serde::{Deserialize, Serialize};

use crate::arbitration::Behaviour;
use crate::reward::Reward;
use crate::situation::{Situation, nearest};

/// The running indicators of a run.
///
/// - `L+(t) = R+(t) / t` and `L-(t) = R-(t) / t` (section 2.2), where `t` counts the moves of
///   the avoidance module only and `R±` the moves among them reinforced ±1;
/// - `G(t) = DO(t) / t` (section 1.1), where `DO` sums one value per obstacle encounter: its
///   nearest approach, the largest sensor reading seen during the encounter (higher means
///   closer). An encounter is a maximal run of consecutive avoidance moves; the current one
///   counts with its maximum so far. Here `t` counts encounters, not moves: the paper's
///   figure 6 reads G ≈ 1.0 for the Braitenberg vehicle ("sensor value approximately equal to
///   1.0"), which a sum of one value per encounter divided by the number of moves (many per
///   encounter) could never reach. So G is the mean nearest approach per encounter;
/// - the distance covered: the net forward travel along the robot's heading over every move,
///   forward behaviour included, in millimetres. A robot that shuttles forwards and backwards
///   in front of an obstacle (the reward hack of section 8) covers almost none.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Indicators {
    /// Avoidance moves so far (`t`).
    pub avoidance_moves: u32,
    /// Control steps so far, both behaviours.
    pub steps: u32,
    /// Avoidance moves reinforced +1 (`R+`).
    pub positive: u32,
    /// Avoidance moves reinforced -1 (`R-`).
    pub negative: u32,
    /// Completed encounters' nearest approaches, summed.
    completed_nearest: f32,
    /// Nearest approach in the encounter under way, if any.
    current_nearest: Option<f32>,
    /// Encounters so far, the current one included.
    pub encounters: u32,
    /// Net forward travel, millimetres.
    pub distance_mm: f32,
}

impl Indicators {
    /// Fresh accumulators.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records one control step. `behaviour` is the one that acted, `before` the readings it
    /// acted on, `reward` the reinforcement of the move (ignored for forward moves) and
    /// `forward_mm` the net travel along the heading during the move.
    pub fn record(
        &mut self,
        behaviour: Behaviour,
        before: &Situation,
        reward: Reward,
        forward_mm: f32,
    ) {
        self.steps += 1;
        self.distance_mm += forward_mm;
        match behaviour {
            Behaviour::Forward => {
                if let Some(n) = self.current_nearest.take() {
                    self.completed_nearest += n;
                }
            }
            Behaviour::Avoidance => {
                self.avoidance_moves += 1;
                match reward {
                    Reward::Positive => self.positive += 1,
                    Reward::Negative => self.negative += 1,
                    Reward::Zero => {}
                }
                let n = nearest(before);
                self.current_nearest = Some(match self.current_nearest {
                    Some(m) => m.max(n),
                    None => {
                        self.encounters += 1;
                        n
                    }
                });
            }
        }
    }

    /// `L+(t)`; 0 before any avoidance move.
    pub fn l_plus(&self) -> f32 {
        ratio(self.positive as f32, self.avoidance_moves)
    }

    /// `L-(t)`; 0 before any avoidance move.
    pub fn l_minus(&self) -> f32 {
        ratio(self.negative as f32, self.avoidance_moves)
    }

    /// `G(t)`: the mean nearest approach per encounter; 0 before any encounter.
    pub fn g(&self) -> f32 {
        ratio(self.nearest_sum(), self.encounters)
    }

    /// `DO(t)`: the nearest approaches summed over encounters.
    pub fn nearest_sum(&self) -> f32 {
        self.completed_nearest + self.current_nearest.unwrap_or(0.0)
    }
}

fn ratio(count: f32, moves: u32) -> f32 {
    if moves == 0 {
        0.0
    } else {
        count / moves as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_max(v: f32) -> Situation {
        [0.0, 0.0, v, 0.0, 0.0, 0.0, 0.0, 0.0]
    }

    #[test]
    fn l_plus_and_l_minus_count_avoidance_moves_only() {
        let mut i = Indicators::new();
        i.record(Behaviour::Forward, &[0.0; 8], Reward::Positive, 16.0);
        assert_eq!((i.l_plus(), i.l_minus(), i.g()), (0.0, 0.0, 0.0));
        i.record(Behaviour::Avoidance, &with_max(0.5), Reward::Positive, 0.0);
        i.record(Behaviour::Avoidance, &with_max(0.9), Reward::Negative, -8.0);
        i.record(Behaviour::Avoidance, &with_max(0.3), Reward::Zero, 8.0);
        i.record(Behaviour::Avoidance, &with_max(0.3), Reward::Positive, 8.0);
        assert_eq!(i.avoidance_moves, 4);
        assert_eq!(i.steps, 5);
        assert_eq!(i.l_plus(), 0.5);
        assert_eq!(i.l_minus(), 0.25);
        assert_eq!(i.distance_mm, 24.0);
    }

    #[test]
    fn g_memorises_one_nearest_approach_per_encounter() {
        let mut i = Indicators::new();
        // Encounter 1: max 0.9 over three moves.
        for v in [0.4, 0.9, 0.6] {
            i.record(Behaviour::Avoidance, &with_max(v), Reward::Zero, 0.0);
        }
        i.record(Behaviour::Forward, &[0.0; 8], Reward::Zero, 16.0);
        // Encounter 2, still under way: max 0.5 so far.
        i.record(Behaviour::Avoidance, &with_max(0.5), Reward::Zero, 0.0);
        assert_eq!(i.encounters, 2);
        assert!((i.nearest_sum() - 1.4).abs() < 1e-6);
        assert!((i.g() - 1.4 / 2.0).abs() < 1e-6);
    }
}
