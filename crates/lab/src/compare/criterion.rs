//! The objective learning criterion and the indicators it judges, pooled over the test runs.

use qlearn::Indicators;
use serde::{Deserialize, Serialize};

use crate::error::LabError;

/// The objective learning criterion.
///
/// The defaults, and why:
///
/// - `every = 50` learning moves between tests: 1/100 of the default budget and half the
///   fastest learning time the paper reports (Q-KOHON, 100 moves), so that the resolution of
///   the moves-to-learn measure is finer than every difference the paper claims;
/// - `test_moves = 50` avoidance moves from each start pose (250 pooled moves in the 5-start
///   `a4` arena): enough encounters per start (typically 5-15) for the ratios to mean
///   something, and a 250-move pool makes a 0.02 threshold equal to 5 collisions;
/// - `max_collisions = 0.02`: "no more collisions", allowing the occasional one that the
///   Braitenberg benchmark also has (the paper's figure 14: even its benchmark collides);
/// - `min_positive = 0.05`: the paper's "minimum number of positive rewards" exists to reject
///   the behaviour "that consists in stopping far from any obstacle", whose L+ is 0; any small
///   positive floor does that, and 0.05 (one avoidance move in 20 rewarded) rejects it without
///   requiring the robot to be good at a reward it is not asked to maximise per move.
///
/// - `min_travel = 0.5`: the mean net forward distance per test run must be at least half the
///   Braitenberg vehicle's (figure 3) in the same test: the same arena, start poses, session
///   seeds and test length ([`travel_reference`](super::travel_reference)). Section 3.5's
///   experimenter judged obstacle *avoidance* by eye, and section 8 names the behaviour the
///   other two thresholds cannot reject: move toward an obstacle, back off before the collision
///   threshold, repeat, which "maximises rewards" with no collision and no travel. Travel is
///   judged relative to the hand-designed avoider, not in millimetres, so that it means the
///   same in every arena and test length. One half is the midpoint between the shuttle (net
///   travel about 0) and the benchmark (1): a learner that avoids obstacles while moving on
///   covers as much ground as the vehicle up to its coarser one-bit sensor coding (section
///   3.5: "the performances after learning are not perfect"); a learner that keeps less than
///   half has spent most of the test not going anywhere. `min_travel = 0` drops the
///   requirement (the criterion of L- and L+ alone).
///
/// L+ and L- are over the pooled test moves (sums of R+ and R- over every start, divided by the
/// sum of the avoidance moves). The net forward distance is the signed odometry along the
/// robot's heading, summed over every control step of the test run, both behaviours
/// ([`qlearn::Indicators::distance_mm`]): a move backwards counts negative, a turn on the spot
/// zero, so a shuttle scores about 0 whatever its speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriterionConfig {
    /// Real learning moves between two tests (E).
    pub every: u32,
    /// Avoidance moves of the test from each start pose (T).
    pub test_moves: u32,
    /// A test passes only if its pooled L- is at most this.
    pub max_collisions: f32,
    /// A test passes only if its pooled L+ is at least this.
    pub min_positive: f32,
    /// A test passes only if its mean net forward distance per run is at least this share of
    /// the Braitenberg vehicle's in the same test; 0 drops the requirement.
    pub min_travel: f32,
}

impl Default for CriterionConfig {
    fn default() -> Self {
        Self {
            every: 50,
            test_moves: 50,
            max_collisions: 0.02,
            min_positive: 0.05,
            min_travel: 0.5,
        }
    }
}

impl CriterionConfig {
    /// Whether a test with these pooled indicators passes, `reference_mm` being the
    /// Braitenberg vehicle's mean net forward distance per run in the same test (ignored when
    /// `min_travel` is 0).
    pub fn passes(&self, test: &Pooled, reference_mm: f32) -> bool {
        test.avoidance_moves > 0
            && test.l_minus() <= self.max_collisions
            && test.l_plus() >= self.min_positive
            && self.travels(test, reference_mm)
    }

    /// Whether a test meets the travel requirement alone.
    pub fn travels(&self, test: &Pooled, reference_mm: f32) -> bool {
        self.min_travel == 0.0 || test.distance_per_run_mm() >= self.min_travel * reference_mm
    }

    /// The index of the first passing test of a sequence, if any.
    pub fn first_pass<'a>(
        &self,
        tests: impl IntoIterator<Item = &'a Pooled>,
        reference_mm: f32,
    ) -> Option<usize> {
        tests.into_iter().position(|t| self.passes(t, reference_mm))
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LabError> {
        let bad = |field, reason: &str| {
            Err(LabError::Config {
                field,
                reason: reason.to_string(),
            })
        };
        if self.every == 0 {
            return bad("every", "must be at least 1");
        }
        if self.test_moves == 0 {
            return bad("test-moves", "must be at least 1");
        }
        if !(0.0..=1.0).contains(&self.max_collisions) {
            return bad("max-collisions", "must be within [0, 1]");
        }
        if !(0.0..=1.0).contains(&self.min_positive) {
            return bad("min-positive", "must be within [0, 1]");
        }
        if !(0.0..=1.0).contains(&self.min_travel) {
            return bad(
                "min-travel",
                "must be within [0, 1] (a share of the Braitenberg vehicle's travel)",
            );
        }
        Ok(())
    }
}

