//! `judge`: the criterion's frozen test of `compare` for any policy, a Rust learner, a
//! reference controller or a Python callable (a Stable-Baselines3 agent, a hand-written rule).

use std::cell::RefCell;

use khepera_lab::compare::{test_controller, test_frozen, test_seed, travel_reference};
use khepera_lab::experiment::ControllerKind;
use khepera_lab::rows;
use khepera_lab::settings::{JudgeSettings, JudgeSetup};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use qlearn::{Controller, Situation, WheelCommand};

use crate::convert;
use crate::envs::MAX_SPEED;
use crate::errors;
use crate::learner::PyLearner;

/// A Python callable as the avoidance module: called with the situation (float32 array of 8
/// readings), it returns an action index (0-24) or `(left, right)` speeds. Its first error is
/// kept in `error` and the robot stopped for the rest of the test, which then fails with it.
struct Callable<'a, 'py> {
    policy: &'a Bound<'py, PyAny>,
    error: &'a RefCell<Option<PyErr>>,
}

impl Controller for Callable<'_, '_> {
    fn decide(&mut self, situation: &Situation) -> WheelCommand {
        if self.error.borrow().is_some() {
            return WheelCommand::STOP;
        }
        let obs = PyArray1::from_slice(self.policy.py(), situation);
        let decided = self
            .policy
            .call1((obs,))
            .and_then(|action| convert::command(&action, MAX_SPEED));
        decided.unwrap_or_else(|e| {
            *self.error.borrow_mut() = Some(e);
            WheelCommand::STOP
        })
    }
}

/// Runs the frozen test of `compare`'s criterion on `policy`. See the package's `judge`:
/// `settings` are `khepera_lab::settings::JudgeSettings`.
#[pyfunction]
#[pyo3(signature = (policy, **settings))]
pub fn judge<'py>(
    py: Python<'py>,
    policy: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings: JudgeSettings = crate::settings::from_kwargs(py, "judge", settings)?;
    let JudgeSetup { base, seed, config } = settings.resolve().map_err(errors::lab)?;
    let (pooled, steps) = if let Ok(learner) = policy.cast::<PyLearner>() {
        let learner = PyLearner::read(learner)?.inner.clone();
        py.detach(|| test_frozen(&base, seed, &config, &learner))
            .map_err(errors::lab)?
    } else if let Ok(name) = policy.extract::<String>() {
        let kind = match name.as_str() {
            "braitenberg" => ControllerKind::Braitenberg,
            "random" => ControllerKind::Random,
            other => {
                return Err(errors::config(format!(
                    "policy {other:?} is not a reference controller (braitenberg or random); \
                     pass a Learner or a callable"
                )));
            }
        };
        py.detach(|| {
            test_controller(&base, seed, &config, &mut |index| -> Box<dyn Controller> {
                kind.build(test_seed(seed, index))
            })
        })
        .map_err(errors::lab)?
    } else if policy.is_callable() {
        // The callable runs with the GIL held, one wrapper per start pose.
        let error = RefCell::new(None);
        let result = test_controller(&base, seed, &config, &mut |_| {
            Box::new(Callable {
                policy,
                error: &error,
            })
        });
        if let Some(e) = error.into_inner() {
            return Err(e);
        }
        result.map_err(errors::lab)?
    } else {
        return Err(errors::config(
            "policy must be a Learner, \"braitenberg\", \"random\" or a callable \
             (situation -> action index or (left, right))",
        ));
    };
    let reference_mm = py
        .detach(|| travel_reference(&base, seed, &config))
        .map_err(errors::lab)?;
    // What the test found, as `compare`'s cells report it.
    let verdict = rows::Verdict::of(&pooled, steps, &config.criterion, reference_mm);
    crate::columns::record(py, &verdict)
}
