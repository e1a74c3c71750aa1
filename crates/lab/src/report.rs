//! The results of runs and training as typed reports: the CLI's JSON and text tables and the
//! Python binding are all produced from these, so a result has one shape wherever it is read.

use qlearn::IndicatorReport;
use serde::{Deserialize, Serialize};

use crate::compare::{Comparison, CriterionConfig, Verdict};
use crate::experiment::{RunResult, TrainConfig, TrainResult};
use crate::inspect::MemoryDescription;
use crate::learners::{AnyLearner, LearnerKind};
use crate::remedy::Remedies;
use crate::stats::{MeanStd, Summary};

/// One run's seed and final indicators.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RunReport {
    /// The run's seed.
    pub seed: u64,
    /// Its indicators at the end.
    #[serde(flatten)]
    pub indicators: IndicatorReport,
    /// With a reflex: the share of the avoidance moves the reflex, not the learner, chose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_share: Option<f32>,
}

impl From<&RunResult> for RunReport {
    fn from(r: &RunResult) -> Self {
        Self {
            seed: r.seed,
            indicators: IndicatorReport::from(&r.indicators),
            reflex_share: r.reflex_share(),
        }
    }
}

/// The mean and spread of the runs' reflex shares, when the runs had a reflex.
pub fn reflex_share<'a>(runs: impl IntoIterator<Item = &'a RunReport>) -> Option<MeanStd> {
    let shares: Option<Vec<f64>> = runs
        .into_iter()
        .map(|r| r.reflex_share.map(f64::from))
        .collect();
    shares.filter(|s| !s.is_empty()).map(MeanStd::of)
}

/// The saved model a run used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModelReport {
    /// Its file.
    pub path: std::path::PathBuf,
    /// Its learner.
    pub learner: LearnerKind,
}

/// A controller run on several seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunsReport {
    /// `braitenberg`, `random` or `model`.
    pub controller: &'static str,
    /// The saved model, for `model`.
    pub model: Option<ModelReport>,
    /// The arena's name.
    pub arena: String,
    /// Control steps per run.
    pub steps: u32,
    /// Every run, in seed order.
    pub runs: Vec<RunReport>,
    /// Their indicators over runs.
    pub summary: Summary,
    /// With a reflex: the share of the avoidance moves it chose, over runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_share: Option<MeanStd>,
}

impl RunsReport {
    /// The controller's name for people: `model (LEARNER)` for a saved model.
    pub fn controller_name(&self) -> String {
        match &self.model {
            Some(m) => format!("model ({})", m.learner.name()),
            None => self.controller.to_owned(),
        }
    }
}

/// One trained run: its test (flattened: seed and indicators), its learning phase, and for the
/// map learners their neurones' Q values.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainRunReport {
    /// The test after learning.
    #[serde(flatten)]
    pub test: RunReport,
    /// The learning phase.
    pub learning: RunReport,
    /// Learning updates made.
    pub updates: u64,
    /// The memory at the end of learning.
    pub memory: MemoryDescription,
    /// Map learners: every neurone's Q at the end of learning.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_q: Option<Vec<f32>>,
    /// Map learners: whether every neurone's Q is non-negative at the end (section 6.2).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub all_q_non_negative: Option<bool>,
    /// When recorded: every neurone's Q after each learning move (figure 43).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub neuron_q: Option<Vec<Vec<f32>>>,
    /// When recorded: the neurones' mean Q after each learning move (figure 44).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_q: Option<Vec<f32>>,
    /// The learned criterion's verdict on the trained learner, when judged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub criterion: Option<VerdictReport>,
}

/// The learned criterion's verdict on one trained learner (`compare`'s frozen test of its
/// seed).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VerdictReport {
    /// Whether the test passes the criterion.
    pub passed: bool,
    /// The test's L+.
    pub l_plus: f32,
    /// The test's L-.
    pub l_minus: f32,
    /// The test's mean net forward distance per run, mm.
    pub distance_mm: f32,
    /// The Braitenberg vehicle's in the same sessions, mm.
    pub reference_mm: f32,
    /// The test's behaviour class of figure 47.
    pub class: &'static str,
}

