//! The reading options of `Learner` and the environments, from their keyword arguments (the
//! settings of `run`, `compare`, `judge` and `Learner.train` are `crate::settings`'). A
//! reading is named as its type's serde form names it (`seen-pairs`, `actions-stay`, ..., as
//! `khepera --help`).

use khepera_lab::Readings;
use khepera_lab::recipe::Recipe;
use khepera_lab::remedy::{Forbid, Reflex, Remedies};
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

/// The learners' readings.
pub fn learner_readings(
    dyna_planning: &str,
    cluster_forward: &str,
    cluster_motion: &str,
    cluster_spread: &str,
) -> PyResult<Readings> {
    Ok(Readings {
        dyna_planning: pick("dyna_planning", dyna_planning)?,
        cluster_forward: pick("cluster_forward", cluster_forward)?,
        cluster_motion: pick("cluster_motion", cluster_motion)?,
        cluster_spread: pick("cluster_spread", cluster_spread)?,
        ..Readings::default()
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

/// The recipe named `value` (`"paper"` or `"forward"`).
pub fn recipe(value: &str) -> PyResult<Recipe> {
    pick("recipe", value)
}

/// A recipe (`"paper"` or `"forward"`, `khepera_lab::recipe`) with the remedies given beside
/// it: each of `forbid`, `reward`, `reflexes` not at the paper's value replaces the recipe's
/// value of that remedy (as the command line's flags do).
pub fn recipe_settings(
    recipe: &str,
    forbid: &str,
    reward: &str,
    reflexes: &str,
) -> PyResult<khepera_lab::recipe::Settings> {
    let given = remedies(forbid, reward, reflexes)?;
    let mut settings = self::recipe(recipe)?.settings();
    let paper = Remedies::default();
    if given.forbid != paper.forbid {
        settings.remedies.forbid = given.forbid;
    }
    if given.reward != paper.reward {
        settings.remedies.reward = given.reward;
    }
    if given.reflexes != paper.reflexes {
        settings.remedies.reflexes = given.reflexes;
    }
    Ok(settings)
}
