//! The behaviour classes of the paper's figure 47, read from a frozen test's distance curve.

use serde::Serialize;

use super::criterion::Pooled;

/// What a test's distance curve says the policy does (figure 47: "a predilection for moving
/// forward, or for moving backward, or for small movements, or for change in its policy").
///
/// The rule, on the test's distance curve (mean net forward distance per run against
/// avoidance moves) and `R`, the Braitenberg vehicle's mean distance per run in the same test:
///
/// - the curve is cut at its middle avoidance move ([`Pooled::half_moves`]); a half *goes
///   forward* if it covers at least [`SMALL_SHARE`] × R / 2 and *goes backward* if it covers at
///   most minus that;
/// - one half going forward and the other backward is [`TravelClass::Changes`] ("changes
///   policy": the curve turns round);
/// - otherwise the whole test decides: *mostly forward* if it covers at least
///   [`SMALL_SHARE`] × R, *mostly backward* if at most minus that, *small movements* in between.
///
/// [`SMALL_SHARE`] is 0.25, half the travel criterion's default share (0.5,
/// [`CriterionConfig::min_travel`](super::CriterionConfig::min_travel)): a test whose travel is
/// less than half of what the criterion asks is not going anywhere, whatever its wheels do; a
/// shuttle (forward to the obstacle, back, again) covers about 0 and is *small*. The classes do
/// not depend on `--min-travel`, so they describe a policy under either criterion. With R of
/// 0 mm or less the thresholds are 0: any net progress is *forward*. A curve that flattens (the
/// Braitenberg vehicle in `a4` covers its whole distance in the first half of a test and then
/// rests) is not *changes*: only one that turns round is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TravelClass {
    /// Mostly forward (figure 47 a).
    Forward,
    /// Mostly backward (figure 47 b).
    Backward,
    /// Small movements (figure 47 c), the shuttle of section 8 included.
    Small,
    /// Changes its policy during the test (figure 47 d): one half goes forward, the other
    /// backward.
    Changes,
}

/// The share of the reference's pace below which a half of the test is "small movements".
pub const SMALL_SHARE: f32 = 0.25;

impl TravelClass {
    /// Every class, in figure 47's order.
    pub const ALL: [Self; 4] = [Self::Forward, Self::Backward, Self::Small, Self::Changes];

    /// The class of `test`, `reference_mm` being the Braitenberg vehicle's mean net forward
    /// distance per run in the same test.
    pub fn of(test: &Pooled, reference_mm: f32) -> Self {
        let threshold = SMALL_SHARE * reference_mm.max(0.0);
        let direction = |mm: f32, threshold: f32| {
            if mm > 0.0 && mm >= threshold {
                Self::Forward
            } else if mm < 0.0 && mm <= -threshold {
                Self::Backward
            } else {
                Self::Small
            }
        };
        let (first, second) = test.halves_per_run_mm();
        match (
            direction(first, threshold / 2.0),
            direction(second, threshold / 2.0),
        ) {
            (Self::Forward, Self::Backward) | (Self::Backward, Self::Forward) => Self::Changes,
            _ => direction(first + second, threshold),
        }
    }

    /// The class's name in JSON and tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::Forward => "forward",
            Self::Backward => "backward",
            Self::Small => "small",
            Self::Changes => "changes",
        }
    }
}

/// How many seeds of a row fall in each class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct TravelClasses {
    /// Mostly forward.
    pub forward: u32,
    /// Mostly backward.
    pub backward: u32,
    /// Small movements.
    pub small: u32,
    /// Changes policy.
    pub changes: u32,
}

impl TravelClasses {
    /// Counts `classes`.
    pub fn of(classes: impl IntoIterator<Item = TravelClass>) -> Self {
        let mut counts = Self::default();
        for class in classes {
            *match class {
                TravelClass::Forward => &mut counts.forward,
                TravelClass::Backward => &mut counts.backward,
                TravelClass::Small => &mut counts.small,
                TravelClass::Changes => &mut counts.changes,
            } += 1;
        }
        counts
    }

    /// The count of `class`.
    pub fn get(&self, class: TravelClass) -> u32 {
        match class {
            TravelClass::Forward => self.forward,
            TravelClass::Backward => self.backward,
            TravelClass::Small => self.small,
            TravelClass::Changes => self.changes,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A test of 5 runs covering `first` and `second` mm per run in its halves.
    fn curve(first: f32, second: f32) -> Pooled {
        Pooled {
            runs: 5,
            distance_half_mm: 5.0 * first,
            distance_mm: 5.0 * (first + second),
            ..Pooled::default()
        }
    }

    #[test]
    fn the_halves_decide_the_class() {
        // Reference 100 mm per run: a half goes forward from 12.5 mm, a test from 25 mm.
        let class = |a, b| TravelClass::of(&curve(a, b), 100.0);
        assert_eq!(class(50.0, 50.0), TravelClass::Forward);
        assert_eq!(class(100.0, 0.0), TravelClass::Forward, "moves, then rests");
        assert_eq!(class(12.5, 12.5), TravelClass::Forward);
        assert_eq!(class(12.0, 12.0), TravelClass::Small);
        assert_eq!(class(-40.0, -20.0), TravelClass::Backward);
        assert_eq!(class(3.0, -2.0), TravelClass::Small, "the shuttle");
        assert_eq!(class(12.0, -12.0), TravelClass::Small);
        assert_eq!(class(60.0, -13.0), TravelClass::Changes, "turns round");
        assert_eq!(class(-30.0, 30.0), TravelClass::Changes);
        assert_eq!(TravelClass::of(&curve(1.0, 1.0), 0.0), TravelClass::Forward);
        assert_eq!(TravelClass::of(&curve(0.0, 0.0), -5.0), TravelClass::Small);
    }

    #[test]
    fn classes_are_counted() {
        let counts =
            TravelClasses::of([TravelClass::Small, TravelClass::Forward, TravelClass::Small]);
        assert_eq!(counts.get(TravelClass::Small), 2);
        assert_eq!(counts.get(TravelClass::Forward), 1);
        assert_eq!(counts.get(TravelClass::Changes), 0);
    }
}