/// Indicators pooled over the test runs from every start pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Pooled {
    /// Test runs pooled.
    pub runs: u32,
    /// Avoidance moves.
    pub avoidance_moves: u32,
    /// Control steps, both behaviours.
    pub steps: u64,
    /// Avoidance moves reinforced +1.
    pub positive: u32,
    /// Avoidance moves reinforced -1.
    pub negative: u32,
    /// Encounters.
    pub encounters: u32,
    /// Nearest approaches summed over encounters.
    pub nearest_sum: f32,
    /// Net forward travel summed over the runs, mm.
    pub distance_mm: f32,
    /// Net forward travel summed over the runs up to each run's middle avoidance move
    /// ([`Pooled::half_moves`]), or its end if it stopped before, mm: the first half of the
    /// test's distance curve, for the behaviour class.
    pub distance_half_mm: f32,
    /// With a reflex: the avoidance moves the reflex, not the learner, chose (0 in a test of
    /// the learner alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_moves: Option<u32>,
}

impl Pooled {
    /// The avoidance move that ends the first half of a test run of `test_moves` moves.
    pub fn half_moves(test_moves: u32) -> u32 {
        test_moves.div_ceil(2)
    }

    /// Adds one run's indicators, `half_mm` being its net travel at its middle avoidance move.
    pub fn add(&mut self, i: &Indicators, half_mm: f32) {
        self.runs += 1;
        self.distance_half_mm += half_mm;
        self.avoidance_moves += i.avoidance_moves;
        self.steps += u64::from(i.steps);
        self.positive += i.positive;
        self.negative += i.negative;
        self.encounters += i.encounters;
        self.nearest_sum += i.nearest_sum();
        self.distance_mm += i.distance_mm;
    }

    /// With a reflex: the share of the avoidance moves it chose.
    pub fn reflex_share(&self) -> Option<f32> {
        self.reflex_moves
            .map(|n| ratio(n as f32, self.avoidance_moves))
    }

    /// Pooled L+.
    pub fn l_plus(&self) -> f32 {
        ratio(self.positive as f32, self.avoidance_moves)
    }

    /// Pooled L-.
    pub fn l_minus(&self) -> f32 {
        ratio(self.negative as f32, self.avoidance_moves)
    }

    /// Pooled G: the mean nearest approach per encounter.
    pub fn g(&self) -> f32 {
        ratio(self.nearest_sum, self.encounters)
    }

    /// The mean distance covered per test run, mm.
    pub fn distance_per_run_mm(&self) -> f32 {
        ratio(self.distance_mm, self.runs)
    }

    /// The mean distance covered per test run in its first and its second half, mm.
    pub fn halves_per_run_mm(&self) -> (f32, f32) {
        let first = ratio(self.distance_half_mm, self.runs);
        (first, self.distance_per_run_mm() - first)
    }
}

fn ratio(x: f32, n: u32) -> f32 {
    if n == 0 { 0.0 } else { x / n as f32 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pooled(moves: u32, positive: u32, negative: u32) -> Pooled {
        Pooled {
            runs: 5,
            distance_mm: 500.0,
            avoidance_moves: moves,
            positive,
            negative,
            ..Pooled::default()
        }
    }

    #[test]
    fn the_first_passing_test_is_found() {
        let c = CriterionConfig {
            min_travel: 0.0,
            ..CriterionConfig::default()
        };
        let tests = [
            pooled(250, 100, 30), // L- 0.12: collides
            pooled(250, 0, 0),    // L+ 0: the do-nothing policy
            pooled(250, 12, 6),   // L- 0.024 > 0.02
            pooled(250, 13, 5),   // L- 0.02, L+ 0.052: passes
            pooled(250, 200, 0),  // passes too, but later
        ];
        assert_eq!(c.first_pass(&tests, 0.0), Some(3));
        assert!(!c.passes(&pooled(250, 12, 0), 0.0), "L+ 0.048 < 0.05");
        assert!(c.passes(&pooled(250, 13, 0), 0.0));
        assert!(
            !c.passes(&Pooled::default(), 0.0),
            "a test without avoidance moves never passes"
        );
    }

    #[test]
    fn a_learner_that_never_passes_is_never_learned() {
        let c = CriterionConfig::default();
        let tests = [pooled(250, 100, 30), pooled(250, 0, 0), pooled(250, 90, 6)];
        assert_eq!(c.first_pass(&tests, 100.0), None);
        let strict = CriterionConfig {
            max_collisions: 0.0,
            ..c
        };
        assert_eq!(
            strict.first_pass(&[pooled(250, 90, 1), pooled(250, 90, 0)], 100.0),
            Some(1)
        );
    }

    #[test]
    fn travel_is_judged_against_the_reference() {
        // 500 mm over 5 runs: 100 mm per run.
        let test = pooled(250, 90, 0);
        let c = CriterionConfig::default();
        assert!(c.passes(&test, 200.0), "100 mm is half of 200");
        assert!(!c.passes(&test, 201.0), "100 mm is less than half of 201");
        let old = CriterionConfig {
            min_travel: 0.0,
            ..c
        };
        assert!(old.passes(&test, 1e9), "min_travel 0 ignores travel");
        let backwards = Pooled {
            distance_mm: -500.0,
            ..test
        };
        assert!(old.passes(&backwards, 100.0));
        assert!(!c.passes(&backwards, 100.0));
    }
}
