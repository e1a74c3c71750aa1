//! Guards that watching a comparison (its recordings) sees every step of each cell's session
//! and changes no result.

use std::sync::{Arc, Mutex};

use khepera_lab::compare::{CellObserver, CompareConfig, Subject, compare, unwatched};
use khepera_lab::error::LabError;
use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::observer::{Phase, StepView};
use khepera_sim::Arena;
use qlearn::Observer;

/// What one cell's observer saw.
#[derive(Debug, Default, Clone, PartialEq)]
struct Seen {
    steps: u64,
    learned: u32,
    last_step: u64,
    phases: Vec<Phase>,
    with_learner: u64,
    ended: u32,
}

struct Counter(Arc<Mutex<Seen>>);

/// Every cell's observer, by subject and seed, in the order they were made.
type Log = Arc<Mutex<Vec<(Subject, u64, Arc<Mutex<Seen>>)>>>;

impl Observer<StepView, AnyLearner> for Counter {
    type Error = LabError;

    fn step(&mut self, view: &StepView, learner: Option<&AnyLearner>) -> Result<(), LabError> {
        let mut seen = self.0.lock().unwrap();
        seen.steps += 1;
        seen.learned += u32::from(view.outcome.learned);
        assert_eq!(
            view.step,
            seen.last_step + 1,
            "steps are numbered 1, 2, ..."
        );
        seen.last_step = view.step;
        if !seen.phases.contains(&view.phase) {
            seen.phases.push(view.phase);
        }
        seen.with_learner += u64::from(learner.is_some());
        Ok(())
    }

    fn end(&mut self) -> Result<(), LabError> {
        self.0.lock().unwrap().ended += 1;
        Ok(())
    }
}

#[test]
fn a_watched_comparison_is_the_comparison_and_shows_every_session_step() {
    let base = RunConfig::new(Arena::resolve("a4").unwrap(), 11);
    let config = CompareConfig {
        budget: 120,
        ..CompareConfig::default()
    };
    let kinds = [LearnerKind::Qtable, LearnerKind::Som];
    let seeds = [11, 12];
    let plain = compare(&base, &kinds, &seeds, &config, &|| {}, &|| {}, &unwatched).unwrap();
    let log: Log = Arc::default();
    let watched = compare(
        &base,
        &kinds,
        &seeds,
        &config,
        &|| {},
        &|| {},
        &|s, seed| {
            let seen = Arc::new(Mutex::new(Seen::default()));
            log.lock().unwrap().push((s, seed, seen.clone()));
            Ok(Some(Box::new(Counter(seen)) as Box<CellObserver<'static>>))
        },
    )
    .unwrap();
    assert_eq!(
        serde_json::to_string(&watched).unwrap(),
        serde_json::to_string(&plain).unwrap(),
        "watching changed a result"
    );
    let log = log.lock().unwrap();
    assert_eq!(log.len(), plain.cells.len(), "one observer per cell");
    for cell in &plain.cells {
        let (_, _, seen) = log
            .iter()
            .find(|(s, seed, _)| *s == cell.subject && *seed == cell.seed)
            .expect("the cell was watched");
        let seen = seen.lock().unwrap().clone();
        assert_eq!(seen.ended, 1, "{cell:?}");
        match cell.subject {
            Subject::Learner(_) => {
                assert_eq!(seen.learned, cell.moves, "every learning move is shown");
                assert_eq!(seen.phases, [Phase::Learning]);
                assert_eq!(seen.with_learner, seen.steps);
                assert!(seen.steps < cell.steps, "the tests are not shown");
            }
            Subject::Reference(_) => {
                assert_eq!(seen.phases, [Phase::Run]);
                assert_eq!(seen.with_learner, 0);
                assert!(
                    seen.steps > 0 && seen.steps < cell.steps,
                    "the first start's test"
                );
            }
        }
    }
}
