//! The reading options and the simulator's noise, from Python's keyword arguments. A reading
//! is named as its type's serde form names it (`seen-pairs`, `actions-stay`, ..., as
//! `khepera --help`).

use khepera_lab::experiment::RunConfig;
use khepera_lab::readings::Readings;
use khepera_lab::recipe::Recipe;
use khepera_lab::reflex::Reflex;
use khepera_lab::remedy::{Forbid, Remedies};
use khepera_sim::SimConfig;
use pyo3::PyResult;
use qlearn::RewardRule;
use qlearn::Rounding;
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

/// The Braitenberg vehicle's rounding.
pub fn rounding(value: &str) -> PyResult<Rounding> {
    pick("braitenberg_rounding", value)
}

/// The simulator of `robot` with the noise levels given (None: the robot's).
pub fn sim(
    robot: khepera_sim::RobotModel,
    wheel_noise: Option<f32>,
    sensor_gain_noise: Option<f32>,
    sensor_offset_noise: Option<f32>,
) -> PyResult<SimConfig> {
    let mut sim = robot.sim_config();
    if let Some(f) = wheel_noise {
        sim.drive.speed_noise = f;
    }
    if let Some(f) = sensor_gain_noise {
        sim.sensor.gain_noise = f;
    }
    if let Some(f) = sensor_offset_noise {
        sim.sensor.offset_noise = f;
    }
    sim.validate()
        .map_err(|e| errors::config(format!("noise: {e}")))?;
    Ok(sim)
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

/// The keyword arguments that `run` and `compare` share: the learners' readings
/// (`dyna_planning`, `cluster_forward`, `cluster_motion`, `cluster_spread`), the Braitenberg
/// vehicle's rounding, the simulator's noise, section 8's remedies and the recipe.
pub struct Settings<'a> {
    /// `dyna_planning`, `cluster_forward`, `cluster_motion`, `cluster_spread`.
    pub readings: [&'a str; 4],
    /// `braitenberg_rounding`.
    pub braitenberg_rounding: &'a str,
    /// `wheel_noise`, `sensor_gain_noise`, `sensor_offset_noise` (None: the default).
    pub noise: [Option<f32>; 3],
    /// `forbid`, `reward`, `reflexes`: each one not at the paper's value replaces the
    /// recipe's value of that remedy (as the command line's flags do).
    pub remedies: [&'a str; 3],
    /// `recipe`: `"paper"` or `"forward"` (`khepera_lab::recipe`).
    pub recipe: &'a str,
    /// `robot_model`: the simulated robot (`"khepera1"` or `"epuck"`), its simulator and its
    /// Braitenberg vehicle's weights.
    pub robot_model: &'a str,
}

impl Settings<'_> {
    /// Gives `base` these settings (a forbidden-sequence file is read here).
    pub fn apply(&self, base: &mut RunConfig) -> PyResult<()> {
        let [dyna, forward, motion, spread] = self.readings;
        base.readings = learner_readings(dyna, forward, motion, spread)?;
        base.readings.braitenberg_rounding = rounding(self.braitenberg_rounding)?;
        base.readings.robot = robot(self.robot_model)?;
        let [wheel, gain, offset] = self.noise;
        base.sim = sim(base.readings.robot, wheel, gain, offset)?;
        let [forbid, reward, reflexes] = self.remedies;
        recipe_settings(self.recipe, forbid, reward, reflexes)?
            .apply(base)
            .map_err(errors::lab)
    }
}