impl From<&Verdict> for VerdictReport {
    fn from(v: &Verdict) -> Self {
        Self {
            passed: v.passed,
            l_plus: v.test.l_plus(),
            l_minus: v.test.l_minus(),
            distance_mm: v.test.distance_per_run_mm(),
            reference_mm: v.reference_mm,
            class: v.class.name(),
        }
    }
}

/// In how many runs every neurone of a map learner ends with a non-negative Q.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct QNonNegative {
    /// Runs whose every neurone ends with a non-negative Q.
    pub runs: usize,
    /// Runs.
    pub of: usize,
    /// `runs / of`.
    pub share: f64,
}

/// A learner trained and tested on several seeds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainReport {
    /// The learner.
    pub learner: LearnerKind,
    /// The arena of the learning.
    pub arena: String,
    /// The arena of the test (`arena` unless tested elsewhere).
    pub test_arena: String,
    /// Learning moves per run.
    pub iterations: u32,
    /// Avoidance moves of each test.
    pub test_moves: u32,
    /// The memory figure (percent of a table, or connections) over runs.
    pub memory: MeanStd,
    /// Every run, in seed order.
    pub runs: Vec<TrainRunReport>,
    /// The tests' indicators over runs.
    pub summary: Summary,
    /// Map learners: how many runs end with every neurone's Q non-negative.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub q_non_negative: Option<QNonNegative>,
    /// The learned criterion the runs were judged by, when judged.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub criterion: Option<CriterionConfig>,
    /// The section-8 remedies the learners were taught with, unless none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub remedies: Option<Remedies>,
    /// With a reflex: the share of the tests' avoidance moves it chose, over runs (0 when the
    /// tests are of the learner alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_share: Option<MeanStd>,
    /// Whether the tests were of the learner alone, its reflex off (`--test-reflex off`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub learner_alone: bool,
    /// The frozen tests over a suite of arenas, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suite: Option<crate::suite::SuiteReport>,
    /// The arenas the learning went through, episode by episode, when more than one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub train_arenas: Option<Vec<String>>,
}

impl TrainReport {
    /// The report of `results` (one trained learner per seed, in seed order) of `kind` learned
    /// in `arena` and tested in `test_arena` under `train`; `q_history`, when recorded, is every
    /// run's neurone Q after each learning move.
    pub fn new(
        kind: LearnerKind,
        (arena, test_arena): (&str, &str),
        train: &TrainConfig,
        results: &[(AnyLearner, TrainResult)],
        q_history: Option<&[Vec<Vec<f32>>]>,
    ) -> Self {
        let runs: Vec<TrainRunReport> = results
            .iter()
            .enumerate()
            .map(|(k, (learner, r))| {
                let final_q = learner.neuron_q_values().map(|q| q.to_vec());
                let history = q_history.and_then(|h| h.get(k)).cloned();
                TrainRunReport {
                    test: RunReport::from(&r.test),
                    learning: RunReport::from(&r.learning),
                    updates: r.updates,
                    memory: MemoryDescription::from(r.memory),
                    all_q_non_negative: final_q.as_ref().map(|q| q.iter().all(|&v| v >= 0.0)),
                    final_q,
                    mean_q: history.as_ref().map(|h| {
                        h.iter()
                            .map(|q| q.iter().sum::<f32>() / q.len().max(1) as f32)
                            .collect()
                    }),
                    neuron_q: history,
                    criterion: None,
                }
            })
            .collect();
        let finals: Option<Vec<bool>> = runs.iter().map(|r| r.all_q_non_negative).collect();
        let q_non_negative = finals.map(|finals| {
            let good = finals.iter().filter(|&&g| g).count();
            QNonNegative {
                runs: good,
                of: finals.len(),
                share: good as f64 / finals.len().max(1) as f64,
            }
        });
        Self {
            learner: kind,
            arena: arena.to_owned(),
            test_arena: test_arena.to_owned(),
            iterations: train.iterations,
            test_moves: train.test_moves,
            memory: MeanStd::of(results.iter().map(|(_, r)| f64::from(r.memory.figure()))),
            reflex_share: reflex_share(runs.iter().map(|r| &r.test)),
            learner_alone: false,
            suite: None,
            train_arenas: None,
            runs,
            summary: Summary::of(results.iter().map(|(_, r)| &r.test.indicators)),
            q_non_negative,
            criterion: None,
            remedies: None,
        }
    }

