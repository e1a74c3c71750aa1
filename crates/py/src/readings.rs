//! The robot model and the reward of the environments, from their keyword arguments (the
//! settings of `Learner`, `run`, `compare`, `judge` and `Learner.train` are
//! `crate::settings`'). A value is named as its type's serde form names it (`epuck`,
//! `forward-escape`, ..., as `khepera --help`).

use khepera_lab::reflex::Reflex;
use khepera_lab::remedy::{Forbid, Remedies};
use pyo3::PyResult;
use qlearn::RewardRule;
use serde::de::{DeserializeOwned, IntoDeserializer};

use crate::errors;

/// The reading `value` names, or a `ConfigError` naming `field` and the readings there are.
fn pick<T: DeserializeOwned>(field: &str, value: &str) -> PyResult<T> {
    T::deserialize(value.into_deserializer()).map_err(|e: serde::de::value::Error| {
        errors::config(format!(
            "{field} must be one of its readings, not {value:?}: {e}"
        ))
    })
}

/// The robot model named `value` (`"khepera1"` or `"epuck"`).
pub fn robot(value: &str) -> PyResult<khepera_sim::RobotModel> {
    pick("robot_model", value)
}

/// Section 8's remedies (`forbid`: "none", "shuttle" or a file; `reward`: "paper" or
/// "forward"; `reflexes`: "none" or "braitenberg").
pub fn remedies(forbid: &str, reward: &str, reflexes: &str) -> PyResult<Remedies> {
    Ok(Remedies {
        forbid: Forbid::parse(forbid),
        reward: pick::<RewardRule>("reward", reward)?,
        reflexes: reflex(reflexes)?,
    })
}

/// The reflex a learner starts from.
pub fn reflex(reflexes: &str) -> PyResult<Reflex> {
    pick("reflexes", reflexes)
}

/// The reinforcement function with `forbid` and `reward` (a file is read here).
pub fn reward(forbid: &str, reward: &str) -> PyResult<qlearn::RewardConfig> {
    remedies(forbid, reward, "none")?
        .reward(qlearn::RewardConfig::default())
        .map_err(errors::lab)
}
