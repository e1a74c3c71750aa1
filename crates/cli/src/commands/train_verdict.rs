//! `train`'s report of the learned criterion: each trained learner under `compare`'s frozen
//! test of the same seed, beside the Braitenberg vehicle's travel in the same sessions.

use khepera_lab::compare::{CompareConfig, TravelClasses, Verdict};
use khepera_lab::experiment::{RunConfig, TrainResult};
use khepera_lab::learners::AnyLearner;
use khepera_lab::stats::MeanStd;

/// The verdict on every trained learner, in seed order, in parallel.
pub fn verdicts(
    base: &RunConfig,
    config: &CompareConfig,
    results: &[(AnyLearner, TrainResult)],
) -> anyhow::Result<Vec<Verdict>> {
    use rayon::prelude::*;
    Ok(results
        .par_iter()
        .map(|(learner, r)| Verdict::of(base, r.test.seed, config, learner))
        .collect::<Result<_, _>>()?)
}

/// The summary line of the verdicts.
pub fn line(config: &CompareConfig, arena: &str, starts: usize, verdicts: &[Verdict]) -> String {
    let c = &config.criterion;
    let passed = verdicts.iter().filter(|v| v.passed).count();
    let mean = |f: fn(&Verdict) -> f32| MeanStd::of(verdicts.iter().map(|v| f64::from(f(v))));
    let distance = mean(|v| v.test.distance_per_run_mm());
    let reference = mean(|v| v.reference_mm);
    let k = TravelClasses::of(verdicts.iter().map(|v| v.class));
    let travel = if c.min_travel == 0.0 {
        String::new()
    } else {
        format!(", distance >= {} x the Braitenberg vehicle's", c.min_travel)
    };
    format!(
        "\nthe learned criterion (`khepera compare`'s frozen test of the same seed: {} avoidance \
         moves from each of the {starts} start poses of {arena}; L- <= {}, L+ >= {}{travel}): \
         passed by {passed} of {} runs\n\
         distance per test run {distance:.0} mm, the Braitenberg vehicle's {reference:.0} mm; \
         forward/backward/small/changes (figure 47): {}/{}/{}/{}",
        c.test_moves,
        c.max_collisions,
        c.min_positive,
        verdicts.len(),
        k.forward,
        k.backward,
        k.small,
        k.changes,
    )
}