    /// This report with each run's verdict (`verdicts` in seed order) under `criterion`.
    pub fn judged(mut self, criterion: CriterionConfig, verdicts: &[Verdict]) -> Self {
        self.criterion = Some(criterion);
        for (run, verdict) in self.runs.iter_mut().zip(verdicts) {
            run.criterion = Some(VerdictReport::from(verdict));
        }
        self
    }

    /// This report naming the remedies the learners were taught with, unless none.
    pub fn taught_with(mut self, remedies: &Remedies) -> Self {
        self.remedies = (!remedies.is_default()).then(|| remedies.clone());
        self
    }

    /// The learning phases' indicators over runs.
    pub fn learning_summary(&self) -> Summary {
        Summary::of_reports(self.runs.iter().map(|r| &r.learning.indicators))
    }

    /// The learning updates over runs.
    pub fn updates(&self) -> MeanStd {
        MeanStd::of(self.runs.iter().map(|r| r.updates as f64))
    }
}

/// A comparison and the section-8 remedies its learners were taught with, unless none.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ComparisonReport<'a> {
    /// The comparison.
    #[serde(flatten)]
    pub comparison: &'a Comparison,
    /// The remedies, unless none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub remedies: Option<&'a Remedies>,
    /// Whether the frozen tests were of the learners alone, their reflex off.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub learner_alone: bool,
    /// Each learner's frozen tests over a suite of arenas, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub suites: Option<&'a [crate::suite::LearnerSuite]>,
}

impl<'a> ComparisonReport<'a> {
    /// The report of `comparison`, whose learners were taught with `remedies`.
    pub fn new(comparison: &'a Comparison, remedies: &'a Remedies) -> Self {
        Self {
            comparison,
            remedies: (!remedies.is_default()).then_some(remedies),
            learner_alone: false,
            suites: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::RunConfig;
    use khepera_sim::Arena;

    fn trained(kind: LearnerKind) -> TrainReport {
        let base = RunConfig::new(Arena::resolve("a4").expect("a4"), 1);
        let train = TrainConfig {
            iterations: 20,
            test_moves: 10,
            ..TrainConfig::default()
        };
        let results =
            crate::runs::train_many(&base, kind, &[1, 2], &train, &|| {}).expect("training");
        TrainReport::new(kind, ("a4", "a4"), &train, &results, None)
    }

    #[test]
    fn a_run_is_its_seed_beside_its_indicators() {
        let report = trained(LearnerKind::Qtable);
        let run = serde_json::to_value(&report.runs[0]).expect("serialises");
        let mut keys: Vec<&str> = run
            .as_object()
            .unwrap()
            .keys()
            .map(|k| k.as_str())
            .collect();
        keys.sort_unstable();
        assert_eq!(
            keys,
            [
                "avoidance_moves",
                "distance_mm",
                "encounters",
                "g",
                "l_minus",
                "l_plus",
                "learning",
                "memory",
                "seed",
                "steps",
                "updates"
            ]
        );
        assert_eq!(run["seed"], 1);
        assert_eq!(run["memory"]["kind"], "table");
        assert!(report.q_non_negative.is_none());
    }

    #[test]
    fn a_map_learner_reports_its_neurones_q() {
        let report = trained(LearnerKind::Som);
        let q = report.q_non_negative.expect("a map learner");
        assert_eq!(q.of, 2);
        let non_negative = report
            .runs
            .iter()
            .filter(|r| r.final_q.as_ref().unwrap().iter().all(|&v| v >= 0.0))
            .count();
        assert_eq!(q.runs, non_negative);
        let json = serde_json::to_value(&report).expect("serialises");
        assert_eq!(json["learner"], "som");
        assert_eq!(
            json["runs"][1]["final_q"].as_array().map(Vec::len),
            Some(16)
        );
        assert!(json["runs"][1].get("neuron_q").is_none(), "not recorded");
    }
}
